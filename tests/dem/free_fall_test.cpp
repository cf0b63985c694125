// Free fall is exact for the half-step scheme. With velocities stored at half
// steps, v(t_n + dt/2) = v(-dt/2) + (n + 1) a dt and x_n = x0 + n v(-dt/2) dt +
// a dt^2 n (n + 1) / 2; starting consistently, v(-dt/2) = v0 - a dt / 2, this is
// x_n = x0 + v0 t_n + a t_n^2 / 2 exactly (a = -g): only round-off remains.
#include <gtest/gtest.h>

#include <random>
#include <vector>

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
// a skin from where it was at the last build, and only then. The step reads
// the build positions only where its bound on the moves says such a move is
// possible; this checks, after every step, that the builds are exactly the
// ones the plain rule picks on the solver's own positions (the limit: half a
// skin less the largest rounding of the single-precision build positions).
template <int dim>
void expect_builds_follow_the_rule(Simulation<dim>& sim, int cycles) {
  using Vec = typename Dimension<dim>::Vec;
  const double half_skin = 0.5 * sim.settings().skin;
  std::vector<Vec> at_build;
  double limit = 0.0;
  const auto build = [&] {
    const auto& x = sim.particles().position;
    at_build.resize(x.size());
    double rounding = 0.0;
    for (std::size_t p = 0; p < x.size(); ++p) {
      at_build[p] = x[p].template cast<float>().template cast<double>();
      rounding = std::max(rounding, (x[p] - at_build[p]).norm());
    }
    limit = half_skin - rounding;
  };
  long builds = 1;  // at construction
  build();
  for (int n = 1; n <= cycles; ++n) {
    sim.step();  // rebuilds first where the last step moved a particle far
    ASSERT_EQ(sim.neighbour_builds(), builds) << "cycle " << n;
    bool moved_far = false;
    for (std::size_t p = 0; p < at_build.size(); ++p) {
      moved_far |= !((sim.particles().position[p] - at_build[p]).squaredNorm() <= limit * limit);
    }
    if (moved_far) {
      ++builds;
      build();
    }
  }
}

TEST(FreeFall, TheListsAreRebuiltAfterEveryHalfSkinOfTravel) {
  const double dt = 1e-4, g = 9.81;
  auto settings = test::plain_settings(1e8, 0.3, dt);
  settings.gravity = Vec2(0.0, -g);
  // A thrown disk that slows, turns and speeds up again (0 to 4.8 m/s, up
  // 0.46 m and down 1.2 m): a build every 0.1 to 5 steps, and about 2 500.
  const Vec2 x0(0.0, 1.0), thrown(0.05, 3.0);
  Simulation<2> slow({}, test::one_disk(x0, 0.005, thrown + Vec2(0.0, 0.5 * g * dt)), settings);
  expect_builds_follow_the_rule(slow, 8000);
  EXPECT_GT(slow.neighbour_builds(), 2000);  // a real test: many builds
  // Two half skins a step from the first step on: a build before every step
  // (the step's bound cannot foresee the first one; the test after it does).
  settings.gravity = Vec2::Zero();
  Simulation<2> fast({}, test::one_disk(x0, 0.005, Vec2(0.0, -10.0)), settings);
  expect_builds_follow_the_rule(fast, 500);
  EXPECT_EQ(fast.neighbour_builds(), 500);
}

// Many particles at once, on 1 and 2 threads: 40 disks 2 cm apart, thrown
// at random speeds up to 0.2 m/s, falling (some may collide); the fastest one
// sets the bound.
TEST(FreeFall, TheListsAreRebuiltAfterEveryHalfSkinOfTravelOfAnyParticle) {
  const double dt = 1e-4;
  auto settings = test::plain_settings(1e5, 0.3, dt);  // soft: a collision stays below the critical step
  settings.gravity = Vec2(0.0, -9.81);
  Particles<2> cloud;
  std::mt19937 gen(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 40; ++k) {
    cloud.add(k, Vec2(0.02 * (k % 8), 1.0 + 0.02 * (k / 8)), 0.005, 7800.0, Vec2(0.2 * u(gen), 0.2 * u(gen)));
  }
  for (const int threads : {1, 2}) {
    Simulation<2> sim({}, cloud, settings);
    sim.set_threads(threads);
    sim.set_sort_interval(0);  // a sort rebuilds the lists too
    expect_builds_follow_the_rule(sim, 3000);
    EXPECT_GT(sim.neighbour_builds(), 500) << threads << " threads";
  }
}

}  // namespace
}  // namespace diefill::dem
