// powder.fill.from: which reader a file takes, the particles in id order,
// and the digest of its bytes.
#include "geometry/initial_state.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <sstream>

namespace diefill::geometry {

namespace {

// An HDF5 file begins with these 8 bytes (the HDF5 file format
// specification's "format signature"; DieFill writes no user block before it).
bool is_hdf5(const std::string& bytes) { return bytes.rfind("\x89HDF\r\n\x1a\n", 0) == 0; }

std::string read_bytes(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    throw InitialStateError(
        fmt::format("{}: no such file{}", file.string(),
                    std::filesystem::exists(file, ec) ? " (it is a folder or not a plain file)" : ""));
  }
  std::ifstream in(file, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (!in && !in.eof()) throw InitialStateError(fmt::format("{}: cannot be read", file.string()));
  return bytes.str();
}

}  // namespace

std::string file_digest(const std::string& bytes) {
  std::uint64_t hash = 14695981039346656037ull;  // FNV-1a's offset basis and prime
  for (const char c : bytes) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 1099511628211ull;
  }
  return fmt::format("fnv1a64:{:016x}:{}", hash, bytes.size());
}

InitialState read_initial_state(const std::filesystem::path& file) {
  const std::string bytes = read_bytes(file);
  InitialState state = is_hdf5(bytes) ? read_dem_frame(file) : read_lammps_data(file, bytes);
  state.file = file;
  state.digest = file_digest(bytes);
  auto& p = state.particles;
  if (p.empty()) throw InitialStateError(fmt::format("{}: the {} holds no particles", file.string(), state.format));
  std::stable_sort(p.begin(), p.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
  const auto twin = std::adjacent_find(p.begin(), p.end(), [](const auto& a, const auto& b) { return a.id == b.id; });
  if (twin != p.end()) {
    throw InitialStateError(fmt::format("{}: the {} lists particle id {} twice; each id must be unique", file.string(),
                                        state.format, twin->id));
  }
  return state;
}

}  // namespace diefill::geometry
