// A LAMMPS or LIGGGHTS data file of atom_style sphere or granular, as the
// read_data command reads it: the first line is a title and skipped; '#'
// starts a comment; header lines give a count or bounds before their keyword
// ("100 atoms", "-0.5 0.5 xlo xhi"); the first other line begins the body,
// whose sections are a keyword line, one skipped line, then one line per item.
// Atoms: atom-ID atom-type diameter density x y z [ix iy iz];
// Velocities: atom-ID vx vy vz wx wy wz.
#include <fmt/format.h>

#include <array>
#include <charconv>
#include <optional>
#include <sstream>
#include <unordered_map>

#include "geometry/initial_state.hpp"

namespace diefill::geometry {

namespace {

struct Line {
  long number = 0;                 // 1-based, for messages
  std::vector<std::string> words;  // comment removed
};

std::vector<Line> lines_of(const std::string& text) {
  std::vector<Line> lines;
  std::istringstream in(text);
  std::string raw;
  for (long number = 1; std::getline(in, raw); ++number) {
    const auto hash = raw.find('#');
    std::istringstream words(raw.substr(0, hash));
    Line line{number, {}};
    for (std::string w; words >> w;) line.words.push_back(w);
    lines.push_back(std::move(line));
  }
  return lines;
}

std::string joined(const std::vector<std::string>& words, std::size_t from = 0) {
  std::string out;
  for (std::size_t i = from; i < words.size(); ++i) out += (out.empty() ? "" : " ") + words[i];
  return out;
}

class Reader {
 public:
  Reader(const std::filesystem::path& file, std::vector<Line> lines) : file_(file), lines_(std::move(lines)) {}

  InitialState read() {
    std::size_t i = 1;  // the title line is skipped
    for (; i < lines_.size(); ++i) {
      if (lines_[i].words.empty()) continue;
      if (!is_number(lines_[i].words.front())) break;
      read_header(lines_[i]);
    }
    for (; i < lines_.size();) {
      if (lines_[i].words.empty()) {
        ++i;
        continue;
      }
      i = read_section(i);
    }
    if (!atoms_) fail(0, "has no Atoms section");
    InitialState state;
    state.format = "LAMMPS data file";
    for (const std::int64_t id : order_) state.particles.push_back(particles_.at(id));
    return state;
  }

 private:
  [[noreturn]] void fail(long line, const std::string& what) const {
    throw InitialStateError(line > 0 ? fmt::format("{}:{}: {}", file_.string(), line, what)
                                     : fmt::format("{}: {}", file_.string(), what));
  }

  static bool is_number(const std::string& w) {
    double v = 0.0;
    const auto [end, ec] = std::from_chars(w.data(), w.data() + w.size(), v);
    return ec == std::errc() && end == w.data() + w.size();
  }
  double number(const Line& l, std::size_t k, const char* what) const {
    const std::string& w = l.words[k];
    double v = 0.0;
    const auto [end, ec] = std::from_chars(w.data(), w.data() + w.size(), v);
    if (ec != std::errc() || end != w.data() + w.size())
      fail(l.number, fmt::format("{} \"{}\" is not a number", what, w));
    return v;
  }
  std::int64_t integer(const Line& l, std::size_t k, const char* what) const {
    const std::string& w = l.words[k];
    std::int64_t v = 0;
    const auto [end, ec] = std::from_chars(w.data(), w.data() + w.size(), v);
    if (ec != std::errc() || end != w.data() + w.size()) {
      fail(l.number, fmt::format("{} \"{}\" is not a whole number", what, w));
    }
    return v;
  }

  // "N atoms", "N atom types", "lo hi xlo xhi" and the like; other header
  // lines (bonds, tilt factors) say nothing a bed of spheres needs.
  void read_header(const Line& l) {
    std::size_t numbers = 0;
    while (numbers < l.words.size() && is_number(l.words[numbers])) ++numbers;
    const std::string keyword = joined(l.words, numbers);
    if (keyword == "atoms" || keyword == "atom types") {
      if (numbers != 1) fail(l.number, "write it as \"N " + keyword + "\"");
      const std::int64_t n = integer(l, 0, "the count");
      if (n < 0) fail(l.number, "a count must not be negative");
      (keyword == "atoms" ? atom_count_ : type_count_) = n;
    }
    for (int axis = 0; axis < 3; ++axis) {
      if (keyword == fmt::format("{0}lo {0}hi", "xyz"[axis])) {
        if (numbers != 2) fail(l.number, fmt::format("write it as \"lo hi {}\"", keyword));
        box_[axis] = {number(l, 0, "lo"), number(l, 1, "hi")};
      }
    }
  }

  // Reads the section whose keyword is on line i; returns the line after it.
  std::size_t read_section(std::size_t i) {
    const Line& head = lines_[i];
    const std::string name = joined(head.words);
    std::int64_t items = 0;
    if (name == "Atoms" || name == "Velocities") {
      items = atom_count_;
    } else if (name == "Masses" || name == "Pair Coeffs") {
      items = type_count_;
    } else if (name == "PairIJ Coeffs") {
      items = type_count_ * (type_count_ + 1) / 2;
    } else {
      fail(head.number, fmt::format("\"{}\" is neither a header line (a number before its keyword, as \"100 "
                                    "atoms\") nor a section DieFill reads (Atoms, Velocities; Masses, Pair Coeffs "
                                    "and PairIJ Coeffs are skipped): is this a LAMMPS data file of atom_style "
                                    "sphere or granular?",
                                    joined(head.words)));
    }
    if (name == "Atoms" && atoms_) fail(head.number, "a second Atoms section");
    if (name == "Velocities" && !atoms_) fail(head.number, "the Velocities section must come after the Atoms section");
    if (items == 0)
      fail(head.number, fmt::format("a {} section, but the header gives no count for it (\"N atoms\" "
                                    "or \"N atom types\")",
                                    name));
    const std::size_t first = i + 2;  // the line after the keyword is skipped
    if (first + static_cast<std::size_t>(items) > lines_.size()) {
      fail(head.number, fmt::format("the {} section ends early: the header promises {} lines, the file has {} after it",
                                    name, items, lines_.size() > first ? lines_.size() - first : 0));
    }
    for (std::size_t k = first; k < first + static_cast<std::size_t>(items); ++k) {
      if (name == "Atoms") read_atom(lines_[k]);
      if (name == "Velocities") read_velocity(lines_[k]);
    }
    if (name == "Atoms") atoms_ = true;
    return first + static_cast<std::size_t>(items);
  }

  void read_atom(const Line& l) {
    const std::size_t n = l.words.size();
    if (n != 7 && n != 10) {
      fail(l.number, fmt::format("an Atoms line of atom_style sphere or granular has 7 columns (atom-ID atom-type "
                                 "diameter density x y z) or 10 (with the image flags ix iy iz); this one has {}",
                                 n));
    }
    if (image_flags_ && *image_flags_ != (n == 10)) {
      fail(l.number, "image flags on some Atoms lines only: give them on every line or on none");
    }
    image_flags_ = n == 10;
    InitialParticle p;
    p.id = integer(l, 0, "the atom-ID");
    (void)integer(l, 1, "the atom-type");
    const double diameter = number(l, 2, "the diameter");
    if (!(diameter > 0.0))
      fail(l.number, fmt::format("atom {} has diameter {}; a particle's must be > 0", p.id, diameter));
    p.radius = 0.5 * diameter;
    (void)number(l, 3, "the density");  // masses come from powder.density
    for (int axis = 0; axis < 3; ++axis) {
      p.position[axis] = number(l, 4 + axis, "a coordinate");
      // An image flag n puts the atom n box lengths along that axis.
      if (n == 10)
        p.position[axis] +=
            static_cast<double>(integer(l, 7 + axis, "an image flag")) * (box_[axis][1] - box_[axis][0]);
    }
    if (!particles_.emplace(p.id, p).second) fail(l.number, fmt::format("atom-ID {} appears twice in Atoms", p.id));
    order_.push_back(p.id);
  }

  void read_velocity(const Line& l) {
    if (l.words.size() != 7) {
      fail(l.number, fmt::format("a Velocities line of atom_style sphere or granular has 7 columns (atom-ID vx vy vz "
                                 "wx wy wz); this one has {}",
                                 l.words.size()));
    }
    const std::int64_t id = integer(l, 0, "the atom-ID");
    const auto p = particles_.find(id);
    if (p == particles_.end()) fail(l.number, fmt::format("a velocity for atom-ID {}, which Atoms does not list", id));
    if (!with_velocity_.emplace(id, true).second) fail(l.number, fmt::format("a second velocity for atom-ID {}", id));
    for (int axis = 0; axis < 3; ++axis) {
      p->second.velocity[axis] = number(l, 1 + axis, "a velocity");
      p->second.spin[axis] = number(l, 4 + axis, "an angular velocity");
    }
  }

  std::filesystem::path file_;
  std::vector<Line> lines_;
  std::int64_t atom_count_ = 0, type_count_ = 0;
  std::array<std::array<double, 2>, 3> box_{{{-0.5, 0.5}, {-0.5, 0.5}, {-0.5, 0.5}}};  // read_data's defaults
  bool atoms_ = false;
  std::optional<bool> image_flags_;
  std::unordered_map<std::int64_t, InitialParticle> particles_;
  std::unordered_map<std::int64_t, bool> with_velocity_;
  std::vector<std::int64_t> order_;  // file order
};

}  // namespace

InitialState read_lammps_data(const std::filesystem::path& file, const std::string& text) {
  return Reader(file, lines_of(text)).read();
}

}  // namespace diefill::geometry
