// The die's walls as LAMMPS blocks (engines/lammps_blocks.hpp) against the die's
// geometry worked out by hand, and against DieFill's own walls.
#include "engines/lammps_blocks.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "geometry/study_file.hpp"

namespace diefill::engines {
namespace {

const std::string studies = DIEFILL_SOURCE_DIR "/studies/";

const SolidBlock* block_with_edge(const std::vector<SolidBlock>& blocks, int edge) {
  for (const auto& b : blocks) {
    if (std::find(b.edges.begin(), b.edges.end(), edge) != b.edges.end()) return &b;
  }
  return nullptr;
}

// ci-small (studies/ci-small.toml, vertices numbered there): the main floor
// (edge 0) and the well's left wall (1) meet at the reflex corner (0.12, 0.06):
// one block [0, 0.12] x [0, 0.06]. The feed column's right wall (8), the
// baffle's underside (7) and its right face (6) meet at the reflex corners
// (0.12, 0.10) and (0.14, 0.10): one block [0.12, 0.14] x [0.10, 0.38]. The
// well and pocket floor (2), the pocket's right wall (3), the roof with its
// vent (4, 5) and the left wall (10) are straight walls, each a slab.
TEST(LammpsBlocks, CiSmallHasTheBlocksWorkedOutByHand) {
  const Study s = load_study(studies + "ci-small.toml");
  const auto blocks = solid_blocks(s.die.outline, 0.01);
  ASSERT_EQ(blocks.size(), 6u);
  const auto* step = block_with_edge(blocks, 0);
  ASSERT_NE(step, nullptr);
  EXPECT_EQ(step->edges, (std::vector<int>{0, 1}));
  EXPECT_DOUBLE_EQ(step->lo.x(), 0.0);
  EXPECT_DOUBLE_EQ(step->lo.y(), 0.0);
  EXPECT_DOUBLE_EQ(step->hi.x(), 0.12);
  EXPECT_DOUBLE_EQ(step->hi.y(), 0.06);
  const auto* baffle = block_with_edge(blocks, 7);
  ASSERT_NE(baffle, nullptr);
  EXPECT_EQ(baffle->edges, (std::vector<int>{6, 7, 8}));
  EXPECT_DOUBLE_EQ(baffle->lo.x(), 0.12);
  EXPECT_DOUBLE_EQ(baffle->lo.y(), 0.10);
  EXPECT_DOUBLE_EQ(baffle->hi.x(), 0.14);
  EXPECT_DOUBLE_EQ(baffle->hi.y(), 0.38);
  const auto* roof = block_with_edge(blocks, 4);
  ASSERT_NE(roof, nullptr);
  EXPECT_EQ(roof->edges, (std::vector<int>{4, 5}));  // the vent and the roof: one straight side
  // The slab behind the floor of the well and pocket (y = 0) goes down, 0.01 deep.
  const auto* floor = block_with_edge(blocks, 2);
  ASSERT_NE(floor, nullptr);
  EXPECT_DOUBLE_EQ(floor->lo.y(), -0.01);
  EXPECT_DOUBLE_EQ(floor->hi.y(), 0.0);
  EXPECT_DOUBLE_EQ(floor->lo.x(), 0.12);
  EXPECT_DOUBLE_EQ(floor->hi.x(), 0.16);
}

// Every shipped rectilinear die: the blocks give each particle the contacts
// DieFill's walls give it (count, distance to 1e-12 of the die's size, normal
// to 1e-9), on centres half the smallest radius apart and on rings
// round every corner.
TEST(LammpsBlocks, ShippedDiesTouchParticlesAsDieFillsWallsDo) {
  for (const char* name : {"ci-small", "thesis-model1", "thesis-model2", "thesis-3d", "feed-shoe", "die-vibration"}) {
    SCOPED_TRACE(name);
    const Study s = load_study(studies + name + ".toml");
    const auto blocks = solid_blocks(s.die.outline, 2.0 * s.powder.radius_max);
    EXPECT_EQ(blocks_mismatch(s.die.outline, blocks, s.powder.radius_max, 0.5 * s.powder.radius_min), "");
  }
}

// The check can fail: a straight wall split between two blocks gives a second
// contact at the joint, and a reflex corner carried by two blocks gives two.
TEST(LammpsBlocks, TheCheckFindsAJointAndADoubledCorner) {
  const Study s = load_study(studies + "ci-small.toml");
  auto blocks = solid_blocks(s.die.outline, 0.01);
  auto split = blocks;
  for (std::size_t k = 0; k < split.size(); ++k) {
    if (split[k].edges == std::vector<int>{10}) {  // the left wall x = 0, y in [0.06, 0.38]
      SolidBlock upper = split[k];
      split[k].hi.y() = 0.2;
      upper.lo.y() = 0.2;
      split.push_back(upper);
      break;
    }
  }
  EXPECT_NE(blocks_mismatch(s.die.outline, split, s.powder.radius_max, 0.5 * s.powder.radius_min), "");
  auto doubled = blocks;
  doubled.push_back({{0.11, 0.0}, {0.12, 0.06}, {1}});  // a second block with the corner (0.12, 0.06)
  EXPECT_NE(blocks_mismatch(s.die.outline, doubled, s.powder.radius_max, 0.5 * s.powder.radius_min), "");
}

TEST(LammpsBlocks, ASlantedDieIsRefusedNamingTheEdge) {
  const Study s = load_study(studies + "tapered-die.toml");
  try {
    solid_blocks(s.die.outline, 0.01);
    FAIL() << "a slanted die was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("is slanted"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("liggghts"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace diefill::engines
