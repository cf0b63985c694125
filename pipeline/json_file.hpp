#pragma once
// A JSON file read whole, for the markers and records a run leaves.

#include <filesystem>
#include <nlohmann/json.hpp>

namespace diefill::pipeline {

// The file's JSON, keys in their order; null when the file is absent, and a
// discarded value (neither object nor array) when it is no valid JSON.
nlohmann::ordered_json read_json_file(const std::filesystem::path& path);

}  // namespace diefill::pipeline
