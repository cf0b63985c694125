#pragma once
// One snapshot of a LAMMPS/LIGGGHTS text dump (dump custom or dump local):
// its step, its box and its table of numbers, checked whole. The format:
//   ITEM: TIMESTEP / step / ITEM: NUMBER OF ATOMS|ENTRIES / n /
//   ITEM: BOX BOUNDS ... / three lines / ITEM: ATOMS|ENTRIES names / n rows.

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace diefill::compare {

struct DumpTable {
  std::filesystem::path file;
  long step = 0;
  std::array<double, 3> box_low{}, box_high{};
  std::vector<std::string> columns;
  std::vector<double> values;  // rows x columns, row by row

  std::size_t rows() const { return columns.empty() ? 0 : values.size() / columns.size(); }
  double at(std::size_t row, int column) const {
    return values[row * columns.size() + static_cast<std::size_t>(column)];
  }
  // The column's index; throws naming it, the file and `needed` (what the reader takes).
  int column(const std::string& name, const std::string& needed) const;
  // The column's index, or -1.
  int find(const std::string& name) const;
};

// Reads the first snapshot of `file`. Throws std::runtime_error naming the file:
// unreadable, not a dump, truncated (fewer rows or numbers than it says), a
// value that is not a finite number.
DumpTable read_dump_table(const std::filesystem::path& file);

}  // namespace diefill::compare
