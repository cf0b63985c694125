// diefill dem STUDY: run the DEM solver on a study, with frames, checkpoints and progress.

#include <fmt/format.h>

#include <memory>

#include "cli/commands.hpp"
#include "dem/io/run.hpp"
#include "geometry/study_file.hpp"
#include "io/study_layout.hpp"

namespace diefill::cli {

namespace {

struct DemOptions {
  StudyOptions study;
  std::string out;
  int threads = 1;
  bool resume = false;
  double extend_to = 0.0;  // s; > 0: --extend-to
  bool quiet = false;
};

// The command that goes on from the checkpoint: this one, every option kept, with --resume.
std::string resume_command(const DemOptions& o) {
  std::string command = "diefill dem " + o.study.command_words();
  if (!o.out.empty()) command += " --out " + shell_word(o.out);
  if (o.threads != 1) command += fmt::format(" --threads {}", o.threads);
  if (o.quiet) command += " --quiet";
  return command + " --resume";
}

}  // namespace

Command add_dem_command(CLI::App& app) {
  auto options = std::make_shared<DemOptions>();
  CLI::App* sub = app.add_subcommand("dem", "Run the DEM solver on a study: frames, ParaView files, checkpoints");
  options->study.add_to(*sub);
  sub->add_option("--out", options->out, "Output folder (default: out/STUDY/dem)");
  sub->add_option("--threads", options->threads,
                  "Threads for the solver (OpenMP); the result is bit-identical for any count")
      ->check(whole_count(1024))
      ->capture_default_str();
  sub->add_flag("--resume", options->resume, "Go on from the last checkpoint of a killed or interrupted run");
  sub->add_option("--extend-to", options->extend_to,
                  "Go on from the last checkpoint of a finished (or stopped) run to this simulated time, s, whatever "
                  "its equilibrium: --resume with dem.end.time=T and dem.end.equilibrium=false")
      ->check(positive_number());
  sub->add_flag("--quiet", options->quiet, "No progress line");
  return {sub, [options] {
            if (options->extend_to > 0.0) {
              options->study.assignments.push_back(fmt::format("dem.end.time={}", options->extend_to));
              options->study.assignments.push_back("dem.end.equilibrium=false");
              options->resume = true;
              options->extend_to = 0.0;  // now overrides: the resume hint repeats them with --resume
            }
            const Study study = options->study.load();
            dem::RunOptions run;
            run.out_dir = options->out.empty() ? io::StudyLayout(default_output_dir(study)).dem() : std::filesystem::path(options->out);
            run.resume = options->resume;
            run.quiet = options->quiet;
            run.threads = options->threads;
            const dem::RunSummary s = dem::run_study(study, run);
            if (s.interrupted) {
              fmt::print("Interrupted at cycle {} (t = {:.4g} s); checkpoint written. Go on with: {}\n", s.cycles, s.time,
                         resume_command(*options));
              return 130;
            }
            const std::string departed =
                s.departed == 0 ? ""
                                : fmt::format(" ({} left through open edges, {:.4g} kg{})", s.departed, s.mass_departed,
                                              study.die.is_3d() ? "" : "/m");
            fmt::print("DEM {}: {} particles{}, {} cycles, t = {:.4g} s, ended by {}; {:.2f} s wall, {:.3g} particle-steps/s\n",
                       study.name, s.particles, departed, s.cycles, s.time, s.end_reason, s.wall_seconds,
                       s.particle_steps_per_second);
            fmt::print("Output: {} ({} frames; ParaView: {}/vtk/particles.pvd)\n", run.out_dir.string(), s.frames,
                       run.out_dir.string());
            return 0;
          }};
}

}  // namespace diefill::cli
