// Shows that the die outline's geometry is right for polygons whose answers are
// known by hand: areas, inside tests on edges and corners, inward normals, and a
// rectangle decomposition that tiles the outline exactly.

#include <gtest/gtest.h>

#include "geometry/outline.hpp"

namespace diefill::geometry {
namespace {

using K = EdgeKind;

Outline square() {  // unit square, counter-clockwise
  return Outline({{0, 0}, {1, 0}, {1, 1}, {0, 1}}, {K::wall, K::wall, K::wall, K::atmosphere});
}

// An L: a 2 x 1 base with a 1 x 1 tower on its left, clockwise. Area 3.
Outline ell_clockwise() {
  return Outline({{0, 0}, {0, 2}, {1, 2}, {1, 1}, {2, 1}, {2, 0}}, std::vector<K>(6, K::wall));
}

// Thesis-like die: a step, a pocket and a baffle (as in studies/thesis-model1.toml).
Outline die_with_pocket() {
  return Outline({{0, 0.15}, {0.30, 0.15}, {0.30, 0}, {0.40, 0}, {0.40, 0.35}, {0.39, 0.35}, {0.34, 0.35},
                  {0.34, 0.25}, {0.30, 0.25}, {0.30, 1.05}, {0, 1.05}},
                 std::vector<K>(11, K::wall));
}

TEST(Outline, AreasOfKnownPolygons) {
  // Exact up to round-off of the shoelace sum of a few products.
  EXPECT_DOUBLE_EQ(square().area(), 1.0);
  EXPECT_DOUBLE_EQ(ell_clockwise().area(), 3.0);
  // By hand: main 0.30 x 0.20, pocket 0.10 x 0.35 less baffle 0.04 x 0.10, column 0.30 x 0.70.
  EXPECT_NEAR(die_with_pocket().area(), 0.06 + 0.035 - 0.004 + 0.21, 1e-15);
}

TEST(Outline, InsideOnEdgesAndCorners) {
  const Outline l = ell_clockwise();
  EXPECT_TRUE(l.contains({0.5, 0.5}));
  EXPECT_TRUE(l.contains({0.5, 1.5}));   // in the tower
  EXPECT_FALSE(l.contains({1.5, 1.5}));  // the notch of the L
  // Points on the boundary belong to the closed outline.
  EXPECT_TRUE(l.contains({0.0, 0.0}));   // convex corner
  EXPECT_TRUE(l.contains({1.0, 1.0}));   // concave corner
  EXPECT_TRUE(l.contains({2.0, 0.5}));   // on an edge
  EXPECT_TRUE(l.contains({1.5, 1.0}));   // on the notch's floor
  EXPECT_TRUE(l.contains({1.0, 1.5}));   // on the notch's wall
  EXPECT_FALSE(l.contains({1.5, 1.0 + 1e-9}));
  EXPECT_FALSE(l.contains({-1e-9, 0.5}));
  EXPECT_FALSE(l.contains({2.5, 0.5}));
  // A ray from this point passes exactly through the concave corner (1, 1).
  EXPECT_TRUE(l.contains({0.5, 1.0}));
}

TEST(Outline, WallNormalsPointIntoTheDomain) {
  for (const Outline& o : {square(), ell_clockwise(), die_with_pocket()}) {
    for (const Edge& e : o.edges()) {
      EXPECT_DOUBLE_EQ(e.inward_normal.norm(), 1.0);
      EXPECT_DOUBLE_EQ(e.inward_normal.dot(e.b - e.a), 0.0);
      const Vec2 mid = 0.5 * (e.a + e.b);
      const double step = 1e-6;
      EXPECT_TRUE(o.contains(mid + step * e.inward_normal)) << "edge " << e.index;
      EXPECT_FALSE(o.contains(mid - step * e.inward_normal)) << "edge " << e.index;
    }
  }
}

TEST(Outline, RectanglesTileTheOutlineExactly) {
  for (const Outline& o : {square(), ell_clockwise(), die_with_pocket()}) {
    double sum = 0.0;
    const auto& rects = o.rectangles();
    for (size_t i = 0; i < rects.size(); ++i) {
      sum += rects[i].area();
      EXPECT_TRUE(o.contains(rects[i].centre()));
      for (size_t j = i + 1; j < rects.size(); ++j) {
        EXPECT_EQ(overlap_area(rects[i], rects[j]), 0.0) << "rectangles " << i << " and " << j << " overlap";
      }
    }
    // Covering: areas add up to the outline's, with no overlap, so they tile it.
    EXPECT_NEAR(sum, o.area(), 1e-14 * o.area());
  }
  EXPECT_EQ(ell_clockwise().rectangles().size(), 3u);  // tensor grid 2 x 2 less the notch
}

TEST(Outline, AreaInsideABox) {
  const Outline l = ell_clockwise();
  EXPECT_DOUBLE_EQ(l.area_inside({{0.5, 0.5}, {1.5, 1.5}}), 0.75);  // three quarters inside
  EXPECT_DOUBLE_EQ(l.area_inside({{1.2, 1.2}, {1.8, 1.8}}), 0.0);   // in the notch
  EXPECT_DOUBLE_EQ(l.area_inside({{-1, -1}, {3, 3}}), 3.0);         // the whole outline
}

TEST(Outline, ParticleWallsSkipOnlyAtmosphereEdges) {
  const Outline o({{0, 0}, {1, 0}, {1, 1}, {0, 1}}, {K::wall, K::vent, K::wall, K::atmosphere});
  const auto walls = o.particle_walls();
  ASSERT_EQ(walls.size(), 3u);
  EXPECT_EQ(walls[1].kind, K::vent);  // a vent holds the powder
}

TEST(Outline, CollinearSplitEdgesAreAllowed) {
  // The top edge is split in two, e.g. for a vent.
  const Outline o({{0, 0}, {1, 0}, {1, 1}, {0.5, 1}, {0, 1}}, {K::wall, K::wall, K::vent, K::wall, K::wall});
  EXPECT_DOUBLE_EQ(o.area(), 1.0);
}

TEST(Outline, RejectsBadOutlines) {
  auto bad = [](std::vector<Vec2> v) { return Outline(v, std::vector<K>(v.size(), K::wall)); };
  EXPECT_THROW(bad({{0, 0}, {1, 0}, {0, 1}}), OutlineError);                        // too few corners
  EXPECT_THROW(bad({{0, 0}, {1, 0}, {1, 1}, {0, 2}}), OutlineError);                // slanted edge
  EXPECT_THROW(bad({{0, 0}, {1, 0}, {1, 0}, {1, 1}, {0, 1}}), OutlineError);        // zero-length edge
  EXPECT_THROW(bad({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, -1}, {0, -1}}), OutlineError);  // crossing (figure eight)
  EXPECT_THROW(bad({{0, 0}, {2, 0}, {1, 0}, {1, 1}, {0, 1}}), OutlineError);        // doubles back
  // Two squares touching at one corner: a pinch point.
  EXPECT_THROW(bad({{0, 0}, {1, 0}, {1, 1}, {2, 1}, {2, 2}, {1, 2}, {1, 1}, {0, 1}}), OutlineError);
  try {
    bad({{0, 0}, {1, 0}, {1, 1}, {0, 2}});
  } catch (const OutlineError& e) {
    EXPECT_NE(std::string(e.what()).find("edge 2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("axis-parallel"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace diefill::geometry
