#pragma once
// The DEM run's progress line: where the run is, how far from rest, its speed
// and how long it has left as far as that can be known.

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>
#include <deque>
#include <string>

#include "dem/simulation.hpp"
#include "geometry/study.hpp"

namespace diefill::dem {

// How far the run has come since it started (or resumed) in this process.
struct RunPace {
  double start_time = 0.0, time = 0.0;  // s of simulated time
  long start_cycle = 0, cycle = 0;
  double wall_seconds = 0.0;            // run time since the start
};

// The time left to the run's end limits (dem.end.time, dem.end.cycles,
// whichever comes first at the pace since `pace`'s start: the progress line
// takes the last half minute, so the fixed phase's long steps do not set the
// pace of the adaptive ones after it). With the equilibrium test on the run may
// stop sooner, and the text says so; with no limit but equilibrium it says the
// end cannot be known. Early in a run the pace is not yet measured and the text
// says that instead of a number.
std::string time_left_text(const DemEnd& end, const RunPace& pace);

// Prints the progress line to stderr: redrawn in place on a terminal every
// half second, a line every 10 s into a log.
class Progress {
 public:
  Progress(const Study& study, bool quiet) : end_(study.dem.end), quiet_(quiet), terminal_(::isatty(STDERR_FILENO)) {}

  template <int dim>
  // `particle_steps`: the particles present summed over this process's steps
  // (the count falls as particles leave). `final`: the run has ended (or
  // stopped): printed whatever the time since the last line.
  void update(const Simulation<dim>& sim, double wall_seconds, double particle_steps, bool final = false) {
    if (quiet_) return;
    if (!final && wall_seconds - last_print_ < (terminal_ ? 0.5 : 10.0)) return;
    last_print_ = wall_seconds;
    // The pace over about the last half minute (a sample older than that is dropped
    // once a younger one also lies at least that far back).
    recent_.push_back({wall_seconds, sim.time(), sim.cycle()});
    while (recent_.size() > 2 && wall_seconds - recent_[1].wall >= pace_window) recent_.pop_front();
    const Sample& from = recent_.front();
    const RunPace pace{from.time, sim.time(), from.cycle, sim.cycle(), wall_seconds - from.wall};
    const double rate = wall_seconds > 0 ? particle_steps / wall_seconds : 0.0;
    // The equilibrium measures of the last check (dem.end): mean and largest
    // unbalanced force ratio, and the share of the weight the walls do not
    // carry with how long it has stayed below its bound ("-" while a wall
    // moves or without gravity: not tested).
    const Balance& balance = sim.balance();
    const std::string weight = balance.weight_tested
                                   ? fmt::format("{:.1e} held {:.3f} s", balance.weight_ratio, balance.weight_held)
                                   : "-";
    const std::string limit = end_.time > 0 ? fmt::format("/{:g}", end_.time) : "";
    const std::string line = fmt::format(
        "cycle {:>9}  t {:.4f}{} s  dt {:.2e} s  KE {:.3e} J  force ratio {:.1e} max {:.1e}  weight {}  "
        "{:.2e} particle-steps/s  left {}",
        sim.cycle(), sim.time(), limit, sim.dt(), sim.kinetic_energy(), balance.force_ratio, balance.max_force_ratio,
        weight, rate, final ? "none: the run stops here" : time_left_text(end_, pace));
    if (terminal_) {
      fmt::print(stderr, "\r{:<200}", line);
      std::fflush(stderr);
    } else {
      fmt::print(stderr, "{}\n", line);
    }
  }
  // Where this process took the run up (0, or the checkpoint resumed from).
  void start_at(double time, long cycle) { recent_.assign(1, {0.0, time, cycle}); }
  void finish() {
    if (!quiet_ && terminal_) fmt::print(stderr, "\n");
  }

 private:
  DemEnd end_;
  bool quiet_, terminal_;
  double last_print_ = -1e9;
  static constexpr double pace_window = 30.0;  // s of run time
  struct Sample {
    double wall, time;
    long cycle;
  };
  std::deque<Sample> recent_{{0.0, 0.0, 0}};
};

}  // namespace diefill::dem
