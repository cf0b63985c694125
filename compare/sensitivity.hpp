#pragma once
// How much the comparison moves with the CFD's resolution: each CFD model run
// again with half the cell size, and with half the time step (half
// cfd.max_courant, or half a fixed cfd.time_step), compared with the same DEM
// result on the same grid (docs/compare.md, "Sensitivity").

#include <filesystem>
#include <string>
#include <vector>

#include "geometry/study.hpp"

namespace diefill::compare {

struct SensitivityVariant {
  std::string name;         // "half-cell", "half-time-step"
  std::string description;  // what changed, in words, with the values
  Study study;              // the study as the variant runs it
};

// The variants of `study`. Each keeps the study's comparison grid (compare.spacing
// fixed at the study's own), so a metric moves with the CFD, not with the measure.
std::vector<SensitivityVariant> sensitivity_variants(const Study& study);

}  // namespace diefill::compare
