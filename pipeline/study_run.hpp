#pragma once
// `diefill study`: a whole study end to end. The calibration (cached while the
// powder is the same), then the DEM and its replicates, each CFD model and its
// comparison, the sensitivity variants, side by side at most `jobs` at once
// (stages.hpp), then the plots and the report. A stage whose inputs (the
// resolved study, the program, the stages before it) are unchanged is skipped
// unless forced.

#include <filesystem>

#include "geometry/study.hpp"

namespace diefill::pipeline {

struct StudyRunOptions {
  bool force = false;
  bool quiet = false;
  bool sensitivity = false;  // each CFD model again at half the cell size and half the time step
  int threads = 1;           // DEM solver threads (the result is the same for any count)
  int processors = 1;        // CFD processes (> 1: decomposed, mpirun)
  int jobs = 0;              // stages at once; 0: default_stage_jobs
  // ENGINE:DIR (compare/dem_source.hpp): an engine's dumps are the DEM result; the
  // DEM stage and its replicates do not run, nor the plots of DieFill's DEM folder.
  std::string dem_from;
  std::filesystem::path out;       // the study's folder; empty: out/NAME
  std::filesystem::path data_dir;  // the plot scripts (scripts/) and report generator (report/)
};

// As many stages at once as the cores hold, each taking `threads` or `processors` of them.
int default_stage_jobs(int threads, int processors);

// Runs the study; throws Interrupted (stages.hpp) on SIGINT or SIGTERM, and
// std::runtime_error naming the stage that failed.
void run_study(const Study& study, const StudyRunOptions& options);

}  // namespace diefill::pipeline
