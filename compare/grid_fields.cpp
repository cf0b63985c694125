#include "compare/grid_fields.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "compare/cell_mapping.hpp"
#include "compare/cfd_mass.hpp"
#include "dem/coarse_grain.hpp"

namespace diefill::compare {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

const std::vector<double>& require(const CfdResult& cfd, const std::string& name) {
  auto it = cfd.scalars.find(name);
  if (it == cfd.scalars.end()) {
    std::string have;
    for (const auto& [n, v] : cfd.scalars) have += (have.empty() ? "" : ", ") + n;
    throw std::runtime_error(fmt::format("{}: time {} has no field {} (it has: {}).", cfd.case_dir.string(), cfd.time,
                                         name, have.empty() ? "none" : have));
  }
  return it->second;
}

std::string phase_of(const CfdPhases& phases) { return phases.powder_field.substr(phases.powder_field.find('.') + 1); }

}  // namespace

std::optional<SolidsPressure> cfd_solids_pressure(const CfdResult& cfd, const CfdPhases& phases) {
  const std::string phase = phase_of(phases);
  std::optional<cfd::KineticClosures> closures = phases.kinetic;
  if (!closures && !cfd.case_dir.empty()) closures = cfd::read_kinetic_closures(cfd.case_dir, phase);
  if (!closures) return std::nullopt;
  const auto& alpha = require(cfd, phases.powder_field);
  const auto& theta = require(cfd, "Theta." + phase);
  SolidsPressure s;
  s.granular.resize(alpha.size());
  s.frictional.resize(alpha.size());
  s.total.resize(alpha.size());
  for (size_t c = 0; c < alpha.size(); ++c) {
    s.granular[c] = closures->granular_pressure(alpha[c], theta[c], phases.powder_density);
    s.frictional[c] = closures->frictional_pressure_in_momentum(alpha[c]);
    s.total[c] = s.granular[c] + s.frictional[c];
  }
  return s;
}

double atmosphere_pressure(const CfdResult& cfd, const std::vector<double>& alpha) {
  double top = -INFINITY;
  for (size_t c = 0; c < cfd.cells.size(); ++c) top = std::max(top, cfd.cells[c].max.y());
  double sum = 0.0, area = 0.0;
  const auto& p = require(cfd, "p");
  for (size_t c = 0; c < cfd.cells.size(); ++c) {
    if (cfd.cells[c].max.y() >= top - 1e-12 && alpha[c] < 0.01) {
      const double weight = cfd.cells[c].area() * (cfd.depth_share.empty() ? 1.0 : cfd.depth_share[c]);
      sum += p[c] * weight;
      area += weight;
    }
  }
  return area > 0.0 ? sum / area : 0.0;
}

std::string powder_velocity_field(const CfdResult& cfd, const CfdPhases& phases) {
  const std::string phase = phase_of(phases);
  return cfd.vectors.count("U." + phase) ? "U." + phase : "U";
}

std::vector<std::pair<std::string, const std::vector<double>*>> GridFields::scalar_fields() const {
  return {{"inside_fraction", &inside},
          {"cfd_covered", &cfd_covered},
          {"cfd_alpha", &cfd_alpha},
          {"cfd_density", &cfd_density},
          {"cfd_p", &cfd_p},
          {"cfd_p_rgh", &cfd_p_rgh},
          {"cfd_pressure", &cfd_pressure},
          {"cfd_granular_pressure", &cfd_granular_pressure},
          {"cfd_frictional_pressure", &cfd_frictional_pressure},
          {"cfd_solids_pressure", &cfd_solids_pressure},
          {"cfd_stress", &cfd_stress},
          {"dem_solid_fraction", &dem_solid_fraction},
          {"dem_porosity", &dem_porosity},
          {"dem_bulk_density", &dem_bulk_density},
          {"dem_mean_stress", &dem_mean_stress},
          {"dem_vertical_stress", &dem_vertical_stress},
          {"dem_particle_count", &dem_particle_count},
          {"density_difference", &density_difference},
          {"density_ratio", &density_ratio},
          {"stress_difference", &stress_difference}};
}

std::vector<std::pair<std::string, const std::vector<Eigen::Vector2d>*>> GridFields::vector_fields() const {
  return {{"cfd_velocity", &cfd_velocity}, {"dem_velocity", &dem_velocity}};
}

GridFields build_grid_fields(const Study& study, const DemFrame& dem, const CfdResult& cfd, const CfdPhases& phases) {
  GridFields f;
  f.grid = geometry::UniformGrid::covering(study.die.outline.bounding_box(), study.compare_spacing());
  f.inside = geometry::inside_fraction(study.die.outline, f.grid);
  const size_t cells = static_cast<size_t>(f.grid.cell_count());
  auto outside_to_nan = [&](std::vector<double>& v) {
    for (size_t c = 0; c < cells; ++c) {
      if (f.inside[c] <= 0.0) v[c] = nan;
    }
  };

  // CFD: one mapping for every field.
  const CellMapping mapping(cfd.cells, f.grid, cfd.depth_share, cfd.sections);
  f.cfd_covered.assign(cells, nan);
  for (size_t c = 0; c < cells; ++c) {
    if (f.inside[c] > 0.0) f.cfd_covered[c] = std::min(1.0, mapping.covered_area()[c] / (f.inside[c] * f.grid.cell_area()));
  }
  for (double a : cfd_cell_areas(cfd)) f.cfd_meshed_area += a;
  f.cfd_alpha = mapping.apply(require(cfd, phases.powder_field));
  std::vector<double> mixture(cfd.cells.size());
  const auto& alpha = require(cfd, phases.powder_field);
  for (size_t c = 0; c < mixture.size(); ++c) {
    mixture[c] = alpha[c] * phases.powder_density + (1.0 - alpha[c]) * phases.air_density;
  }
  f.cfd_density = mapping.apply(mixture);
  f.cfd_p = mapping.apply(require(cfd, "p"));
  f.cfd_p_rgh = cfd.scalars.count("p_rgh") ? mapping.apply(cfd.scalars.at("p_rgh")) : std::vector<double>(cells, nan);
  // Gauge pressure: less the pressure of the air at the atmosphere, taken as
  // the area-weighted mean p of the cells (almost) free of powder at the top.
  {
    const double atmosphere = atmosphere_pressure(cfd, alpha);
    f.cfd_pressure = f.cfd_p;
    for (double& v : f.cfd_pressure) v -= atmosphere;
  }
  // The stress set against the DEM's vertical stress. A fluid at rest carries
  // its weight in p, so p itself. In kinetic theory the particles' pressure
  // carries the bed (the particles' weight less the gas's buoyancy on them),
  // the gas pressure the gas's weight, the buoyancy and whatever drag the gas
  // takes from the particles while it drains from a compacting bed: their sum
  // is the isotropic part of the mixture's stress, set against the weight
  // cfd_weight_above integrates (mixture density). The solver's viscous normal
  // stress (kinetic and frictional viscosity) is not in it (docs/compare.md).
  // Computed per CFD cell, then mapped: the closures are nonlinear in alpha.
  if (const auto solids = cfd_solids_pressure(cfd, phases)) {
    f.cfd_granular_pressure = mapping.apply(solids->granular);
    f.cfd_frictional_pressure = mapping.apply(solids->frictional);
    f.cfd_solids_pressure = mapping.apply(solids->total);
    f.cfd_stress.resize(cells);
    for (size_t c = 0; c < cells; ++c) f.cfd_stress[c] = f.cfd_solids_pressure[c] + f.cfd_pressure[c];
    f.cfd_stress_measure = "solids pressure + gauge gas pressure";
  } else {
    f.cfd_granular_pressure.assign(cells, nan);
    f.cfd_frictional_pressure.assign(cells, nan);
    f.cfd_solids_pressure.assign(cells, nan);
    f.cfd_stress = f.cfd_pressure;
    f.cfd_stress_measure = "gauge pressure";
  }
  {
    const std::string velocity_name = powder_velocity_field(cfd, phases);
    f.cfd_velocity.assign(cells, Eigen::Vector2d::Constant(nan));
    if (auto it = cfd.vectors.find(velocity_name); it != cfd.vectors.end()) {
      std::vector<double> ux(it->second.size()), uy(it->second.size());
      for (size_t c = 0; c < ux.size(); ++c) {
        ux[c] = it->second[c].x();
        uy[c] = it->second[c].y();
      }
      const auto mx = mapping.apply(ux), my = mapping.apply(uy);
      for (size_t c = 0; c < cells; ++c) f.cfd_velocity[c] = {mx[c], my[c]};
    }
  }

  // DEM: coarse-grained, then per area of die inside each cell.
  const dem::CoarseGrainedFields g = coarse_grain_frame(f.grid, dem);
  f.dem_solid_fraction.assign(cells, nan);
  f.dem_mean_stress.assign(cells, nan);
  f.dem_vertical_stress.assign(cells, nan);
  f.dem_velocity.assign(cells, Eigen::Vector2d::Constant(nan));
  f.dem_particle_count.assign(cells, nan);
  for (size_t c = 0; c < cells; ++c) {
    if (f.inside[c] <= 0.0) continue;
    const double inside_area = f.inside[c] * f.grid.cell_area();
    f.dem_solid_fraction[c] = g.solid_area[c] / inside_area;
    // Stress sums are per the whole cell's area; the force network lies inside the die.
    f.dem_mean_stress[c] = g.mean_stress[c] / f.inside[c];
    f.dem_vertical_stress[c] = -g.stress[c](1, 1) / f.inside[c];
    if (g.solid_area[c] > 0.0) f.dem_velocity[c] = g.velocity[c];
    f.dem_particle_count[c] = g.particle_count[c];
  }
  f.dem_porosity.resize(cells);
  f.dem_bulk_density.resize(cells);
  f.density_difference.resize(cells);
  f.density_ratio.resize(cells);
  f.stress_difference.resize(cells);
  for (size_t c = 0; c < cells; ++c) {
    f.dem_porosity[c] = 1.0 - f.dem_solid_fraction[c];
    f.dem_bulk_density[c] = f.dem_solid_fraction[c] * study.powder.density;
    f.density_difference[c] = f.dem_bulk_density[c] - f.cfd_density[c];
    f.density_ratio[c] = f.cfd_density[c] > 0.0 ? f.dem_bulk_density[c] / f.cfd_density[c] : nan;
    f.stress_difference[c] = f.dem_vertical_stress[c] - f.cfd_stress[c];
  }
  for (auto* v : {&f.cfd_alpha, &f.cfd_density, &f.cfd_p, &f.cfd_p_rgh, &f.cfd_pressure, &f.cfd_granular_pressure,
                  &f.cfd_frictional_pressure, &f.cfd_solids_pressure, &f.cfd_stress}) {
    outside_to_nan(*v);
  }
  return f;
}

dem::CoarseGrainedFields coarse_grain_frame(const geometry::UniformGrid& grid, const DemFrame& frame,
                                            bool with_contacts) {
  if (frame.dimension == 3) {
    return dem::coarse_grain(grid, frame.particles_3d,
                             with_contacts ? frame.contacts_3d : std::vector<dem::ContactRecord<3>>{}, frame.depth,
                             frame.period_z);
  }
  return dem::coarse_grain(grid, frame.particles, with_contacts ? frame.contacts : std::vector<dem::ContactRecord<2>>{});
}

}  // namespace diefill::compare
