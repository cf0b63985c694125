// diefill export STUDY --to lammps|liggghts: the study as another engine's deck.

#include <fmt/format.h>

#include <memory>

#include "cli/commands.hpp"
#include "engines/export.hpp"
#include "io/study_layout.hpp"

namespace diefill::cli {

namespace {

struct ExportCommandOptions {
  StudyOptions study;
  std::string to;
  std::string out;
  bool force = false;
  int slurm_ranks = 4;
};

}  // namespace

Command add_export_command(CLI::App& app) {
  auto options = std::make_shared<ExportCommandOptions>();
  CLI::App* sub = app.add_subcommand(
      "export",
      "Write the study as a runnable LAMMPS or LIGGGHTS deck: data file, walls, dumps, run and Slurm scripts");
  options->study.add_to(*sub);
  sub->add_option("--to", options->to, "The engine: lammps or liggghts")
      ->required()
      ->check(CLI::IsMember({"lammps", "liggghts"}));
  sub->add_option("--out", options->out, "Output folder (default: out/STUDY/export-ENGINE)");
  sub->add_flag("--force", options->force, "Replace a previous export in the output folder, its dumps included");
  sub->add_option("--slurm-ranks", options->slurm_ranks, "MPI ranks the Slurm script asks for (default 4)")
      ->check(whole_count(1 << 20));
  return {sub, [options] {
            const Study study = options->study.load();
            engines::ExportOptions o;
            o.engine = engines::engine_from_name(options->to);
            o.out_dir = options->out.empty() ? io::StudyLayout(default_output_dir(study)).engine_export(options->to)
                                             : std::filesystem::path(options->out);
            o.force = options->force;
            o.slurm_ranks = options->slurm_ranks;
            const engines::ExportManifest m = engines::export_study(study, o);
            fmt::print("exported {} to {} in {}: {} particles, {} steps of {:.4g} s, dumps every {} steps\n",
                       study.name, options->to, o.out_dir.string(), m.particles, m.steps, m.time_step, m.dump_every);
            for (const auto& d : m.differences) fmt::print("  differs from DieFill: {}\n", d);
            fmt::print("run it: {}/run.sh [RANKS]   (Slurm: sbatch job.slurm there)\n", o.out_dir.string());
            return 0;
          }};
}

}  // namespace diefill::cli
