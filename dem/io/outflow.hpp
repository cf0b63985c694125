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
  int blocks = 8;            // equal-time blocks whose rates give the rate's standard error
  long min_departures = 20;  // fewer in the window: no rate
};

// The steady discharge through all open edges together (the study's outlet).
struct SteadyDischarge {
  bool has_rate = false;      // false: fewer departures in the window than the rule needs
  double window_start = 0.0;  // s: the first and last departure of the window
  double window_end = 0.0;
  long particles_in_window = 0;      // departures in the window, both ends included
  double mass_in_window = 0.0;       // kg (per metre in 2D): from the first departure's to the last's running total
  double rate = 0.0;                 // kg/s (per metre in 2D): least-squares slope of the departed mass on time
  double rate_standard_error = 0.0;  // from the spread of the blocks' rates
  double mean_diameter = 0.0;        // m: mean 2 r of the departures in the window
};

// Applies the rule to the departures in the order they happened (all edges
// together). Blocks: the window cut into `blocks` equal times; a block's rate is
// the mass that left in it over its duration; the standard error is their
// standard deviation over sqrt(blocks). Consecutive departed masses are
// correlated, so the slope's own least-squares error would be too small.
// `mass_remaining`: the powder still in the die at the end.
SteadyDischarge steady_discharge(const std::vector<Departure>& departures, double mass_remaining,
                                 const SteadyWindowRule& rule = {});

}  // namespace diefill::dem
