#pragma once
// DEM replicates (dem.replicates = N): the study's DEM run again with the seeds
// seed + 1, ..., seed + N - 1, each compared with the same CFD result, so that
// every DEM metric a verdict stands on has a spread over seeds
// (Metrics::dem_replicates, docs/compare.md "Replicates").

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "compare/metrics.hpp"
#include "geometry/study.hpp"
#include "io/study_layout.hpp"

namespace diefill::compare {

struct ReplicateRun {
  unsigned seed = 0;
  std::filesystem::path dir;  // StudyLayout::dem_replicate(K)
};

// The runs after the study's own (none for dem.replicates = 1).
std::vector<ReplicateRun> dem_replicates(const Study& study, const io::StudyLayout& layout);

// The study as a replicate runs it: the same in all but its seed.
Study with_seed(const Study& study, unsigned seed);

// The numbers the report's verdicts stand on (the DEM's, and the CFD's over each seed's mask), by metrics.json path.
std::vector<std::pair<std::string, double>> dem_metric_values(const Metrics& m);

// Each named metric over the runs: mean and sample standard deviation of its
// finite values (NaN with fewer than two).
ReplicateSpread replicate_spread(const std::vector<unsigned>& seeds, const std::vector<Metrics>& runs);

}  // namespace diefill::compare
