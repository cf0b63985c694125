#pragma once
// Reading the internal field of an ascii OpenFOAM volume field file (what the
// cases write: writeFormat ascii, uncompressed), for checks and integrals that
// do not trust the solver's log.

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace diefill::cfd {

// The cell values of a scalar field; a `uniform` field gives `cells` copies.
// Throws std::runtime_error naming the file when it cannot be read.
std::vector<double> read_scalar_field(const std::filesystem::path& file, size_t cells = 0);
std::vector<std::array<double, 3>> read_vector_field(const std::filesystem::path& file, size_t cells = 0);

// sum over cells of field * V (V: the cell volumes in 0/V, written by the run).
double volume_integral(const std::filesystem::path& case_dir, const std::string& time, const std::string& field);

}  // namespace diefill::cfd
