#pragma once
// Both results on the common grid: a uniform grid over the die's bounding box,
// with each cell's inside fraction, the CFD fields mapped onto it
// (conservatively, cell_mapping.hpp) and the DEM fields coarse-grained onto it
// (dem/coarse_grain.hpp). Values are per area of die inside the cell; cells
// wholly outside the die hold NaN.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "cfd_cases/kinetic_closures.hpp"
#include "compare/dem_frame.hpp"
#include "dem/coarse_grain.hpp"
#include "compare/openfoam_case.hpp"
#include "geometry/grid.hpp"
#include "geometry/study.hpp"

namespace diefill::compare {

// What the CFD model's fields mean: which volume fraction is the powder and
// the densities of its phases.
struct CfdPhases {
  std::string powder_field;    // e.g. alpha.powder
  double powder_density = 0.0;  // kg/m^3 of the powder phase
  double air_density = 1.2;
  double packed_fraction = 1.0;  // the powder field's value in packed powder (alpha_max for kinetic)
  // Kinetic theory's closures for the particles' pressure. Unset: read from the
  // case (constant/turbulenceProperties.<phase>, cfd::read_kinetic_closures)
  // when its powder phase is RAS kineticTheory; else the model has none.
  std::optional<cfd::KineticClosures> kinetic;
  double solid_fraction_per_unit = 1.0;  // solid fraction per unit of the field (interfoam: the bulk packing)
};

// The particles' pressure of a kinetic-theory case in each CFD cell, Pa, from
// its alpha.<phase> and Theta.<phase> (cfd_cases/kinetic_closures.hpp):
// granular = Theta x Lun's coefficient (kinetic + collisional), frictional =
// Johnson-Jackson-Schaeffer as the momentum equation applies it, total = both.
struct SolidsPressure {
  std::vector<double> granular, frictional, total;
};
// nullopt where the case's powder phase has no kinetic theory (phases.kinetic
// unset and none in the case). Throws, naming it, where Theta.<phase> is missing.
std::optional<SolidsPressure> cfd_solids_pressure(const CfdResult& cfd, const CfdPhases& phases);

// The atmosphere's pressure: the area-weighted mean p of the powder-free
// (alpha < 0.01) cells of the mesh's top row; 0 where there are none.
double atmosphere_pressure(const CfdResult& cfd, const std::vector<double>& alpha);

// The powder phase's velocity field in `cfd`: U.<phase> (twoPhaseEulerFoam), else U.
std::string powder_velocity_field(const CfdResult& cfd, const CfdPhases& phases);

struct GridFields {
  geometry::UniformGrid grid;
  std::vector<double> inside;  // share of each cell inside the die

  // CFD
  // Share of each cell's die area that CFD cells cover (1 but where a snapped
  // mesh leaves a corner of the die uncovered or a staircase cuts it; NaN
  // outside the die). A cell no CFD cell covers holds NaN in every CFD field.
  std::vector<double> cfd_covered;
  double cfd_meshed_area = 0.0;              // the CFD cells' x-y area (cfd_cell_areas), m^2
  std::vector<double> cfd_alpha;             // powder volume fraction
  std::vector<double> cfd_density;           // mixture density, kg/m^3
  std::vector<double> cfd_p, cfd_p_rgh;      // Pa, as the solver wrote them
  std::vector<double> cfd_pressure;          // gauge: p less the atmosphere's, Pa
  // kinetic only (NaN for the other models): the particles' pressure (SolidsPressure), Pa
  std::vector<double> cfd_granular_pressure, cfd_frictional_pressure, cfd_solids_pressure;
  // The CFD stress set against the DEM's sigma_yy: the gauge pressure; for
  // kinetic the particles' pressure plus the gauge gas pressure (the isotropic
  // part: the viscous normal stress is left out), Pa.
  std::vector<double> cfd_stress;
  std::string cfd_stress_measure;            // what cfd_stress is, in words
  std::vector<Eigen::Vector2d> cfd_velocity; // of the powder phase, m/s
  // DEM
  std::vector<double> dem_solid_fraction, dem_porosity;
  std::vector<double> dem_bulk_density;      // solid fraction x solid density, kg/m^3
  std::vector<double> dem_mean_stress;       // -trace/2 of the Love-Weber stress, Pa (shown, not compared)
  std::vector<double> dem_vertical_stress;   // -sigma_yy, Pa (compression positive): compared with cfd_stress
  std::vector<Eigen::Vector2d> dem_velocity;
  std::vector<double> dem_particle_count;
  // Derived
  std::vector<double> density_difference;    // DEM - CFD
  std::vector<double> density_ratio;         // DEM / CFD
  std::vector<double> stress_difference;     // DEM vertical stress - cfd_stress, Pa

  // Names and values of every scalar field, for the writers.
  std::vector<std::pair<std::string, const std::vector<double>*>> scalar_fields() const;
  std::vector<std::pair<std::string, const std::vector<Eigen::Vector2d>*>> vector_fields() const;
};

GridFields build_grid_fields(const Study& study, const DemFrame& dem, const CfdResult& cfd, const CfdPhases& phases);

// The frame's fields on the grid: a 2D frame's directly, a 3D frame's averaged
// over the depth (dem::coarse_grain). Without contacts: no stress.
dem::CoarseGrainedFields coarse_grain_frame(const geometry::UniformGrid& grid, const DemFrame& frame,
                                            bool with_contacts = true);

}  // namespace diefill::compare
