// Shows that the steady-rate window rule of dem/io/outflow.hpp picks the departures
// between 20 % and 70 % of the departed mass (or half of all the powder, if sooner), that its least-squares rate is the
// rate of departures made at a known constant rate (exactly, and within a few
// standard errors when the times are jittered), and that it gives no rate with
// too few departures; and that outflow_by_edge reports each open edge's length.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "dem/io/outflow.hpp"

namespace diefill::dem {
namespace {

// n departures of mass m, the i-th at t0 + i m / rate (constant rate from t0).
std::vector<Departure> at_constant_rate(int n, double m, double rate, double t0) {
  std::vector<Departure> d;
  for (int i = 0; i < n; ++i) d.push_back({i, 5, i, t0 + i * m / rate, m, 0.001});
  return d;
}

TEST(SteadyDischarge, ConstantRateIsRecoveredExactly) {
  // 1000 departures of 0.01 kg at 5 kg/s from 0.4 s.
  const SteadyDischarge s = steady_discharge(at_constant_rate(1000, 0.01, 5.0, 0.4), 10.0);  // half the powder still in
  ASSERT_TRUE(s.has_rate);
  // The running total reaches 20 % (2 kg) at the 200th departure (index 199) and 70 % at the 700th.
  EXPECT_NEAR(s.window_start, 0.4 + 199 * 0.01 / 5.0, 1e-12);
  EXPECT_NEAR(s.window_end, 0.4 + 699 * 0.01 / 5.0, 1e-12);
  EXPECT_EQ(s.particles_in_window, 501);
  EXPECT_NEAR(s.mass_in_window, 500 * 0.01, 1e-9);
  // Points on a line: the slope to rounding (1e-9 relative: sums of 500 terms).
  EXPECT_NEAR(s.rate, 5.0, 5e-9);
  EXPECT_NEAR(s.mean_diameter, 0.002, 1e-15);
  // Equal blocks of a uniform sequence differ by at most one departure's mass:
  // 500 over 8 blocks is 62 or 63 a block, a spread of about 1/62 of the rate.
  EXPECT_LT(s.rate_standard_error, 0.02 * 5.0);
}

TEST(SteadyDischarge, StartUpAndRunningLowAreLeftOut) {
  // A slow start (200 at 1 kg/s), a steady stretch (600 at 4 kg/s) and a tail
  // (200 at 0.5 kg/s) of 0.01 kg each: 20 % of the 10 kg is reached at the
  // start's end and 70 % inside the steady stretch, so the window sees 4 kg/s only.
  std::vector<Departure> d;
  double t = 0.0;
  const auto add = [&](int n, double rate) {
    for (int i = 0; i < n; ++i, t += 0.01 / rate)
      d.push_back({static_cast<std::int64_t>(d.size()), 5, 0, t, 0.01, 0.001});
  };
  add(200, 1.0);
  add(600, 4.0);
  add(200, 0.5);
  const SteadyDischarge s = steady_discharge(d, 10.0);
  ASSERT_TRUE(s.has_rate);
  // The 200th departure (index 199) is the start's last, 2.0 kg; the window begins there.
  EXPECT_NEAR(s.window_start, 199 * 0.01, 1e-12);
  // The window's first step is still the start's pace (0.01 kg in 0.01 s then 0.0025 s): one point of 501, within 1 %.
  EXPECT_NEAR(s.rate, 4.0, 0.04);
}

TEST(SteadyDischarge, JitteredTimesGiveTheRateWithinItsError) {
  // 2000 departures at 3 kg/s, each time jittered by up to half a spacing
  // (seeded): the rate within 4 of its standard errors, which is below 5 %.
  std::vector<Departure> d = at_constant_rate(2000, 0.002, 3.0, 0.0);
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> jitter(-0.5, 0.5);
  for (Departure& x : d) x.time += jitter(random) * 0.002 / 3.0;
  const SteadyDischarge s = steady_discharge(d, 4.0);
  ASSERT_TRUE(s.has_rate);
  EXPECT_GT(s.rate_standard_error, 0.0);
  EXPECT_LT(s.rate_standard_error, 0.05 * 3.0);
  EXPECT_NEAR(s.rate, 3.0, 4.0 * s.rate_standard_error);
}

TEST(SteadyDischarge, ARunThatEmptiesTheBinAndOneStoppedEarlierGiveTheSameRate) {
  // 1000 departures of 0.01 kg at 4 kg/s, then the bin runs low: 500 at 0.5 kg/s.
  std::vector<Departure> d;
  double t = 0.0;
  for (int i = 0; i < 1500; ++i, t += 0.01 / (i < 1000 ? 4.0 : 0.5)) d.push_back({i, 5, 0, t, 0.01, 0.001});
  // Run to empty (nothing left) or stopped after 1200 departures (3 kg left): 70 % of
  // the departed (10.5 kg, in the tail, or 8.4 kg) or half the powder (7.5 kg in both),
  // whichever is first, ends both windows at the 750th departure, in the steady stretch.
  const SteadyDischarge emptied = steady_discharge(d, 0.0);
  const SteadyDischarge stopped = steady_discharge({d.begin(), d.begin() + 1200}, 3.0);
  ASSERT_TRUE(emptied.has_rate && stopped.has_rate);
  EXPECT_EQ(emptied.window_end, stopped.window_end);
  EXPECT_NEAR(emptied.window_end, 749 * 0.01 / 4.0, 1e-12);
  // Both on the steady 4 kg/s only (the first point of the longer one's window is
  // still steady too): the slope of points on a line, to rounding.
  EXPECT_NEAR(emptied.rate, 4.0, 1e-8);
  EXPECT_NEAR(stopped.rate, 4.0, 1e-8);
}

TEST(SteadyDischarge, TooFewDeparturesGiveNoRate) {
  // 30 departures: the window holds 16, fewer than the 20 the rule needs.
  const SteadyDischarge s = steady_discharge(at_constant_rate(30, 0.01, 1.0, 0.0), 0.3);
  EXPECT_FALSE(s.has_rate);
  EXPECT_EQ(s.particles_in_window, 16);
  EXPECT_FALSE(steady_discharge({}, 1.0).has_rate);
}

TEST(OutflowByEdge, ReportsEachOpenEdgesLength) {
  // A 4 x 3 box whose floor is split at x = 1 and 3; the middle part (edge 1, 2 long) and the top are open.
  const geometry::Outline outline({{0, 0}, {1, 0}, {3, 0}, {4, 0}, {4, 3}, {0, 3}},
                                  {geometry::EdgeKind::wall, geometry::EdgeKind::atmosphere, geometry::EdgeKind::wall,
                                   geometry::EdgeKind::wall, geometry::EdgeKind::atmosphere, geometry::EdgeKind::wall});
  const std::vector<EdgeOutflow> o = outflow_by_edge(outline, {{1, 1, 10, 0.1, 0.5, 0.01}});
  ASSERT_EQ(o.size(), 2u);
  EXPECT_EQ(o[0].edge, 1);
  EXPECT_DOUBLE_EQ(o[0].length, 2.0);
  EXPECT_EQ(o[0].count, 1);
  EXPECT_EQ(o[1].edge, 4);
  EXPECT_DOUBLE_EQ(o[1].length, 4.0);
  EXPECT_EQ(o[1].count, 0);
}

}  // namespace
}  // namespace diefill::dem
