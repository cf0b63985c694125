#pragma once
// Where diefill finds its plot scripts and report generator: an installed
// diefill in PREFIX/bin takes PREFIX/share/diefill; one run from the build
// tree takes the source tree it was built from. DIEFILL_DATA_DIR overrides both.

#include <filesystem>

namespace diefill::cli {

// A folder holding scripts/ and report/; throws std::runtime_error naming where
// it looked when none of them does.
std::filesystem::path data_dir();

}  // namespace diefill::cli
