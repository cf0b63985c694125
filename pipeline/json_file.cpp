#include "pipeline/json_file.hpp"

#include <fstream>
#include <sstream>

namespace diefill::pipeline {

nlohmann::ordered_json read_json_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return nullptr;
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return nlohmann::ordered_json::parse(text.str(), nullptr, false);
}

}  // namespace diefill::pipeline
