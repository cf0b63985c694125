#include "dem/settings.hpp"

#include "dem/contact_models.hpp"

namespace diefill::dem {

SimulationSettings<2> settings_from_study(const Study& study) {
  const Powder& powder = study.powder;
  const DampingModelEntry& damping = damping_model(powder.damping.model);
  const double zeta = damping.contact_damping_ratio(powder.damping);

  SimulationSettings<2> settings;
  settings.particle_law.normal.kn = powder.kn;
  settings.particle_law.shear = {powder.ks, powder.friction};
  settings.particle_law.dashpot.damping_ratio = zeta;
  settings.wall_law.normal.kn = powder.kn_wall;
  settings.wall_law.shear = {powder.ks_wall, powder.wall_friction};
  settings.wall_law.dashpot.damping_ratio = zeta;
  settings.local_damping = damping.local_damping(powder.damping);
  settings.skin = study.dem_skin();
  settings.time_step = study.dem.time_step;
  settings.end = study.dem.end;
  return settings;
}

}  // namespace diefill::dem
