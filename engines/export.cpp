#include "engines/export.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <stdexcept>
#include <system_error>

#include "engines/decks.hpp"
#include "engines/engine_study.hpp"
#include "geometry/study_file.hpp"
#include "io/atomic_write.hpp"

namespace diefill::engines {
namespace fs = std::filesystem;
namespace {

std::string executable(Engine engine) { return engine == Engine::lammps ? "lmp" : "liggghts"; }

// ./run.sh [RANKS]: one rank runs the engine itself, more run it under mpirun.
std::string run_script(const ExportManifest& m) {
  const std::string exe = executable(m.engine);
  const std::string var = m.engine == Engine::lammps ? "LMP" : "LIGGGHTS";
  return fmt::format(
      "#!/bin/sh\n"
      "# Runs {study}'s {engine} deck here: ./run.sh [RANKS] (default 1). The dumps go to {dumps}/,\n"
      "# the log to log.{engine}; `diefill compare {study} --dem-from {engine}:THIS_FOLDER` reads them.\n"
      "# {var}=PATH picks another {exe}; MPIRUN_FLAGS adds mpirun options (e.g. --oversubscribe).\n"
      "set -eu\n"
      "cd \"$(dirname \"$0\")\"\n"
      "ranks=${{1:-1}}\n"
      "case $ranks in ''|*[!0-9]*|0) echo \"run.sh: RANKS must be a positive integer, not '$ranks'\" >&2; exit 2 ;; "
      "esac\n"
      "exe=${{{var}:-{exe}}}\n"
      "mkdir -p {dumps}\n"
      "if [ \"$ranks\" -eq 1 ]; then\n"
      "  exec \"$exe\" -in in.diefill -log log.{engine}\n"
      "fi\n"
      "root=\n"
      "[ \"$(id -u)\" -eq 0 ] && root=--allow-run-as-root\n"
      "exec mpirun -np \"$ranks\" $root ${{MPIRUN_FLAGS:-}} \"$exe\" -in in.diefill -log log.{engine}\n",
      fmt::arg("study", m.study_name), fmt::arg("engine", engine_name(m.engine)), fmt::arg("dumps", m.dump_folder),
      fmt::arg("var", var), fmt::arg("exe", exe));
}

std::string slurm_script(const ExportManifest& m, int ranks) {
  return fmt::format(
      "#!/bin/bash\n"
      "# {study}'s {engine} deck on a Slurm cluster: sbatch job.slurm (from this folder).\n"
      "# {steps} steps of {particles} particles: set --time from your machine's speed\n"
      "# (particle-steps per second per rank; bench/README.md measures it here).\n"
      "#SBATCH --job-name=diefill-{study}-{engine}\n"
      "#SBATCH --ntasks={ranks}\n"
      "#SBATCH --time=02:00:00\n"
      "#SBATCH --output=slurm-%j.log\n"
      "set -eu\n"
      "cd \"${{SLURM_SUBMIT_DIR:-.}}\"\n"
      "mkdir -p {dumps}\n"
      "srun {exe} -in in.diefill -log log.{engine}\n",
      fmt::arg("study", m.study_name), fmt::arg("engine", engine_name(m.engine)), fmt::arg("steps", m.steps),
      fmt::arg("particles", m.particles), fmt::arg("ranks", ranks), fmt::arg("dumps", m.dump_folder),
      fmt::arg("exe", executable(m.engine)));
}

void prepare_out_dir(const fs::path& dir, bool force) {
  if (!fs::exists(dir)) return;
  if (!fs::is_directory(dir))
    throw std::runtime_error(dir.string() + " exists and is not a folder: choose another --out.");
  if (fs::is_empty(dir)) return;
  if (!fs::exists(dir / "diefill-export.json")) {
    throw std::runtime_error(dir.string() +
                             " exists and is not an export's folder (no diefill-export.json): choose another --out; "
                             "nothing was written.");
  }
  if (!force) {
    throw std::runtime_error(dir.string() +
                             " holds a previous export (and perhaps its run's dumps): add --force to replace it "
                             "whole, or choose another --out; nothing was written.");
  }
}

}  // namespace

ExportManifest export_study(const Study& study, const ExportOptions& options) {
  if (options.slurm_ranks < 1) throw std::runtime_error("the Slurm script's ranks must be at least 1");
  prepare_out_dir(options.out_dir, options.force);
  const EngineStudy es = engine_study(study, options.engine);
  const Deck deck =
      options.engine == Engine::lammps ? lammps_deck(es, study.die.outline) : liggghts_deck(es, study.die.outline);
  ExportManifest m;
  m.engine = options.engine;
  m.study_name = study.name;
  m.study_text = study.text;
  m.study_resolved = to_toml(study);
  m.dimension = es.dimension;
  m.depth = es.depth;
  m.periodic_z = es.periodic_z;
  m.time_step = es.time_step;
  m.dump_every = es.dump_every;
  m.steps = es.steps;
  m.particles = static_cast<int>(es.particles.size());
  m.walls = deck.walls;
  m.differences = es.differences;

  // Built beside the folder, then renamed into place: a failure leaves nothing.
  const fs::path parent = options.out_dir.has_parent_path() ? options.out_dir.parent_path() : fs::path(".");
  fs::create_directories(parent);
  const fs::path staging = parent / fmt::format(".{}.export-{}", options.out_dir.filename().string(), ::getpid());
  fs::remove_all(staging);
  fs::create_directories(staging / m.dump_folder);
  try {
    for (const DeckFile& f : deck.files) io::write_file_atomically(staging / f.name, f.text);
    io::write_file_atomically(staging / "run.sh", run_script(m));
    fs::permissions(staging / "run.sh", fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                    fs::perm_options::add);
    io::write_file_atomically(staging / "job.slurm", slurm_script(m, options.slurm_ranks));
    write_manifest(staging / "diefill-export.json", m);
    if (fs::exists(options.out_dir)) fs::remove_all(options.out_dir);
    fs::rename(staging, options.out_dir);
  } catch (...) {
    std::error_code ignored;
    fs::remove_all(staging, ignored);
    throw;
  }
  return m;
}

}  // namespace diefill::engines
