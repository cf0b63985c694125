// Particle generation: the same seed gives the same particles, none overlap or
// leave the outline, radii stay in range, and a region too small is an error.
#include <gtest/gtest.h>

#include <string>

#include "dem/generation.hpp"
#include "dem_test_support.hpp"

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

}  // namespace
}  // namespace diefill::dem
