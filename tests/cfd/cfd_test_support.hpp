#pragma once
// Shared by the CFD tests: paths, the study files, reading a run case.

#include <filesystem>
#include <string>

#include "geometry/study_file.hpp"

namespace diefill::cfd::test {

inline const std::filesystem::path kSource = DIEFILL_SOURCE_DIR;
inline const std::filesystem::path kRuns = DIEFILL_CFD_RUNS_DIR;  // where the fixture ran ci-small

inline Study study(const std::string& name) { return load_study(kSource / "studies" / (name + ".toml")); }

}  // namespace diefill::cfd::test
