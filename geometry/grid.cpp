#include "geometry/grid.hpp"

#include "geometry/polygon_clip.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace diefill::geometry {

UniformGrid UniformGrid::covering(const Box& bounds, double spacing) {
  if (!(spacing > 0.0)) throw std::invalid_argument("grid spacing must be positive");
  UniformGrid grid;
  grid.origin = bounds.min;
  grid.spacing = spacing;
  // The small allowance keeps a side that is a whole multiple of the spacing
  // from gaining an extra sliver of a cell to round-off.
  grid.nx = std::max(1, static_cast<int>(std::ceil(bounds.width() / spacing - 1e-9)));
  grid.ny = std::max(1, static_cast<int>(std::ceil(bounds.height() / spacing - 1e-9)));
  return grid;
}

Box UniformGrid::cell(int i, int j) const {
  const Vec2 lo = origin + spacing * Vec2(i, j);
  return {lo, lo + Vec2(spacing, spacing)};
}

namespace {

// Rectangles tile a rectilinear outline without overlap, so adding each one's
// overlap with the cells it touches gives every cell's inside area exactly
// once. This is the sum the comparison's stored results were made with.
void add_rectangle_areas(const Outline& outline, const UniformGrid& grid, std::vector<double>& area) {
  for (const Box& r : outline.rectangles()) {
    const int i0 = std::max(0, static_cast<int>(std::floor((r.min.x() - grid.origin.x()) / grid.spacing)));
    const int j0 = std::max(0, static_cast<int>(std::floor((r.min.y() - grid.origin.y()) / grid.spacing)));
    const int i1 = std::min(grid.nx - 1, static_cast<int>(std::floor((r.max.x() - grid.origin.x()) / grid.spacing)));
    const int j1 = std::min(grid.ny - 1, static_cast<int>(std::floor((r.max.y() - grid.origin.y()) / grid.spacing)));
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        area[grid.index(i, j)] += overlap_area(r, grid.cell(i, j));
      }
    }
  }
}

// Any outline: the polygon clipped to each row of cells, then that strip to
// each cell of the row (exact, polygon_clip.cpp). Clipping to the row first
// keeps each cell's clip to the few corners near it.
void add_clipped_areas(const Outline& outline, const UniformGrid& grid, std::vector<double>& area) {
  for (int j = 0; j < grid.ny; ++j) {
    const Box row_box = grid.cell(0, j);
    const Ring row = clip_to_band(outline.vertices(), 1, row_box.min.y(), row_box.max.y());
    if (row.size() < 3) continue;
    for (int i = 0; i < grid.nx; ++i) {
      const Box cell = grid.cell(i, j);
      area[grid.index(i, j)] = std::abs(signed_area(clip_to_band(row, 0, cell.min.x(), cell.max.x())));
    }
  }
}

}  // namespace

std::vector<double> inside_fraction(const Outline& outline, const UniformGrid& grid) {
  std::vector<double> fraction(grid.cell_count(), 0.0);
  if (outline.is_rectilinear()) {
    add_rectangle_areas(outline, grid, fraction);
  } else {
    add_clipped_areas(outline, grid, fraction);
  }
  // A cell wholly inside sums to its area only up to round-off (a cell's corners
  // are origin + i h, its area their differences squared): within 1e-9 it is 1, so
  // that tests of "wholly inside" (fraction >= 1) take it.
  for (double& f : fraction) {
    f /= grid.cell_area();
    if (f > 1.0 - 1e-9) f = 1.0;
  }
  return fraction;
}

}  // namespace diefill::geometry
