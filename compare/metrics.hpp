#pragma once
// The numbers the comparison reports (metrics.json): per-region fill and
// density by each method; the fill's shape (where each method has powder)
// apart from the density inside it (over cells packed in both); the density
// variation of both methods over the same cells at the same cell size, the
// depth trend removed; pressure against depth with hydrostatic and Janssen
// curves, K mu_w with a confidence interval; and the DEM density fluctuations
// at growing coarse-graining lengths, which a continuum cannot show.
// docs/compare.md defines each.

#include <string>
#include <vector>

#include "compare/grid_fields.hpp"

namespace diefill::compare {

struct MethodStats {
  double fill_fraction = 0.0;  // share of the region's area holding powder
  double density_mean = 0.0;   // kg/m^3, area-weighted over the region's cells
  double density_std = 0.0;
};

// Both methods over the region's die area that CFD cells cover (the whole of
// it on a blockMesh die; a snapped mesh can leave a corner uncovered).
struct RegionMetrics {
  std::string name;
  MethodStats dem, cfd;
  double covered_share = 1.0;  // of the region's die area, the part compared
};

// Janssen's law for a slot of width W between two walls (2D): d sigma / dz =
// rho(z) g - 2 K mu_w sigma / W, sigma(0) = 0, with the density rho(z) measured
// row by row (for a constant rho, sigma = rho g W / (2 K mu_w) (1 - exp(-2 K mu_w
// z / W))). K mu_w = 0 is the hydrostatic column, the weight above.
struct JanssenFit {
  int points = 0;                 // rows below the surface the fit stands on
  double effective_points = 0.0;  // independent ones, from the residuals' correlation
  double k_mu = 0.0;              // K mu_w, fitted (NaN with fewer than 3 points)
  double saturation_depth = 0.0;  // W / (2 K mu_w), m
  double saturation_stress = 0.0; // rho g W / (2 K mu_w) at the fitted rows' mean density, Pa
  double rms_residual = 0.0;      // Pa
  // 95 % interval of K mu_w: the values whose sum of squared residuals lies
  // within the F test's bound of the best one (profile likelihood, one
  // parameter). k_mu_low is 0 where the hydrostatic column fits as well,
  // k_mu_high infinite where a column carrying nothing does.
  double k_mu_low = 0.0, k_mu_high = 0.0;
  // Arching is measurable only where the interval excludes the hydrostatic column.
  bool arching_measurable() const { return points >= 3 && k_mu_low > 0.0; }
};

// Where each method has powder (over half its packed fraction), over the die
// regions compared: the fill's shape, apart from its density.
struct FillShape {
  double dem_empty_share = 0.0, cfd_empty_share = 0.0;  // of the die regions' area
  double overlap = 0.0;  // area filled in both / area filled in either (1: the same shape)
  // Cavities: the share of the die regions' area empty while the same grid column
  // holds powder higher up (an empty cell under powder, not an unfilled top).
  double dem_cavity_share = 0.0, cfd_cavity_share = 0.0;
  double cell_share = 0.0;  // one grid cell's area over the die regions' area
  // Of the die regions' area, the part no CFD cell covers: left out of every
  // share above for both methods (not counted as empty for the CFD).
  double uncovered_share = 0.0;
  // Of that left-out area, the part where the DEM has powder (as a share of the
  // die regions' area): what the comparison cannot see of the DEM's fill.
  double dem_filled_uncovered_share = 0.0;
  // Pearson correlation and RMS difference of the two density fields over the
  // whole die, empty cells included: dominated by the shape, not the density.
  double density_correlation = 0.0, density_rms_difference = 0.0;
};

// The density where both methods have powder: cells over half the packed
// fraction in both, weighted by their area inside the die.
struct PackedDensity {
  int cells = 0;
  double dem_mean = 0.0, cfd_mean = 0.0;  // kg/m^3
  double bias = 0.0;                      // cfd_mean - dem_mean, kg/m^3
  double bias_error = 0.0;                // standard error of the bias (cell to cell scatter / sqrt(cells)), kg/m^3
  double rms_difference = 0.0;            // kg/m^3
};

// The density variation of both methods over one mask at one cell size (the
// comparison grid's): cells wholly inside the die that, with their four
// neighbours, hold powder in both methods (the bed's interior, away from its
// surface and the empty die). The cv is the solid fraction's standard
// deviation over its mean; detrended, about a straight-line fit in height
// (a bed packs denser under the weight above it). Each cv has a sampling
// error cv / sqrt(2 (n - 1)) (independent, normal cells).
struct DensityVariation {
  int cells = 0;                           // the common mask
  int dem_interior_cells = 0, cfd_interior_cells = 0;  // each method's interior alone
  double cell_size = 0.0;                  // m
  double dem_cv = 0.0, cfd_cv = 0.0;
  double dem_cv_detrended = 0.0, cfd_cv_detrended = 0.0;
  double dem_cv_error = 0.0, cfd_cv_error = 0.0;  // of the detrended cv
  std::string not_available;               // why there is no measure; empty where there is
};

struct ProfileRow {
  double y = 0.0;
  double dem_depth = 0.0, cfd_depth = 0.0;  // below each method's powder surface, m (< 0 above it)
  double dem_vertical_stress = 0.0, dem_mean_stress = 0.0, cfd_pressure = 0.0;  // Pa, row means
  double cfd_solids_pressure = 0.0;         // kinetic: the particles' pressure (NaN for the other models), Pa
  double cfd_stress = 0.0;                  // the CFD stress compared (GridFields::cfd_stress), Pa
  double hydrostatic = 0.0;                 // rho_bulk g (DEM depth), Pa
  double dem_weight_above = 0.0, cfd_weight_above = 0.0;  // each method's powder weight above the row per area, Pa
  double janssen_dem = 0.0, janssen_cfd = 0.0;
};

struct FluctuationRow {
  double length = 0.0;  // coarse-graining cell size, m
  int cells = 0;        // packed cells wholly inside the die
  double mean = 0.0, cv = 0.0;  // of the DEM solid fraction
};

// DEM metrics over several seeds (dem.replicates; compare/replicates.hpp).
struct ReplicateSpread {
  std::vector<unsigned> seeds;             // the study's own first
  std::vector<std::string> names;          // metrics.json paths
  std::vector<std::vector<double>> values;  // [name][run]
  std::vector<double> mean, std;           // per name; std the sample one (n - 1), NaN under 2 runs
};

// The CFD mesh against the die: a blockMesh die is meshed exactly; a snapped
// one approximates its slanted walls and can pinch off a corner cell.
struct MeshCoverage {
  double die_area = 0.0;     // the outline's, m^2
  double meshed_area = 0.0;  // the CFD cells' x-y area, m^2
  double covered_share = 0.0;  // of the die's area, the part CFD cells cover
  double area_error() const { return die_area > 0.0 ? meshed_area / die_area - 1.0 : 0.0; }
};

struct Metrics {
  MeshCoverage mesh;
  std::vector<RegionMetrics> regions;
  FillShape fill_shape;
  PackedDensity packed_density;
  DensityVariation density_variation;
  std::string profile_region;
  double profile_width = 0.0;
  // The W of the Janssen fits: the profile's width, or with front and back walls
  // (a walled 3D die of depth D) the section's area over half its perimeter, W D / (W + D).
  double janssen_width = 0.0;
  double bulk_density = 0.0;  // kg/m^3, DEM mean over the packed part of the profile column
  double cfd_bulk_density = 0.0;  // kg/m^3, CFD mixture density, mean over its rows holding powder
  // The DEM's vertical stress sigma_yy is set against cfd_stress, which is
  // this (GridFields::cfd_stress_measure): the gauge pressure, or for kinetic
  // the particles' pressure plus the gauge gas pressure.
  std::string cfd_stress_measure;
  // Fits to the DEM vertical stress and to cfd_stress, each with its own density row by row.
  JanssenFit janssen_dem, janssen_cfd;
  // Stress at the bottom of the profile over the weight above it per area
  // (each method's own density): 1 when the stress carries all the weight
  // (hydrostatic), below 1 when the walls carry part of it (Janssen, arches).
  // DEM: vertical stress; CFD: cfd_stress.
  double dem_weight_ratio = 0.0, cfd_weight_ratio = 0.0;
  double dem_weight_bottom = 0.0, cfd_weight_bottom = 0.0;  // the weights above the bottom row per area, Pa
  double profile_depth = 0.0;  // the bottom row's depth below the DEM's powder surface, m
  std::vector<ProfileRow> profile;
  std::vector<FluctuationRow> dem_fluctuations;
  // Set by run_compare: the study's seed alone, or with its replicates'.
  ReplicateSpread dem_replicates;
};

Metrics compute_metrics(const Study& study, const GridFields& fields, const DemFrame& dem, const CfdPhases& phases);

// Least-squares Janssen fit of stress against depth (points with depth > 0),
// density per point, with its interval.
JanssenFit fit_janssen(const std::vector<double>& depth, const std::vector<double>& stress,
                       const std::vector<double>& density, double width);

// Janssen's stress at each depth for `k_mu` (0 at and above the surface).
std::vector<double> janssen_stress(const std::vector<double>& depth, const std::vector<double>& density, double k_mu,
                                   double width);

// The 97.5 % quantile of Student's t with `dof` degrees of freedom (two-sided 95 %).
double student_t_975(int dof);

// DensityVariation of two solid-fraction fields on `grid` (NaN: no value),
// where inside[c] is the share of cell c inside the die and a cell holds
// powder at or over the method's `present` fraction.
DensityVariation density_variation(const geometry::UniformGrid& grid, const std::vector<double>& inside,
                                   const std::vector<double>& dem_fraction, double dem_present,
                                   const std::vector<double>& cfd_fraction, double cfd_present);

}  // namespace diefill::compare
