// Particle generation: the same seed gives the same particles, none overlap or
// leave the outline, radii stay in range, and a region too small is an error.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "dem/generation.hpp"
#include "dem_test_support.hpp"
#include "geometry/study_file.hpp"

namespace diefill::dem {
namespace {

GenerationSpec small_fill(std::uint64_t seed) {
  GenerationSpec spec;
  spec.region = {{0.0, 0.05}, {0.12, 0.25}};
  spec.count = 100;
  spec.radius_min = 0.004;
  spec.radius_max = 0.005;
  spec.density = 7800.0;
  spec.seed = seed;
  return spec;
}

TEST(Generation, SameSeedSameParticles) {
  const auto outline = test::box_outline(0.12, 0.3);
  const auto a = generate_particles(outline, small_fill(3));
  const auto b = generate_particles(outline, small_fill(3));
  EXPECT_TRUE(a == b);  // bit for bit: our own uniform mapping, no std distributions
  const auto c = generate_particles(outline, small_fill(4));
  EXPECT_FALSE(a == c);
}

TEST(Generation, ParticlesAreInsideAtRestAndApart) {
  const auto outline = test::box_outline(0.12, 0.3);
  const auto spec = small_fill(1);
  const auto p = generate_particles(outline, spec);
  ASSERT_EQ(p.size(), 100u);
  const double gap = 0.1 * spec.radius_min;
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_GE(p.radius[i], spec.radius_min);
    EXPECT_LE(p.radius[i], spec.radius_max);
    EXPECT_EQ(p.velocity[i], test::Vec2::Zero());
    EXPECT_TRUE(outline.contains(p.position[i]));
    // At least r + gap from the walls (exact comparison: the construction keeps it with margin).
    EXPECT_GE(p.position[i].x() - p.radius[i], gap * 0.999);
    EXPECT_GE(0.12 - p.position[i].x() - p.radius[i], gap * 0.999);
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      EXPECT_GT((p.position[i] - p.position[j]).norm(), p.radius[i] + p.radius[j]);
    }
  }
  // Filled from the top row down: the first particle sits in the top row.
  EXPECT_GT(p.position[0].y(), p.position[99].y());
}

TEST(Generation, TooSmallARegionSaysHowManyFit) {
  const auto outline = test::box_outline(0.12, 0.3);
  auto spec = small_fill(1);
  spec.region.max.x() = 0.118;  // away from a column boundary, so the count is not a round-off question
  spec.count = 1000;
  try {
    generate_particles(outline, spec);
    FAIL() << "1000 particles cannot fit";
  } catch (const std::runtime_error& e) {
    const std::string message = e.what();
    // Pitch 10.4 mm, rows 9.0 mm apart, inset 5.4 mm: 22 rows of 11 and 10 sites.
    EXPECT_NE(message.find("holds 231 particles"), std::string::npos) << message;
    EXPECT_NE(message.find("make the fill region larger or ask for fewer particles"), std::string::npos) << message;
  }
}


// Fill-on: a bed from a file (powder.fill.from) comes first, exactly as the
// file has it, and the lattice particles go on the sites clear of it. Five
// disks of 4-5 mm across the fill region's top rows, moving and turning.
const char* kBed = R"(bed across the fill region
5 atoms
1 atom types

Atoms # sphere

5 1 0.01 7800 0.17 0.28 0
4 1 0.01 7800 0.135 0.28 0
3 1 0.01 7800 0.1 0.28 0
2 1 0.01 7800 0.065 0.28 0
1 1 0.008 7800 0.03 0.28 0

Velocities

1 0.1 -0.2 0 0 0 3
2 0 0 0 0 0 0
3 0 0 0 0 0 0
4 0 0 0 0 0 0
5 0 0 0 0 0 -2
)";

const char* kFillOnStudy = R"(
[die]
outline = [[0, 0], [0.2, 0], [0.2, 0.3], [0, 0.3], [0, 0]]
open_edges = [2]
[powder]
density = 7800.0
radius_min = 0.004
radius_max = 0.005
[powder.fill]
region = { min = [0, 0.15], max = [0.2, 0.3] }
count = 100
from = "bed.data"
[dem]
end = { time = 1.0 }
[cfd]
cell_size = 0.01
)";

// The smallest gap between particle i's surface and any other's (negative: an overlap).
double nearest_gap(const Particles<2>& p, std::size_t i) {
  double gap = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < p.size(); ++j) {
    if (j != i) gap = std::min(gap, (p.position[i] - p.position[j]).norm() - p.radius[i] - p.radius[j]);
  }
  return gap;
}

TEST(Generation, FillOnKeepsTheFilesParticlesAndPutsTheLatticeClearOfThem) {
  const auto dir = std::filesystem::temp_directory_path() / ("diefill-fill-on-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "bed.data") << kBed;
  const Study study = parse_study(kFillOnStudy, dir / "fill-on.toml");
  const Particles<2> p = generate_particles(study);
  ASSERT_EQ(p.size(), 105u);
  for (std::size_t i = 0; i < p.size(); ++i) EXPECT_EQ(p.id[i], static_cast<std::int64_t>(i));
  // The file's, in its id order, exactly: file id 1 first, then 2 to 5.
  EXPECT_EQ(p.position[0], Vec2(0.03, 0.28));
  EXPECT_EQ(p.radius[0], 0.004);
  EXPECT_EQ(p.velocity[0], Vec2(0.1, -0.2));
  EXPECT_EQ(p.spin[0], 3.0);
  EXPECT_EQ(p.position[4], Vec2(0.17, 0.28));
  EXPECT_EQ(p.spin[4], -2.0);
  EXPECT_EQ(p.mass[4], Dimension<2>::mass(7800.0, 0.005));  // powder.density, not the file's column
  // The lattice keeps its clearance (a tenth of radius_min) from the file's
  // particles as from its own; 1e-12 m is round-off on distances of 0.1 m.
  const double gap = 0.1 * study.powder.radius_min;
  for (std::size_t i = 5; i < p.size(); ++i) EXPECT_GE(nearest_gap(p, i), gap - 1e-12) << "particle " << i;
  // And sites were skipped, not missed by luck: without the file the lattice
  // puts particles where the file's disks are.
  Study plain = study;
  plain.powder.fill.initial.reset();
  plain.powder.fill.from.clear();
  const Particles<2> alone = generate_particles(plain);
  ASSERT_EQ(alone.size(), 100u);
  Particles<2> both = alone;
  for (std::size_t i = 0; i < 5; ++i) both.add(1000 + i, p.position[i], p.radius[i], 7800.0);
  double worst = 0.0;
  for (std::size_t i = 100; i < both.size(); ++i) worst = std::min(worst, nearest_gap(both, i));
  EXPECT_LT(worst, 0.0) << "the file's disks would overlap the plain lattice";
}

TEST(Generation, SpheresOnTheLatticeKeepClearOfOccupiedOnes) {
  const auto outline = test::box_outline(0.12, 0.3);
  auto spec = small_fill(1);
  spec.occupied = {{Eigen::Vector3d(0.06, 0.2, 0.015), 0.005}, {Eigen::Vector3d(0.03, 0.22, 0.01), 0.004}};
  spec.first_id = 2;
  const Particles<3> p = generate_particles(outline, spec, 0.03);
  ASSERT_EQ(p.size(), 100u);
  EXPECT_EQ(p.id.front(), 2);
  const double gap = 0.1 * spec.radius_min;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (const auto& o : spec.occupied) {
      EXPECT_GE((p.position[i] - o.centre).norm() - p.radius[i] - o.radius, gap - 1e-12) << "particle " << i;
    }
  }
}

}  // namespace
}  // namespace diefill::dem
