// Coulomb friction against closed forms: a disk thrown sliding decelerates at
// mu g and ends rolling at 2/3 of its speed; on an incline (gravity tilted) it
// rolls at (2/3) g sin(theta) when tan(theta) < 3 mu and slips above.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dem_test_support.hpp"

namespace diefill::dem {
namespace {

using test::Vec2;

constexpr double r = 0.005, g = 9.81, dt = 1e-5, k = 1e8;

// A disk resting on the floor at its static overlap under gravity `gravity`.
Simulation<2> disk_on_floor(Vec2 gravity, double mu, Vec2 v0) {
  auto settings = test::plain_settings(k, mu, dt);
  settings.gravity = gravity;
  const double m = Dimension<2>::mass(7800.0, r);
  const double overlap = m * -gravity.y() / k;
  return Simulation<2>(test::floor_wall(), test::one_disk({0.0, r - overlap}, r, v0), settings);
}

TEST(Friction, SlidingDiskDeceleratesAtMuGThenRollsAtTwoThirds) {
  const double mu = 0.3, v0 = 1.0;
  Simulation<2> sim = disk_on_floor({0.0, -g}, mu, {v0, 0.0});
  const double t_slip = v0 / (3.0 * mu * g);  // v0 - mu g t = 2 mu g t
  const long slipping = std::lround(0.5 * t_slip / dt);
  for (long n = 0; n < slipping; ++n) sim.step();
  const double t = sim.time();
  // The shear spring saturates within a few steps, so the deceleration is
  // mu g from the start up to O(dt) and the normal force's 1e-8 wobble.
  EXPECT_NEAR(sim.particles().velocity[0].x(), v0 - mu * g * t, 1e-3 * v0);
  // Spin up at 2 mu g / R.
  EXPECT_NEAR(-sim.particles().spin[0] * r, 2.0 * mu * g * t, 1e-3 * v0);

  while (sim.time() < 2.0 * t_slip) sim.step();
  // Rolling: the tangential spring oscillates undamped after sticking, with
  // a velocity amplitude of about mu m g / sqrt(ks m) ~ 4e-4 m/s.
  EXPECT_NEAR(sim.particles().velocity[0].x(), 2.0 / 3.0 * v0, 2e-3 * v0);
  EXPECT_NEAR(sim.particles().velocity[0].x() + sim.particles().spin[0] * r, 0.0, 2e-3 * v0);  // no slip
}

double incline_acceleration(double theta, double mu, double* slip_speed) {
  Simulation<2> sim = disk_on_floor(g * Vec2(std::sin(theta), -std::cos(theta)), mu, {0.0, 0.0});
  const long steps = 10000;  // 0.1 s
  for (long n = 0; n < steps; ++n) sim.step();
  const auto& p = sim.particles();
  *slip_speed = p.velocity[0].x() + p.spin[0] * r;
  return p.velocity[0].x() / sim.time();
}

TEST(Friction, DiskRollsDownAGentleInclineAtTwoThirdsGSinTheta) {
  const double mu = 0.3, theta = 30.0 * std::numbers::pi / 180.0;  // tan 30 = 0.58 < 3 mu = 0.9
  double slip = 0.0;
  const double a = incline_acceleration(theta, mu, &slip);
  // The shear spring starts unloaded: a start-up transient of a few tangential
  // periods (~1e-4 s of 0.1 s) plus its undamped oscillation: 0.5 %.
  EXPECT_NEAR(a, 2.0 / 3.0 * g * std::sin(theta), 5e-3 * g * std::sin(theta));
  EXPECT_LT(std::abs(slip), 1e-3 * a * 0.1);  // contact point at rest: no slip
}

TEST(Friction, DiskSlipsDownASteepIncline) {
  const double mu = 0.3, theta = 50.0 * std::numbers::pi / 180.0;  // tan 50 = 1.19 > 0.9
  double slip = 0.0;
  const double a = incline_acceleration(theta, mu, &slip);
  const double expected = g * (std::sin(theta) - mu * std::cos(theta));
  EXPECT_NEAR(a, expected, 2e-3 * expected);  // slipping: the force is mu N from the first steps
  // Slip speed grows as (a - 2 mu g cos(theta)) t.
  EXPECT_NEAR(slip, (expected - 2.0 * mu * g * std::cos(theta)) * 0.1, 2e-3 * expected * 0.1);
}

}  // namespace
}  // namespace diefill::dem
