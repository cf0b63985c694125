#pragma once
// The comparison's output, out/STUDY/compare/MODEL/: compare.h5 (grid, mask,
// every field, the metrics, provenance), compare.vti (ParaView), metrics.json
// and profiles.csv. Each written whole under a temporary name.

#include <filesystem>
#include <nlohmann/json.hpp>

#include "compare/metrics.hpp"

namespace diefill::compare {

struct Provenance {
  std::string study_name, study_text, model;
  std::filesystem::path dem_frame, cfd_case;
  double dem_time = 0.0, cfd_time = 0.0;
};

nlohmann::json metrics_json(const Metrics& metrics, const Provenance& provenance, const GridFields& fields);

void write_compare_outputs(const std::filesystem::path& dir, const GridFields& fields, const Metrics& metrics,
                           const Provenance& provenance);

}  // namespace diefill::compare
