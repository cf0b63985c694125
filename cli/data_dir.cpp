#include "cli/data_dir.hpp"

#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

namespace diefill::cli {

namespace fs = std::filesystem;

namespace {

bool holds_scripts(const fs::path& dir) {
  std::error_code ec;
  return fs::is_regular_file(dir / "scripts" / "plotlib.py", ec) && fs::is_regular_file(dir / "report" / "make_report.py", ec);
}

}  // namespace

fs::path data_dir() {
  std::vector<fs::path> tried;
  if (const char* env = std::getenv("DIEFILL_DATA_DIR"); env && *env) {
    if (holds_scripts(env)) return env;
    throw std::runtime_error(std::string("DIEFILL_DATA_DIR = ") + env +
                             " holds no scripts/plotlib.py and report/make_report.py; unset it or point it at "
                             "PREFIX/share/diefill.");
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "diefill";
    if (holds_scripts(installed)) return installed;
    tried.push_back(installed);
  }
  const fs::path source = DIEFILL_SOURCE_DIR;
  if (holds_scripts(source)) return source;
  tried.push_back(source);
  std::string where;
  for (const fs::path& p : tried) where += (where.empty() ? "" : ", ") + p.string();
  throw std::runtime_error("cannot find diefill's plot scripts and report generator (looked in " + where +
                           "); install diefill (cmake --install) or set DIEFILL_DATA_DIR.");
}

}  // namespace diefill::cli
