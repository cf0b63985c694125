// Shows that the compare grid's mask gives each cell the exact share of its
// area inside the die: 1 inside, 0 outside, the cut share on the outline, for
// axis-parallel and slanted edges alike.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "geometry/grid.hpp"
#include "geometry/polygon_clip.hpp"

namespace diefill::geometry {
namespace {

TEST(Grid, CoversTheBoundingBox) {
  const UniformGrid g = UniformGrid::covering({{0, 0}, {0.4, 1.05}}, 0.1);
  EXPECT_EQ(g.nx, 4);   // 0.4 / 0.1 is 4 up to round-off: no extra sliver column
  EXPECT_EQ(g.ny, 11);  // 10.5 cells: the last row reaches past the box
}

TEST(Grid, CellHalfOutsideCountsByHalf) {
  // Unit square on a grid of spacing 0.4 starting at (-0.2, -0.2).
  const Outline o({{0, 0}, {1, 0}, {1, 1}, {0, 1}}, std::vector<EdgeKind>(4, EdgeKind::wall));
  UniformGrid g;
  g.origin = {-0.2, -0.2};
  g.spacing = 0.4;
  g.nx = g.ny = 4;
  const auto f = inside_fraction(o, g);
  EXPECT_DOUBLE_EQ(f[g.index(0, 1)], 0.5);   // left column: x in [-0.2, 0.2], half inside
  EXPECT_DOUBLE_EQ(f[g.index(0, 0)], 0.25);  // corner cell: a quarter inside
  EXPECT_DOUBLE_EQ(f[g.index(1, 1)], 1.0);   // fully inside
  EXPECT_DOUBLE_EQ(f[g.index(3, 1)], 0.0);   // x in [1.0, 1.4]: outside
  // Inside area over the grid equals the outline's area (each fraction is exact).
  const double inside = std::accumulate(f.begin(), f.end(), 0.0) * g.cell_area();
  EXPECT_NEAR(inside, 1.0, 1e-12);
}

TEST(Grid, InsideAreaOfThePocketDieIsItsArea) {
  const Outline o({{0, 0.15}, {0.30, 0.15}, {0.30, 0}, {0.40, 0}, {0.40, 0.35}, {0.39, 0.35}, {0.34, 0.35},
                   {0.34, 0.25}, {0.30, 0.25}, {0.30, 1.05}, {0, 1.05}},
                  std::vector<EdgeKind>(11, EdgeKind::wall));
  for (double h : {0.01, 0.007, 0.033}) {
    const UniformGrid g = UniformGrid::covering(o.bounding_box(), h);
    const auto f = inside_fraction(o, g);
    const double inside = std::accumulate(f.begin(), f.end(), 0.0) * g.cell_area();
    EXPECT_NEAR(inside, o.area(), 1e-12) << "spacing " << h;
  }
}

TEST(Grid, EveryCellWhollyInsideCountsAsWhole) {
  // A die whose walls lie at multiples of h from 0 (0.15, 0.25, 0.34 on 0.01 m):
  // its cells' corners are origin + i h in floating point, so their areas are h^2
  // only up to round-off; a cell wholly inside must still be exactly 1, since the
  // comparison's interior masks test fraction >= 1 (the thesis die lost 86 of 432
  // such cells to round-off before).
  const Outline o({{0, 0.15}, {0.30, 0.15}, {0.30, 0}, {0.40, 0}, {0.40, 0.35}, {0.39, 0.35}, {0.34, 0.35},
                   {0.34, 0.25}, {0.30, 0.25}, {0.30, 1.05}, {0, 1.05}},
                  std::vector<EdgeKind>(11, EdgeKind::wall));
  const UniformGrid g = UniformGrid::covering(o.bounding_box(), 0.01);
  const auto f = inside_fraction(o, g);
  int whole = 0, between = 0;
  for (double x : f) {
    whole += x == 1.0;
    between += x > 0.0 && x < 1.0;
  }
  // Every corner of the outline lies on the grid's lines: no cell is cut, and the
  // cells wholly inside are the die's area over h^2 (3010).
  EXPECT_EQ(between, 0);
  EXPECT_EQ(whole, static_cast<int>(std::lround(o.area() / g.cell_area())));
}


// Area of the triangle x, y >= 0, x + y <= 1 within [0, a] x [0, b] (a, b in
// [0, 1]): the rectangle less the corner beyond the hypotenuse.
double triangle_area_below(double a, double b) {
  const double beyond = std::max(0.0, a + b - 1.0);
  return a * b - 0.5 * beyond * beyond;
}

TEST(Grid, SlantedEdgeCellsTakeTheirCutShare) {
  const Outline t({{0, 0}, {1, 0}, {0, 1}}, std::vector<EdgeKind>(3, EdgeKind::wall));
  // A spacing that puts no grid line through a corner but the origin's.
  const UniformGrid g = UniformGrid::covering(t.bounding_box(), 0.13);
  ASSERT_EQ(g.nx, 8);  // 1 / 0.13 = 7.7: the last column reaches past x = 1
  const auto f = inside_fraction(t, g);
  int cut = 0;
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) {
      const Box c = g.cell(i, j);
      const auto in_triangle = [](double v) { return std::clamp(v, 0.0, 1.0); };
      const double expected = triangle_area_below(in_triangle(c.max.x()), in_triangle(c.max.y())) -
                              triangle_area_below(in_triangle(c.min.x()), in_triangle(c.max.y())) -
                              triangle_area_below(in_triangle(c.max.x()), in_triangle(c.min.y())) +
                              triangle_area_below(in_triangle(c.min.x()), in_triangle(c.min.y()));
      // Round-off of a few products of numbers below 1, over a cell area of 0.0169.
      EXPECT_NEAR(f[g.index(i, j)], expected / g.cell_area(), 1e-13) << "cell " << i << ", " << j;
      cut += f[g.index(i, j)] > 0.0 && f[g.index(i, j)] < 1.0;
    }
  }
  EXPECT_GE(cut, g.nx);  // the hypotenuse cuts at least a cell a column
}

TEST(Grid, InsideAreaOfASlantedDieIsItsArea) {
  // A hopper: a feed column 0.3 wide narrowing over slanted walls into a cavity 0.1 wide.
  const Outline o({{0.10, 0}, {0.20, 0}, {0.20, 0.10}, {0.30, 0.25}, {0.30, 0.60}, {0, 0.60}, {0, 0.25},
                   {0.10, 0.10}},
                  std::vector<EdgeKind>(8, EdgeKind::wall));
  // By hand: cavity 0.1 x 0.1, the hopper a trapezoid (0.1 + 0.3) / 2 x 0.15, column 0.3 x 0.35.
  EXPECT_NEAR(o.area(), 0.01 + 0.03 + 0.105, 1e-15);
  for (double h : {0.01, 0.007, 0.033}) {
    const UniformGrid g = UniformGrid::covering(o.bounding_box(), h);
    const auto f = inside_fraction(o, g);
    // Each cell's share is exact to round-off (about 1e-16 of its area); their
    // sum over some 10^4 cells and the 1e-9 rounding up of nearly whole cells
    // stay far below 1e-11 of the area.
    const double inside = std::accumulate(f.begin(), f.end(), 0.0) * g.cell_area();
    EXPECT_NEAR(inside, o.area(), 1e-11 * o.area()) << "spacing " << h;
  }
}

TEST(Grid, RectilinearFractionsAgreeWithTheClippedPolygon) {
  // The rectangle sum a rectilinear outline keeps (the numbers stored results
  // were made with) against the clip of each cell: two exact methods agree to
  // round-off in a cell's area.
  const Outline o({{0, 0.15}, {0.30, 0.15}, {0.30, 0}, {0.40, 0}, {0.40, 0.35}, {0.39, 0.35}, {0.34, 0.35},
                   {0.34, 0.25}, {0.30, 0.25}, {0.30, 1.05}, {0, 1.05}},
                  std::vector<EdgeKind>(11, EdgeKind::wall));
  const UniformGrid g = UniformGrid::covering(o.bounding_box(), 0.033);
  const auto f = inside_fraction(o, g);
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) {
      const double clipped = area_in_box(o.vertices(), g.cell(i, j)) / g.cell_area();
      EXPECT_NEAR(f[g.index(i, j)], clipped > 1.0 - 1e-9 ? 1.0 : clipped, 1e-12) << "cell " << i << ", " << j;
    }
  }
}

}  // namespace
}  // namespace diefill::geometry
