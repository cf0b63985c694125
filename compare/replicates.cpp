#include "compare/replicates.hpp"

#include <cmath>
#include <string>

#include "io/study_layout.hpp"

namespace diefill::compare {

std::vector<ReplicateRun> dem_replicates(const Study& study, const io::StudyLayout& layout) {
  std::vector<ReplicateRun> runs;
  for (int k = 1; k < study.dem.replicates; ++k) {
    const unsigned seed = study.dem.seed + static_cast<unsigned>(k);  // wraps past 2^32 - 1, as seeds may
    runs.push_back({seed, layout.dem_replicate(seed)});
  }
  return runs;
}

Study with_seed(const Study& study, unsigned seed) {
  Study s = study;
  s.dem.seed = seed;
  s.dem.replicates = 1;
  return s;
}

std::vector<std::pair<std::string, double>> dem_metric_values(const Metrics& m) {
  return {{"density_variation.dem_cv_detrended", m.density_variation.dem_cv_detrended},
          {"packed_density.dem_mean", m.packed_density.dem_mean},
          {"packed_density.bias", m.packed_density.bias},
          {"profile.dem_weight_ratio", m.dem_weight_ratio},
          {"profile.bulk_density", m.bulk_density},
          {"profile.janssen_dem.k_mu", m.janssen_dem.k_mu},
          {"fill_shape.dem_empty_share", m.fill_shape.dem_empty_share},
          {"fill_shape.dem_cavity_share", m.fill_shape.dem_cavity_share},
          // The CFD side of each verdict's statistic, over the cells each seed's mask picks.
          {"density_variation.cfd_cv_detrended", m.density_variation.cfd_cv_detrended},
          {"profile.cfd_weight_ratio", m.cfd_weight_ratio},
          {"fill_shape.cfd_cavity_share", m.fill_shape.cfd_cavity_share}};
}

ReplicateSpread replicate_spread(const std::vector<unsigned>& seeds, const std::vector<Metrics>& runs) {
  ReplicateSpread spread;
  spread.seeds = seeds;
  if (runs.empty()) return spread;
  for (const auto& [name, value] : dem_metric_values(runs.front())) {
    (void)value;
    spread.names.push_back(name);
  }
  spread.values.assign(spread.names.size(), {});
  for (const Metrics& m : runs) {
    const auto values = dem_metric_values(m);
    for (size_t k = 0; k < values.size(); ++k) spread.values[k].push_back(values[k].second);
  }
  for (const auto& values : spread.values) {
    double n = 0.0, sum = 0.0;
    for (double v : values) {
      if (std::isfinite(v)) {
        n += 1.0;
        sum += v;
      }
    }
    const double mean = n > 0.0 ? sum / n : std::nan("");
    double squares = 0.0;
    for (double v : values) {
      if (std::isfinite(v)) squares += (v - mean) * (v - mean);
    }
    spread.mean.push_back(mean);
    spread.std.push_back(n >= 2.0 ? std::sqrt(squares / (n - 1.0)) : std::nan(""));
  }
  return spread;
}

}  // namespace diefill::compare
