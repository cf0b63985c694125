#include "cfd_cases/mesh_check.hpp"

#include <sstream>

namespace diefill::cfd {

bool mesh_ok(const std::string& check_mesh_log) { return check_mesh_log.find("Mesh OK.") != std::string::npos; }

std::vector<std::string> failed_mesh_checks(const std::string& check_mesh_log) {
  std::vector<std::string> failed;
  std::stringstream in(check_mesh_log);
  for (std::string line; std::getline(in, line);) {
    const size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos) continue;
    const std::string text = line.substr(first);
    if (text.rfind("***", 0) == 0 || (text.rfind("Failed ", 0) == 0 && text.find("mesh checks") != std::string::npos)) {
      failed.push_back(text);
    }
  }
  return failed;
}

}  // namespace diefill::cfd
