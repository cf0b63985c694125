#pragma once
// The uniform grid over the die's bounding box that the comparison samples
// both methods onto, and the share of each cell that lies inside the die.

#include <vector>

#include "geometry/outline.hpp"

namespace diefill::geometry {

struct UniformGrid {
  Vec2 origin{0.0, 0.0};  // lower-left corner of cell (0, 0)
  double spacing = 0.0;
  int nx = 0, ny = 0;

  // Covers `bounds` with square cells of `spacing`; the last row and column
  // reach past the box when its sides are not multiples of the spacing.
  static UniformGrid covering(const Box& bounds, double spacing);

  int cell_count() const { return nx * ny; }
  int index(int i, int j) const { return j * nx + i; }  // x runs fastest
  Box cell(int i, int j) const;
  double cell_area() const { return spacing * spacing; }
};

// Per cell (in `grid.index` order), the fraction of its area inside the
// outline: 1 inside, 0 outside, in between for cells cut by the outline, at
// any angle. Exact up to round-off (a cell within 1e-9 of whole counts as 1).
std::vector<double> inside_fraction(const Outline& outline, const UniformGrid& grid);

}  // namespace diefill::geometry
