#pragma once
// Refusing a DEM run the machine cannot hold, before it starts: an estimate of
// the memory and the disk the study needs against what is available.

#include <filesystem>

#include "geometry/study.hpp"

namespace diefill::dem {

struct ResourceEstimate {
  long particles = 0;
  double memory_bytes = 0.0;  // peak, solver and neighbour lists
  double disk_bytes = 0.0;    // frames (HDF5 and ParaView) and checkpoints, when the run has a time limit
  long frames = 0;
};

ResourceEstimate estimate_resources(const Study& study);

// Throws std::runtime_error with the estimate and what to change when the
// memory available or the free disk under `out_dir` would not do.
void check_resources(const Study& study, const std::filesystem::path& out_dir);

}  // namespace diefill::dem
