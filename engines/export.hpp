#pragma once
// `diefill export STUDY --to lammps|liggghts`: a folder with the study as a
// runnable deck of the engine (decks.hpp), a run script for 1 or N MPI ranks,
// a Slurm script, and diefill-export.json (manifest.hpp), from which
// `diefill compare --dem-from ENGINE:DIR` reads the run's dumps back.

#include <filesystem>

#include "engines/manifest.hpp"
#include "geometry/study.hpp"

namespace diefill::engines {

struct ExportOptions {
  Engine engine = Engine::lammps;
  std::filesystem::path out_dir;
  bool force = false;   // replace a previous export in out_dir
  int slurm_ranks = 4;  // the Slurm script's --ntasks
};

// Writes the whole folder or nothing: it is built beside out_dir and renamed
// into place. Throws std::runtime_error for a study the engine cannot run as
// written (engine_study.hpp, decks.hpp), and for an out_dir that exists and is
// not a previous export (or is one, without `force`).
ExportManifest export_study(const Study& study, const ExportOptions& options);

}  // namespace diefill::engines
