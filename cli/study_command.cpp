// diefill study STUDY: the whole study end to end. DEM, the CFD models the
// study names, the comparison for each, the plots and the report; a stage
// whose output is newer than its inputs (the same resolved study, no upstream
// stage run again) is skipped unless --force. The stages are
// pipeline/study_run's; this file parses and calls.

#include <memory>

#include "cli/commands.hpp"
#include "cli/data_dir.hpp"
#include "pipeline/study_run.hpp"

namespace diefill::cli {

namespace {

struct StudyCommandOptions {
  StudyOptions study;
  pipeline::StudyRunOptions run;
  std::string out;  // the study's folder; empty: out/NAME
};

}  // namespace

Command add_study_command(CLI::App& app) {
  auto options = std::make_shared<StudyCommandOptions>();
  CLI::App* sub = app.add_subcommand("study", "Run a whole study: DEM, CFD models, comparison, plots and the report");
  options->study.add_to(*sub);
  sub->add_flag("--force", options->run.force, "Run every stage, even those whose output is up to date");
  sub->add_flag("--quiet", options->run.quiet, "No progress lines");
  sub->add_option("--threads", options->run.threads,
                  "Threads for the DEM runs (calibration, the study's run, its replicates); the result is the same "
                  "for any count")
      ->check(whole_count(1024))
      ->capture_default_str();
  sub->add_option("--np", options->run.processors, "Processes for each CFD case: > 1 decomposes it and runs the solver with mpirun")
      ->check(whole_count(1024))
      ->capture_default_str();
  sub->add_flag("--sensitivity", options->run.sensitivity,
                "Also run each CFD model with half the cell size and with half the time step, and compare each with "
                "the DEM (STUDY_DIR/sensitivity/; the report says how far each metric moved)");
  sub->add_option("--out", options->out, "The study's folder (default out/NAME, NAME the study's name)");
  sub->add_option("--dem-from", options->run.dem_from,
                  "ENGINE:DIR: the DEM result from the dumps of a deck `diefill export` wrote (ENGINE lammps or "
                  "liggghts); the DEM stage does not run, the comparisons, plots and report take the dumps");
  sub->add_option("--jobs", options->run.jobs,
                  "Stages run at once: the CFD models side by side and beside the DEM (default: the cores over the "
                  "larger of --threads and --np; 1 runs one stage after another)")
      ->check(whole_count(1024));
  return {sub, [options] {
            const Study study = options->study.load();
            pipeline::StudyRunOptions run = options->run;
            run.out = options->out;
            run.data_dir = data_dir();  // the plot scripts and report generator, found before anything runs
            pipeline::run_study(study, run);
            return 0;
          }};
}

}  // namespace diefill::cli
