// Free fall is exact for the half-step scheme. With velocities stored at half
// steps, v(t_n + dt/2) = v(-dt/2) + (n + 1) a dt and x_n = x0 + n v(-dt/2) dt +
// a dt^2 n (n + 1) / 2; starting consistently, v(-dt/2) = v0 - a dt / 2, this is
// x_n = x0 + v0 t_n + a t_n^2 / 2 exactly (a = -g): only round-off remains.
#include <gtest/gtest.h>

#include "dem_test_support.hpp"

namespace diefill::dem {
namespace {

using test::Vec2;

TEST(FreeFall, PositionIsExactForTheHalfStepScheme) {
  const double dt = 1e-4, g = 9.81;
  const Vec2 x0(0.0, 1.0), v0(0.3, 2.0);
  auto settings = test::plain_settings(1e8, 0.3, dt);
  settings.gravity = Vec2(0.0, -g);
  // v(-dt/2) = v0 - a dt/2 with a = (0, -g).
  Simulation<2> sim({}, test::one_disk(x0, 0.005, v0 + Vec2(0.0, 0.5 * g * dt)), settings);
  for (int n = 1; n <= 2000; ++n) {
    sim.step();
    const double t = n * dt;
    const Vec2 expected = x0 + v0 * t + Vec2(0.0, -0.5 * g * t * t);
    // Round-off of 2000 additions of O(1) numbers: well below 1e-12 m.
    ASSERT_NEAR(sim.particles().position[0].x(), expected.x(), 1e-12) << "cycle " << n;
    ASSERT_NEAR(sim.particles().position[0].y(), expected.y(), 1e-12) << "cycle " << n;
  }
  // The stored velocity is the half-step one, v(t - dt/2) = v0 + a (t - dt/2).
  EXPECT_NEAR(sim.particles().velocity[0].y(), v0.y() - g * (2000 * dt - 0.5 * dt), 1e-12);
  EXPECT_NEAR(sim.time(), 2000 * dt, 1e-13);  // round-off of 2000 additions of 1e-4
}

TEST(FreeFall, LocalDampingSlowsFreeFallByOneMinusAlpha) {
  // PFC local damping acts on absolute motion: a falling particle accelerates
  // at (1 - alpha) g (a documented property of the model, not a bug).
  const double dt = 1e-4, g = 9.81, alpha = 0.7;
  auto settings = test::plain_settings(1e8, 0.3, dt);
  settings.gravity = Vec2(0.0, -g);
  settings.local_damping = alpha;
  Simulation<2> sim({}, test::one_disk({0.0, 1.0}, 0.005, Vec2(0.0, -1e-3)), settings);
  for (int n = 0; n < 100; ++n) sim.step();
  // v = v(-dt/2) - (1 - alpha) g * 100 dt, exact up to round-off.
  EXPECT_NEAR(sim.particles().velocity[0].y(), -1e-3 - (1.0 - alpha) * g * 100 * dt, 1e-13);
}

// The lists are rebuilt after every step that moved a particle more than half
// a skin from where it was at the last build, and only then (the step reads
// the build positions only where its bound on the moves says such a move is
// possible). The reference applies that rule to the exact free-fall path.
long builds_on_the_exact_path(const Vec2& x0, const Vec2& v0, double g, double dt, double half_skin, int cycles) {
  long builds = 1;  // at the start
  Vec2 at_build = x0;
  for (int n = 1; n < cycles; ++n) {  // a build at the start of the step after the move
    const double t = n * dt;
    const Vec2 x = x0 + v0 * t + Vec2(0.0, -0.5 * g * t * t);
    if ((x - at_build).norm() > half_skin) {
      ++builds;
      at_build = x;
    }
  }
  return builds;
}

long builds_in_the_solver(const Vec2& x0, const Vec2& v0, double g, double dt, int cycles) {
  auto settings = test::plain_settings(1e8, 0.3, dt);
  settings.gravity = Vec2(0.0, -g);
  Simulation<2> sim({}, test::one_disk(x0, 0.005, v0 + Vec2(0.0, 0.5 * g * dt)), settings);
  for (int n = 1; n <= cycles; ++n) sim.step();
  return sim.neighbour_builds();
}

TEST(FreeFall, TheListsAreRebuiltAfterEveryHalfSkinOfTravel) {
  const double dt = 1e-4, g = 9.81, half_skin = 0.5 * test::plain_settings(1e8, 0.3, dt).skin;
  // A thrown disk that slows, turns and speeds up again (0 to 4.8 m/s): up
  // 0.46 m, then down 0.68 m.
  const Vec2 x0(0.0, 1.0), thrown(0.05, 3.0);
  const long expected = builds_on_the_exact_path(x0, thrown, g, dt, half_skin, 8000);
  ASSERT_GT(expected, 1000);  // a real test: many builds
  // The solver's limit is half a skin less the rounding of its single-precision
  // build positions (~1e-8 m here), and the path is exact to 1e-12 m: a move
  // that lands within that of the limit may fall either side.
  EXPECT_NEAR(static_cast<double>(builds_in_the_solver(x0, thrown, g, dt, 8000)), static_cast<double>(expected), 2.0);
  // A disk that moves two half skins a step, from the first: a build before
  // every step (the step's bound cannot foresee the first one).
  const Vec2 fast(0.0, -10.0);
  EXPECT_EQ(builds_on_the_exact_path(x0, fast, 0.0, dt, half_skin, 500), 500);
  EXPECT_EQ(builds_in_the_solver(x0, fast, 0.0, dt, 500), 500);
}

}  // namespace
}  // namespace diefill::dem
