// Shows that wall sets ([dem.walls.NAME]), the die's motion (die.motion) and
// [metrics] load into the motions they state (closed-form displacements), print
// back to TOML that loads to the same study, and that bad input stops with one
// message naming the file, the key, the value and what is allowed.

#include <gtest/gtest.h>

#include <string>

#include "geometry/study_file.hpp"
#include "study_test_support.hpp"

namespace diefill {
namespace {

const std::string kSource = DIEFILL_SOURCE_DIR;

// A plate with a cavity and a shoe over it; each bad-input test breaks one thing.
const std::string kValid = R"(
[die]
outline = [[-0.03, 0], [0, 0], [0, -0.01], [0.02, -0.01], [0.02, 0], [0.05, 0], [0.05, 0.02], [-0.03, 0.02], [-0.03, 0]]
open_edges = [6]
motion = { kind = "sine", amplitude = [0, 0.0005], frequency = 40, cycles = 20, start = 1.0 }

[die.regions]
cavity = { min = [0, -0.01], max = [0.02, 0] }

[powder]
density = 7800.0
radius_min = 0.0004
radius_max = 0.0005

[powder.fill]
region = { min = [-0.028, 0.001], max = [-0.008, 0.01] }
count = 100

[dem]
end = { time = 1.0 }

[dem.walls.shoe]
box = { min = [-0.029, 0.0001], max = [-0.007, 0.019] }
motion = { kind = "pass", speed = 0.2, distance = 0.05, start = 0.1 }

[dem.walls.gate]
segments = [[0, -0.005], [0.02, -0.005]]
vanish = 0.5

[metrics]
fill_region = "cavity"
slow_fill_packing = 0.8

[cfd]
cell_size = 0.001
)";

using test::expect_error;
using test::replace;

TEST(WallSets, LoadTheMotionsTheyState) {
  const Study s = parse_study(kValid, "unit.toml");
  ASSERT_EQ(s.dem.walls.size(), 2u);
  const WallSet& gate = s.dem.walls[0];  // in name order
  const WallSet& shoe = s.dem.walls[1];
  EXPECT_EQ(gate.name, "gate");
  EXPECT_EQ(gate.vanish, 0.5);
  EXPECT_TRUE(gate.active(0.499));
  EXPECT_FALSE(gate.active(0.5));
  EXPECT_FALSE(gate.motion.moves());
  // The box open at the bottom: right side up, top, left side down.
  ASSERT_EQ(shoe.segments.size(), 4u);
  EXPECT_EQ(shoe.segments.front(), Vec2(-0.007, 0.0001));
  EXPECT_EQ(shoe.segments[1], Vec2(-0.007, 0.019));
  EXPECT_EQ(shoe.segments[2], Vec2(-0.029, 0.019));
  EXPECT_EQ(shoe.segments.back(), Vec2(-0.029, 0.0001));
  // A pass: at rest until 0.1 s, then 0.2 m/s along x for 0.05 m (0.25 s), then at rest.
  EXPECT_EQ(shoe.motion.displacement(0.05), Vec2(0.0, 0.0));
  EXPECT_NEAR(shoe.motion.displacement(0.2).x(), 0.02, 1e-15);
  EXPECT_NEAR(shoe.motion.displacement(1.0).x(), 0.05, 1e-15);
  EXPECT_NEAR(shoe.motion.end_time(), 0.35, 1e-15);
  // The die's sine: 20 periods of 40 Hz from 1 s; Gamma = A (2 pi f)^2 / g.
  EXPECT_NEAR(s.die.motion.displacement(1.0 + 1.0 / 160.0).y(), 0.0005, 1e-15);
  EXPECT_EQ(s.die.motion.displacement(1.0 + 0.5 + 1e-9), Vec2(0.0, 0.0));
  EXPECT_NEAR(s.die.motion.gamma(), 0.0005 * std::pow(2.0 * M_PI * 40.0, 2) / 9.81, 1e-12);
  EXPECT_EQ(s.metrics.region, "cavity");
  EXPECT_EQ(s.metrics.slow_fill_packing, 0.8);
}

TEST(WallSets, StrokeGoesThereAndBack) {
  const Study s = parse_study(replace(kValid, R"(kind = "pass", speed = 0.2, distance = 0.05, start = 0.1)",
                                      R"(kind = "stroke", speed = 0.2, distance = 0.05, dwell = 0.1, direction = [2, 0])"),
                              "unit.toml");
  const Motion& m = s.dem.walls[1].motion;
  EXPECT_NEAR(m.displacement(0.3).x(), 0.05, 1e-15);   // out at 0.25 s, waiting
  EXPECT_NEAR(m.displacement(0.35).x(), 0.05, 1e-15);  // back from 0.35 s
  EXPECT_NEAR(m.displacement(0.6).x(), 0.0, 1e-15);    // home at 0.6 s
  EXPECT_NEAR(m.displacement(5.0).x(), 0.0, 1e-15);
}

TEST(WallSets, PrintBackToTheSameStudy) {
  const Study s = parse_study(kValid, "unit.toml");
  const Study again = parse_study(to_toml(s), "printed.toml");
  EXPECT_TRUE(again == s) << to_toml(s);
  const Study shipped = load_study(kSource + "/studies/feed-shoe.toml");
  EXPECT_TRUE(parse_study(to_toml(shipped), "printed.toml") == shipped);
}

TEST(WallSets, SpeedCanBeSet) {
  const Study s = parse_study(kValid, "unit.toml", {Override::parse("dem.walls.shoe.motion.speed=0.5")});
  EXPECT_NEAR(s.dem.walls[1].motion.legs[0].velocity.x(), 0.5, 0.0);
  expect_error(kValid, {"--set dem.walls.shoe.motion.speed", "out of range"},
               {Override::parse("dem.walls.shoe.motion.speed=-1")});
}

TEST(WallSets, BadInputIsRefused) {
  expect_error(replace(kValid, "vanish = 0.5", "box = { min = [0, 0], max = [0.01, 0.01] }"),
               {"dem.walls.gate", "exactly one of segments"});
  expect_error(replace(kValid, "segments = [[0, -0.005], [0.02, -0.005]]", "vanish0 = 1"),
               {"dem.walls.gate", "exactly one of segments"});
  expect_error(replace(kValid, "[[0, -0.005], [0.02, -0.005]]", "[[0, -0.005]]"), {"segments", "at least two"});
  expect_error(replace(kValid, "[[0, -0.005], [0.02, -0.005]]", "[[0, -0.005], [0, -0.005]]"),
               {"segments", "positive length"});
  expect_error(replace(kValid, "[[0, -0.005], [0.02, -0.005]]", "[[0, -0.005], [20, -0.005]]"),
               {"dem.walls.gate", "outside the die"});
  expect_error(replace(kValid, "vanish = 0.5", "vanish = 0.5\nappear = 0.6"), {"vanish", "after appear"});
  expect_error(replace(kValid, R"(kind = "pass")", R"(kind = "slide")"), {"dem.walls.shoe.motion.kind", "pass", "sine"});
  expect_error(replace(kValid, "speed = 0.2, ", ""), {"dem.walls.shoe.motion.speed", "required"});
  expect_error(replace(kValid, "speed = 0.2", "speed = 0.2, frequency = 3"),
               {"unknown key dem.walls.shoe.motion.frequency"});
  expect_error(replace(kValid, "amplitude = [0, 0.0005]", "amplitude = [0, 0]"), {"die.motion.amplitude", "zero"});
  expect_error(replace(kValid, "frequency = 40", "frequency = 0"), {"die.motion.frequency", "> 0"});
  expect_error(replace(kValid, "cycles = 20", "cycles = 2.5"), {"die.motion.cycles", "whole number"});
  expect_error(replace(kValid, R"(kind = "sine", )", ""), {"die.motion.kind", "required"});
  expect_error(replace(kValid, "max = [-0.007, 0.019] }", "max = [-0.007, 0.019] }\nopen = \"front\""),
               {"dem.walls.shoe.open", "bottom"});
  expect_error(replace(kValid, R"(fill_region = "cavity")", R"(fill_region = "die")"),
               {"metrics.fill_region", "cavity"});
  expect_error(replace(kValid, R"(fill_region = "cavity")", ""), {"slow_fill_packing", "fill_region"});
  expect_error(replace(kValid, "slow_fill_packing = 0.8", "slow_fill_packing = 1.5"), {"slow_fill_packing", "[0, 1]"});
  expect_error(replace(kValid, "slow_fill_packing = 0.8", "slow_fill_packing = 0.8\nbulk_region = \"bed\""),
               {"metrics.bulk_region", "cavity"});
}

TEST(WallSets, BulkRegionIsReadAndPrintedBack) {
  const Study s = parse_study(replace(kValid, "slow_fill_packing = 0.8", "slow_fill_packing = 0.8\nbulk_region = \"cavity\""),
                              "unit.toml");
  EXPECT_EQ(s.metrics.bulk_region, "cavity");
  EXPECT_TRUE(parse_study(to_toml(s), "printed.toml") == s) << to_toml(s);
  // Unset, it is not printed: the resolved text of a study without it stays as it was.
  EXPECT_EQ(to_toml(parse_study(kValid, "unit.toml")).find("bulk_region"), std::string::npos);
}

}  // namespace
}  // namespace diefill
