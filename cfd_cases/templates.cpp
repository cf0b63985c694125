#include "cfd_cases/templates.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "io/atomic_write.hpp"

namespace diefill::cfd {

namespace fs = std::filesystem;

namespace {

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file.string() + ": cannot read this case template.");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

fs::path executable_dir() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : self.parent_path();
}

}  // namespace

fs::path templates_dir() {
  if (const char* env = std::getenv("DIEFILL_CFD_TEMPLATES"); env && *env) {
    if (!fs::is_directory(env)) {
      throw std::runtime_error(fmt::format("DIEFILL_CFD_TEMPLATES={} is not a folder; point it at cfd_cases/templates.", env));
    }
    return env;
  }
  const fs::path installed = executable_dir() / ".." / "share" / "diefill" / "cfd_templates";
  if (fs::is_directory(installed / "common")) return installed;
  const fs::path source = DIEFILL_CFD_TEMPLATES_DIR;
  if (fs::is_directory(source / "common")) return source;
  throw std::runtime_error(fmt::format("the OpenFOAM case templates are missing (looked in {} and {}); set "
                                       "DIEFILL_CFD_TEMPLATES to the cfd_cases/templates folder.",
                                       installed.string(), source.string()));
}

std::string render(const std::string& text, const Variables& variables, const std::string& origin) {
  std::string out;
  out.reserve(text.size());
  size_t line = 1;
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\n') ++line;
    if (text[i] != '@') {
      out += text[i];
      continue;
    }
    const size_t end = text.find('@', i + 1);
    const std::string name = end == std::string::npos ? "" : text.substr(i + 1, end - i - 1);
    const bool is_name = !name.empty() && name.find_first_not_of("abcdefghijklmnopqrstuvwxyz_0123456789") == std::string::npos;
    if (!is_name) {
      out += text[i];  // a lone '@' is text
      continue;
    }
    const auto it = variables.find(name);
    if (it == variables.end()) {
      throw std::logic_error(fmt::format("{}:{}: the template uses @{}@, which the case writer does not fill.", origin, line, name));
    }
    out += it->second;
    i = end;
  }
  return out;
}

int render_templates(const std::string& model, const fs::path& case_dir, const Variables& variables) {
  const fs::path root = templates_dir();
  if (!fs::is_directory(root / model)) {
    throw std::runtime_error(fmt::format("{}: no templates for model {}.", (root / model).string(), model));
  }
  std::map<fs::path, fs::path> files;  // case-relative path -> template file
  for (const char* layer : {"common", model.c_str()}) {
    for (const auto& entry : fs::recursive_directory_iterator(root / layer)) {
      if (entry.is_regular_file()) files[fs::relative(entry.path(), root / layer)] = entry.path();
    }
  }
  for (const auto& [relative, source] : files) {
    const fs::path target = case_dir / relative;
    fs::create_directories(target.parent_path());
    io::write_file_atomically(target, render(read_text(source), variables, source.string()));
    // Allrun and Allclean stay runnable, as the template files are.
    fs::permissions(target, fs::status(source).permissions(), fs::perm_options::replace);
  }
  return static_cast<int>(files.size());
}

}  // namespace diefill::cfd
