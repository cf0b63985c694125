// Shows that the die outline's geometry is right for polygons whose answers are
// known by hand: areas, inside tests on edges and corners, inward normals, a
// rectangle decomposition that tiles a rectilinear outline exactly, the area of
// a box inside an outline with slanted edges, and a message naming the edges
// for each way an outline can meet itself.

#include <gtest/gtest.h>

#include "geometry/outline.hpp"
#include "geometry/polygon_clip.hpp"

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

TEST(Outline, RectilinearRectanglesAreTheTensorGridCellsInside) {
  // The L's tensor grid of corner coordinates {0, 1, 2} x {0, 1, 2}, less the notch.
  const Outline l = ell_clockwise();
  EXPECT_TRUE(l.is_rectilinear());
  EXPECT_EQ(l.x_breaks(), (std::vector<double>{0, 1, 2}));
  EXPECT_EQ(l.y_breaks(), (std::vector<double>{0, 1, 2}));
  const std::vector<Box> expected{{{0, 0}, {1, 1}}, {{1, 0}, {2, 1}}, {{0, 1}, {1, 2}}};
  EXPECT_EQ(l.rectangles(), expected);
}

// A trapezoid, counter-clockwise: base 4 on y = 0, top 2 on y = 2, slanted
// sides x = y / 2 and x = 4 - y / 2. Area (4 + 2) / 2 * 2 = 6.
Outline trapezoid() { return Outline({{0, 0}, {4, 0}, {3, 2}, {1, 2}}, std::vector<K>(4, K::wall)); }

// The right triangle x, y >= 0, x + y <= 1, clockwise. Area 1/2.
Outline triangle() { return Outline({{0, 0}, {0, 1}, {1, 0}}, std::vector<K>(3, K::wall)); }

// A square 2 x 2 with a V notch cut from the top to (1, 1): concave. Area 4 - 1 = 3.
Outline notched_square() { return Outline({{0, 0}, {2, 0}, {2, 2}, {1, 1}, {0, 2}}, std::vector<K>(5, K::wall)); }

TEST(Outline, SlantedOutlinesAreAcceptedWithoutRectangles) {
  for (const Outline& o : {trapezoid(), triangle(), notched_square()}) {
    EXPECT_FALSE(o.is_rectilinear());
    // No set of axis-aligned rectangles tiles a slanted edge: none are given.
    EXPECT_TRUE(o.rectangles().empty());
    EXPECT_TRUE(o.x_breaks().empty());
    EXPECT_TRUE(o.y_breaks().empty());
  }
  EXPECT_DOUBLE_EQ(trapezoid().area(), 6.0);
  EXPECT_DOUBLE_EQ(triangle().area(), 0.5);
  EXPECT_DOUBLE_EQ(notched_square().area(), 3.0);
  // A slanted edge's normal is as exact as an axis-parallel one's (WallNormalsPointIntoTheDomain's check).
  for (const Outline& o : {trapezoid(), triangle(), notched_square()}) {
    for (const Edge& e : o.edges()) {
      EXPECT_NEAR(e.inward_normal.dot(e.b - e.a), 0.0, 1e-15);
      const Vec2 mid = 0.5 * (e.a + e.b);
      EXPECT_TRUE(o.contains(mid + 1e-6 * e.inward_normal)) << "edge " << e.index;
      EXPECT_FALSE(o.contains(mid - 1e-6 * e.inward_normal)) << "edge " << e.index;
    }
  }
}

// Each expected value is the integral of the box's cross-section by hand; the
// clip is exact but for round-off in a few products of numbers of order 1,
// hence 1e-15.
TEST(Outline, AreaInsideABoxCuttingATriangle) {
  const Outline t = triangle();
  EXPECT_NEAR(t.area_inside({{0, 0}, {0.5, 0.5}}), 0.25, 1e-15);      // wholly inside: x + y <= 1
  EXPECT_NEAR(t.area_inside({{0.5, 0}, {1, 0.5}}), 0.125, 1e-15);     // the triangle (0.5, 0), (1, 0), (0.5, 0.5)
  EXPECT_NEAR(t.area_inside({{0.5, 0.5}, {1, 1}}), 0.0, 1e-15);       // touches at one corner only
  EXPECT_NEAR(t.area_inside({{0.25, 0.25}, {0.75, 0.75}}), 0.125, 1e-15);  // the edge is the box's diagonal
  // A pentagon: x <= 0.8 for y in [0.1, 0.2], x <= 1 - y for y in [0.2, 0.3]: 0.04 + 0.035.
  EXPECT_NEAR(t.area_inside({{0.4, 0.1}, {0.8, 0.3}}), 0.075, 1e-15);
  EXPECT_NEAR(t.area_inside({{0.1, 0.1}, {0.2, 0.2}}), 0.01, 1e-15);  // wholly inside
  EXPECT_EQ(t.area_inside({{2, 2}, {3, 3}}), 0.0);                    // wholly outside
  EXPECT_NEAR(t.area_inside({{-1, -1}, {2, 2}}), 0.5, 1e-15);         // holds the whole triangle
}

TEST(Outline, AreaInsideABoxCuttingATrapezoid) {
  const Outline t = trapezoid();
  EXPECT_NEAR(t.area_inside({{0, 0}, {4, 1}}), 3.5, 1e-14);  // width 4 - y over y in [0, 1]
  EXPECT_NEAR(t.area_inside({{0, 0}, {1, 2}}), 1.0, 1e-14);  // width 1 - y / 2 right of x = y / 2
  // Straddling both slanted sides and the top: inside for y in [1.5, 2] only, width 4 - y: 2 - 0.875.
  EXPECT_NEAR(t.area_inside({{-1, 1.5}, {5, 2.5}}), 1.125, 1e-14);
}

TEST(Outline, AreaInsideABoxCuttingAConcaveOutline) {
  const Outline v = notched_square();
  // The top half: the square's 2 less the notch's 1.
  EXPECT_NEAR(v.area_inside({{0, 1}, {2, 2}}), 1.0, 1e-15);
  // y in [1.5, 2]: two separate triangles, each of area 1/8 (width 2 - y on the left).
  EXPECT_NEAR(v.area_inside({{0, 1.5}, {2, 2}}), 0.25, 1e-15);
  // Around the notch's tip, x in [0.5, 1.5], y in [1, 2]: inside below the notch, height |x - 1|: 2 x 1/8.
  EXPECT_NEAR(v.area_inside({{0.5, 1}, {1.5, 2}}), 0.25, 1e-15);
  EXPECT_NEAR(v.area_inside({{0.9, 1.5}, {1.1, 2}}), 0.0, 1e-15);  // in the notch
}

TEST(Outline, RectilinearAreaInsideAgreesWithTheClippedPolygon) {
  // The rectangle sum (kept for rectilinear outlines, bit for bit as before)
  // and the clip are two exact methods: they agree to round-off.
  const Outline o = die_with_pocket();
  for (const Box& b : {Box{{0.1, 0.1}, {0.35, 0.3}}, Box{{0.33, 0.2}, {0.41, 0.36}}, Box{{-1, -1}, {1, 2}},
                       Box{{0.295, 0.0}, {0.305, 1.05}}}) {
    EXPECT_NEAR(o.area_inside(b), area_in_box(o.vertices(), b), 1e-15) << b.min.transpose() << " " << b.max.transpose();
  }
}

TEST(Outline, SideLengthJoinsThePartsOfASplitEdge) {
  // The top edge split at x = 0.5 (a vent in it): one straight side of length 1.
  const Outline o({{0, 0}, {1, 0}, {1, 1}, {0.5, 1}, {0, 1}}, {K::wall, K::wall, K::vent, K::wall, K::wall});
  EXPECT_DOUBLE_EQ(o.side_length(2), 1.0);
  EXPECT_DOUBLE_EQ(o.side_length(3), 1.0);
  EXPECT_EQ(o.side_edges(3), (std::pair<int, int>{2, 3}));
  EXPECT_DOUBLE_EQ(o.side_length(1), 1.0);
  EXPECT_EQ(o.side_edges(1), (std::pair<int, int>{1, 1}));
  // A slanted side split in three, whose corners are collinear only to round-off.
  const Outline s({{0, 0}, {0.3, 0}, {0.2, 0.1}, {0.1, 0.2}, {0, 0.3}}, std::vector<K>(5, K::wall));
  EXPECT_NEAR(s.side_length(2), 0.3 * std::sqrt(2.0), 1e-15);
  EXPECT_EQ(s.side_edges(2), (std::pair<int, int>{1, 3}));
}

// The message of the outline these corners make (all walls).
std::string refusal(std::vector<Vec2> v) {
  try {
    Outline(v, std::vector<K>(v.size(), K::wall));
  } catch (const OutlineError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(Outline, RejectsBadOutlines) {
  auto bad = [](std::vector<Vec2> v) { return Outline(v, std::vector<K>(v.size(), K::wall)); };
  EXPECT_THROW(bad({{0, 0}, {1, 0}}), OutlineError);                                // too few corners
  EXPECT_THROW(bad({{0, 0}, {1, 0}, {1, 0}, {1, 1}, {0, 1}}), OutlineError);        // zero-length edge
  EXPECT_THROW(bad({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, -1}, {0, -1}}), OutlineError);  // crossing (figure eight)
  EXPECT_THROW(bad({{0, 0}, {2, 0}, {1, 0}, {1, 1}, {0, 1}}), OutlineError);        // doubles back
  EXPECT_THROW(bad({{0, 0}, {1, 0}, {2, 0}}), OutlineError);                        // a flat triangle
  // Two squares touching at one corner: a pinch point.
  EXPECT_NE(refusal({{0, 0}, {1, 0}, {1, 1}, {2, 1}, {2, 2}, {1, 2}, {1, 1}, {0, 1}}).find(
                "edge 1 from (1, 0) to (1, 1) and edge 5 from (1, 2) to (1, 1) meet at the corner (1, 1)"),
            std::string::npos);
}

TEST(Outline, EachSelfIntersectionNamesItsEdges) {
  auto expect_message = [](const std::vector<Vec2>& corners, const std::string& part) {
    const std::string message = refusal(corners);
    EXPECT_NE(message.find(part), std::string::npos) << message;
    EXPECT_NE(message.find("the outline self-intersects"), std::string::npos) << message;
  };
  // A bowtie: the diagonals cross in the middle.
  expect_message({{0, 0}, {1, 1}, {1, 0}, {0, 1}},
                 "edge 0 from (0, 0) to (1, 1) and edge 2 from (1, 0) to (0, 1) cross at (0.5, 0.5)");
  // A corner on a slanted edge that is not its neighbour; 0.2 + 0.2 is 0.4 only
  // to round-off, so the corner lies on the edge only within the tolerance.
  expect_message({{0, 0}, {0.4, 0}, {0, 0.4}, {0, 0.3}, {0.2, 0.2}, {0, 0.1}},
                 "edge 1 from (0.4, 0) to (0, 0.4) and edge 3 from (0, 0.3) to (0.2, 0.2) touch: the corner (0.2, "
                 "0.2) of edge 3 lies on edge 1");
  // Edge 4 runs back along edge 0's line over x in [1, 2].
  expect_message({{0, 0}, {2, 0}, {2, -1}, {4, -1}, {3, 0}, {1, 0}, {1, 1}},
                 "edge 0 from (0, 0) to (2, 0) and edge 4 from (3, 0) to (1, 0) overlap along one line from (2, 0) "
                 "to (1, 0)");
  // A slanted edge folding back over the one before it.
  expect_message({{0, 0}, {2, 2}, {1, 1}, {0, 2}}, "edge 1 from (2, 2) to (1, 1) doubles back over the edge before it");
}

// A square bin with a baffle hanging from its lid to 0.05 above the floor:
// the passage under it is the gap, 0.05 wide, between the floor (edge 0) and
// the baffle's faces (edges 3, 4, 5). Exact: differences of decimals that are
// the same double (0.05 - 0).
TEST(Outline, GapUnderABaffleNamesTheEdgesOnEitherSide) {
  const Outline o({{0, 0}, {1, 0}, {1, 1}, {0.6, 1}, {0.6, 0.05}, {0.4, 0.05}, {0.4, 1}, {0, 1}},
                  std::vector<K>(8, K::wall));
  const std::vector<Gap> gaps = o.gaps_narrower_than(0.1);
  ASSERT_EQ(gaps.size(), 3u);
  for (const Gap& g : gaps) {
    EXPECT_EQ(g.edge_a, 0);
    EXPECT_DOUBLE_EQ(g.width, 0.05);
    EXPECT_DOUBLE_EQ(g.on_a.y(), 0.0);
    EXPECT_DOUBLE_EQ(g.on_b.y(), 0.05);
  }
  EXPECT_EQ(gaps[0].edge_b, 3);
  EXPECT_EQ(gaps[1].edge_b, 4);
  EXPECT_EQ(gaps[2].edge_b, 5);
  // A gap as wide as the width asked about is not narrower than it.
  EXPECT_TRUE(o.gaps_narrower_than(0.05).empty());
}

// What is no gap: two pockets' sides 0.01 apart across the solid wall between
// them (not across the inside); a split side's parts (a 0.005 vent); sides
// that meet at a corner.
TEST(Outline, NoGapAcrossTheSolidAlongASplitSideOrAtACorner) {
  const Outline pockets({{0, 0}, {0.495, 0}, {0.495, 0.5}, {0.505, 0.5}, {0.505, 0}, {1, 0}, {1, 1}, {0, 1}},
                        std::vector<K>(8, K::wall));
  EXPECT_TRUE(pockets.gaps_narrower_than(0.02).empty());
  const Outline vent({{0, 0}, {0.5, 0}, {0.505, 0}, {1, 0}, {1, 1}, {0, 1}},
                     {K::wall, K::vent, K::wall, K::wall, K::wall, K::atmosphere});
  EXPECT_TRUE(vent.gaps_narrower_than(0.01).empty());
  // A thin wedge: its two long sides meet at the tip, which is no passage.
  const Outline wedge({{0, 0}, {1, 0}, {0, 0.01}}, std::vector<K>(3, K::wall));
  EXPECT_TRUE(wedge.gaps_narrower_than(0.1).empty());
}

}  // namespace
}  // namespace diefill::geometry
