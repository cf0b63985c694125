#pragma once
// Contact laws as small value types. A law is a pure function of the contact
// state (overlap, normal, relative velocity, stored shear force) that returns
// the contact force; it is chosen once when the run is set up, never through a
// virtual call per contact. Particle-wall contacts use the same law with the
// wall's stiffness and friction (a wall only answers distance, normal, velocity).
//
// The parts of a law (normal spring, normal dashpot, tangential spring with
// Coulomb cap, rolling resistance) are listed in contact_models.hpp, the only
// file to edit to add a model.

#include <algorithm>
#include <cmath>

#include "dem/dimension.hpp"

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

// Slot for rolling resistance (a resisting moment); not implemented yet, so
// `none` is the only model and it adds nothing.
enum class RollingModel { none };
struct RollingResistance {
  RollingModel model = RollingModel::none;
  double coefficient = 0.0;
};

struct ContactLaw {
  LinearNormalSpring normal;
  NormalDashpot dashpot;
  CoulombShearSpring shear;
  RollingResistance rolling;

  // The largest stiffness one contact adds to a translational degree of freedom.
  double max_stiffness() const { return std::max(normal.kn, shear.ks); }
};

// What a law needs to know about one contact. `normal` points from particle i
// to the other body; `relative_velocity` is i's velocity relative to the other
// body at the contact point (spin included).
template <int dim>
struct ContactState {
  using Vec = typename Dimension<dim>::Vec;
  double overlap;
  Vec normal;
  Vec relative_velocity;
  double effective_mass;
  double dt;
  Vec shear_force;  // stored from the last step: the shear force on i
};

template <int dim>
struct ContactForce {
  using Vec = typename Dimension<dim>::Vec;
  double normal_force;  // >= 0, pushes i away from the other body
  Vec shear_force;      // on i, in the current contact plane; the new history
};

// The contact force on particle i. Pure: same state, same force.
template <int dim>
inline ContactForce<dim> evaluate(const ContactLaw& law, const ContactState<dim>& s) {
  using Vec = typename Dimension<dim>::Vec;
  const double normal_speed = s.relative_velocity.dot(s.normal);  // > 0: approaching
  double fn = law.normal.kn * s.overlap;
  if (law.dashpot.damping_ratio > 0.0) {
    const double c = 2.0 * law.dashpot.damping_ratio * std::sqrt(law.normal.kn * s.effective_mass);
    fn += c * normal_speed;
  }
  fn = std::max(fn, 0.0);  // no attraction

  const Vec tangential_velocity = s.relative_velocity - normal_speed * s.normal;
  Vec fs = Dimension<dim>::rotate_into_plane(s.shear_force, s.normal);
  fs -= (law.shear.ks * s.dt) * tangential_velocity;
  const double cap = law.shear.friction * fn;
  const double fs2 = fs.squaredNorm();
  if (fs2 > cap * cap) fs *= cap / std::sqrt(fs2);  // slipping: Coulomb cap
  return {fn, fs};
}

}  // namespace diefill::dem
