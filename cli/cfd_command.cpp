// diefill cfd STUDY: write the OpenFOAM case of each model and run it, with progress.

#include <fmt/format.h>

#include <memory>

#include "cfd_cases/case_writer.hpp"
#include "cfd_cases/runner.hpp"
#include "cli/commands.hpp"
#include "dem/generation.hpp"
#include "io/output_folder.hpp"
#include "io/study_layout.hpp"
#include "geometry/study_file.hpp"

namespace diefill::cli {

namespace {

struct CfdOptions {
  StudyOptions study;
  std::vector<std::string> models;
  std::string out;
  int processors = 1;
  bool generate_only = false;
  bool quiet = false;
};

}  // namespace

Command add_cfd_command(CLI::App& app) {
  auto options = std::make_shared<CfdOptions>();
  CLI::App* sub = app.add_subcommand(
      "cfd", "Write the OpenFOAM case of each CFD model (out/STUDY/cfd/MODEL/) and run it: blockMesh, checkMesh, "
             "setFields, the solver");
  options->study.add_to(*sub);
  sub->add_option("--model", options->models,
                  "Model to run, instead of the study's cfd.models (repeatable): interfoam, kinetic, mixing");
  sub->add_option("--out", options->out, "Folder that holds one case per model (default: out/STUDY/cfd)");
  sub->add_option("--np", options->processors, "Processes: > 1 decomposes the case and runs the solver with mpirun")
      ->check(whole_count(1024))
      ->capture_default_str();
  sub->add_flag("--generate-only", options->generate_only, "Write the cases, do not run them (run one with its ./Allrun)");
  sub->add_flag("--quiet", options->quiet, "No progress line");
  return {sub, [options] {
            const Study loaded = options->study.load();
            const std::vector<std::string> models = options->models.empty() ? loaded.cfd.models : options->models;
            for (const std::string& m : models) cfd::find_model(m);  // every name checked before any run
            const Study study = calibrated(loaded, options->quiet, models);
            const std::filesystem::path root =
                options->out.empty() ? io::StudyLayout(default_output_dir(study)).cfd() : std::filesystem::path(options->out);
            // The cases start with the DEM's powder: the particles it generates.
            const double powder_solid_area = dem::generated_solid_area(study);
            for (const std::string& m : models) {
              // Held while the case is written and run: no other run writes into it meanwhile.
              const io::OutputFolder folder(root / m, io::this_command(), cfd::is_case_folder);
              const cfd::CaseInfo info = cfd::write_case(study, m, root / m, {options->processors, powder_solid_area});
              if (options->generate_only) {
                fmt::print("CFD {} {}: case written to {} ({} cells, {}); run it with {}/Allrun\n", study.name, m,
                           info.dir.string(), info.cells, info.solver, info.dir.string());
                continue;
              }
              cfd::RunOptions run;
              run.quiet = options->quiet;
              const cfd::RunSummary s = cfd::run_case(info, run);
              fmt::print("CFD {} {}: {} to t = {} s in {} steps on {} process{}; {:.1f} s wall ({:.1f} s solver)\n",
                         study.name, m, info.solver, s.last_time, s.solver.steps, info.processors,
                         info.processors == 1 ? "" : "es", s.wall_seconds, s.solver_wall_seconds);
              fmt::print("Output: {} (logs log.*, ParaView: {}/case.foam)\n", info.dir.string(), info.dir.string());
            }
            return 0;
          }};
}

}  // namespace diefill::cli
