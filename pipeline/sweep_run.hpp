#pragma once
// Running a sweep's points: each a child process of this same diefill
// (`diefill dem` or `diefill study` with the point's overrides) in the point's
// folder, a few at a time; its attempt recorded before it starts and its done
// marker written last, so that a killed or failed point runs again next time
// and a finished one does not.

#include <string>
#include <vector>

#include "pipeline/sweep_plan.hpp"

namespace diefill::pipeline {

struct SweepRunOptions {
  int jobs = 1;        // points at a time
  int threads = 1;     // DEM threads of each point (SweepMode::dem)
  bool force = false;  // run finished points again
};

struct SweepRunCounts {
  int ran = 0, skipped = 0;
  std::vector<std::string> failed;  // point ids, interrupted ones included
  int stop_signal = 0;              // SIGINT or SIGTERM that stopped the run, or 0
};

// Runs the `selected` points (not those done, unless forced), printing a line
// as each starts again or ends.
SweepRunCounts run_sweep_points(const SweepPlan& plan, const std::vector<const SweepPoint*>& selected,
                                const SweepRunOptions& options);

}  // namespace diefill::pipeline
