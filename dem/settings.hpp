#pragma once
// The solver's settings: one plain struct, filled in one place from the study
// (settings_from_study) or by hand in tests. SI units.

#include "dem/contact_law.hpp"
#include "dem/dimension.hpp"
#include "geometry/study.hpp"

namespace diefill::dem {

template <int dim>
struct SimulationSettings {
  using Vec = typename Dimension<dim>::Vec;
  Vec gravity = Vec::UnitY() * -9.81;
  ContactLaw particle_law;  // particle-particle: kn, ks, friction
  ContactLaw wall_law;      // particle-wall: kn_wall, ks_wall, wall_friction
  double local_damping = 0.0;  // PFC local damping alpha; 0: none
  double skin = 0.0;           // Verlet skin, m (> 0)
  int threads = 1;             // OpenMP threads for the step; any count gives bit-identical results
  DemTimeStep time_step;       // fixed phase, then safety * critical step
  DemEnd end;                  // cycles, time, equilibrium
};

SimulationSettings<2> settings_from_study(const Study& study);

}  // namespace diefill::dem
