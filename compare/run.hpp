#pragma once
// A whole comparison of one study and one CFD model: read both results, put
// them on the common grid, compute the metrics, write the outputs.

#include <filesystem>
#include <string>

#include "compare/dem_source.hpp"
#include "compare/metrics.hpp"
#include "compare/rest.hpp"
#include "geometry/study.hpp"

namespace diefill::compare {

struct CompareOptions {
  std::string model;                  // a CFD model of the study
  double time = -1.0;                 // < 0: each method's final state
  std::filesystem::path study_dir;    // the study's outputs; default out/STUDY
  DemSource dem;                      // default: DieFill's frames in STUDY_DIR/dem
  std::filesystem::path cfd_case;     // default STUDY_DIR/cfd/MODEL
  std::filesystem::path out_dir;      // default STUDY_DIR/compare/MODEL
};

struct CompareSummary {
  Metrics metrics;
  double dem_time = 0.0, cfd_time = 0.0;
  std::filesystem::path out_dir;
  MethodRest dem_rest, cfd_rest;
};

CompareSummary run_compare(const Study& study, CompareOptions options);

}  // namespace diefill::compare
