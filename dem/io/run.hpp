#pragma once
// A whole DEM run of a study: the solver stepped to its end criterion, with
// frames, checkpoints, a progress line and a summary, resumable after a kill.

#include <filesystem>
#include <string>

#include "geometry/study.hpp"

namespace diefill::dem {

struct RunOptions {
  std::filesystem::path out_dir;  // out/STUDY/dem
  bool resume = false;            // go on from out_dir/checkpoint.h5
  bool quiet = false;             // no progress output
  int threads = 1;                // solver threads; results are bit-identical for any count
};

struct RunSummary {
  std::size_t particles = 0;  // in the die at the end
  std::size_t departed = 0;   // left through open edges
  double mass_departed = 0.0;
  long cycles = 0;
  double time = 0.0;
  std::string end_reason;
  int frames = 0;
  double wall_seconds = 0.0;     // this run only (a resumed run: since the resume)
  double particle_steps_per_second = 0.0;
  bool interrupted = false;      // stopped by SIGINT/SIGTERM after writing a checkpoint
};

// Throws std::runtime_error with a message a user can act on.
RunSummary run_study(const Study& study, const RunOptions& options);

}  // namespace diefill::dem
