#include "compare/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "dem/coarse_grain.hpp"

namespace diefill::compare {

namespace {

constexpr double g = 9.81;

// Powder is "present" where the fraction is over half its packed value.
bool dem_present(double solid_fraction, const Study& s) {
  return solid_fraction >= 0.5 * s.cfd.model<InterfoamModel>().bulk_packing.used();
}
bool cfd_present(double alpha, const CfdPhases& phases) { return alpha >= 0.5 * phases.packed_fraction; }

struct Accumulator {
  double weight = 0.0, sum = 0.0, sum2 = 0.0;
  void add(double value, double w) {
    weight += w;
    sum += w * value;
    sum2 += w * value * value;
  }
  double mean() const { return weight > 0.0 ? sum / weight : 0.0; }
  double std() const { return weight > 0.0 ? std::sqrt(std::max(0.0, sum2 / weight - mean() * mean())) : 0.0; }
};

// Area of die inside grid cell c that lies in box b.
double cell_area_in(const GridFields& f, int i, int j, const geometry::Box& b) {
  return geometry::overlap_area(f.grid.cell(i, j), b) * f.inside[static_cast<size_t>(f.grid.index(i, j))];
}

// Whether any CFD cell covers grid cell c (the CFD fields hold NaN where none
// does); fields built without the coverage count as covered.
bool covered_by_cfd(const GridFields& f, size_t c) { return f.cfd_covered.empty() || f.cfd_covered[c] > 0.0; }

}  // namespace

double student_t_975(int dof) {
  // Exact values where the series is poor, then its Cornish-Fisher expansion
  // about the normal quantile to 1/dof^4 (Abramowitz and Stegun 26.7.5),
  // within 3e-4 of the tables from 5 degrees of freedom on.
  static constexpr double small[] = {12.7062, 4.3027, 3.1824, 2.7764};
  if (dof < 1) return std::nan("");
  if (dof <= 4) return small[dof - 1];
  const double z = 1.959964, n = dof;
  const double z3 = z * z * z, z5 = z3 * z * z, z7 = z5 * z * z, z9 = z7 * z * z;
  return z + (z3 + z) / (4 * n) + (5 * z5 + 16 * z3 + 3 * z) / (96 * n * n) +
         (3 * z7 + 19 * z5 + 17 * z3 - 15 * z) / (384 * n * n * n) +
         (79 * z9 + 776 * z7 + 1482 * z5 - 1920 * z3 - 945 * z) / (92160 * n * n * n * n);
}

std::vector<double> janssen_stress(const std::vector<double>& depth, const std::vector<double>& density, double k_mu,
                                   double width) {
  std::vector<double> stress(depth.size(), 0.0);
  if (!std::isfinite(k_mu)) return std::vector<double>(depth.size(), std::nan(""));
  std::vector<size_t> order;
  for (size_t k = 0; k < depth.size(); ++k) {
    if (depth[k] > 0.0) order.push_back(k);
  }
  std::sort(order.begin(), order.end(), [&](size_t x, size_t y) { return depth[x] < depth[y]; });
  // d sigma / dz = rho g - a sigma, a = 2 K mu_w / W, from sigma = 0 at the surface,
  // each step from the row above to this one at this row's density (exact for a
  // constant density over the step).
  const double a = 2.0 * k_mu / width;
  double sigma = 0.0, z = 0.0;
  for (size_t k : order) {
    const double rho = std::isfinite(density[k]) ? density[k] : 0.0, dz = depth[k] - z;
    if (a > 0.0) {
      const double saturated = rho * g / a;
      sigma = saturated + (sigma - saturated) * std::exp(-a * dz);
    } else {
      sigma += rho * g * dz;
    }
    z = depth[k];
    stress[k] = sigma;
  }
  return stress;
}

JanssenFit fit_janssen(const std::vector<double>& depth, const std::vector<double>& stress,
                       const std::vector<double>& density, double width) {
  JanssenFit fit;
  auto used = [&](size_t k) { return depth[k] > 0.0 && std::isfinite(stress[k]); };
  auto sse = [&](double k_mu) {
    const std::vector<double> model = janssen_stress(depth, density, k_mu, width);
    double s = 0.0;
    for (size_t k = 0; k < depth.size(); ++k) {
      if (used(k)) s += std::pow(stress[k] - model[k], 2);
    }
    return s;
  };
  for (size_t k = 0; k < depth.size(); ++k) fit.points += used(k);
  if (fit.points < 3) {  // one parameter and its scatter need three rows at least
    fit.k_mu = fit.saturation_depth = fit.saturation_stress = fit.rms_residual = std::nan("");
    fit.k_mu_high = INFINITY;
    fit.effective_points = fit.points;
    return fit;
  }
  // Golden-section search on log(K mu_w) over [1e-6, 1e3], from a column
  // indistinguishable from hydrostatic to one whose walls carry all of it;
  // the hydrostatic column itself (K mu_w = 0) where it fits better.
  const double log_low = std::log(1e-6), log_high = std::log(1e3);
  double a = log_low, b = log_high;
  const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = b - phi * (b - a), d = a + phi * (b - a);
  for (int k = 0; k < 200; ++k) {
    if (sse(std::exp(c)) < sse(std::exp(d))) {
      b = d;
    } else {
      a = c;
    }
    c = b - phi * (b - a);
    d = a + phi * (b - a);
  }
  fit.k_mu = std::exp(0.5 * (a + b));
  if (sse(0.0) <= sse(fit.k_mu)) fit.k_mu = 0.0;
  const double best = sse(fit.k_mu);
  double mean_density = 0.0;
  for (size_t k = 0; k < depth.size(); ++k) {
    if (used(k) && std::isfinite(density[k])) mean_density += density[k] / fit.points;
  }
  fit.saturation_depth = fit.k_mu > 0.0 ? width / (2.0 * fit.k_mu) : INFINITY;
  fit.saturation_stress = mean_density * g * fit.saturation_depth;
  fit.rms_residual = std::sqrt(best / fit.points);

  // The rows of a profile are not independent (a particle spans more than one,
  // the stress field is smooth): the residuals' lag-one correlation r1 in depth
  // order gives n_eff = n (1 - r1) / (1 + r1) independent points, which widens
  // the interval by n / n_eff and takes Student's t at n_eff - 1 (docs/compare.md).
  {
    const std::vector<double> model = janssen_stress(depth, density, fit.k_mu, width);
    std::vector<std::pair<double, double>> residual;  // (depth, residual)
    for (size_t k = 0; k < depth.size(); ++k) {
      if (used(k)) residual.emplace_back(depth[k], stress[k] - model[k]);
    }
    std::sort(residual.begin(), residual.end());
    double lag = 0.0, squares = 0.0;
    for (size_t k = 0; k < residual.size(); ++k) {
      squares += residual[k].second * residual[k].second;
      if (k + 1 < residual.size()) lag += residual[k].second * residual[k + 1].second;
    }
    const double r1 = squares > 0.0 ? std::clamp(lag / squares, 0.0, 0.99) : 0.0;
    fit.effective_points = std::clamp(fit.points * (1.0 - r1) / (1.0 + r1), 3.0, static_cast<double>(fit.points));
  }
  const double t = student_t_975(static_cast<int>(std::floor(fit.effective_points)) - 1);
  const double bound = best * (1.0 + t * t * fit.points / (fit.effective_points * (fit.points - 1)));
  auto within = [&](double log_k) { return sse(std::exp(log_k)) <= bound; };
  // From the best value outwards to where the sum of squares crosses the bound.
  auto edge = [&](double inside_log, double outside_log) {
    for (int k = 0; k < 60; ++k) {
      const double mid = 0.5 * (inside_log + outside_log);
      (within(mid) ? inside_log : outside_log) = mid;
    }
    return std::exp(inside_log);
  };
  const double best_log = fit.k_mu > 0.0 ? std::log(fit.k_mu) : log_low;
  fit.k_mu_low = sse(0.0) <= bound || within(log_low) ? 0.0 : edge(best_log, log_low);
  double total = 0.0;  // a column whose walls carry everything: sigma = 0
  for (size_t k = 0; k < depth.size(); ++k) {
    if (used(k)) total += stress[k] * stress[k];
  }
  fit.k_mu_high = total <= bound || within(log_high) ? INFINITY : edge(best_log, log_high);
  return fit;
}

namespace {

// Standard deviation of v about its straight-line fit in y.
double detrended_std(const std::vector<double>& y, const std::vector<double>& v) {
  const double n = static_cast<double>(v.size());
  double my = 0.0, mv = 0.0;
  for (size_t k = 0; k < v.size(); ++k) {
    my += y[k] / n;
    mv += v[k] / n;
  }
  double syy = 0.0, syv = 0.0;
  for (size_t k = 0; k < v.size(); ++k) {
    syy += (y[k] - my) * (y[k] - my);
    syv += (y[k] - my) * (v[k] - mv);
  }
  const double slope = syy > 0.0 ? syv / syy : 0.0;
  double r2 = 0.0;
  for (size_t k = 0; k < v.size(); ++k) r2 += std::pow(v[k] - mv - slope * (y[k] - my), 2);
  return std::sqrt(r2 / (n - 2.0));  // two parameters fitted
}

}  // namespace

DensityVariation density_variation(const geometry::UniformGrid& grid, const std::vector<double>& inside,
                                   const std::vector<double>& dem_fraction, double dem_present,
                                   const std::vector<double>& cfd_fraction, double cfd_present) {
  // Fewer cells than this give no variation worth a verdict.
  constexpr int min_cells = 10;
  DensityVariation v;
  v.cell_size = grid.spacing;
  auto holds = [&](const std::vector<double>& field, double present, int i, int j) {
    if (i < 0 || j < 0 || i >= grid.nx || j >= grid.ny) return false;
    const size_t c = static_cast<size_t>(grid.index(i, j));
    return inside[c] >= 1.0 && std::isfinite(field[c]) && field[c] >= present;
  };
  auto interior = [&](const std::vector<double>& field, double present, int i, int j) {
    return holds(field, present, i, j) && holds(field, present, i - 1, j) && holds(field, present, i + 1, j) &&
           holds(field, present, i, j - 1) && holds(field, present, i, j + 1);
  };
  std::vector<double> height, dem, cfd;
  for (int j = 0; j < grid.ny; ++j) {
    for (int i = 0; i < grid.nx; ++i) {
      const bool in_dem = interior(dem_fraction, dem_present, i, j);
      const bool in_cfd = interior(cfd_fraction, cfd_present, i, j);
      v.dem_interior_cells += in_dem;
      v.cfd_interior_cells += in_cfd;
      if (!in_dem || !in_cfd) continue;
      const size_t c = static_cast<size_t>(grid.index(i, j));
      height.push_back(grid.origin.y() + (j + 0.5) * grid.spacing);
      dem.push_back(dem_fraction[c]);
      cfd.push_back(cfd_fraction[c]);
    }
  }
  v.cells = static_cast<int>(dem.size());
  auto too_few = [&](const char* who, int n) {
    return fmt::format("{} has {} interior cell{} of {:g} m", who, n, n == 1 ? "" : "s", grid.spacing);
  };
  std::vector<std::string> lacking;
  if (v.dem_interior_cells < min_cells) lacking.push_back(too_few("the DEM", v.dem_interior_cells));
  if (v.cfd_interior_cells < min_cells) lacking.push_back(too_few("the CFD", v.cfd_interior_cells));
  if (lacking.empty() && v.cells < min_cells) {
    lacking.push_back(fmt::format("both methods' interiors share {} cells of {:g} m", v.cells, grid.spacing));
  }
  if (!lacking.empty()) v.not_available = fmt::format("{} (at least {} needed)", fmt::join(lacking, "; "), min_cells);
  if (!v.not_available.empty()) {
    v.dem_cv = v.cfd_cv = v.dem_cv_detrended = v.cfd_cv_detrended = v.dem_cv_error = v.cfd_cv_error = std::nan("");
    return v;
  }
  auto cv_of = [&](const std::vector<double>& x, double* cv, double* detrended, double* error) {
    Accumulator a;
    for (double value : x) a.add(value, 1.0);
    *cv = a.mean() > 0.0 ? a.std() / a.mean() : std::nan("");
    *detrended = a.mean() > 0.0 ? detrended_std(height, x) / a.mean() : std::nan("");
    // The cv's sampling error for n independent cells (McKay's approximation, good
    // for a cv under about a third): cv sqrt(1 / (2 (n - 1)) + cv^2 / n).
    *error = *detrended * std::sqrt(1.0 / (2.0 * (v.cells - 1)) + *detrended * *detrended / v.cells);
  };
  cv_of(dem, &v.dem_cv, &v.dem_cv_detrended, &v.dem_cv_error);
  cv_of(cfd, &v.cfd_cv, &v.cfd_cv_detrended, &v.cfd_cv_error);
  return v;
}

Metrics compute_metrics(const Study& s, const GridFields& f, const DemFrame& dem, const CfdPhases& phases) {
  Metrics m;
  const auto& grid = f.grid;

  // The mesh against the die.
  {
    double die = 0.0, covered = 0.0;
    for (size_t c = 0; c < f.inside.size(); ++c) {
      if (!(f.inside[c] > 0.0)) continue;
      die += f.inside[c] * grid.cell_area();
      covered += f.inside[c] * grid.cell_area() * (f.cfd_covered.empty() ? 1.0 : f.cfd_covered[c]);
    }
    m.mesh = {s.die.outline.area(), f.cfd_meshed_area, die > 0.0 ? covered / die : 0.0};
  }

  // Per region: fill and density by each method, over the die area the CFD covers.
  for (const Region& region : s.die.regions) {
    RegionMetrics r{region.name, {}, {}};
    Accumulator dem_density, cfd_density;
    double area = 0.0, uncovered = 0.0, dem_filled = 0.0, cfd_filled = 0.0;
    for (int j = 0; j < grid.ny; ++j) {
      for (int i = 0; i < grid.nx; ++i) {
        const double a = cell_area_in(f, i, j, region.box);
        if (a <= 0.0) continue;
        const size_t c = static_cast<size_t>(grid.index(i, j));
        if (!covered_by_cfd(f, c)) {
          uncovered += a;
          continue;
        }
        area += a;
        dem_density.add(f.dem_bulk_density[c], a);
        if (dem_present(f.dem_solid_fraction[c], s)) dem_filled += a;
        if (std::isfinite(f.cfd_density[c])) cfd_density.add(f.cfd_density[c], a);
        if (std::isfinite(f.cfd_alpha[c]) && cfd_present(f.cfd_alpha[c], phases)) cfd_filled += a;
      }
    }
    r.covered_share = area + uncovered > 0.0 ? area / (area + uncovered) : 0.0;
    r.dem = {area > 0 ? dem_filled / area : 0.0, dem_density.mean(), dem_density.std()};
    r.cfd = {area > 0 ? cfd_filled / area : 0.0, cfd_density.mean(), cfd_density.std()};
    m.regions.push_back(r);
  }

  // The fill's shape: the two density fields over the whole die, empty cells
  // included, and where each method has powder in the die regions compared.
  {
    Accumulator x, y;
    double cross = 0.0, weight = 0.0, diff2 = 0.0;
    for (size_t c = 0; c < f.inside.size(); ++c) {
      if (f.inside[c] <= 0.0 || !std::isfinite(f.cfd_density[c]) || !std::isfinite(f.dem_bulk_density[c])) continue;
      const double w = f.inside[c];
      x.add(f.dem_bulk_density[c], w);
      y.add(f.cfd_density[c], w);
      cross += w * f.dem_bulk_density[c] * f.cfd_density[c];
      diff2 += w * std::pow(f.dem_bulk_density[c] - f.cfd_density[c], 2);
      weight += w;
    }
    const double covariance = weight > 0 ? cross / weight - x.mean() * y.mean() : 0.0;
    m.fill_shape.density_correlation = (x.std() > 0 && y.std() > 0) ? covariance / (x.std() * y.std()) : 0.0;
    m.fill_shape.density_rms_difference = weight > 0 ? std::sqrt(diff2 / weight) : 0.0;

    std::vector<const Region*> die_regions;
    for (const Region& r : s.die.regions) {
      const auto& names = s.compare.die_regions;
      if (names.empty() || std::find(names.begin(), names.end(), r.name) != names.end()) die_regions.push_back(&r);
    }
    // Each grid column's highest cell holding powder, per method (-1: none).
    std::vector<int> dem_top(static_cast<size_t>(grid.nx), -1), cfd_top(static_cast<size_t>(grid.nx), -1);
    for (int j = 0; j < grid.ny; ++j) {
      for (int i = 0; i < grid.nx; ++i) {
        const size_t c = static_cast<size_t>(grid.index(i, j));
        if (f.inside[c] <= 0.0) continue;
        if (dem_present(f.dem_solid_fraction[c], s)) dem_top[static_cast<size_t>(i)] = j;
        if (std::isfinite(f.cfd_alpha[c]) && cfd_present(f.cfd_alpha[c], phases)) cfd_top[static_cast<size_t>(i)] = j;
      }
    }
    double area = 0.0, uncovered = 0.0, dem_uncovered = 0.0, dem_empty = 0.0, cfd_empty = 0.0, both = 0.0, either = 0.0,
           dem_cavity = 0.0, cfd_cavity = 0.0;
    for (int j = 0; j < grid.ny; ++j) {
      for (int i = 0; i < grid.nx; ++i) {
        // A die without regions is one cavity.
        double a = die_regions.empty() ? f.inside[static_cast<size_t>(grid.index(i, j))] * grid.cell_area() : 0.0;
        for (const Region* r : die_regions) a += cell_area_in(f, i, j, r->box);
        if (a <= 0.0) continue;
        const size_t c = static_cast<size_t>(grid.index(i, j));
        if (!covered_by_cfd(f, c)) {
          uncovered += a;
          if (dem_present(f.dem_solid_fraction[c], s)) dem_uncovered += a;
          continue;
        }
        const bool in_dem = dem_present(f.dem_solid_fraction[c], s);
        const bool in_cfd = std::isfinite(f.cfd_alpha[c]) && cfd_present(f.cfd_alpha[c], phases);
        area += a;
        if (!in_dem) dem_empty += a;
        if (!in_cfd) cfd_empty += a;
        if (!in_dem && dem_top[static_cast<size_t>(i)] > j) dem_cavity += a;
        if (!in_cfd && cfd_top[static_cast<size_t>(i)] > j) cfd_cavity += a;
        if (in_dem && in_cfd) both += a;
        if (in_dem || in_cfd) either += a;
      }
    }
    m.fill_shape.dem_empty_share = area > 0 ? dem_empty / area : 0.0;
    m.fill_shape.cfd_empty_share = area > 0 ? cfd_empty / area : 0.0;
    m.fill_shape.overlap = either > 0 ? both / either : 0.0;
    m.fill_shape.dem_cavity_share = area > 0 ? dem_cavity / area : 0.0;
    m.fill_shape.cfd_cavity_share = area > 0 ? cfd_cavity / area : 0.0;
    m.fill_shape.cell_share = area > 0 ? grid.cell_area() / area : 0.0;
    m.fill_shape.uncovered_share = area + uncovered > 0 ? uncovered / (area + uncovered) : 0.0;
    m.fill_shape.dem_filled_uncovered_share = area + uncovered > 0 ? dem_uncovered / (area + uncovered) : 0.0;
  }

  // The density where both have powder, cell by cell.
  {
    Accumulator dem_density, cfd_density, difference;
    for (size_t c = 0; c < f.inside.size(); ++c) {
      if (f.inside[c] <= 0.0 || !std::isfinite(f.cfd_alpha[c]) || !std::isfinite(f.cfd_density[c]) ||
          !cfd_present(f.cfd_alpha[c], phases) || !dem_present(f.dem_solid_fraction[c], s)) {
        continue;
      }
      dem_density.add(f.dem_bulk_density[c], f.inside[c]);
      cfd_density.add(f.cfd_density[c], f.inside[c]);
      difference.add(f.cfd_density[c] - f.dem_bulk_density[c], f.inside[c]);
      ++m.packed_density.cells;
    }
    PackedDensity& p = m.packed_density;
    const bool any = p.cells > 0;
    p.dem_mean = any ? dem_density.mean() : std::nan("");
    p.cfd_mean = any ? cfd_density.mean() : std::nan("");
    p.bias = any ? difference.mean() : std::nan("");
    p.bias_error = p.cells > 1 ? difference.std() / std::sqrt(p.cells - 1.0) : std::nan("");
    p.rms_difference = any ? std::sqrt(difference.sum2 / difference.weight) : std::nan("");
  }

  // Pressure against depth in the profile region's columns (the whole height of the die above it too).
  {
    const Region* column = s.region(s.compare.profile_region);
    const geometry::Box box = column ? column->box : s.die.outline.bounding_box();
    m.profile_region = column ? column->name : "die";
    m.profile_width = box.width();
    // The walls that carry the column: a slot's two sides (2D, or a periodic depth);
    // with front and back walls too, the section's perimeter over its area, 2 (W + D) / (W D).
    const bool walled_depth = s.die.is_3d() && !s.die.periodic_depth;
    m.janssen_width = walled_depth ? box.width() * s.die.depth / (box.width() + s.die.depth) : box.width();
    const geometry::Box whole = s.die.outline.bounding_box();
    const geometry::Box strip{{box.min.x(), box.min.y()}, {box.max.x(), whole.max.y()}};
    std::vector<double> row_y, dem_vertical, dem_mean, cfd_p, cfd_solids, cfd_stress, dem_phi, cfd_alpha, cfd_rho;
    // A row mean where the field has values; NaN where it has none (a model without it).
    auto mean_or_nan = [](const Accumulator& a) { return a.weight > 0.0 ? a.mean() : std::nan(""); };
    for (int j = 0; j < grid.ny; ++j) {
      Accumulator dv, dm, cp, cs, ct, phi, al, rho;
      for (int i = 0; i < grid.nx; ++i) {
        const double a = cell_area_in(f, i, j, strip);
        if (a <= 0.0) continue;
        const size_t c = static_cast<size_t>(grid.index(i, j));
        dv.add(f.dem_vertical_stress[c], a);
        dm.add(f.dem_mean_stress[c], a);
        phi.add(f.dem_solid_fraction[c], a);
        if (std::isfinite(f.cfd_pressure[c])) cp.add(f.cfd_pressure[c], a);
        if (std::isfinite(f.cfd_solids_pressure[c])) cs.add(f.cfd_solids_pressure[c], a);
        if (std::isfinite(f.cfd_stress[c])) ct.add(f.cfd_stress[c], a);
        if (std::isfinite(f.cfd_alpha[c])) al.add(f.cfd_alpha[c], a);
        if (std::isfinite(f.cfd_density[c])) rho.add(f.cfd_density[c], a);
      }
      if (dv.weight <= 0.0) continue;
      row_y.push_back(grid.origin.y() + (j + 0.5) * grid.spacing);
      dem_vertical.push_back(dv.mean());
      dem_mean.push_back(dm.mean());
      cfd_p.push_back(cp.mean());
      cfd_solids.push_back(mean_or_nan(cs));
      cfd_stress.push_back(mean_or_nan(ct));
      dem_phi.push_back(phi.mean());
      cfd_alpha.push_back(al.mean());
      cfd_rho.push_back(rho.mean());
    }
    // Each method's powder surface: the top of the highest row holding powder.
    double dem_surface = -INFINITY, cfd_surface = -INFINITY;
    for (size_t k = 0; k < row_y.size(); ++k) {
      if (dem_present(dem_phi[k], s)) dem_surface = std::max(dem_surface, row_y[k] + 0.5 * grid.spacing);
      if (cfd_present(cfd_alpha[k], phases)) cfd_surface = std::max(cfd_surface, row_y[k] + 0.5 * grid.spacing);
    }
    Accumulator bulk, cfd_bulk;
    for (size_t k = 0; k < row_y.size(); ++k) {
      if (dem_present(dem_phi[k], s)) bulk.add(dem_phi[k] * s.powder.density, 1.0);
      if (cfd_present(cfd_alpha[k], phases)) cfd_bulk.add(cfd_rho[k], 1.0);
    }
    m.bulk_density = bulk.mean();
    // The CFD's own bulk density: for kinetic the packed bed's alpha rho_p, not
    // the particles' density (a Janssen curve of rho_p would overstate the
    // hydrostatic slope by 1 / alpha).
    m.cfd_bulk_density = cfd_bulk.weight > 0.0 ? cfd_bulk.mean() : phases.powder_density;
    m.cfd_stress_measure = f.cfd_stress_measure;
    std::vector<double> dem_depth, cfd_depth;
    for (size_t k = 0; k < row_y.size(); ++k) {
      dem_depth.push_back(std::isfinite(dem_surface) ? dem_surface - row_y[k] : 0.0);
      cfd_depth.push_back(std::isfinite(cfd_surface) ? cfd_surface - row_y[k] : 0.0);
    }
    // Janssen fits with each method's own measured density row by row: a bed denser
    // at depth is not taken for one whose walls carry less.
    std::vector<double> dem_density;
    for (double phi : dem_phi) dem_density.push_back(phi * s.powder.density);
    m.janssen_dem = fit_janssen(dem_depth, dem_vertical, dem_density, m.janssen_width);
    m.janssen_cfd = fit_janssen(cfd_depth, cfd_stress, cfd_rho, m.janssen_width);
    const std::vector<double> janssen_dem_curve = janssen_stress(dem_depth, dem_density, m.janssen_dem.k_mu, m.janssen_width);
    const std::vector<double> janssen_cfd_curve = janssen_stress(cfd_depth, cfd_rho, m.janssen_cfd.k_mu, m.janssen_width);
    // Each method's weight above a row: its own density integrated down from the top.
    std::vector<double> dem_weight(row_y.size(), 0.0), cfd_weight(row_y.size(), 0.0);
    for (size_t k = row_y.size(); k-- > 0;) {
      const double above_dem = k + 1 < row_y.size() ? dem_weight[k + 1] + 0.5 * dem_phi[k + 1] * s.powder.density * g * grid.spacing : 0.0;
      const double above_cfd = k + 1 < row_y.size() ? cfd_weight[k + 1] + 0.5 * cfd_rho[k + 1] * g * grid.spacing : 0.0;
      dem_weight[k] = above_dem + 0.5 * dem_phi[k] * s.powder.density * g * grid.spacing;
      cfd_weight[k] = above_cfd + 0.5 * cfd_rho[k] * g * grid.spacing;
    }
    if (!row_y.empty()) {
      m.dem_weight_bottom = dem_weight.front();
      m.profile_depth = dem_depth.front();
      m.cfd_weight_bottom = cfd_weight.front();
      m.dem_weight_ratio = dem_weight.front() > 0 ? dem_vertical.front() / dem_weight.front() : 0.0;
      m.cfd_weight_ratio = cfd_weight.front() > 0 ? cfd_stress.front() / cfd_weight.front() : 0.0;
    }
    for (size_t k = 0; k < row_y.size(); ++k) {
      ProfileRow row;
      row.dem_weight_above = dem_weight[k];
      row.cfd_weight_above = cfd_weight[k];
      row.y = row_y[k];
      row.dem_depth = dem_depth[k];
      row.cfd_depth = cfd_depth[k];
      row.dem_vertical_stress = dem_vertical[k];
      row.dem_mean_stress = dem_mean[k];
      row.cfd_pressure = cfd_p[k];
      row.cfd_solids_pressure = cfd_solids[k];
      row.cfd_stress = cfd_stress[k];
      row.hydrostatic = std::max(0.0, m.bulk_density * g * dem_depth[k]);
      row.janssen_dem = janssen_dem_curve[k];
      row.janssen_cfd = janssen_cfd_curve[k];
      m.profile.push_back(row);
    }
  }

  // Density fluctuations: coefficient of variation of the DEM solid fraction
  // over packed cells wholly inside the die, at growing cell sizes.
  {
    const double r_max = dem.max_radius();
    for (double factor : {1.0, 2.0, 4.0, 8.0, 16.0}) {
      const double length = 2.0 * r_max * factor;
      const auto coarse = geometry::UniformGrid::covering(s.die.outline.bounding_box(), length);
      const auto inside = geometry::inside_fraction(s.die.outline, coarse);
      const auto cg = coarse_grain_frame(coarse, dem, false);
      Accumulator phi;
      int cells = 0;
      for (size_t c = 0; c < inside.size(); ++c) {
        if (inside[c] < 1.0 || !dem_present(cg.solid_fraction[c], s)) continue;
        phi.add(cg.solid_fraction[c], 1.0);
        ++cells;
      }
      if (cells < 2) break;
      m.dem_fluctuations.push_back({length, cells, phi.mean(), phi.mean() > 0 ? phi.std() / phi.mean() : 0.0});
    }
  }

  // Both methods' density variation at the comparison grid's cell size, over the same cells.
  m.density_variation = density_variation(grid, f.inside, f.dem_solid_fraction, 0.5 * s.cfd.model<InterfoamModel>().bulk_packing.used(),
                                          f.cfd_alpha, 0.5 * phases.packed_fraction);
  return m;
}

}  // namespace diefill::compare
