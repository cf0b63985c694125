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

// Rebound/impact speed ratio of one impact on a linear spring with a dashpot of
// damping ratio zeta, when the contact ends at zero force (the total normal
// force is clamped at zero, so it never pulls): with u = A exp(-a t) sin(w t),
// F = k u + c u' first vanishes at w t = pi - atan2(2 a w, w0^2 - 2 a^2).
inline double restitution_of_damping_ratio(double zeta) {
  const double a = zeta, w = std::sqrt(1.0 - zeta * zeta);  // in units of w0
  const double t_end = (std::numbers::pi - std::atan2(2.0 * a * w, 1.0 - 2.0 * a * a)) / w;
  return std::exp(-a * t_end) * std::abs(w * std::cos(w * t_end) - a * std::sin(w * t_end)) / w;
}

// The lowest restitution an underdamped dashpot gives in that convention (zeta -> 1: e^-2).
inline constexpr double lowest_dashpot_restitution = 0.1354;

// zeta that gives the restitution e in the zero-force convention, so that the
// study's e is what an impact shows. (The textbook zeta = -ln e / sqrt(pi^2 +
// ln^2 e) assumes the contact ends at zero overlap; with no attraction it
// would give e = 0.55 for 0.5.) e(zeta) falls monotonically: bisection.
inline double damping_ratio_from_restitution(double e) {
  if (e >= 1.0) return 0.0;
  double lo = 0.0, hi = 1.0 - 1e-12;
  for (int k = 0; k < 200 && hi - lo > 1e-15; ++k) {
    const double mid = 0.5 * (lo + hi);
    (restitution_of_damping_ratio(mid) > e ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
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
