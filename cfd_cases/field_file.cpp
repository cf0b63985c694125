#include "cfd_cases/field_file.hpp"

#include <fmt/format.h>

#include <cctype>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace diefill::cfd {

namespace fs = std::filesystem;

namespace {

// The text after "internalField", and the field file's text for messages.
struct Source {
  std::string text;
  size_t at = 0;
  fs::path file;

  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error(fmt::format("{}: {}", file.string(), what));
  }
  void skip_space() {
    while (at < text.size() && std::isspace(static_cast<unsigned char>(text[at]))) ++at;
  }
  std::string word() {
    skip_space();
    const size_t begin = at;
    while (at < text.size() && !std::isspace(static_cast<unsigned char>(text[at])) && text[at] != '(' && text[at] != ';') ++at;
    return text.substr(begin, at - begin);
  }
  double number() {
    skip_space();
    const char* begin = text.c_str() + at;
    char* end = nullptr;
    const double v = std::strtod(begin, &end);
    if (end == begin) fail(fmt::format("expected a number at offset {}.", at));
    at += static_cast<size_t>(end - begin);
    return v;
  }
  void expect(char c) {
    skip_space();
    if (at >= text.size() || text[at] != c) fail(fmt::format("expected '{}' at offset {}.", c, at));
    ++at;
  }
};

Source open_field(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file.string() + ": no such field file (was the case run to this time?).");
  std::stringstream buffer;
  buffer << in.rdbuf();
  Source s{buffer.str(), 0, file};
  const size_t at = s.text.find("internalField");
  if (at == std::string::npos) s.fail("no internalField entry.");
  s.at = at + std::string("internalField").size();
  return s;
}

template <typename Value, typename ReadOne>
std::vector<Value> read_field(const fs::path& file, size_t cells, ReadOne read_one) {
  Source s = open_field(file);
  const std::string kind = s.word();
  if (kind == "uniform") {
    if (cells == 0) s.fail("the field is uniform; give the cell count to expand it.");
    return std::vector<Value>(cells, read_one(s));
  }
  if (kind != "nonuniform") s.fail("internalField is neither uniform nor nonuniform.");
  s.word();  // List<scalar> or List<vector>
  const double count = s.number();
  std::vector<Value> values;
  values.reserve(static_cast<size_t>(count));
  s.expect('(');
  for (long i = 0; i < static_cast<long>(count); ++i) values.push_back(read_one(s));
  s.expect(')');
  if (cells != 0 && values.size() != cells) {
    s.fail(fmt::format("holds {} cell values, expected {}.", values.size(), cells));
  }
  return values;
}

}  // namespace

std::vector<double> read_scalar_field(const fs::path& file, size_t cells) {
  return read_field<double>(file, cells, [](Source& s) { return s.number(); });
}

std::vector<std::array<double, 3>> read_vector_field(const fs::path& file, size_t cells) {
  return read_field<std::array<double, 3>>(file, cells, [](Source& s) {
    s.expect('(');
    std::array<double, 3> v{s.number(), s.number(), s.number()};
    s.expect(')');
    return v;
  });
}

double volume_integral(const fs::path& case_dir, const std::string& time, const std::string& field) {
  const std::vector<double> volumes = read_scalar_field(case_dir / "0" / "V");
  const std::vector<double> values = read_scalar_field(case_dir / time / field, volumes.size());
  double sum = 0.0;
  for (size_t i = 0; i < volumes.size(); ++i) sum += values[i] * volumes[i];
  return sum;
}

}  // namespace diefill::cfd
