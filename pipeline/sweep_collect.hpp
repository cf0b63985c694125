#pragma once
// A sweep's results gathered into one table: each finished point's metrics
// (the DEM's summary, regions and measurement circles, and every *metrics*.json
// its stages wrote), one row a point, one column a metric.

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "pipeline/sweep_plan.hpp"

namespace diefill::pipeline {

using MetricRow = std::vector<std::pair<std::string, std::string>>;  // column, value, in the order found

// The metrics of one finished point: fill_ratio first (the first metric of that
// name, wherever it is), then dem.* and each metrics file's numbers, named by
// the folder and file they came from (compare.interfoam.density_rmse).
MetricRow point_metrics(const SweepPlan& plan, const SweepPoint& point);

struct SweepTable {
  std::string csv;                   // sweep.csv: point, each key's value, status, each metric
  nlohmann::ordered_json points;     // per point: id, dir, overrides, status
  int done = 0;                      // points finished
};
// The table of every point (an unfinished point's metrics empty): columns
// fill_ratio first, then the DEM's, then the rest, each in the order found.
SweepTable sweep_table(const SweepPlan& plan);

}  // namespace diefill::pipeline
