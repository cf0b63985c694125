#pragma once
// The blockMesh plan of a die: one hex block per rectangle of the outline's
// tensor grid, a whole number of cells per grid interval (shared by every
// block on that interval, so neighbouring blocks conform), and each boundary
// face of each block assigned to the patch of the outline edge it lies on.
// Written from C++ because v1912's #calc needs a compiler and #eval gives
// doubles, which blockMesh refuses as cell counts.

#include <array>
#include <map>
#include <string>
#include <vector>

#include "geometry/outline.hpp"

namespace diefill::cfd {

// One boundary face of one block, as its four vertex numbers (outward normal).
using BlockFace = std::array<int, 4>;

struct BlockMesh {
  std::vector<double> x_breaks, y_breaks;  // the tensor grid (from the outline)
  std::vector<int> x_cells, y_cells;       // cells per grid interval
  double z_min = 0.0, z_max = 0.0;         // thickness: one cell in 2D, the die depth in 3D
  int z_cells = 1;
  bool two_d = true;                       // front and back are `empty`
  // Vertices as grid indices (i, j, k with k 0 or 1); numbered by position here.
  std::vector<std::array<int, 3>> vertices;
  struct Block {
    int i = 0, j = 0;           // the grid interval this block spans
    std::array<int, 8> corners;  // vertex numbers in blockMesh's hex order
  };
  std::vector<Block> blocks;
  // Patch name -> its faces. Names: walls, atmosphere, vent (for the outline's
  // edges) and, in 2D, frontAndBack. Patches without faces are left out.
  std::map<std::string, std::vector<BlockFace>> patches;

  long cell_count() const;
  // Sum of the blocks' areas in the x-y plane (m^2).
  double area() const;
};

// `cell_size` > 0. In 2D (depth 0) the mesh is one cell of cell_size thick.
BlockMesh plan_block_mesh(const geometry::Outline& outline, double cell_size, double depth);

// The OpenFOAM patch name and type of an edge kind.
const char* patch_name(geometry::EdgeKind kind);

// system/blockMeshDict for the plan (without the FoamFile header's banner).
std::string block_mesh_dict(const BlockMesh& mesh);

}  // namespace diefill::cfd
