#pragma once
// The die's walls as LAMMPS represents them: axis-aligned blocks of solid, each
// a region with `side out` and its own `fix wall/gran/region`. A block gives a
// particle outside it one contact at its nearest point (a face, an edge or a
// corner: LAMMPS's RegBlock::surface_exterior), which is DieFill's five-region
// rule (dem/walls.hpp) wherever no two blocks answer for the same wall. So
// every straight wall is one face of one block, and the two walls of each
// reflex corner of the die (a corner of solid that points into the powder) are
// faces of the same block, whose corner it is. (A union region, LAMMPS's way to
// join blocks, gives NaN forces on exterior contacts in 29 Sep 2021; an
// interior union of the die's own rectangles drops contacts at reflex corners.)

#include <Eigen/Core>
#include <string>
#include <vector>

#include "geometry/outline.hpp"

namespace diefill::engines {

struct SolidBlock {
  Eigen::Vector2d lo = Eigen::Vector2d::Zero(), hi = Eigen::Vector2d::Zero();
  std::vector<int> edges;  // the outline's wall and vent edges on its faces
};

// The blocks of a rectilinear outline, each `thickness` (at most) deep into the
// solid beside its walls, none reaching into the die. Throws std::runtime_error
// saying which edge or corner cannot be so represented (a slanted edge, a wall
// whose block would reach into the die).
std::vector<SolidBlock> solid_blocks(const geometry::Outline& outline, double thickness);

// Checks that the blocks give every particle centre within `reach` of a wall
// the contacts DieFill's walls give it (same count, distances and normals to
// round-off), on a grid of centres `spacing` apart over the die and rings
// around each corner. Returns an empty string, or the first centre where they
// differ and how.
std::string blocks_mismatch(const geometry::Outline& outline, const std::vector<SolidBlock>& blocks, double reach,
                            double spacing);

}  // namespace diefill::engines
