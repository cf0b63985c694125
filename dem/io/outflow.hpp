#pragma once
// Outflow: the particles that left through the die's open edges, per edge and
// over time. outflow.csv lists every departure with the running totals of its
// edge and of all edges; frames and summary.json carry the totals per edge.

#include <filesystem>
#include <vector>

#include "dem/state.hpp"
#include "geometry/outline.hpp"

namespace diefill::dem {

// What left through one open edge up to some time.
struct EdgeOutflow {
  int edge = 0;
  long count = 0;
  double mass = 0.0;  // kg (kg per metre of depth in 2D, as the particles' masses)
};

// One entry per atmosphere edge of the outline, in edge order, zeros included.
std::vector<EdgeOutflow> outflow_by_edge(const geometry::Outline& outline, const std::vector<Departure>& departures);

// Rewrites DEM_DIR/outflow.csv whole from the departures (a header only where none left).
void write_outflow_csv(const std::filesystem::path& dem_dir, const std::vector<Departure>& departures);

}  // namespace diefill::dem
