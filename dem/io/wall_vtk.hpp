#pragma once
// The die and every wall set as ParaView files beside the particles: one file
// per frame with each wall where it is at that frame (a moving feed shoe, a
// vibrated die; a gate only while it is there) and the outline's open edges,
// and the series file that lists them.

#include <filesystem>
#include <vector>

#include "dem/walls.hpp"
#include "geometry/study.hpp"

namespace diefill::dem {

// What a cell of walls_NNNNNN.vtp is (its `kind` cell value).
enum class WallCellKind { wall = 0, vent = 1, open = 2, wall_set = 3 };

// Writes vtk/walls_NNNNNN.vtp for frame `index` and rewrites vtk/walls.pvd.
// 2D: a line per wall and open edge, in the plane z = 0. 3D: a quadrilateral
// per face (a periodic die's faces over [0, depth]), a triangle per triangle,
// the outline's polygon for the front and back planes, and a quadrilateral
// per open edge. Cell data: `kind` (WallCellKind), `set` (0: the die, then
// the study's [dem.walls] sets in order, -1 for open edges; their names in
// the field data `set_names`), `index` (the outline edge or wall number).
template <int dim>
void write_walls_vtk(const std::filesystem::path& dem_dir, int index, const Study& study,
                     const std::vector<Wall<dim>>& walls, const std::vector<double>& frame_times);

}  // namespace diefill::dem
