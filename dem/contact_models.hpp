#pragma once
// The table of contact models: the only file to edit to add one. Each row
// maps the study file's damping keyword (already parsed to DampingModel) to
// how it sets up the contact law and the body damping. Adding a model is one
// value type in contact_law.hpp and one row here.

#include <array>
#include <cmath>
#include <numbers>
#include <string_view>

#include "dem/contact_law.hpp"
#include "geometry/study.hpp"

namespace diefill::dem {

// zeta from a normal coefficient of restitution e (zero-overlap convention):
// zeta = -ln e / sqrt(pi^2 + ln^2 e).
inline double damping_ratio_from_restitution(double e) {
  if (e >= 1.0) return 0.0;
  const double l = std::log(e);
  return -l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
}

struct DampingModelEntry {
  DampingModel model;
  std::string_view keyword;
  // zeta of the normal dashpot of every contact (0: no dashpot).
  double (*contact_damping_ratio)(const Damping&);
  // alpha of PFC local damping on every particle (0: none).
  double (*local_damping)(const Damping&);
};

inline constexpr std::array damping_models{
    DampingModelEntry{DampingModel::local, "local", [](const Damping&) { return 0.0; },
                      [](const Damping& d) { return d.coefficient; }},
    DampingModelEntry{DampingModel::viscous, "viscous",
                      [](const Damping& d) { return damping_ratio_from_restitution(d.restitution); },
                      [](const Damping&) { return 0.0; }},
};

inline const DampingModelEntry& damping_model(DampingModel model) {
  for (const auto& entry : damping_models) {
    if (entry.model == model) return entry;
  }
  return damping_models.front();  // unreachable: every enum value has a row
}

}  // namespace diefill::dem
