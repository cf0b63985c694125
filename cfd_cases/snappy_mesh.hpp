#pragma once
// The snappyHexMesh plan of a die whose outline has slanted edges (blockMesh
// stays the route for rectilinear outlines, where it is exact): a background
// blockMesh box one cell beyond the outline's bounding box, cells of about the
// study's cell size with faces through every axis-parallel edge (so those are
// meshed exactly), the outline extruded through the thickness as an STL surface
// with one solid per patch (walls, atmosphere, vent), castellated on it
// without refinement or layers: the cells kept are the background's whose
// centre lies inside the die, then snapped: the points of the cells the
// surface cuts move onto it (only theirs: no smoothing into the interior), so a
// slanted wall is a plane again. Those skewed cells are then numbered even
// (renumberMesh, skewed_cells_on_even_numbers): Debian's v1912 build returns
// fvc::reconstruct wrong in every odd-numbered cell that is not orthogonal,
// which made interFoam diverge on any snapped mesh (docs/cfd-models.md, "The
// mesh"). The background and the snapped mesh are one cell thick; its back
// patch is then extruded through the thickness (extrudeMesh, as the tutorial
// incompressible/pimpleFoam/RAS/wingMotion does), to one cell in 2D, to the
// depth's cells in 3D, so that every cell is a prism with planar front and back
// faces and a slanted wall is one plane through the depth (snapping a 3D
// background moved points in z and off the floor: non-orthogonality 65 deg).
// createPatch makes front and back `frontAndBack` (`empty`) in 2D, part of
// `walls` in 3D.

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "cfd_cases/block_mesh.hpp"
#include "geometry/outline.hpp"

namespace diefill::cfd {

struct SnappyMesh {
  geometry::Box background;         // x-y extent of the background box
  int nx = 1, ny = 1;               // background cells (the background is one cell thick)
  int nz = 1;                       // cells through the thickness, made by extrudeMesh: 1 in 2D
  // The background's cell faces along x and y (nx + 1, ny + 1 of them): through
  // every axis-parallel edge's coordinates, cells of about the cell size.
  std::vector<double> x_faces, y_faces;
  double z_min = 0.0, z_max = 0.0;  // the mesh's thickness: one cell in 2D, the die depth in 3D
  bool two_d = true;
  std::vector<geometry::EdgeKind> surface_kinds;    // the kinds of edge the outline has: one STL solid each
  Eigen::Vector3d location_in_mesh{0.0, 0.0, 0.0};  // a background cell centre well inside the outline
  // The background cells whose centre lies inside the outline, one block each:
  // the cells castellation keeps (a cell the surface cuts stays when its centre
  // is on the die's side), so the start fill and the cell count are exact.
  BlockMesh cells_inside;

  // The background and the snapped slab: one of the nz cells through the thickness.
  double slab_thickness() const { return (z_max - z_min) / nz; }
};

// `cell_size` > 0. In 2D (depth 0) the mesh is one cell of cell_size thick.
SnappyMesh plan_snappy_mesh(const geometry::Outline& outline, double cell_size, double depth);

// system/blockMeshDict of the background box (without the FoamFile header's banner).
std::string background_block_mesh_dict(const SnappyMesh& mesh);
// constant/triSurface/die.stl: the outline's edges extruded one cell beyond
// the thickness on both sides, one ASCII solid per patch, normals outward.
std::string die_surface_stl(const geometry::Outline& outline, const SnappyMesh& mesh);
// system/snappyHexMeshDict, system/extrudeMeshDict and
// system/createPatchDict (without the FoamFile header's banner).
std::string snappy_hex_mesh_dict(const SnappyMesh& mesh);
std::string extrude_mesh_dict(const SnappyMesh& mesh);
std::string create_patch_dict(const SnappyMesh& mesh);

// snappyHexMesh's refinement records in constant/polyMesh (hexRef8's cell and
// point levels, its edge length, the surface each face snapped to): sized for
// the snapped slab, wrong for the extruded mesh (3D: 224 levels for 448
// cells), and read by renumberMesh, decomposePar and any later refinement, so
// removed after extrudeMesh.
inline constexpr const char* kSnappyRefinementFiles[] = {"cellLevel", "pointLevel", "level0Edge", "surfaceIndex"};

// system/renumberMeshDict: renumberMesh's manual method, reading constant/cellMap.
std::string renumber_mesh_dict();

// The cell order that puts every skewed cell (one whose reconstruction tensor,
// the sum over its faces of n n |Sf|, has off-diagonal components: a cell
// snapping moved) on an even number and the orthogonal cells on the odd ones,
// read from an ASCII polyMesh (points, faces, owner, neighbour). Debian's
// OpenFOAM v1912 (1912.200626) computes fvc::reconstruct wrong in every
// odd-numbered cell whose tensor is not diagonal (measured: potentialFoam's
// uniform flow through a 5 deg parallelogram channel comes out 38 times too
// fast in exactly the odd cells), and interFoam's and twoPhaseEulerFoam's
// velocity is that reconstruction: the error grows 10 to 1000 times a step.
struct CellOrder {
  std::vector<long> new_to_old;  // renumberMesh's manual cellMap: the old cell at each new number
  long skewed = 0;               // cells with a non-diagonal reconstruction tensor
};
// Throws std::runtime_error when the mesh cannot be read, or when more than
// half its cells are skewed (no such order).
CellOrder skewed_cells_on_even_numbers(const std::filesystem::path& poly_mesh);
// constant/cellMap, the labelList renumberMesh's manual method reads.
std::string cell_map_file(const CellOrder& order);

}  // namespace diefill::cfd
