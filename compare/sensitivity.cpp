#include "compare/sensitivity.hpp"

#include <fmt/format.h>

namespace diefill::compare {

std::vector<SensitivityVariant> sensitivity_variants(const Study& study) {
  Study fine = study;
  fine.cfd.cell_size = 0.5 * study.cfd.cell_size;
  fine.compare.spacing = study.compare_spacing();
  Study short_step = study;
  short_step.compare.spacing = study.compare_spacing();
  std::string step;
  if (study.cfd.time_step > 0.0) {
    short_step.cfd.time_step = 0.5 * study.cfd.time_step;
    step = fmt::format("fixed time step {:g} s instead of {:g} s", short_step.cfd.time_step, study.cfd.time_step);
  } else {
    short_step.cfd.max_courant = 0.5 * study.cfd.max_courant;
    step = fmt::format("max Courant number {:g} instead of {:g}", short_step.cfd.max_courant, study.cfd.max_courant);
  }
  return {{"half-cell", fmt::format("cell size {:g} m instead of {:g} m", fine.cfd.cell_size, study.cfd.cell_size), fine},
          {"half-time-step", step, short_step}};
}

}  // namespace diefill::compare
