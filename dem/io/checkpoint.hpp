#pragma once
// Checkpoints: the whole solver state plus the output bookkeeping, from which
// `diefill dem --resume` goes on to the same final state bit for bit.
// checkpoint.h5 is written whole under a temporary name; the one it replaces
// is kept as checkpoint.previous.h5 until the new one is complete.

#include <filesystem>
#include <string>
#include <vector>

#include "dem/state.hpp"

namespace diefill::dem {

template <int dim>
struct Checkpoint {
  SimulationState<dim> state;
  int next_frame = 0;                // index of the next frame to write
  long last_frame_cycle = -1;        // cycle of the last frame written (-1: none)
  std::vector<double> frame_times;   // times of the frames written so far
  double next_checkpoint_time = 0.0;
  std::string study_text;            // the study it belongs to, as given (file text and --set)
  std::string study_resolved;        // and resolved (to_toml): resume compares it key by key; "" before it was kept
  double wall_seconds = 0.0;         // run time so far, for the summary
  // The solid fraction of [metrics] bulk_region when the gate opened (summary.json's
  // discharge.bulk_density); -1: not measured yet.
  double bulk_solid_fraction = -1.0;
  // What a hertz_mindlin contact's shear history holds: "displacement" (since
  // issue 21, LIGGGHTS's form); "" in a checkpoint from before, a force.
  std::string hertz_shear_history = "displacement";
};

std::filesystem::path checkpoint_path(const std::filesystem::path& dem_dir);

template <int dim>
void write_checkpoint(const std::filesystem::path& dem_dir, const Checkpoint<dim>& checkpoint);
// Throws std::runtime_error naming the file when there is none, it is
// unreadable, or it holds a run of the other dimension.
template <int dim>
Checkpoint<dim> read_checkpoint(const std::filesystem::path& dem_dir);

}  // namespace diefill::dem
