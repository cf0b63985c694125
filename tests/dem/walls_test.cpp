// The five-region wall rule: side and end-point contacts, one contact at a
// convex corner, two in a concave corner, one across a collinear joint.
#include <gtest/gtest.h>

#include "dem_test_support.hpp"

namespace diefill::dem {
namespace {

using test::segment;
using test::Vec2;

// How many walls of the list the disk touches under the five-region rule.
int touching(const std::vector<Wall<2>>& walls, Vec2 centre, double r) {
  int count = 0;
  for (const auto& w : walls) {
    const auto near = wall_proximity(w, walls, centre);
    count += near.found && near.distance < r;
  }
  return count;
}

TEST(Walls, SideContactUsesTheSegmentNormalTowardTheParticle) {
  std::vector<Wall<2>> walls{segment(0, {0, 0}, {1, 0})};
  connect_walls(walls);
  const auto above = wall_proximity(walls[0], walls, {0.5, 0.004});
  EXPECT_TRUE(above.found);
  EXPECT_NEAR(above.distance, 0.004, 1e-15);  // exact geometry up to round-off
  EXPECT_NEAR(above.normal.y(), 1.0, 1e-15);
  const auto below = wall_proximity(walls[0], walls, {0.5, -0.004});
  EXPECT_NEAR(below.normal.y(), -1.0, 1e-15);
}

TEST(Walls, EndPointContactUsesTheNormalFromTheEndPoint) {
  std::vector<Wall<2>> walls{segment(0, {0, 0}, {1, 0})};
  connect_walls(walls);
  const auto near = wall_proximity(walls[0], walls, {1.003, 0.004});
  EXPECT_TRUE(near.found);
  EXPECT_NEAR(near.distance, 0.005, 1e-15);
  EXPECT_NEAR(near.normal.x(), 0.6, 1e-12);  // 3-4-5 triangle, round-off only
  EXPECT_NEAR(near.normal.y(), 0.8, 1e-12);
}

TEST(Walls, ConvexCornerGivesOneContact) {
  // A step down: the shared vertex (1, 0) belongs to one segment only.
  std::vector<Wall<2>> walls{segment(0, {0, 0}, {1, 0}), segment(1, {1, 0}, {1, -1})};
  connect_walls(walls);
  EXPECT_EQ(touching(walls, {1.003, 0.003}, 0.005), 1);
}

TEST(Walls, ConcaveCornerGivesTwoContacts) {
  std::vector<Wall<2>> walls{segment(0, {0, 0}, {1, 0}), segment(1, {0, 1}, {0, 0})};
  connect_walls(walls);
  EXPECT_EQ(touching(walls, {0.004, 0.004}, 0.005), 2);
}

TEST(Walls, CollinearJointGivesOneContact) {
  // A wall split into two edges (as around a vent): no extra end-point contact.
  std::vector<Wall<2>> walls{segment(0, {0, 0}, {1, 0}), segment(1, {1, 0}, {2, 0})};
  connect_walls(walls);
  EXPECT_EQ(touching(walls, {1.001, 0.004}, 0.005), 1);
  EXPECT_EQ(touching(walls, {0.999, 0.004}, 0.005), 1);
}

TEST(Walls, ReflexCornerSideRegionWinsOverTheEndPoint) {
  // Baffle tip: underside (0.34,0.25)->(0.30,0.25), right face (0.34,0.35)->(0.34,0.25).
  std::vector<Wall<2>> walls{segment(0, {0.34, 0.35}, {0.34, 0.25}), segment(1, {0.34, 0.25}, {0.30, 0.25})};
  connect_walls(walls);
  // Under the underside, just left of the tip: segment 1's side; the tip
  // (owned by segment 0) is also within reach but must not count again.
  EXPECT_EQ(touching(walls, {0.3395, 0.246}, 0.005), 1);
  // Diagonally off the tip: the vertex, once.
  EXPECT_EQ(touching(walls, {0.343, 0.247}, 0.005), 1);
}

TEST(Walls, OutlineGivesWallsAndVentsButNoOpenEdges) {
  const auto walls = walls_from_outline(test::box_outline(1.0, 2.0));
  ASSERT_EQ(walls.size(), 3u);
  EXPECT_EQ(walls[0].index, 0);
  EXPECT_EQ(walls[1].index, 1);
  EXPECT_EQ(walls[2].index, 3);
}

}  // namespace
}  // namespace diefill::dem
