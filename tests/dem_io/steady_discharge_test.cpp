// Shows that the steady-rate window rule of dem/io/outflow.hpp picks the departures
// between 20 % and 70 % of the departed mass (or half of all the powder, if sooner), that its least-squares rate is the
// rate of departures made at a known constant rate (exactly, and within a few
// standard errors when the times are jittered), and that it gives no rate with
// too few departures; that the rate's standard error is the scatter of the
// least-squares rate over many random departure series; that the block rates'
// trend test finds a steady rate steady (at its level's rate) and a decaying one
// not; that a stopped flow with powder over the opening is clogged and a flowing
// or emptied one is not; and that outflow_by_edge reports each open edge's length.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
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

// `n` departures of a Poisson-like flow from t = 0: `burst` departures at once
// (1 to `burst`, uniformly) at exponential intervals of mean burst_mean / rate
// (departures per second), masses uniform in [m, 1.44 m] (radii 1 to 1.2).
std::vector<Departure> random_flow(std::mt19937_64& random, int n, double rate, double m, int burst = 1) {
  std::uniform_int_distribution<int> size(1, burst);
  std::uniform_real_distribution<double> scale(1.0, 1.44);
  std::exponential_distribution<double> interval(rate / ((1.0 + burst) / 2.0));
  std::vector<Departure> d;
  double t = 0.0;
  while (static_cast<int>(d.size()) < n) {
    t += interval(random);
    for (int k = size(random); k > 0 && static_cast<int>(d.size()) < n; --k) {
      const double f = scale(random);
      d.push_back({static_cast<std::int64_t>(d.size()), 5, 0, t, m * f, 0.001 * std::sqrt(f)});
    }
  }
  return d;
}

TEST(SteadyDischarge, TheRatesStandardErrorIsTheScatterOfTheLeastSquaresRate) {
  // 4000 series of 1500 departures at 800 a second, each analysed alone: the
  // reported standard errors' root mean square against the rates' standard
  // deviation over the series. Single departures (Poisson), and bursts of 1 to 4
  // at once (correlated within a block: a Poisson formula would be 1.6 x off).
  // Tolerance 7 %: the two estimates' sampling errors over 4000 series are about
  // 1.2 % together, the batch-means estimate's own bias (8 blocks, the window's
  // ends chosen from the data) 0 to 3 %; the blocks' rates' spread (the secant's
  // error, what summary.json reported before) is 8-10 % low and is shown to fail.
  for (const int burst : {1, 4}) {
    std::mt19937_64 random(11 + burst);
    const int series = 4000;
    double sum = 0.0, square = 0.0, se_square = 0.0, secant_square = 0.0;
    for (int k = 0; k < series; ++k) {
      const std::vector<Departure> d = random_flow(random, 1500, 800.0, 0.03, burst);
      double departed = 0.0;
      for (const Departure& x : d) departed += x.mass;
      const SteadyDischarge s = steady_discharge(d, departed);  // as much still in: the 70 % end applies
      ASSERT_TRUE(s.has_rate);
      sum += s.rate;
      square += s.rate * s.rate;
      se_square += s.rate_standard_error * s.rate_standard_error;
      secant_square += s.block_rate_standard_error * s.block_rate_standard_error;
    }
    const double mean = sum / series;
    const double scatter = std::sqrt((square - series * mean * mean) / (series - 1));
    const double reported = std::sqrt(se_square / series), secant = std::sqrt(secant_square / series);
    EXPECT_NEAR(reported / scatter, 1.0, 0.07) << "bursts of up to " << burst;
    std::cout << "bursts of up to " << burst << ": reported / actual " << reported / scatter << ", secant's "
              << secant / scatter << "\n";
    EXPECT_LT(secant / scatter, 0.93) << "the secant's error passes too: the test cannot tell them apart";
    // The mean rate: 800 a second of mean mass 1.22 x 0.03 kg, within 0.5 % (about 10 of the mean's errors).
    EXPECT_NEAR(mean, 800.0 * 0.0366, 0.005 * 800.0 * 0.0366);
  }
}

TEST(SteadyDischarge, ASteadyRateIsSteadyAndADecayingOneIsNot) {
  // Constant rate: 1000 Poisson series of 2000 departures; the trend test at 5 %
  // flags between 3 and 7.5 % of them (binomial spread 0.7 %: the level holds;
  // the normal quantile in place of Student's t for 6 degrees of freedom would
  // flag 9.8 %).
  std::mt19937_64 random(5);
  int flagged = 0;
  for (int k = 0; k < 1000; ++k) {
    const SteadyDischarge s = steady_discharge(random_flow(random, 2000, 800.0, 0.03), 100.0);
    ASSERT_TRUE(s.has_rate);
    ASSERT_EQ(s.block_rates.size(), 8u);
    flagged += !s.steady;
  }
  EXPECT_GE(flagged, 30);
  EXPECT_LE(flagged, 75);
  // One seeded series (any has a 5 % chance of being flagged; this one's p is 0.29):
  // steady, its relative change small (8 blocks of about 125 departures: 0.11 a standard error).
  std::mt19937_64 other(7);
  const SteadyDischarge one = steady_discharge(random_flow(other, 2000, 800.0, 0.03), 100.0);
  EXPECT_TRUE(one.steady) << "p = " << one.trend_p;
  EXPECT_GT(one.trend_p, 0.05);
  EXPECT_LT(std::abs(one.trend_relative_change), 0.25);

  // A rate falling linearly from r0 to 0.4 r0 over the run (time-rescaled Poisson
  // departures, 20000): in the window (20 to 70 % of what left, at t/T = 0.1464
  // and 0.5969) it falls from 0.9121 r0 to 0.6419 r0, a relative change of -0.348.
  // Detected (p < 1e-3; about 10 standard errors, p near 1e-4 with 6 degrees of
  // freedom), the change within 0.1 (3 of its standard errors, 0.035 with 1250
  // departures a block).
  std::vector<Departure> d = random_flow(random, 20000, 800.0, 0.03);
  const double a = 0.6, total_time = d.back().time / (1.0 - a / 2.0);
  for (Departure& x : d) {  // Lambda(t) = r0 (t - a t^2 / (2 T)) = r0 s: t from the operational time s
    x.time = total_time / a * (1.0 - std::sqrt(1.0 - 2.0 * a * x.time / total_time));
  }
  const SteadyDischarge s = steady_discharge(d, 1000.0);
  ASSERT_TRUE(s.has_rate);
  EXPECT_FALSE(s.steady);
  EXPECT_LT(s.trend_p, 1e-3);
  EXPECT_NEAR(s.trend_relative_change, -0.348, 0.1);
}

TEST(Clogging, AFlowThatStoppedOverPowderIsCloggedAndOneThatRanOrEmptiedIsNot) {
  // 500 departures from 0.4 s at 1 ms intervals (the window's mean interval 1 ms:
  // the quiet time needed is the 0.1 s floor, 20 intervals being 0.02 s).
  const std::vector<Departure> d = at_constant_rate(500, 0.01, 10.0, 0.4);  // the last at 0.899 s
  const SteadyDischarge window = steady_discharge(d, 5.0);
  const Clogging stopped = clogging(d, window, 1.2, false, 40);
  EXPECT_TRUE(stopped.clogged);
  EXPECT_NEAR(stopped.quiet_time, 1.2 - 0.899, 1e-12);
  EXPECT_DOUBLE_EQ(stopped.quiet_needed, 0.1);
  EXPECT_EQ(stopped.particles_above_opening, 40);
  // Still flowing at the end (quiet 0.05 s < 0.1 s), or stopped with nothing over the opening (emptied).
  EXPECT_FALSE(clogging(d, window, 0.949, false, 40).clogged);
  EXPECT_FALSE(clogging(d, window, 1.2, false, 0).clogged);
  // Ended at rest with powder over the opening: an arch, however short the quiet time.
  EXPECT_TRUE(clogging(d, window, 0.91, true, 3).clogged);
  EXPECT_FALSE(clogging(d, window, 0.91, true, 0).clogged);
  // A slow flow (one departure every 20 ms): the quiet time needed is 20 intervals, 0.4 s.
  const std::vector<Departure> slow = at_constant_rate(100, 0.01, 0.5, 0.4);  // the last at 2.38 s
  const Clogging paused = clogging(slow, steady_discharge(slow, 1.0), 2.68, false, 40);
  EXPECT_NEAR(paused.quiet_needed, 0.4, 1e-9);
  EXPECT_FALSE(paused.clogged);
  EXPECT_TRUE(clogging(slow, steady_discharge(slow, 1.0), 2.79, false, 40).clogged);
}

TEST(Clogging, ParticlesOverTheOpeningAreThoseWhoseFallMeetsItFirst) {
  // A 3 x 3 box, its floor open between x = 1 and 2 (edge 1), a shelf from the
  // right wall over x = 1.2 to 3 at y = 1 to 1.1 (edges 4 to 6).
  const std::vector<geometry::Vec2> corners{{0, 0},     {1, 0},     {2, 0},   {3, 0}, {3, 1},
                                            {1.2, 1.0}, {1.2, 1.1}, {3, 1.1}, {3, 3}, {0, 3}};
  std::vector<geometry::EdgeKind> kinds(corners.size(), geometry::EdgeKind::wall);
  kinds[1] = geometry::EdgeKind::atmosphere;
  const geometry::Outline outline(corners, kinds);
  const geometry::Vec2 g(0.0, -9.81);
  EXPECT_EQ(particles_above_opening(outline, {{1.1, 2.0}}, g), 1);  // falls past the shelf's tip into the outlet
  EXPECT_EQ(particles_above_opening(outline, {{1.5, 2.0}}, g), 0);  // lands on the shelf
  EXPECT_EQ(particles_above_opening(outline, {{1.5, 0.5}}, g), 1);  // under the shelf, over the outlet
  EXPECT_EQ(particles_above_opening(outline, {{2.5, 0.5}}, g), 0);  // over the floor
  EXPECT_EQ(particles_above_opening(outline, {{0.5, 2.0}, {1.1, 2.0}, {1.9, 0.2}}, g), 2);
  EXPECT_EQ(particles_above_opening(outline, {{1.5, 0.5}}, {0.0, 0.0}), 0);  // no gravity: nothing is over anything
  // Gravity along +x: the open edge is never below anything.
  EXPECT_EQ(particles_above_opening(outline, {{1.5, 0.5}}, {9.81, 0.0}), 0);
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
