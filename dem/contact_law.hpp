#pragma once
// Contact laws as small value types. A law is a pure function of the contact
// state (overlap, normal, relative velocity, stored shear force) that returns
// the contact force; it is chosen once when the run is set up, never through a
// virtual call per contact. Particle-wall contacts use the same law with the
// wall's stiffness and friction (a wall only answers distance, normal, velocity).
//
// The parts of a law (normal spring, normal dashpot, tangential spring with
// Coulomb cap) are set up from the study in contact_models.hpp; what a new law
// touches is listed in docs/architecture.md.
//
// Two laws (ContactLaw::model, the study's powder.contact_model):
//   linear         PFC's linear springs k_n, k_s;
//   hertz_mindlin  Hertz normal force and Mindlin's no-slip tangential
//                  stiffness from the bodies' elastic constants.
// In 2D (disks of unit thickness) the same point-contact formulas are applied
// to the disks' radii, as LAMMPS's and LIGGGHTS's 2D granular styles do.

#include <algorithm>
#include <cmath>
#include <numbers>

#include "dem/dimension.hpp"
#include "geometry/study.hpp"

namespace diefill::dem {

// PFC linear normal spring: F_n = k_n * overlap.
struct LinearNormalSpring {
  double kn = 0.0;
};

// Viscous normal dashpot c = 2 zeta sqrt(k_n m_eff); zeta = 0 switches it off.
// With the total normal force clamped at zero (no attraction) the contact ends
// when the force reaches zero, slightly before the overlap does: the "zero
// force" convention. damping_ratio_from_restitution (contact_models.hpp)
// solves for zeta in that convention, so one impact rebounds at exactly e.
struct NormalDashpot {
  double damping_ratio = 0.0;  // zeta
};

// PFC incremental shear spring, dF_s = -k_s V_s dt, capped by |F_s| <= mu F_n.
struct CoulombShearSpring {
  double ks = 0.0;
  double friction = 0.0;  // mu
};

// Young's modulus and Poisson ratio of a particle or wall material.
struct ElasticMaterial {
  double youngs_modulus = 0.0;  // E, Pa
  double poisson_ratio = 0.0;   // nu
  double shear_modulus() const { return youngs_modulus / (2.0 * (1.0 + poisson_ratio)); }
};

// Hertz normal force and Mindlin no-slip tangential stiffness (LIGGGHTS
// `gran model hertz` with `tangential history`, the EDEM Hertz-Mindlin (no
// slip) model). With the contact radius a = sqrt(R* delta):
//   F_n = 4/3 E* sqrt(R*) delta^(3/2),  S_n = dF_n/d delta = 2 E* a,
//   k_t = S_t = 8 G* a.
// R* = R_i R_j / (R_i + R_j) between particles, R_i on a wall (ContactState).
struct HertzMindlinElasticity {
  double effective_youngs_modulus = 0.0;  // E*, Pa
  double effective_shear_modulus = 0.0;   // G*, Pa
};

// E* and G* of two materials in contact:
//   1/E* = (1 - nu_1^2)/E_1 + (1 - nu_2^2)/E_2,
//   1/G* = 2 (2 - nu_1)(1 + nu_1)/E_1 + 2 (2 - nu_2)(1 + nu_2)/E_2.
inline HertzMindlinElasticity hertz_mindlin_elasticity(const ElasticMaterial& a, const ElasticMaterial& b) {
  const auto compliance = [](const ElasticMaterial& m) {
    return (1.0 - m.poisson_ratio * m.poisson_ratio) / m.youngs_modulus;
  };
  const auto shear_compliance = [](const ElasticMaterial& m) {
    return 2.0 * (2.0 - m.poisson_ratio) * (1.0 + m.poisson_ratio) / m.youngs_modulus;
  };
  return {1.0 / (compliance(a) + compliance(b)), 1.0 / (shear_compliance(a) + shear_compliance(b))};
}

// The Rayleigh time step of a particle (the time a Rayleigh surface wave
// takes to cross it; Li, Xu and Thornton, Powder Technol. 160 (2005) 219,
// as EDEM and LIGGGHTS use it): dt_R = pi R sqrt(rho / G) / (0.1631 nu + 0.8766).
// The critical step of hertz_mindlin contacts, whatever their overlap.
inline double rayleigh_time_step(double radius, double density, const ElasticMaterial& m) {
  return std::numbers::pi * radius * std::sqrt(density / m.shear_modulus()) / (0.1631 * m.poisson_ratio + 0.8766);
}

// The Rayleigh step of a disk (dim 2, mass per metre of thickness) or a
// sphere (dim 3) of the given radius and mass.
template <int dim>
double rayleigh_time_step_of(double radius, double mass, const ElasticMaterial& m) {
  return rayleigh_time_step(radius, mass / Dimension<dim>::mass(1.0, radius), m);
}

struct ContactLaw {
  ContactModel model = ContactModel::linear;
  LinearNormalSpring normal;       // linear only (0 with hertz_mindlin)
  NormalDashpot dashpot;           // zeta; hertz_mindlin: also the tangential dashpot
  CoulombShearSpring shear;        // ks: linear only (0 with hertz_mindlin); friction: both
  HertzMindlinElasticity hertz;    // hertz_mindlin only

  // The largest linear stiffness one contact adds to a translational degree
  // of freedom. 0 for hertz_mindlin, whose critical step is the particles'
  // Rayleigh step: its contacts add nothing to the linear sums.
  double max_stiffness() const { return std::max(normal.kn, shear.ks); }
};

// What a law needs to know about one contact. `normal` points from particle i
// to the other body; `relative_velocity` is i's velocity relative to the other
// body at the contact point (spin included). Vec is the dimension's Eigen
// vector, or in the vectorized force loop a plain one (pair_lanes.hpp).
template <int dim, typename Vec = typename Dimension<dim>::Vec>
struct ContactState {
  double overlap;
  Vec normal;
  Vec relative_velocity;
  // sqrt(m*), m* = m_i m_j / (m_i + m_j) (on a wall m_i): the dashpots scale
  // with sqrt(k m*) = sqrt(k) sqrt(m*), so the law takes sqrt(m*), not m*.
  double root_effective_mass;
  double dt;
  Vec shear_force;  // stored from the last step: the shear history on i
  double effective_radius = 0.0;  // R* = R_i R_j / (R_i + R_j); on a wall R_i (used by hertz_mindlin)
};

template <int dim, typename Vec = typename Dimension<dim>::Vec>
struct ContactForce {
  double normal_force;  // >= 0, pushes i away from the other body
  Vec shear_force;      // on i, in the current contact plane
  // What to store for the next step: the shear force without its dashpot
  // part (the same as shear_force for the linear law, which has none).
  Vec shear_history;
};

template <int dim, typename Vec>
inline ContactForce<dim, Vec> evaluate_hertz_mindlin(const ContactLaw& law, const ContactState<dim, Vec>& s);

template <int dim, typename Vec>
inline ContactForce<dim, Vec> evaluate_linear(const ContactLaw& law, const ContactState<dim, Vec>& s);

// The contact force on particle i under the law `model`, chosen at compile time
// (the vectorized force loop, pair_lanes.hpp): a ContactModel without a case
// here does not compile.
template <ContactModel model, int dim, typename Vec>
inline ContactForce<dim, Vec> evaluate_as(const ContactLaw& law, const ContactState<dim, Vec>& s) {
  if constexpr (model == ContactModel::linear) {
    return evaluate_linear(law, s);
  } else if constexpr (model == ContactModel::hertz_mindlin) {
    return evaluate_hertz_mindlin(law, s);
  } else {
    static_assert(model == ContactModel::linear, "evaluate_as: a contact model without its force");
  }
}

// The contact force on particle i. Pure: same state, same force.
template <int dim, typename Vec>
inline ContactForce<dim, Vec> evaluate(const ContactLaw& law, const ContactState<dim, Vec>& s) {
  switch (law.model) {  // no default: a new ContactModel does not compile until it is evaluated here
    case ContactModel::linear:
      return evaluate_linear(law, s);
    case ContactModel::hertz_mindlin:
      return evaluate_hertz_mindlin(law, s);
  }
  __builtin_unreachable();
}

// PFC's linear law: spring and dashpot along the normal, an incremental shear
// spring capped by Coulomb friction.
//
// Both laws are written without branches (a choice is a factor or a select):
// the force loop runs them over many contacts at once as vector lanes
// (pair_lanes.hpp), where a branch would stop the compiler vectorizing.
template <int dim, typename Vec>
inline ContactForce<dim, Vec> evaluate_linear(const ContactLaw& law, const ContactState<dim, Vec>& s) {
  const double normal_speed = s.relative_velocity.dot(s.normal);  // > 0: approaching
  // zeta = 0: c = 0, no dashpot.
  const double c = 2.0 * law.dashpot.damping_ratio * std::sqrt(law.normal.kn) * s.root_effective_mass;
  const double fn = std::max(law.normal.kn * s.overlap + c * normal_speed, 0.0);  // no attraction

  const Vec tangential_velocity = s.relative_velocity - normal_speed * s.normal;
  Vec fs = Dimension<dim>::rotate_into_plane(s.shear_force, s.normal);
  fs -= (law.shear.ks * s.dt) * tangential_velocity;
  const double cap = law.shear.friction * fn;
  const double fs2 = fs.squaredNorm();
  fs *= fs2 > cap * cap ? cap / std::sqrt(fs2) : 1.0;  // slipping: Coulomb cap
  return {fn, fs, fs};
}

// Hertz-Mindlin (no slip), after LIGGGHTS's `gran model hertz tangential
// history` (doc/gran_model_hertz.txt, src/normal_model_hertz.h,
// src/tangential_model_history.h) and Tsuji, Tanaka and Ishida, Powder
// Technol. 71 (1992) 239:
//   F_n = 4/3 E* sqrt(R*) delta^(3/2) + gamma_n v_n,  gamma_n = 2 zeta sqrt(S_n m*),
//   F_t = F_t,spring - gamma_t v_t,                    gamma_t = 2 zeta sqrt(S_t m*),
// with zeta = -sqrt(5/6) beta, beta = ln e / sqrt(ln^2 e + pi^2)
// (hertz_mindlin_damping_ratio, contact_models.hpp), so gamma = -2 sqrt(5/6) beta sqrt(S m*).
// The spring part is accumulated incrementally, dF_t = -k_t v_t dt with the
// current k_t = 8 G* sqrt(R* delta) (LAMMPS granular `mindlin/force`), kept
// in the current contact plane, and capped at mu F_n; while it slips the
// tangential force is the cap and its dashpot acts not (LIGGGHTS). The
// normal force never pulls (clamped at zero, LIGGGHTS's `limitForce on`):
// the rebound then ends a little before zero overlap and an impact's
// restitution is somewhat above e (0.550 for e = 0.5, 0.902 for e = 0.9;
// tests/dem/hertz_mindlin_test.cpp).
template <int dim, typename Vec>
inline ContactForce<dim, Vec> evaluate_hertz_mindlin(const ContactLaw& law, const ContactState<dim, Vec>& s) {
  const double normal_speed = s.relative_velocity.dot(s.normal);  // > 0: approaching
  const double contact_radius = std::sqrt(s.effective_radius * s.overlap);
  const double sn = 2.0 * law.hertz.effective_youngs_modulus * contact_radius;
  const double kt = 8.0 * law.hertz.effective_shear_modulus * contact_radius;
  const Vec tangential_velocity = s.relative_velocity - normal_speed * s.normal;
  // zeta = 0: no dashpots.
  const double damping = 2.0 * law.dashpot.damping_ratio * s.root_effective_mass;
  const Vec tangential_damping = (damping * std::sqrt(kt)) * tangential_velocity;
  // 4/3 E* sqrt(R*) delta^(3/2) + gamma_n v_n, never pulling.
  const double fn = std::max((2.0 / 3.0) * sn * s.overlap + damping * std::sqrt(sn) * normal_speed, 0.0);

  Vec fs = Dimension<dim>::rotate_into_plane(s.shear_force, s.normal);
  fs -= (kt * s.dt) * tangential_velocity;
  const double cap = law.shear.friction * fn;
  const double fs2 = fs.squaredNorm();
  const bool slipping = fs2 > cap * cap;  // Coulomb cap, and no tangential dashpot
  fs *= slipping ? cap / std::sqrt(fs2) : 1.0;
  return {fn, fs - (slipping ? 0.0 : 1.0) * tangential_damping, fs};
}

}  // namespace diefill::dem
