#include "compare/dump_table.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace diefill::compare {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void bad(const fs::path& file, const std::string& what) {
  throw std::runtime_error(fmt::format("{}: {}", file.string(), what));
}

// The next line, or a "truncated" error saying what was expected.
std::string next_line(std::istream& in, const fs::path& file, const std::string& expected) {
  std::string line;
  if (!std::getline(in, line))
    bad(file, "truncated: the file ends where " + expected + " should be (an engine killed while writing?)");
  return line;
}

std::vector<std::string> words(const std::string& line) {
  std::istringstream s(line);
  std::vector<std::string> w;
  for (std::string word; s >> word;) w.push_back(word);
  return w;
}

// "ITEM: <what>..." with its words after the item's name.
std::vector<std::string> item(std::istream& in, const fs::path& file, const std::string& what) {
  const std::string line = next_line(in, file, "ITEM: " + what);
  if (!line.starts_with("ITEM: " + what))
    bad(file, fmt::format("not a LAMMPS/LIGGGHTS dump: '{}' where ITEM: {} should be", line, what));
  return words(line.substr(6 + what.size()));
}

long whole_number(const std::string& line, const fs::path& file, const std::string& what) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(line.c_str(), &end, 10);
  if (end == line.c_str() || errno != 0 || !words(end).empty() || v < 0)
    bad(file, fmt::format("{} '{}' is not a whole number", what, line));
  return v;
}

}  // namespace

int DumpTable::find(const std::string& name) const {
  const auto it = std::find(columns.begin(), columns.end(), name);
  return it == columns.end() ? -1 : static_cast<int>(it - columns.begin());
}

int DumpTable::column(const std::string& name, const std::string& needed) const {
  const int k = find(name);
  if (k < 0) {
    bad(file, fmt::format("no column '{}' (the dump has: {}; needed: {}). Write the dump with the lines of "
                          "engines/dump_commands (diefill export does).",
                          name, fmt::join(columns, " "), needed));
  }
  return k;
}

DumpTable read_dump_table(const fs::path& file) {
  std::ifstream in(file);
  if (!in) bad(file, "cannot be read");
  DumpTable t;
  t.file = file;
  item(in, file, "TIMESTEP");
  t.step = whole_number(next_line(in, file, "the step"), file, "step");
  const auto count_words = item(in, file, "NUMBER OF");
  if (count_words.size() != 1 || (count_words[0] != "ATOMS" && count_words[0] != "ENTRIES")) {
    bad(file, "not a LAMMPS/LIGGGHTS dump: ITEM: NUMBER OF ATOMS or ENTRIES expected");
  }
  const long rows = whole_number(next_line(in, file, "the row count"), file, "row count");
  item(in, file, "BOX BOUNDS");
  for (int d = 0; d < 3; ++d) {
    const auto bounds = words(next_line(in, file, "the box bounds"));
    if (bounds.size() < 2) bad(file, "a box bounds line without two numbers");
    t.box_low[d] = std::strtod(bounds[0].c_str(), nullptr);
    t.box_high[d] = std::strtod(bounds[1].c_str(), nullptr);
  }
  const auto names = item(in, file, count_words[0]);
  t.columns.assign(names.begin(), names.end());
  if (t.columns.empty()) bad(file, "a dump without columns");
  // Read only what the file holds: a count it claims is not trusted for allocation.
  for (long r = 0; r < rows; ++r) {
    std::string line;
    if (!std::getline(in, line)) {
      bad(file, fmt::format("truncated: {} of the {} rows it announces (an engine killed while writing?)", r, rows));
    }
    const char* p = line.c_str();
    for (std::size_t c = 0; c < t.columns.size(); ++c) {
      char* end = nullptr;
      const double v = std::strtod(p, &end);
      if (end == p) {
        bad(file, fmt::format("truncated or damaged: row {} has {} of its {} numbers", r + 1, c, t.columns.size()));
      }
      if (!std::isfinite(v))
        bad(file, fmt::format("row {}, column {}: {} is not a finite number", r + 1, t.columns[c], v));
      t.values.push_back(v);
      p = end;
    }
    if (!words(p).empty())
      bad(file, fmt::format("row {} has more numbers than its {} columns", r + 1, t.columns.size()));
  }
  return t;
}

}  // namespace diefill::compare
