#pragma once
// Outflow: the particles that left through the die's open edges, per edge and
// over time. outflow.csv lists every departure with the running totals of its
// edge and of all edges; frames and summary.json carry the totals per edge, and
// summary.json the steady discharge rate (docs/discharge.md).

#include <filesystem>
#include <vector>

#include "dem/state.hpp"
#include "geometry/outline.hpp"

namespace diefill::dem {

// What left through one open edge up to some time.
struct EdgeOutflow {
  int edge = 0;
  double length = 0.0;  // m: the edge's length (an outlet's width in 2D)
  long count = 0;
  double mass = 0.0;  // kg (kg per metre of depth in 2D, as the particles' masses)
};

// One entry per atmosphere edge of the outline, in edge order, zeros included.
std::vector<EdgeOutflow> outflow_by_edge(const geometry::Outline& outline, const std::vector<Departure>& departures);

// Rewrites DEM_DIR/outflow.csv whole from the departures (a header only where none left):
// each departure's time, cycle, id, edge, mass, radius, the running count and mass of its
// edge and of all edges, and its centre and velocity when found outside (z = 0 in 2D).
void write_outflow_csv(const std::filesystem::path& dem_dir, const std::vector<Departure>& departures);

// The steady-rate window: the departures from the one at which the departed
// mass first reaches `start_fraction` of its final total to the one at which it
// first reaches `end_fraction` of it, or `inventory_fraction` of all the powder
// (what left and what is still in the die at the end), whichever comes first.
// The first part is the start-up (the flow forming above the outlet); the end
// stops before the bin runs low, also where it nearly empties (at least half
// the powder still in it by default), so that a long run and a short one give
// the same window where both reach it.
struct SteadyWindowRule {
  double start_fraction = 0.2;
  double end_fraction = 0.7;
  double inventory_fraction = 0.5;
  int blocks = 8;            // equal-time blocks: the batch means of the rate's standard error, the trend test
  long min_departures = 20;  // fewer in the window: no rate
  double trend_level = 0.05;  // the trend test's two-sided level: p below it, not steady
};

// The steady discharge through all open edges together (the study's outlet).
struct SteadyDischarge {
  bool has_rate = false;      // false: fewer departures in the window than the rule needs
  double window_start = 0.0;  // s: the first and last departure of the window
  double window_end = 0.0;
  long particles_in_window = 0;      // departures in the window, both ends included
  double mass_in_window = 0.0;       // kg (per metre in 2D): from the first departure's to the last's running total
  double rate = 0.0;                 // kg/s (per metre in 2D): least-squares slope of the departed mass on time
  double rate_standard_error = 0.0;  // the slope's, by batch means (below)
  double block_rate_standard_error = 0.0;  // the blocks' rates' standard deviation over sqrt(blocks): the secant's
  double mean_diameter = 0.0;              // m: mean 2 r of the departures in the window
  std::vector<double> block_rates;         // kg/s (per metre in 2D): each equal-time block's mass over its duration
  // The blocks' rates regressed on their mid-times: the change of the rate from
  // the window's start to its end relative to the blocks' mean rate, the slope's
  // t statistic (blocks - 2 degrees of freedom) and its two-sided p value; steady
  // unless p < rule.trend_level. Block rates exactly on a line give p = 1 where
  // the line is flat (t = 0), else p = 0 and an infinite t (summary.json omits it).
  double trend_relative_change = 0.0;
  double trend_t = 0.0;
  double trend_p = 1.0;
  bool steady = true;
};

// Applies the rule to the departures in the order they happened (all edges
// together). Blocks: the window cut into `blocks` equal times; a block's rate is
// the mass that left in it over its duration. The rate's standard error is the
// least-squares slope's: the slope less the true rate is sum_j Omega_j u_j
// exactly, u_j = m_j - rate (t_j - t_j-1) the departures' residual increments
// (the fitted rate put for the true one in the estimate) and Omega_j the sum of
// the least-squares weights (t_i - mean t) / S_tt from departure j on; the
// increments' variance per departure is estimated by batch means (the blocks'
// sums of u_j, squared, over the departures, times blocks / (blocks - 1)), which
// also holds for departures correlated within a block, and the variance of the
// slope is that times sum_j Omega_j^2. The running totals themselves are
// strongly correlated, so the slope's ordinary least-squares error would be far
// too small; the blocks' rates' own spread is the secant's error, which for
// independent increments is sqrt(5/6) of the slope's.
// `mass_remaining`: the powder still in the die at the end.
SteadyDischarge steady_discharge(const std::vector<Departure>& departures, double mass_remaining,
                                 const SteadyWindowRule& rule = {});

// A clogged outlet: the flow stopped before the run's end with powder still over
// the opening. No departure during the last `quiet_needed` of the run (the
// larger of min_quiet_time and quiet_intervals times the mean interval between
// departures in the steady window, or over all departures where the window has
// fewer than 2), or a run that ended at rest (an arch holds the powder over an
// open outlet), with particles over the opening.
struct CloggingRule {
  double min_quiet_time = 0.1;  // s
  double quiet_intervals = 20.0;
};

struct Clogging {
  bool clogged = false;
  double quiet_time = 0.0;    // s: from the last departure to the run's end
  double quiet_needed = 0.0;  // s: the quiet time that counts as stopped
  long particles_above_opening = 0;
};

Clogging clogging(const std::vector<Departure>& departures, const SteadyDischarge& window, double end_time,
                  bool ended_at_rest, long particles_above_opening, const CloggingRule& rule = {});

// The centres (in the outline's plane) over an open edge: the first edge the ray
// from the centre along gravity (its in-plane part) meets is an atmosphere edge.
long particles_above_opening(const geometry::Outline& outline, const std::vector<geometry::Vec2>& centres,
                             const geometry::Vec2& gravity);

}  // namespace diefill::dem
