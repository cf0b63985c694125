// Shows that the comparison's statistics give known answers: the Janssen fit
// recovers K mu_w and its 95 % interval covers the true value about 95 % of the
// time on noisy profiles (and takes in the hydrostatic column where there is no
// arching); Student's t matches its table; the density variation is measured on
// the same cells for both methods, its depth trend removed, and is n/a naming
// the method that has no interior.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "compare/metrics.hpp"
#include "compare/replicates.hpp"

namespace diefill::compare {
namespace {

constexpr double g = 9.81;

double janssen_closed_form(double depth, double k_mu, double density, double width) {
  const double length = width / (2.0 * k_mu);
  return density * g * length * (1.0 - std::exp(-depth / length));
}

// A profile of n rows 10 mm apart in a 0.1 m wide column of bulk density 6500,
// with normal scatter whose lag-one correlation down the column is `correlation`.
struct Profile {
  std::vector<double> depth, stress, density;
};
Profile janssen_profile(double k_mu, double noise, std::mt19937& rng, int n = 15, double correlation = 0.0) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Profile p;
  double scatter = noise * normal(rng);
  for (int k = 0; k < n; ++k) {
    p.depth.push_back(0.005 + 0.01 * k);
    p.density.push_back(6500.0);
    const double exact = k_mu > 0.0 ? janssen_closed_form(p.depth.back(), k_mu, 6500.0, 0.1) : 6500.0 * g * p.depth.back();
    p.stress.push_back(exact + scatter);
    scatter = correlation * scatter + std::sqrt(1.0 - correlation * correlation) * noise * normal(rng);
  }
  return p;
}

TEST(Metrics, StudentTMatchesItsTable) {
  // Two-sided 95 % (the 0.975 quantile), from any statistics table to 4 decimals.
  const std::pair<int, double> table[] = {{1, 12.7062}, {3, 3.1824}, {5, 2.5706}, {6, 2.4469}, {8, 2.3060},
                                          {10, 2.2281}, {15, 2.1314}, {30, 2.0423}, {100, 1.9840}};
  for (const auto& [dof, t] : table) EXPECT_NEAR(student_t_975(dof), t, 5e-4) << dof;
}

TEST(Metrics, JanssenFitRecoversKMuAndItsIntervalCoversIt) {
  std::mt19937 rng(7);
  // Without noise: the value itself (the search is over log K mu_w to round-off).
  const Profile exact = janssen_profile(0.3, 0.0, rng);
  const JanssenFit clean = fit_janssen(exact.depth, exact.stress, exact.density, 0.1);
  EXPECT_NEAR(clean.k_mu, 0.3, 1e-6);
  EXPECT_TRUE(clean.arching_measurable());
  // With 20 Pa of scatter (about 2 % of the deepest stress): the interval covers
  // 0.3 in about 95 % of 400 profiles. Binomial sd at 95 %: 1.1 %; allowed 90-99 %.
  int covered = 0, measurable = 0;
  const int trials = 400;
  for (int k = 0; k < trials; ++k) {
    const Profile p = janssen_profile(0.3, 20.0, rng);
    const JanssenFit fit = fit_janssen(p.depth, p.stress, p.density, 0.1);
    EXPECT_EQ(fit.points, 15);
    EXPECT_LE(fit.k_mu_low, fit.k_mu);
    EXPECT_GE(fit.k_mu_high, fit.k_mu);
    covered += fit.k_mu_low <= 0.3 && 0.3 <= fit.k_mu_high;
    measurable += fit.arching_measurable();
  }
  EXPECT_GE(covered, 0.90 * trials);
  EXPECT_LE(covered, 0.99 * trials);
  EXPECT_EQ(measurable, trials);  // 0.3 halves the stress at 0.15 m: far outside the scatter
}

TEST(Metrics, CorrelatedRowsWidenTheInterval) {
  // Scatter correlated 0.8 from row to row (a smooth stress field): the interval
  // still covers the true value in most profiles (counting 15 rows as independent
  // it would cover far fewer). The n_eff correction is approximate: allowed 85-100 %.
  std::mt19937 rng(3);
  int covered = 0;
  double effective = 0.0;
  const int trials = 400;
  for (int k = 0; k < trials; ++k) {
    const Profile p = janssen_profile(0.3, 20.0, rng, 15, 0.8);
    const JanssenFit fit = fit_janssen(p.depth, p.stress, p.density, 0.1);
    covered += fit.k_mu_low <= 0.3 && 0.3 <= fit.k_mu_high;
    effective += fit.effective_points / trials;
  }
  EXPECT_GE(covered, 0.85 * trials);
  EXPECT_LT(effective, 10.0);  // fewer independent rows than 15
}

TEST(Metrics, ADenserBedAtDepthIsNotTakenForArching) {
  // A hydrostatic column whose density rises from 6000 to 7000 kg/m^3 with depth:
  // its stress, the weight above, bends upward; fitted with its measured density
  // it is hydrostatic (K mu_w 0), where a constant mean density would push K mu_w
  // up or down from 0 to match the bend.
  Profile p;
  double weight = 0.0, z = 0.0;
  for (int k = 0; k < 20; ++k) {
    p.depth.push_back(0.005 + 0.01 * k);
    p.density.push_back(6000.0 + 1000.0 * k / 19.0);
    weight += p.density.back() * g * (p.depth.back() - z);
    z = p.depth.back();
    p.stress.push_back(weight);
  }
  const JanssenFit fit = fit_janssen(p.depth, p.stress, p.density, 0.1);
  EXPECT_EQ(fit.k_mu, 0.0);
  EXPECT_FALSE(fit.arching_measurable());
  EXPECT_NEAR(fit.rms_residual, 0.0, 1e-9);
  // The integrated curve for K mu_w = 0 is that weight.
  const std::vector<double> curve = janssen_stress(p.depth, p.density, 0.0, 0.1);
  EXPECT_NEAR(curve.back(), weight, 1e-9 * weight);
}

TEST(Metrics, AHydrostaticColumnHasNoMeasurableArching) {
  std::mt19937 rng(11);
  int measurable = 0;
  const int trials = 200;
  for (int k = 0; k < trials; ++k) {
    const Profile p = janssen_profile(0.0, 20.0, rng);
    const JanssenFit fit = fit_janssen(p.depth, p.stress, p.density, 0.1);
    measurable += fit.arching_measurable();
    if (!fit.arching_measurable()) {
      EXPECT_EQ(fit.k_mu_low, 0.0);
    }
    EXPECT_TRUE(std::isfinite(fit.k_mu_high));  // the scatter bounds how much arching could hide
  }
  // The interval is 95 %: it leaves out the hydrostatic column in about 2.5 % of
  // profiles (one-sided). Allowed up to 6 %.
  EXPECT_LE(measurable, 0.06 * trials);
}

TEST(Metrics, TooFewRowsGiveNoFit) {
  const JanssenFit fit = fit_janssen({0.01, 0.02}, {600.0, 1200.0}, {6500.0, 6500.0}, 0.1);
  EXPECT_EQ(fit.points, 2);
  EXPECT_TRUE(std::isnan(fit.k_mu));
  EXPECT_FALSE(fit.arching_measurable());
}

// A 12 x 10 grid of 10 mm cells, all inside the die: the DEM fraction rises
// with depth and alternates +-delta from cell to cell (a checkerboard: no
// trend in height, so the detrended variation is delta exactly); the CFD is
// uniform. Both hold powder in rows 0-7 and none above.
struct Fields {
  geometry::UniformGrid grid{{0.0, 0.0}, 0.01, 12, 10};
  std::vector<double> inside = std::vector<double>(120, 1.0), dem, cfd;
};
Fields checkerboard(double delta) {
  Fields f;
  for (int j = 0; j < f.grid.ny; ++j) {
    for (int i = 0; i < f.grid.nx; ++i) {
      const bool powder = j < 8;
      f.dem.push_back(powder ? 0.80 + 0.005 * (7 - j) + ((i + j) % 2 ? delta : -delta) : 0.0);
      f.cfd.push_back(powder ? 0.62 : 0.0);
    }
  }
  return f;
}

TEST(Metrics, DensityVariationOnTheSameCellsWithTheTrendRemoved) {
  const Fields f = checkerboard(0.02);
  const DensityVariation v = density_variation(f.grid, f.inside, f.dem, 0.4, f.cfd, 0.31);
  ASSERT_TRUE(v.not_available.empty()) << v.not_available;
  // Interior: not on the grid's edge (no neighbour), not the top powder row (empty above): i 1-10, j 1-6.
  EXPECT_EQ(v.cells, 10 * 6);
  EXPECT_EQ(v.dem_interior_cells, 60);
  EXPECT_EQ(v.cfd_interior_cells, 60);
  EXPECT_DOUBLE_EQ(v.cell_size, 0.01);
  // Mean over rows 1-6: 0.80 + 0.005 x 3.5 = 0.8175 (the checkerboard cancels on 10
  // columns); residuals +-0.02 about the line, their standard deviation over n - 2.
  const double cv = 0.02 * std::sqrt(60.0 / 58.0) / 0.8175;
  EXPECT_NEAR(v.dem_cv_detrended, cv, 1e-12);
  EXPECT_GT(v.dem_cv, v.dem_cv_detrended);  // the raw one carries the trend too
  EXPECT_NEAR(v.dem_cv_error, cv * std::sqrt(1.0 / (2.0 * 59) + cv * cv / 60), 1e-12);
  EXPECT_NEAR(v.cfd_cv, 0.0, 1e-12);
  EXPECT_NEAR(v.cfd_cv_detrended, 0.0, 1e-12);
}

TEST(Metrics, DensityVariationIsNotAvailableWithoutAnInterior) {
  Fields f = checkerboard(0.02);
  // The CFD holds powder in one row only: every cell has an empty neighbour.
  for (int j = 0; j < f.grid.ny; ++j) {
    for (int i = 0; i < f.grid.nx; ++i) f.cfd[static_cast<size_t>(f.grid.index(i, j))] = j == 0 ? 0.62 : 0.0;
  }
  const DensityVariation v = density_variation(f.grid, f.inside, f.dem, 0.4, f.cfd, 0.31);
  EXPECT_EQ(v.cfd_interior_cells, 0);
  EXPECT_NE(v.not_available.find("the CFD has 0 interior cells"), std::string::npos) << v.not_available;
  EXPECT_TRUE(std::isnan(v.dem_cv_detrended));

  // Both have interiors, but they do not meet: the DEM's in the left half, the CFD's in the right.
  Fields apart = checkerboard(0.02);
  for (int j = 0; j < apart.grid.ny; ++j) {
    for (int i = 0; i < apart.grid.nx; ++i) {
      const size_t c = static_cast<size_t>(apart.grid.index(i, j));
      if (i >= 6) apart.dem[c] = 0.0;
      if (i < 6) apart.cfd[c] = 0.0;
    }
  }
  const DensityVariation w = density_variation(apart.grid, apart.inside, apart.dem, 0.4, apart.cfd, 0.31);
  EXPECT_GE(w.dem_interior_cells, 10);
  EXPECT_GE(w.cfd_interior_cells, 10);
  EXPECT_EQ(w.cells, 0);
  EXPECT_NE(w.not_available.find("share 0 cells"), std::string::npos) << w.not_available;
}

TEST(Metrics, CellsPartlyOutsideTheDieAreLeftOut) {
  Fields f = checkerboard(0.02);
  f.inside[static_cast<size_t>(f.grid.index(5, 3))] = 0.5;  // a cell the outline cuts
  const DensityVariation v = density_variation(f.grid, f.inside, f.dem, 0.4, f.cfd, 0.31);
  // It and its four neighbours leave the interior.
  EXPECT_EQ(v.cells, 60 - 5);
}

TEST(Metrics, ReplicatesGiveEachDemMetricItsMeanAndSampleSpread) {
  Study study;
  study.dem.seed = 7;
  study.dem.replicates = 3;
  const auto runs = dem_replicates(study, io::StudyLayout("out/s"));
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[1].seed, 9u);
  EXPECT_EQ(runs[1].dir, std::filesystem::path("out/s/dem-replicates/seed-9"));
  EXPECT_EQ(with_seed(study, 9).dem.seed, 9u);
  EXPECT_EQ(with_seed(study, 9).dem.replicates, 1);

  // Weight ratios 0.9, 0.95, 1.0: mean 0.95, sample standard deviation 0.05.
  std::vector<Metrics> metrics(3);
  for (int k = 0; k < 3; ++k) {
    metrics[static_cast<size_t>(k)].dem_weight_ratio = 0.9 + 0.05 * k;
    metrics[static_cast<size_t>(k)].density_variation.dem_cv_detrended = k == 1 ? std::nan("") : 0.04;
  }
  const ReplicateSpread spread = replicate_spread({7, 8, 9}, metrics);
  auto at = [&](const std::string& name) {
    for (size_t k = 0; k < spread.names.size(); ++k) {
      if (spread.names[k] == name) return k;
    }
    ADD_FAILURE() << name;
    return size_t{0};
  };
  EXPECT_NEAR(spread.mean[at("profile.dem_weight_ratio")], 0.95, 1e-12);
  EXPECT_NEAR(spread.std[at("profile.dem_weight_ratio")], 0.05, 1e-12);
  // A run without the value (n/a) leaves it out: two equal values, spread 0.
  EXPECT_NEAR(spread.mean[at("density_variation.dem_cv_detrended")], 0.04, 1e-12);
  EXPECT_NEAR(spread.std[at("density_variation.dem_cv_detrended")], 0.0, 1e-12);
  // One run: no spread.
  EXPECT_TRUE(std::isnan(replicate_spread({7}, {metrics[0]}).std[at("profile.dem_weight_ratio")]));
}

}  // namespace
}  // namespace diefill::compare
