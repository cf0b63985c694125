#pragma once
// The snappyHexMesh plan of a die whose outline has slanted edges (blockMesh
// stays the route for rectilinear outlines, where it is exact): a background
// blockMesh box one cell beyond the outline's bounding box, cells of about the
// study's cell size with faces through every axis-parallel edge (so those are
// meshed exactly), the outline extruded through the thickness as an STL surface
// with one solid per patch (walls, atmosphere, vent), castellated on it
// without refinement or layers: the cells kept are the background's whose
// centre lies inside the die, a staircase along a slanted wall. Not snapped:
// interFoam at rest diverges on the snapped meshes (docs/cfd-models.md, "The
// mesh"); snappy_hex_mesh_dict says so where it sets `snap false`. 2D: the one-cell slab's back
// patch is extruded again to one cell (extrudeMesh, as the tutorial
// incompressible/pimpleFoam/RAS/wingMotion does) so that every cell is a prism
// with planar front and back faces, and createPatch makes them `frontAndBack`
// (`empty`). 3D: the background's front and back faces are the `walls` patch
// itself, so the die's front and back walls are exact planes.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "cfd_cases/block_mesh.hpp"
#include "geometry/outline.hpp"

namespace diefill::cfd {

struct SnappyMesh {
  geometry::Box background;         // x-y extent of the background box
  int nx = 1, ny = 1, nz = 1;       // background cells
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

};

// `cell_size` > 0. In 2D (depth 0) the mesh is one cell of cell_size thick.
SnappyMesh plan_snappy_mesh(const geometry::Outline& outline, double cell_size, double depth);

// system/blockMeshDict of the background box (without the FoamFile header's banner).
std::string background_block_mesh_dict(const SnappyMesh& mesh);
// constant/triSurface/die.stl: the outline's edges extruded one cell beyond
// the thickness on both sides, one ASCII solid per patch, normals outward.
std::string die_surface_stl(const geometry::Outline& outline, const SnappyMesh& mesh);
// system/snappyHexMeshDict, system/extrudeMeshDict (2D only) and
// system/createPatchDict (without the FoamFile header's banner).
std::string snappy_hex_mesh_dict(const SnappyMesh& mesh);
std::string extrude_mesh_dict(const SnappyMesh& mesh);
std::string create_patch_dict(const SnappyMesh& mesh);

}  // namespace diefill::cfd
