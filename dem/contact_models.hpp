#pragma once
// The tables of contact models. A row of
// contact_models maps the study's powder.contact_model (already parsed to
// ContactModel) to how the powder's keys set up the particle-particle and
// particle-wall laws and how a restitution sets their dashpots; a row of
// damping_models maps powder.damping.model to the contact dashpots and the
// body damping. What else a new model touches: docs/architecture.md.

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

// The damping ratio of the Hertz-Mindlin dashpots for a restitution e, as
// LIGGGHTS (`gran model hertz`) and EDEM set it after Tsuji et al. (1992):
// beta = ln e / sqrt(ln^2 e + pi^2), gamma = -2 sqrt(5/6) beta sqrt(S m*),
// so zeta = -sqrt(5/6) beta in gamma = 2 zeta sqrt(S m*). It gives e exactly
// for a contact that may pull at its end; with the no-attraction clamp the
// rebound is somewhat faster (contact_law.hpp, evaluate_hertz_mindlin).
inline double hertz_mindlin_damping_ratio(double e) {
  if (e >= 1.0) return 0.0;
  const double ln_e = std::log(e);
  const double beta = ln_e / std::sqrt(ln_e * ln_e + std::numbers::pi * std::numbers::pi);
  return -std::sqrt(5.0 / 6.0) * beta;
}

// The two contact laws and the particles' material (hertz_mindlin: their
// Rayleigh step) that a powder gives.
struct ContactLaws {
  ContactLaw particle, wall;
  ElasticMaterial particle_material;  // hertz_mindlin only
};

struct ContactModelEntry {
  ContactModel model;
  // Springs and friction of both laws, from the powder's keys (no dashpots).
  ContactLaws (*laws)(const Powder&);
  // zeta of the contact dashpots that gives the restitution e.
  double (*damping_ratio_from_restitution)(double e);
};

inline constexpr std::array contact_models{
    ContactModelEntry{ContactModel::linear,
                      [](const Powder& p) {
                        ContactLaws laws;
                        laws.particle.normal.kn = p.kn;
                        laws.particle.shear = {p.ks, p.friction};
                        laws.wall.normal.kn = p.kn_wall;
                        laws.wall.shear = {p.ks_wall, p.wall_friction};
                        return laws;
                      },
                      damping_ratio_from_restitution},
    ContactModelEntry{ContactModel::hertz_mindlin,
                      [](const Powder& p) {
                        ContactLaws laws;
                        laws.particle_material = {p.youngs_modulus, p.poisson_ratio};
                        const ElasticMaterial wall{p.wall_youngs_modulus, p.wall_poisson_ratio};
                        laws.particle.model = laws.wall.model = ContactModel::hertz_mindlin;
                        laws.particle.hertz = hertz_mindlin_elasticity(laws.particle_material, laws.particle_material);
                        laws.particle.shear = {0.0, p.friction};
                        laws.wall.hertz = hertz_mindlin_elasticity(laws.particle_material, wall);
                        laws.wall.shear = {0.0, p.wall_friction};
                        return laws;
                      },
                      hertz_mindlin_damping_ratio},
};

// Rows in the enum's order, one for each value: checked when this compiles.
static_assert(contact_models[0].model == ContactModel::linear && contact_models[1].model == ContactModel::hertz_mindlin);

inline const ContactModelEntry& contact_model(ContactModel model) {
  switch (model) {  // no default: a new ContactModel does not compile until it has a row
    case ContactModel::linear:
      return contact_models[0];
    case ContactModel::hertz_mindlin:
      return contact_models[1];
  }
  __builtin_unreachable();
}

struct DampingModelEntry {
  DampingModel model;
  // The restitution the contact dashpots are set for (1: no dashpot).
  double (*dashpot_restitution)(const Damping&);
  // alpha of PFC local damping on every particle (0: none).
  double (*local_damping)(const Damping&);

  // zeta of the dashpots of every contact (0: none) under the contact law in use.
  double contact_damping_ratio(const Damping& d,
                               const ContactModelEntry& law = contact_model(ContactModel::linear)) const {
    const double e = dashpot_restitution(d);
    return e >= 1.0 ? 0.0 : law.damping_ratio_from_restitution(e);
  }
};

inline constexpr std::array damping_models{
    DampingModelEntry{DampingModel::local, [](const Damping&) { return 1.0; },
                      [](const Damping& d) { return d.coefficient; }},
    DampingModelEntry{DampingModel::viscous, [](const Damping& d) { return d.restitution; },
                      [](const Damping&) { return 0.0; }},
};

static_assert(damping_models[0].model == DampingModel::local && damping_models[1].model == DampingModel::viscous);

inline const DampingModelEntry& damping_model(DampingModel model) {
  switch (model) {  // no default: a new DampingModel does not compile until it has a row
    case DampingModel::local:
      return damping_models[0];
    case DampingModel::viscous:
      return damping_models[1];
  }
  __builtin_unreachable();
}

}  // namespace diefill::dem
