#include "dem/io/progress.hpp"

#include "io/duration_text.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace diefill::dem {

namespace {

// The pace is measured once the run has gone this far: before, the first
// cycles' cost (neighbour lists built, caches cold) would be taken for the pace.
constexpr double min_wall_seconds = 1.0;
constexpr long min_cycles = 100;

}  // namespace

std::string time_left_text(const DemEnd& end, const RunPace& pace) {
  const bool has_limit = end.time > 0 || end.cycles > 0;
  if (!has_limit) return end.equilibrium ? "unknown (the run ends at rest)" : "unknown";
  const long cycles_done = pace.cycle - pace.start_cycle;
  const double time_done = pace.time - pace.start_time;
  if (pace.wall_seconds < min_wall_seconds || cycles_done < min_cycles || !(time_done > 0)) return "measuring pace";
  double left = std::numeric_limits<double>::infinity();
  if (end.time > 0) left = std::min(left, std::max(0.0, end.time - pace.time) * pace.wall_seconds / time_done);
  if (end.cycles > 0) {
    left = std::min(left, double(std::max(0L, end.cycles - pace.cycle)) * pace.wall_seconds / double(cycles_done));
  }
  const std::string text = (left < 1.0 ? "" : "about ") + io::duration_text(left);
  return end.equilibrium ? text + ", sooner if it comes to rest" : text;
}

}  // namespace diefill::dem
