#include "cfd_cases/models.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "cfd_cases/kinetic_closures.hpp"

namespace diefill::cfd {

namespace {

// 12 digits: exact for what a study states, without the tail of a sum (0.009000000000000001).
std::string number(double v) { return fmt::format("{:.12g}", v); }

// --- interfoam: the powder as a heavy fluid falling through air (VOF) -------
ModelSetup interfoam_setup(const Study& s) {
  ModelSetup m;
  const double rho = s.powder.density * s.cfd.interfoam_bulk_packing();
  const double nu = s.cfd.viscosity / rho;  // interFoam takes kinematic viscosities
  std::string transport;
  if (s.cfd.rheology == "herschel_bulkley") {
    // v1912's coefficients are kinematic: divide the stresses by the density.
    // nu0 caps the viscosity of the unyielded powder: 1000 times the plastic
    // one is stiff enough to hold a heap, soft enough for the time step.
    transport = fmt::format(
        "    transportModel  HerschelBulkley;\n"
        "    HerschelBulkleyCoeffs\n    {{\n"
        "        k               {};  // cfd.viscosity / rho\n"
        "        n               {};  // cfd.flow_index\n"
        "        tau0            {};  // cfd.yield_stress / rho\n"
        "        nu0             {};  // 1000 k\n    }}",
        number(nu), number(s.cfd.flow_index), number(s.cfd.herschel_bulkley_yield_stress() / rho), number(1000.0 * nu));
  } else {
    transport = fmt::format("    transportModel  Newtonian;\n    nu              {};  // cfd.viscosity / rho", number(nu));
  }
  m.variables["powder_transport"] = transport;
  m.variables["powder_rho"] = number(rho);
  m.default_values = {"volScalarFieldValue alpha.powder 0"};
  m.start_values = {{"alpha.powder", 1.0, 0.0}};
  m.end_time = s.cfd.end_time;
  m.write_interval = s.cfd.write_interval;
  m.max_courant = s.cfd.max_courant;
  m.max_delta_t = std::min(0.01, s.cfd.write_interval);
  m.powder_density = rho;
  m.start_solid_fraction = s.cfd.interfoam_bulk_packing();  // alpha = 1 is powder at its bulk packing
  m.solid_fraction_per_unit = s.cfd.interfoam_bulk_packing();
  return m;
}

// --- kinetic: twoPhaseEulerFoam, kinetic theory + frictional stress ---------
ModelSetup kinetic_setup(const Study& s) {
  ModelSetup m;
  // The particles start as DEM's do: the fill region's solid fraction, kept
  // below the frictional regime so the start is not already a packed bed (the
  // column then reaches above the fill region to hold the same mass).
  const double fill_fraction = s.solid_area() / s.cfd.start_region(s.powder.fill).area();

  const KineticClosures closures = kinetic_closures(s);  // alphaMinFriction, e, JJS constants
  const double alpha_min_friction = closures.alpha_min_friction;
  const double alpha_start = std::min(fill_fraction, 0.95 * alpha_min_friction);
  m.variables["particle_rho"] = number(s.powder.density);
  m.variables["particle_d"] = number(s.powder.radius_min + s.powder.radius_max);
  closures.add_template_variables(m.variables);
  m.default_values = {"volScalarFieldValue alpha.particles 0", "volScalarFieldValue alpha.air 1"};
  m.start_solid_fraction = alpha_start;
  m.packed_field_value = s.cfd.kinetic_alpha_max();  // alpha.particles is the solid fraction
  m.start_values = {{"alpha.particles", alpha_start, 0.0}, {"alpha.air", 1.0 - alpha_start, 1.0}};
  m.end_time = s.cfd.end_time;
  m.write_interval = s.cfd.write_interval;
  // maxCo 0.3 was measured stable for a settling bed; a study may ask for less.
  m.max_courant = std::min(s.cfd.max_courant, 0.3);
  m.max_delta_t = std::min(1e-3, s.cfd.write_interval);
  m.powder_density = s.powder.density;
  return m;
}

// --- mixing: the thesis's heavy gas (mercury vapour) mixing with air --------
ModelSetup mixing_setup(const Study& s) {
  ModelSetup m;
  // Mass fraction 0.1 of vapour (8.34 kg/m^3) in air (1.204 kg/m^3) as a
  // volume fraction: (0.1 / 8.34) / (0.1 / 8.34 + 0.9 / 1.204).
  const double heavy = 0.1 / 8.34, light = 0.9 / 1.204;
  const double alpha = heavy / (heavy + light);
  m.variables["heavy_alpha"] = fmt::format("{:.4f}", alpha);
  m.default_values = {"volScalarFieldValue alpha.heavygas 0"};
  m.start_values = {{"alpha.heavygas", alpha, 0.0}};
  m.end_time = s.cfd.mixing_end_time;
  m.write_interval = s.cfd.mixing_end_time / 20.0;
  m.max_courant = s.cfd.max_courant;
  m.max_delta_t = 0.1;  // the thesis's time step
  m.powder_density = 8.34;
  return m;
}

std::vector<UsedConstant> interfoam_constants(const Study& study) {
  const CfdSettings& c = study.cfd;
  std::vector<UsedConstant> used{{"bulk_packing", &c.bulk_packing, c.interfoam_bulk_packing()}};
  if (c.rheology == "herschel_bulkley") used.push_back({"yield_stress", &c.yield_stress, c.herschel_bulkley_yield_stress()});
  return used;
}

std::vector<UsedConstant> kinetic_constants(const Study& study) {
  const CfdSettings& c = study.cfd;
  return {{"alpha_max", &c.alpha_max, c.kinetic_alpha_max()},
          {"friction_angle", &c.friction_angle, c.kinetic_friction_angle()}};
}

std::vector<UsedConstant> no_constants(const Study&) { return {}; }

}  // namespace

std::vector<UsedConstant> used_constants(const Study& study, const std::string& model) {
  return find_model(model).constants(study);
}

const std::vector<Model>& models() {
  static const std::vector<Model> table{
      {"interfoam", "interFoam", "alpha.powder", "U", "the powder as a heavy fluid falling through air (VOF)",
       interfoam_setup, interfoam_constants},
      {"kinetic", "twoPhaseEulerFoam", "alpha.particles", "U.particles",
       "Euler-Euler gas and particles, kinetic theory of granular flow with frictional stress", kinetic_setup,
       kinetic_constants},
      {"mixing", "twoLiquidMixingFoam", "alpha.heavygas", "U", "a heavy gas mixing with air (the thesis's example 1)",
       mixing_setup, no_constants},
  };
  return table;
}

const Model& find_model(const std::string& name) {
  for (const Model& m : models()) {
    if (m.name == name) return m;
  }
  std::vector<std::string> names;
  for (const Model& m : models()) names.push_back(m.name);
  throw std::invalid_argument(fmt::format("unknown CFD model '{}'; the models are {}.", name, fmt::join(names, ", ")));
}

}  // namespace diefill::cfd
