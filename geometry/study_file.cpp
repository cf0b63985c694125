#include "geometry/study_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <cctype>
#include <cstring>
#include <cmath>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <toml++/toml.h>

namespace diefill {

namespace {

// ---------------------------------------------------------------------------
// Checked reading of one TOML table: every key is looked up through a
// Section, which remembers which keys it knows so that finish() can reject
// the ones it does not (a typo must not be ignored).
// ---------------------------------------------------------------------------

struct Context {
  std::string file;
  std::set<std::string> overridden;  // dotted keys that came from --set
};

std::string node_text(const toml::node& node) {
  // Shortest text that reads back to the same double, as the user typed it.
  if (node.is_floating_point()) return fmt::format("{}", *node.value<double>());
  std::ostringstream out;
  node.visit([&](auto&& n) { out << n; });
  // Arrays and tables on one line, cut short: the line number points at the rest.
  std::string text;
  for (char c : out.str()) {
    if (c == '\n') c = ' ';
    if (c == ' ' && !text.empty() && text.back() == ' ') continue;
    text += c;
  }
  return text.size() > 60 ? text.substr(0, 57) + "..." : text;
}

size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1] ? 1 : 0)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

class Section {
 public:
  Section(const toml::table& table, std::string path, const Context& context)
      : table_(table), path_(std::move(path)), context_(context) {}

  std::string key_path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

  // "file:line:column" of a node, or where an override came from.
  std::string where(const toml::node* node, const std::string& key) const {
    if (node && node->source().begin.line > 0) {
      return fmt::format("{}:{}:{}", context_.file, node->source().begin.line, node->source().begin.column);
    }
    if (context_.overridden.count(key_path(key))) return context_.file + " (--set " + key_path(key) + ")";
    return context_.file;
  }

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    const toml::node* node = table_.get(key);
    if (node) {
      throw StudyError(fmt::format("{}: {} = {}: {}", where(node, key), key_path(key), node_text(*node), what));
    }
    throw StudyError(fmt::format("{}: {}: {}", where(&table_, key), key_path(key), what));
  }

  [[noreturn]] void fail_section(const std::string& what) const {
    throw StudyError(fmt::format("{}: [{}]: {}", where(&table_, ""), path_, what));
  }

  // A required key is absent: a near-miss spelling in the file is the likelier
  // mistake, so name that first.
  [[noreturn]] void fail_missing(const std::string& key, const std::string& allowed) const {
    for (auto&& [k, v] : table_) {
      const std::string present(k.str());
      const bool known = std::find(known_.begin(), known_.end(), present) != known_.end();
      if (!known && present != key && edit_distance(present, key) <= 2) {
        throw StudyError(fmt::format("{}: unknown key {}. Did you mean '{}'?", where(&v, present),
                                     key_path(present), key));
      }
    }
    fail(key, "missing; it is required (" + allowed + ").");
  }

  const toml::node* find(const std::string& key) {
    known_.push_back(key);
    return table_.get(key);
  }
  bool has(const std::string& key) {
    return find(key) != nullptr;
  }

  using Check = std::function<bool(double)>;

  double number(const std::string& key, std::optional<double> fallback, const Check& ok,
                const std::string& allowed) {
    const toml::node* node = find(key);
    if (!node) {
      if (!fallback) fail_missing(key, allowed);
      return *fallback;
    }
    if (!node->is_number()) fail(key, "must be a number (" + allowed + ").");
    const double v = node->is_integer() ? static_cast<double>(*node->value<int64_t>()) : *node->value<double>();
    if (!std::isfinite(v)) fail(key, "must be a finite number (" + allowed + ").");
    if (!ok(v)) fail(key, "out of range: " + allowed + ".");
    return v;
  }

  long integer(const std::string& key, std::optional<long> fallback, long min, long max,
               const std::string& allowed) {
    const toml::node* node = find(key);
    if (!node) {
      if (!fallback) fail_missing(key, allowed);
      return *fallback;
    }
    // A whole number written as a float (1e3, 200.0) is that number.
    const bool whole_float = node->is_floating_point() && std::isfinite(*node->value<double>()) &&
                             std::floor(*node->value<double>()) == *node->value<double>() &&
                             std::abs(*node->value<double>()) < 9.0e18;
    if (!node->is_integer() && !whole_float) fail(key, "must be a whole number (" + allowed + ").");
    const int64_t v = node->is_integer() ? *node->value<int64_t>() : static_cast<int64_t>(*node->value<double>());
    if (v < min) fail(key, "out of range: " + allowed + ".");
    if (v > max) fail(key, fmt::format("out of range: {}, at most {}.", allowed, max));
    return static_cast<long>(v);
  }

  bool boolean(const std::string& key, bool fallback) {
    const toml::node* node = find(key);
    if (!node) return fallback;
    if (!node->is_boolean()) fail(key, "must be true or false.");
    return *node->value<bool>();
  }

  std::string text(const std::string& key, std::optional<std::string> fallback) {
    const toml::node* node = find(key);
    if (!node) {
      if (!fallback) fail_missing(key, "a string");
      return *fallback;
    }
    if (!node->is_string()) fail(key, "must be a string in quotes.");
    return *node->value<std::string>();
  }

  std::string choice(const std::string& key, const std::string& fallback,
                     const std::vector<std::string>& allowed) {
    const std::string v = text(key, fallback);
    if (std::find(allowed.begin(), allowed.end(), v) == allowed.end()) {
      fail(key, "unknown value; allowed: " + fmt::format("{}", fmt::join(allowed, ", ")) + ".");
    }
    return v;
  }

  // A point written as [x, y].
  Vec2 point(const toml::node& node, const std::string& key, const std::string& what) const {
    const toml::array* a = node.as_array();
    if (!a || a->size() != 2 || !(*a)[0].is_number() || !(*a)[1].is_number()) {
      fail(key, what + " must be a point [x, y] of two numbers in metres.");
    }
    auto get = [&](size_t i) {
      const toml::node& n = (*a)[i];
      return n.is_integer() ? static_cast<double>(*n.value<int64_t>()) : *n.value<double>();
    };
    const Vec2 p(get(0), get(1));
    if (!std::isfinite(p.x()) || !std::isfinite(p.y())) fail(key, what + " must be finite.");
    return p;
  }

  const toml::array& array(const std::string& key) {
    const toml::node* node = find(key);
    if (!node) fail_missing(key, "an array");
    if (!node->is_array()) fail(key, "must be an array [ ... ].");
    return *node->as_array();
  }

  // A box written as { min = [x, y], max = [x, y] }.
  Box box(const std::string& key, const std::string& what) {
    const toml::node* node = find(key);
    if (!node) fail_missing(key, what + ", { min = [x, y], max = [x, y] }");
    return box_from(*node, key, what);
  }

  Box box_from(const toml::node& node, const std::string& key, const std::string& what) const {
    const toml::table* t = node.as_table();
    if (!t) fail(key, what + " must be a table { min = [x, y], max = [x, y] }.");
    Section s(*t, key_path(key), context_);
    const toml::node* lo = s.find("min");
    const toml::node* hi = s.find("max");
    if (!lo || !hi) fail(key, what + " needs both min = [x, y] and max = [x, y].");
    Box b{s.point(*lo, "min", "min"), s.point(*hi, "max", "max")};
    s.finish();
    if (!(b.min.x() < b.max.x() && b.min.y() < b.max.y())) {
      fail(key, what + " must have min < max in x and y (a box of positive size).");
    }
    return b;
  }

  // A sub-table; an absent one reads as empty, so that every key takes its default.
  Section section(const std::string& key, bool required = false) {
    const toml::node* node = find(key);
    if (!node) {
      if (required) fail_missing(key, "a section [" + key_path(key) + "]");
      return Section(empty_table(), key_path(key), context_);
    }
    if (!node->is_table()) fail(key, "must be a section (a table).");
    return Section(*node->as_table(), key_path(key), context_);
  }

  // Rejects any key that was never asked for.
  void finish() const {
    for (auto&& [k, v] : table_) {
      const std::string key(k.str());
      if (std::find(known_.begin(), known_.end(), key) != known_.end()) continue;
      std::string hint;
      size_t best = 3;
      for (const std::string& candidate : known_) {
        const size_t d = edit_distance(key, candidate);
        if (d < best) {
          best = d;
          hint = " Did you mean '" + candidate + "'?";
        }
      }
      const std::string allowed =
          known_.empty() ? "none" : fmt::format("{}", fmt::join(known_, ", "));
      const std::string location = where(&v, key);
      throw StudyError(fmt::format("{}: unknown key {}; allowed in {}: {}.{}", location, key_path(key),
                                   path_.empty() ? "the top level" : "[" + path_ + "]", allowed, hint));
    }
  }

  const toml::table& table() const { return table_; }
  const Context& context() const { return context_; }

 private:
  static const toml::table& empty_table() {
    static const toml::table empty;
    return empty;
  }
  const toml::table& table_;
  std::string path_;
  const Context& context_;
  std::vector<std::string> known_;
};

const auto positive = [](double v) { return v > 0.0; };
const auto non_negative = [](double v) { return v >= 0.0; };

// ---------------------------------------------------------------------------
// The sections of a study file.
// ---------------------------------------------------------------------------

std::vector<int> edge_list(Section& die, const std::string& key, int edge_count) {
  std::vector<int> edges;
  if (!die.has(key)) return edges;
  for (const toml::node& n : die.array(key)) {
    if (!n.is_integer()) die.fail(key, "must list edge numbers (edge i runs from corner i to corner i+1).");
    const int64_t e = *n.value<int64_t>();
    if (e < 0 || e >= edge_count) {
      die.fail(key, fmt::format("edge {} does not exist; the outline has edges 0 to {}.", e, edge_count - 1));
    }
    edges.push_back(static_cast<int>(e));
  }
  return edges;
}

Motion read_motion(Section& parent, const std::string& key);

Die read_die(Section die) {
  const toml::array& ring = die.array("outline");
  std::vector<Vec2> corners;
  for (const toml::node& n : ring) corners.push_back(die.point(n, "outline", "each corner of the outline"));
  if (corners.size() < 2 || corners.front() != corners.back()) {
    die.fail("outline", fmt::format("the outline is not closed: the last corner must repeat the first ({}, {}), "
                                    "so that the ring of corners is closed.",
                                    corners.empty() ? 0.0 : corners.front().x(),
                                    corners.empty() ? 0.0 : corners.front().y()));
  }
  corners.pop_back();
  const int edge_count = static_cast<int>(corners.size());

  std::vector<geometry::EdgeKind> kinds(edge_count, geometry::EdgeKind::wall);
  for (int e : edge_list(die, "open_edges", edge_count)) kinds[e] = geometry::EdgeKind::atmosphere;
  for (int e : edge_list(die, "vent_edges", edge_count)) {
    if (kinds[e] != geometry::EdgeKind::wall) die.fail("vent_edges", fmt::format("edge {} is also in open_edges; an edge is one or the other.", e));
    kinds[e] = geometry::EdgeKind::vent;
  }

  Die result;
  try {
    result.outline = geometry::Outline(corners, kinds);
  } catch (const geometry::OutlineError& e) {
    die.fail("outline", e.what());
  }
  if (std::none_of(kinds.begin(), kinds.end(), [](auto k) { return k != geometry::EdgeKind::wall; })) {
    die.fail("open_edges", "the die has no edge open to the atmosphere or vent: list at least one edge in "
                           "open_edges or vent_edges so that air can leave.");
  }
  result.depth = die.number("depth", 0.0, non_negative, "an extrusion depth >= 0 in metres (0: 2D)");
  const bool periodic = die.choice("front_back", "walls", {"walls", "periodic"}) == "periodic";
  if (periodic && result.depth == 0.0) {
    die.fail("front_back", "a periodic front and back needs a 3D die: give die.depth > 0.");
  }
  result.periodic_depth = periodic;
  result.motion = read_motion(die, "motion");

  Section regions = die.section("regions");
  for (auto&& [k, v] : regions.table()) {
    const std::string name(k.str());
    regions.find(name);
    Region r{name, regions.box_from(v, name, "region '" + name + "'")};
    const double inside = result.outline.area_inside(r.box);
    if (inside < r.box.area() * (1.0 - 1e-9)) {
      regions.fail(name, fmt::format("region '{}' reaches outside the die: only {:.4g} of its {:.4g} m^2 lie "
                                     "inside the outline. Move it inside.", name, inside, r.box.area()));
    }
    result.regions.push_back(r);
  }
  regions.finish();
  die.finish();
  return result;
}

// A vector [x, y] in the unit given (a velocity, an amplitude, a direction).
Vec2 vector_from(const Section& s, const toml::node& node, const std::string& key, const std::string& unit) {
  const toml::array* a = node.as_array();
  if (!a || a->size() != 2 || !(*a)[0].is_number() || !(*a)[1].is_number()) {
    s.fail(key, "must be a vector [x, y] of two numbers" + unit + ".");
  }
  auto get = [&](size_t i) {
    const toml::node& n = (*a)[i];
    return n.is_integer() ? static_cast<double>(*n.value<int64_t>()) : *n.value<double>();
  };
  const Vec2 v(get(0), get(1));
  if (!std::isfinite(v.x()) || !std::isfinite(v.y())) s.fail(key, "must be finite.");
  return v;
}

// A prescribed motion, `key` = { kind = ..., ... } (geometry/motion.hpp); only
// the keys of its kind are allowed. Absent: no motion.
Motion read_motion(Section& parent, const std::string& key) {
  Motion m;
  const toml::node* node = parent.find(key);
  if (!node) return m;
  const std::string kinds = "\"legs\", \"stroke\", \"pass\", \"sine\" or \"none\"";
  if (!node->is_table()) parent.fail(key, "must be a table { kind = " + kinds + ", ... }.");
  Section s(*node->as_table(), parent.key_path(key), parent.context());
  if (!s.table().get("kind")) s.fail_missing("kind", kinds);
  const std::string kind = s.choice("kind", "none", {"none", "legs", "stroke", "pass", "sine"});
  if (kind == "none") {
    s.finish();
    return m;
  }
  m.start = s.number("start", 0.0, non_negative, "a start time >= 0 in seconds (at rest before)");
  if (kind == "legs") {
    m.kind = Motion::Kind::legs;
    const toml::array& legs = s.array("legs");
    if (legs.empty()) s.fail("legs", "needs at least one leg { velocity = [vx, vy], duration = s }.");
    for (const toml::node& n : legs) {
      const toml::table* t = n.as_table();
      if (!t) s.fail("legs", "each leg must be a table { velocity = [vx, vy], duration = s }.");
      Section l(*t, s.key_path("legs"), s.context());
      const toml::node* v = l.find("velocity");
      if (!v) l.fail("velocity", "missing; each leg needs velocity = [vx, vy] in m/s and a duration in s.");
      MotionLeg leg;
      leg.velocity = vector_from(l, *v, "velocity", " in m/s");
      leg.duration = l.number("duration", std::nullopt, positive, "a leg duration > 0 in seconds");
      l.finish();
      m.legs.push_back(leg);
    }
  } else if (kind == "stroke" || kind == "pass") {
    // One leg out (pass), or out, an optional pause and back (stroke).
    m.kind = Motion::Kind::legs;
    Vec2 direction(1.0, 0.0);
    if (const toml::node* n = s.find("direction")) direction = vector_from(s, *n, "direction", "");
    if (!(direction.norm() > 0.0)) s.fail("direction", "must be a non-zero direction [x, y].");
    direction /= direction.norm();
    const double speed = s.number("speed", std::nullopt, positive, "a speed > 0 in m/s");
    const double distance = s.number("distance", std::nullopt, positive, "a travel distance > 0 in metres");
    const double duration = distance / speed;
    m.legs.push_back({speed * direction, duration});
    if (kind == "stroke") {
      const double dwell = s.number("dwell", 0.0, non_negative, "a pause >= 0 in seconds at the far end");
      if (dwell > 0.0) m.legs.push_back({Vec2(0.0, 0.0), dwell});
      m.legs.push_back({-speed * direction, duration});
    }
  } else {
    m.kind = Motion::Kind::sine;
    const toml::node* a = s.find("amplitude");
    if (!a) s.fail_missing("amplitude", "an amplitude [ax, ay] in metres");
    m.amplitude = vector_from(s, *a, "amplitude", " in metres");
    if (!(m.amplitude.norm() > 0.0)) s.fail("amplitude", "must not be zero: give [ax, ay] in metres.");
    m.frequency = s.number("frequency", std::nullopt, positive, "a frequency > 0 in Hz");
    m.cycles = s.integer("cycles", 0, 0, 1'000'000'000L, "a whole number of periods >= 0 (0: for ever)");
  }
  s.finish();
  return m;
}

// [dem.walls.NAME]: sets of walls with a motion, appearing and vanishing at given times.
std::vector<WallSet> read_wall_sets(Section w) {
  std::vector<WallSet> sets;
  for (auto&& [k, v] : w.table()) {
    const std::string name(k.str());
    w.find(name);
    if (!v.is_table()) {
      w.fail(name, "each wall set must be a section [dem.walls." + name + "] with segments or box, and a motion.");
    }
    Section ws(*v.as_table(), w.key_path(name), w.context());
    WallSet set;
    set.name = name;
    const bool has_segments = ws.has("segments"), has_box = ws.has("box");
    if (has_segments == has_box) {
      ws.fail_section("give exactly one of segments = [[x0, y0], [x1, y1], ...] (a polyline of walls) and box = "
                      "{ min = [x, y], max = [x, y] } (its sides but the open one, open = \"bottom\" by default).");
    }
    if (has_segments) {
      for (const toml::node& n : ws.array("segments")) {
        set.segments.push_back(ws.point(n, "segments", "each corner of the polyline"));
        if (set.segments.size() > 1 && set.segments[set.segments.size() - 2] == set.segments.back()) {
          ws.fail("segments", "two consecutive corners are equal: every segment needs a positive length.");
        }
      }
      if (set.segments.size() < 2) ws.fail("segments", "needs at least two corners (one segment).");
    } else {
      const Box b = ws.box("box", "the wall box");
      const std::string open = ws.choice("open", "bottom", {"bottom", "top", "left", "right", "none"});
      const Vec2 bl = b.min, br(b.max.x(), b.min.y()), tr = b.max, tl(b.min.x(), b.max.y());
      if (open == "bottom") set.segments = {br, tr, tl, bl};
      if (open == "top") set.segments = {tl, bl, br, tr};
      if (open == "left") set.segments = {bl, br, tr, tl};
      if (open == "right") set.segments = {tr, tl, bl, br};
      if (open == "none") set.segments = {bl, br, tr, tl, bl};
    }
    set.motion = read_motion(ws, "motion");
    set.appear = ws.number("appear", 0.0, non_negative, "a time >= 0 in seconds (no wall before)");
    if (ws.has("vanish")) {
      set.vanish = ws.number("vanish", std::nullopt, [&](double t) { return t > set.appear; },
                             fmt::format("a time in seconds after appear = {}", set.appear));
    }
    ws.finish();
    sets.push_back(std::move(set));
  }
  w.finish();
  return sets;
}

FillMetrics read_metrics(Section s, const Die& die) {
  FillMetrics m;
  std::string names;
  for (const Region& r : die.regions) names += (names.empty() ? "" : ", ") + r.name;
  m.region = s.text("fill_region", "");
  if (!m.region.empty() &&
      std::none_of(die.regions.begin(), die.regions.end(), [&](const Region& r) { return r.name == m.region; })) {
    s.fail("fill_region", "names no region of the die; it has: " + (names.empty() ? "none" : names) + ".");
  }
  m.slow_fill_packing = s.number("slow_fill_packing", 0.0, [](double v) { return v >= 0.0 && v <= 1.0; },
                                 "a solid fraction in [0, 1] (0: no fill ratio)");
  if (m.slow_fill_packing > 0.0 && m.region.empty()) {
    s.fail("slow_fill_packing", "needs fill_region, the region (the die cavity) whose fill it measures.");
  }
  m.map_spacing = s.number("map_spacing", 0.0, non_negative, "a cell size >= 0 in metres (0: 4 radius_max)");
  s.finish();
  return m;
}

// Each contact law's own keys in [powder]: a key of another law is refused.
std::vector<std::string> contact_model_keys(ContactModel model) {
  switch (model) {  // no default: a new ContactModel does not compile until its keys are named
    case ContactModel::linear:
      return {"kn", "ks", "kn_wall", "ks_wall"};
    case ContactModel::hertz_mindlin:
      return {"youngs_modulus", "poisson_ratio", "wall_youngs_modulus", "wall_poisson_ratio"};
  }
  __builtin_unreachable();
}

// The keywords of every value of a model enum, and the value a keyword names
// (one a Section::choice has accepted from those keywords).
template <typename Model, std::size_t n>
std::vector<std::string> keywords(const std::array<Model, n>& all) {
  std::vector<std::string> words;
  for (const Model m : all) words.emplace_back(keyword(m));
  return words;
}

template <typename Model, std::size_t n>
Model model_named(const std::string& word, const std::array<Model, n>& all) {
  for (const Model m : all) {
    if (keyword(m) == word) return m;
  }
  throw std::logic_error("no model has the keyword " + word);  // choice() accepted only the keywords
}

Damping read_damping(Section s, ContactModel law) {
  Damping d;
  d.model = model_named(s.choice("model", "local", keywords(all_damping_models)), all_damping_models);
  d.coefficient = s.number("coefficient", 0.7, [](double v) { return v >= 0.0 && v < 1.0; },
                           "a local damping coefficient in [0, 1) (PFC's default is 0.7)");
  switch (law) {
    case ContactModel::linear:
      // Below e^-2 a linear dashpot that never pulls would have to be overdamped.
      d.restitution = s.number("restitution", 0.5, [](double v) { return v >= 0.14 && v <= 1.0; },
                               "a coefficient of restitution in [0.14, 1] (lower needs an overdamped dashpot)");
      break;
    case ContactModel::hertz_mindlin:
      // The Hertz-Mindlin dashpot (damping ratio sqrt(5/6) |beta| < 0.92) stays underdamped for any e > 0.
      d.restitution = s.number("restitution", 0.5, [](double v) { return v > 0.0 && v <= 1.0; },
                               "a coefficient of restitution in (0, 1] with contact_model = \"hertz_mindlin\"");
      break;
  }
  s.finish();
  return d;
}

Fill read_fill(Section s, const Die& die, const Powder& powder) {
  Fill f;
  f.region = s.box("region", "the fill region");
  const double inside = die.outline.area_inside(f.region);
  if (inside < f.region.area() * (1.0 - 1e-9)) {
    s.fail("region", fmt::format("the fill region reaches outside the die: only {:.4g} of its {:.4g} m^2 lie "
                                 "inside the outline. Move it inside.", inside, f.region.area()));
  }
  const bool has_count = s.has("count"), has_packing = s.has("packing");
  if (has_count == has_packing) {
    s.fail_section("give exactly one of count (number of particles) and packing (area fraction of the fill "
                   "region to cover with particles; a volume fraction in 3D).");
  }
  if (has_count) f.count = static_cast<int>(s.integer("count", std::nullopt, 1, 100'000'000, "a particle count >= 1"));
  // Hexagonal packing of equal disks is the densest a plane can hold; in 3D,
  // the face-centred cubic packing of equal spheres (Kepler).
  const bool in_3d = die.is_3d();
  const double densest = in_3d ? M_PI / (3.0 * std::sqrt(2.0)) : M_PI / (2.0 * std::sqrt(3.0));
  const double fill_size = in_3d ? f.region.area() * die.depth : f.region.area();
  const double particle_size = in_3d ? powder.mean_sphere_volume() : powder.mean_disk_area();
  if (has_packing) {
    f.packing = s.number("packing", std::nullopt, [&](double v) { return v > 0.0 && v <= densest; },
                         in_3d ? fmt::format("a volume fraction in (0, {:.4f}] (face-centred cubic packing)", densest)
                               : fmt::format("an area fraction in (0, {:.4f}] (hexagonal packing)", densest));
    const double count = *f.packing * fill_size / particle_size;
    if (count > 100'000'000.0) {
      s.fail("packing", fmt::format("gives {:.3g} particles of radius {:g}-{:g} m in the fill region, more than the "
                                    "100 million a study may ask for: use larger particles or a smaller region.",
                                    count, powder.radius_min, powder.radius_max));
    }
  }
  if (f.count) {
    const double needed = *f.count * particle_size / fill_size;
    if (needed > densest) {
      s.fail("count", fmt::format("{} particles would fill {:.3f} of the fill region, more than the densest "
                                  "packing of {} ({:.4f}): enlarge the region or lower the count.",
                                  *f.count, needed, in_3d ? "spheres" : "disks", densest));
    }
  }
  s.finish();
  return f;
}

Powder read_powder(Section s, const Die& die) {
  Powder p;
  p.density = s.number("density", std::nullopt, positive, "a solid density > 0 in kg/m^3");
  p.radius_min = s.number("radius_min", std::nullopt, positive, "a radius > 0 in metres");
  p.radius_max = s.number("radius_max", std::nullopt, positive, "a radius > 0 in metres");
  if (p.radius_min > p.radius_max) {
    s.fail("radius_min", fmt::format("is larger than radius_max = {}; radius_min must be <= radius_max.", p.radius_max));
  }
  // The contact law and its own keys; a key of the other law is an error, not ignored.
  const std::string law = s.choice("contact_model", "linear", keywords(all_contact_models));
  p.contact_model = model_named(law, all_contact_models);
  const bool law_given = s.table().get("contact_model") != nullptr;
  for (const ContactModel other : all_contact_models) {
    if (other == p.contact_model) continue;
    for (const std::string& key : contact_model_keys(other)) {
      if (s.has(key)) {
        s.fail(key, fmt::format("applies only to contact_model = \"{}\", and this powder has contact_model = \"{}\"{}: "
                                "remove the key or change contact_model.",
                                keyword(other), law, law_given ? "" : " (the default)"));
      }
    }
  }
  switch (p.contact_model) {  // each law reads its own keys
    case ContactModel::hertz_mindlin: {
      const auto poisson = [](double v) { return v > -1.0 && v < 0.5; };
      p.youngs_modulus =
          s.number("youngs_modulus", std::nullopt, positive,
                   "the particles' Young's modulus > 0 in Pa, required with contact_model = \"hertz_mindlin\"");
      p.poisson_ratio =
          s.number("poisson_ratio", std::nullopt, poisson,
                   "the particles' Poisson ratio in (-1, 0.5), required with contact_model = \"hertz_mindlin\"");
      p.wall_youngs_modulus =
          s.number("wall_youngs_modulus", p.youngs_modulus, positive, "the walls' Young's modulus > 0 in Pa");
      p.wall_poisson_ratio =
          s.number("wall_poisson_ratio", p.poisson_ratio, poisson, "the walls' Poisson ratio in (-1, 0.5)");
      break;
    }
    case ContactModel::linear:
      p.kn = s.number("kn", 1e8, positive, "a normal stiffness > 0 in N/m");
      p.ks = s.number("ks", 1e8, positive, "a shear stiffness > 0 in N/m");
      p.kn_wall = s.number("kn_wall", p.kn, positive, "a normal stiffness > 0 in N/m");
      p.ks_wall = s.number("ks_wall", p.ks, positive, "a shear stiffness > 0 in N/m");
      break;
  }
  p.friction = s.number("friction", 0.1, non_negative, "a friction coefficient >= 0");
  p.wall_friction = s.number("wall_friction", 0.3, non_negative, "a friction coefficient >= 0");
  p.damping = read_damping(s.section("damping"), p.contact_model);
  p.fill = read_fill(s.section("fill", true), die, p);
  s.finish();
  return p;
}

// The fixed step is for the first cycles, while the particles fall towards the
// die. A particle that moves more than its radius in one step can pass a wall
// before its contact is seen, and leave the die. Refused on load (check and dem
// alike) when, within the fixed cycles, the particles can fall onto a solid edge
// below the fill region (a wall or vent edge under it, at the speed of a fall
// from the fill region's top, capped by g times the fixed phase's length) and
// would cross more than the smallest radius in one step there.
void refuse_fixed_step_past_contacts(Section& t, const DemTimeStep& step, const Powder& powder, const Die& die) {
  if (step.fixed_cycles <= 0) return;
  const Box& fill = powder.fill.region;
  double floor = -std::numeric_limits<double>::infinity();  // the highest solid edge under the fill region
  for (const geometry::Edge& e : die.outline.edges()) {
    const bool horizontal = e.a.y() == e.b.y(), solid = e.kind != geometry::EdgeKind::atmosphere;
    const bool under = std::max(e.a.x(), e.b.x()) > fill.min.x() && std::min(e.a.x(), e.b.x()) < fill.max.x();
    if (horizontal && solid && under && e.a.y() <= fill.min.y()) floor = std::max(floor, e.a.y());
  }
  if (!std::isfinite(floor)) return;
  const double phase = step.fixed * static_cast<double>(step.fixed_cycles);  // s
  if (0.5 * standard_gravity * phase * phase < fill.min.y() - floor) return;  // none lands within it
  const double speed = std::min(standard_gravity * phase, std::sqrt(2.0 * standard_gravity * (fill.max.y() - floor)));
  const double move = speed * step.fixed;
  if (move > powder.radius_min) {
    t.fail("fixed", fmt::format(
                        "the step of the first {} cycles (fixed_cycles): particles falling from the fill region land "
                        "on the edge at y = {:g} m within them, at up to {:.3g} m/s, moving {:.3g} m in one step, more "
                        "than the smallest radius {:g} m (powder.radius_min), so a contact could be missed and the "
                        "particle leave the die. Lower dem.time_step.fixed (below {:.3g} s) or "
                        "dem.time_step.fixed_cycles.",
                        step.fixed_cycles, floor, speed, move, powder.radius_min, powder.radius_min / speed));
  }
}

DemSettings read_dem(Section s, const Powder& powder, const Die& die) {
  DemSettings d;
  d.seed = static_cast<unsigned>(s.integer("seed", 1, 0, 4294967295L, "a whole number in [0, 2^32)"));
  d.replicates = static_cast<int>(s.integer("replicates", 1, 1, 32, "a number of DEM runs in [1, 32] (1: no replicates)"));
  d.skin = s.number("skin", 0.0, non_negative, "a Verlet skin >= 0 in metres (0: half the smallest radius)");
  {
    Section t = s.section("time_step");
    d.time_step.fixed = t.number("fixed", 1e-4, positive, "a time step > 0 in seconds");
    d.time_step.fixed_cycles = t.integer("fixed_cycles", 1000, 0, 1'000'000'000'000L, "a cycle count >= 0");
    d.time_step.safety = t.number("safety", 0.8, [](double v) { return v > 0.0 && v <= 1.0; },
                                  "a safety factor in (0, 1] on the critical time step");
    refuse_fixed_step_past_contacts(t, d.time_step, powder, die);
    t.finish();
  }
  {
    Section e = s.section("end");
    d.end.cycles = e.integer("cycles", 0, 0, 1'000'000'000'000L, "a cycle count >= 0 (0: no limit)");
    d.end.time = e.number("time", 0.0, non_negative, "a simulated time >= 0 in seconds (0: no limit)");
    d.end.equilibrium = e.boolean("equilibrium", true);
    d.end.force_ratio = e.number("force_ratio", 1e-3, positive, "a mean unbalanced force ratio > 0");
    d.end.max_force_ratio = e.number("max_force_ratio", 1e-2, positive,
                                     "a largest unbalanced force ratio > 0");
    d.end.kinetic_ratio = e.number("kinetic_ratio", 1e-4, positive, "a kinetic energy ratio > 0");
    d.end.weight_ratio = e.number("weight_ratio", 5e-3, positive,
                                  "a share > 0 of the weight that the walls may leave uncarried");
    d.end.weight_window = e.number("weight_window", 0.05, non_negative,
                                   "a simulated time >= 0 in seconds for which the walls must carry the weight");
    if (d.end.cycles == 0 && d.end.time == 0.0) {
      e.fail_section("give cycles or time (or both) as a limit, so that a run that never settles still ends.");
    }
    e.finish();
  }
  {
    Section m = s.section("measure");
    if (m.has("circles")) {
      for (const toml::node& n : m.array("circles")) {
        const toml::table* t = n.as_table();
        if (!t) m.fail("circles", "each circle must be a table { centre = [x, y], radius = r }.");
        Section c(*t, m.key_path("circles"), m.context());
        const toml::node* centre = c.find("centre");
        if (!centre) c.fail("centre", "missing; each circle needs centre = [x, y] and radius.");
        Circle circle{c.point(*centre, "centre", "centre"), c.number("radius", std::nullopt, positive, "a radius > 0 in metres")};
        c.finish();
        d.measure.circles.push_back(circle);
      }
    }
    if (m.has("pattern")) {
      const toml::node* node = m.find("pattern");
      if (!node->is_table()) m.fail("pattern", "must be a table { region = \"main\", radius = r, spacing = s }.");
      Section c(*node->as_table(), m.key_path("pattern"), m.context());
      CirclePattern pattern;
      pattern.region = c.text("region", std::nullopt);
      pattern.radius = c.number("radius", std::nullopt, positive, "a circle radius > 0 in metres");
      pattern.spacing = c.number("spacing", std::nullopt, positive, "a spacing > 0 in metres");
      c.finish();
      d.measure.pattern = pattern;
    }
    m.finish();
  }
  {
    Section h = s.section("history");
    if (h.has("ids")) {
      for (const toml::node& n : h.array("ids")) {
        if (!n.is_integer() || *n.value<int64_t>() < 0) h.fail("ids", "must list particle ids, whole numbers >= 0.");
        d.history.ids.push_back(static_cast<long>(*n.value<int64_t>()));
      }
    }
    d.history.every = h.integer("every", 0, 0, 1'000'000'000L, "a stride >= 0 (0: none)");
    d.history.interval = h.integer("interval", 100, 1, 1'000'000'000L, "a number of cycles >= 1");
    h.finish();
  }
  {
    Section o = s.section("output");
    d.output.frame_interval = o.number("frame_interval", 0.05, positive, "a simulated time > 0 in seconds");
    d.output.checkpoint_interval = o.number("checkpoint_interval", 0.25, positive, "a simulated time > 0 in seconds");
    d.output.checkpoint_wall_seconds = o.number("checkpoint_wall_seconds", 300.0, positive,
                                                "a wall-clock time > 0 in seconds between checkpoints");
    d.output.vtk = o.boolean("vtk", true);
    d.output.wall_force_interval =
        o.integer("wall_force_interval", 100, 1, 1'000'000'000L, "a number of cycles >= 1 between wall force samples");
    o.finish();
  }
  d.walls = read_wall_sets(s.section("walls"));
  s.finish();
  return d;
}

CfdSettings read_cfd(Section s, const Die& die) {
  CfdSettings c;
  c.models.clear();
  const std::vector<std::string> known{"interfoam", "kinetic", "mixing"};
  if (s.has("models")) {
    for (const toml::node& n : s.array("models")) {
      const auto name = n.value<std::string>();
      if (!name || std::find(known.begin(), known.end(), *name) == known.end()) {
        s.fail("models", "lists an unknown model; allowed: interfoam, kinetic, mixing.");
      }
      if (std::find(c.models.begin(), c.models.end(), *name) != c.models.end()) {
        s.fail("models", "lists " + *name + " twice.");
      }
      c.models.push_back(*name);
    }
    if (c.models.empty()) s.fail("models", "is empty; list at least one of interfoam, kinetic, mixing.");
  } else {
    c.models = {"interfoam"};
  }
  c.cell_size = s.number("cell_size", std::nullopt, positive, "a cell size > 0 in metres");
  c.end_time = s.number("end_time", 1.0, positive, "a simulated time > 0 in seconds");
  c.write_interval = s.number("write_interval", 0.05, [&](double v) { return v > 0.0 && v <= c.end_time; },
                              "a time > 0 and <= end_time in seconds");
  c.max_courant = s.number("max_courant", 0.5, [](double v) { return v > 0.0 && v <= 5.0; },
                           "a Courant number in (0, 5]");
  c.viscosity = s.number("viscosity", 1.0, positive, "a dynamic viscosity > 0 in Pa s");
  // Unset: measured by diefill calibrate on the study's powder.
  const auto fraction = [](double v) { return v > 0.0 && v < 1.0; };
  if (s.has("alpha_max")) c.alpha_max = {s.number("alpha_max", 0.0, fraction, "a packing fraction in (0, 1)"), "study file"};
  if (s.has("bulk_packing")) {
    c.bulk_packing = {s.number("bulk_packing", 0.0, fraction, "a packing fraction in (0, 1)"), "study file"};
  }
  if (s.has("friction_angle")) {
    c.friction_angle = {s.number("friction_angle", 0.0, [](double v) { return v >= 0.0 && v < 90.0; },
                                 "an angle in [0, 90) degrees"),
                        "study file"};
  }
  c.time_step = s.number("time_step", 0.0, [&](double v) { return v >= 0.0 && v <= c.end_time; },
                         "a time step in seconds, 0 (adaptive, limited by max_courant) or fixed in (0, end_time]");
  c.rheology = s.choice("rheology", "newtonian", {"newtonian", "herschel_bulkley"});
  if (s.has("yield_stress")) {
    c.yield_stress = {s.number("yield_stress", 0.0, non_negative, "a yield stress >= 0 in Pa"), "study file"};
  }
  c.flow_index = s.number("flow_index", 1.0, [](double v) { return v > 0.0 && v <= 2.0; },
                          "a power-law index in (0, 2]");
  c.mixing_end_time = s.number("mixing_end_time", 40.0, positive, "a simulated time > 0 in seconds");
  c.stop_at_rest = s.boolean("stop_at_rest", true);
  if (s.has("rest_speed")) c.rest_speed = s.number("rest_speed", 0.0, positive, "an rms powder speed > 0 in m/s");
  c.rest_window = s.number("rest_window", 0.1, positive, "a time > 0 in seconds to average the powder's speed over");
  if (s.has("rest_after")) {
    c.rest_after = s.number("rest_after", 0.0, [&](double v) { return v >= 0.0 && v < c.end_time; },
                            "a time >= 0 and below end_time in seconds");
  }
  if (s.has("fill_region")) {
    c.fill_region = s.box("fill_region", "the CFD start region");
    const double inside = die.outline.area_inside(*c.fill_region);
    if (inside < c.fill_region->area() * (1.0 - 1e-9)) {
      s.fail("fill_region", fmt::format("the CFD start region reaches outside the die: only {:.4g} of its {:.4g} m^2 "
                                        "lie inside the outline. Move it inside.", inside, c.fill_region->area()));
    }
  }
  s.finish();
  return c;
}

CompareSettings read_compare(Section s, const Die& die) {
  CompareSettings c;
  c.spacing = s.number("spacing", 0.0, non_negative, "a grid spacing >= 0 in metres (0: the CFD cell size)");
  auto known_region = [&](const std::string& name) {
    return std::any_of(die.regions.begin(), die.regions.end(), [&](const Region& r) { return r.name == name; });
  };
  std::string names;
  for (const Region& r : die.regions) names += (names.empty() ? "" : ", ") + r.name;
  // The default names the thesis dies' main section; a die without one profiles its whole width.
  c.profile_region = s.text("profile_region", "main");
  if (s.has("profile_region") && !known_region(c.profile_region)) {
    s.fail("profile_region", "names no region of the die; it has: " + (names.empty() ? "none" : names) + ".");
  }
  if (s.has("die_regions")) {
    for (const toml::node& n : s.array("die_regions")) {
      const auto name = n.value<std::string>();
      if (!name || !known_region(*name)) {
        s.fail("die_regions", "must list regions of the die; it has: " + (names.empty() ? "none" : names) + ".");
      }
      c.die_regions.push_back(*name);
    }
  }
  c.density_margin = s.number("density_margin", 0.02, [](double v) { return v > 0.0 && v < 1.0; },
                              "a relative tolerance in (0, 1), e.g. 0.02 for 2 %");
  s.finish();
  return c;
}

// What the [dem] section names must exist in the die and the fill.
void check_dem_against_die(const Study& study, const Context& context) {
  const auto& measure = study.dem.measure;
  if (study.die.periodic_depth) {
    // Nearest images are unique only while a contact's reach is under half the period.
    const double thinnest = 2.0 * (2.0 * study.powder.radius_max + study.dem_skin());
    if (!(study.die.depth > thinnest)) {
      throw StudyError(fmt::format("{}: die.depth = {}: too thin for a periodic die with particles of radius up to {} "
                                   "m and a skin of {} m; it must exceed 2 (2 r_max + skin) = {} m, or use "
                                   "front_back = \"walls\".",
                                   context.file, study.die.depth, study.powder.radius_max, study.dem_skin(), thinnest));
    }
  }
  if (study.die.is_3d()) {
    // In 3D each circle is a sphere at half the depth: it must fit in the depth.
    const double depth = study.die.depth;
    const double largest = std::max(measure.pattern ? measure.pattern->radius : 0.0,
                                    measure.circles.empty() ? 0.0
                                    : std::max_element(measure.circles.begin(), measure.circles.end(),
                                                       [](const Circle& a, const Circle& b) { return a.radius < b.radius; })->radius);
    if (largest > 0.5 * depth) {
      throw StudyError(fmt::format("{}: dem.measure: a measurement radius of {} m does not fit in the die's depth of "
                                   "{} m; in 3D a circle is a sphere centred at half the depth, so its radius must "
                                   "be at most {} m.", context.file, largest, depth, 0.5 * depth));
    }
  }
  for (const Circle& c : measure.circles) {
    const Box bounds{c.centre - Vec2(c.radius, c.radius), c.centre + Vec2(c.radius, c.radius)};
    if (study.die.outline.area_inside(bounds) < bounds.area() * (1.0 - 1e-9)) {
      throw StudyError(fmt::format("{}: dem.measure.circles: the circle at ({}, {}) of radius {} reaches outside the "
                                   "die; a measurement circle must lie wholly inside it.",
                                   context.file, c.centre.x(), c.centre.y(), c.radius));
    }
  }
  if (measure.pattern) {
    const Region* region = study.region(measure.pattern->region);
    if (!region) {
      std::string names;
      for (const Region& r : study.die.regions) names += (names.empty() ? "" : ", ") + r.name;
      throw StudyError(fmt::format("{}: dem.measure.pattern.region = \"{}\": no such region; the die has: {}.",
                                   context.file, measure.pattern->region, names.empty() ? "none" : names));
    }
    if (study.measurement_circles().size() == measure.circles.size()) {
      throw StudyError(fmt::format("{}: dem.measure.pattern: no circle of radius {} fits in region '{}'; use a "
                                   "smaller radius.", context.file, measure.pattern->radius, region->name));
    }
  }
  const long count = study.particle_count();
  for (long id : study.dem.history.ids) {
    if (id >= count) {
      throw StudyError(fmt::format("{}: dem.history.ids: particle {} does not exist; ids run from 0 to {}.",
                                   context.file, id, count - 1));
    }
  }
}

// Wall sets at rest lie within the outline's bounding box (a unit slip, mm
// for m, would put them far outside the die).
void check_wall_sets(const Study& study, const Context& context) {
  const Box bounds = study.die.outline.bounding_box();
  const double slack = 1e-9 * (bounds.width() + bounds.height());
  for (const WallSet& set : study.dem.walls) {
    for (const Vec2& c : set.segments) {
      if (c.x() < bounds.min.x() - slack || c.x() > bounds.max.x() + slack || c.y() < bounds.min.y() - slack ||
          c.y() > bounds.max.y() + slack) {
        throw StudyError(fmt::format("{}: dem.walls.{}: the corner ({}, {}) lies outside the die's outline, whose "
                                     "bounding box is [{}, {}] x [{}, {}] m; wall sets move inside the outline (make "
                                     "the outline the whole domain the walls travel over).",
                                     context.file, set.name, c.x(), c.y(), bounds.min.x(), bounds.max.x(),
                                     bounds.min.y(), bounds.max.y()));
      }
    }
  }
}

// Applies one override to the raw table, creating sections as needed.
void apply_override(toml::table& root, const Override& o, const std::string& file) {
  std::vector<std::string> parts;
  std::stringstream ss(o.key);
  for (std::string part; std::getline(ss, part, '.');) {
    if (part.empty()) throw StudyError(file + ": --set " + o.key + ": the key has an empty part; write it as section.key.");
    parts.push_back(part);
  }
  if (parts.empty()) throw StudyError(file + ": --set needs a key, as in --set powder.friction=0.2.");
  toml::table* t = &root;
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    toml::node* n = t->get(parts[i]);
    if (!n) {
      t->insert(parts[i], toml::table{});
      n = t->get(parts[i]);
    }
    if (!n->is_table()) throw StudyError(file + ": --set " + o.key + ": " + parts[i] + " is a value, not a section.");
    t = n->as_table();
  }
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + o.value);
  } catch (const toml::parse_error&) {
    parsed = toml::table{{"v", o.value}};  // a bare word: take it as a string
  }
  t->insert_or_assign(parts.back(), *parsed.get("v"));
}

}  // namespace

// ---------------------------------------------------------------------------

double Powder::mean_disk_area() const {
  // E[r^2] for r uniform in [a, b] is (a^2 + ab + b^2) / 3.
  const double a = radius_min, b = radius_max;
  return M_PI * (a * a + a * b + b * b) / 3.0;
}

double Powder::mean_sphere_volume() const {
  // E[r^3] for r uniform in [a, b] is (a + b)(a^2 + b^2) / 4.
  const double a = radius_min, b = radius_max;
  return 4.0 / 3.0 * M_PI * (a + b) * (a * a + b * b) / 4.0;
}

int Powder::particle_count(double depth) const {
  if (fill.count) return *fill.count;
  const double packing = fill.packing.value_or(0.0);
  if (depth > 0.0) return static_cast<int>(std::floor(packing * fill.region.area() * depth / mean_sphere_volume()));
  return static_cast<int>(std::floor(packing * fill.region.area() / mean_disk_area()));
}

double Study::dem_rest_speed() const {
  // Radii uniform in [a, b]: r_m = E[r^(k+1)] / E[r^k], k = 2 (disks) or 3 (spheres).
  const double a = powder.radius_min, b = powder.radius_max;
  const int k = die.is_3d() ? 3 : 2;
  auto moment = [&](int n) { return b > a ? (std::pow(b, n + 1) - std::pow(a, n + 1)) / ((n + 1) * (b - a)) : std::pow(a, n); };
  const double mass_mean_radius = moment(k + 1) / moment(k);
  return std::sqrt(2.0 * dem.end.kinetic_ratio * standard_gravity * mass_mean_radius);
}

double Study::solid_area() const {
  if (die.is_3d()) return particle_count() * powder.mean_sphere_volume() / die.depth;
  return particle_count() * powder.mean_disk_area();
}

const Region* Study::region(const std::string& wanted) const {
  for (const Region& r : die.regions) {
    if (r.name == wanted) return &r;
  }
  return nullptr;
}

std::vector<Circle> Study::measurement_circles() const {
  std::vector<Circle> circles = dem.measure.circles;
  if (!dem.measure.pattern) return circles;
  const CirclePattern& p = *dem.measure.pattern;
  const Region* r = region(p.region);
  if (!r) return circles;
  // Centres from one radius inside the region's corner, `spacing` apart, each circle wholly inside.
  const double slack = 1e-12 * (r->box.width() + r->box.height());
  for (double y = r->box.min.y() + p.radius; y <= r->box.max.y() - p.radius + slack; y += p.spacing) {
    for (double x = r->box.min.x() + p.radius; x <= r->box.max.x() - p.radius + slack; x += p.spacing) {
      circles.push_back({{x, y}, p.radius});
    }
  }
  return circles;
}

std::vector<long> Study::history_ids() const {
  std::vector<long> ids = dem.history.ids;
  if (dem.history.every > 0) {
    for (long id = 0; id < particle_count(); id += dem.history.every) ids.push_back(id);
  }
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  return ids;
}

namespace {

// Every leaf of a TOML table as "a.b.c" -> its value's TOML text (arrays whole).
void flatten(const toml::table& table, const std::string& prefix, std::map<std::string, std::string>& out) {
  for (const auto& [key, node] : table) {
    const std::string path = prefix.empty() ? std::string(key.str()) : prefix + "." + std::string(key.str());
    if (const toml::table* sub = node.as_table()) {
      flatten(*sub, path, out);
    } else if (const auto* number = node.as_floating_point()) {
      out[path] = fmt::format("{}", number->get());  // the shortest text that reads back the same
    } else {
      std::ostringstream text;
      node.visit([&](const auto& value) { text << value; });
      out[path] = text.str();
    }
  }
}

std::map<std::string, std::string> flattened(const std::string& resolved, const char* which) {
  try {
    std::map<std::string, std::string> out;
    flatten(toml::parse(resolved), "", out);
    return out;
  } catch (const toml::parse_error& e) {
    throw StudyError(fmt::format("the {} study is not valid TOML: {}", which, e.description()));
  }
}

}  // namespace

std::vector<KeyChange> study_changes(const std::string& resolved_before, const std::string& resolved_after) {
  const auto before = flattened(resolved_before, "earlier"), after = flattened(resolved_after, "later");
  std::vector<KeyChange> changes;
  for (const auto& [key, value] : before) {
    const auto other = after.find(key);
    if (other == after.end()) {
      changes.push_back({key, value, "(none)"});
    } else if (other->second != value) {
      changes.push_back({key, value, other->second});
    }
  }
  for (const auto& [key, value] : after) {
    if (!before.count(key)) changes.push_back({key, "(none)", value});
  }
  std::sort(changes.begin(), changes.end(), [](const KeyChange& a, const KeyChange& b) { return a.key < b.key; });
  return changes;
}

Override Override::parse(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw StudyError("--set " + assignment + ": write it as section.key=value, e.g. --set powder.friction=0.2.");
  }
  return {assignment.substr(0, eq), assignment.substr(eq + 1)};
}

Study parse_study(const std::string& text, const std::filesystem::path& file, const std::vector<Override>& overrides) {
  Context context{file.string(), {}};
  toml::table root;
  try {
    root = toml::parse(text, file.string());
  } catch (const toml::parse_error& e) {
    throw StudyError(fmt::format("{}:{}:{}: not valid TOML: {}", file.string(), e.source().begin.line,
                                 e.source().begin.column, e.description()));
  }
  std::string provenance = text;
  for (const Override& o : overrides) {
    apply_override(root, o, file.string());
    context.overridden.insert(o.key);
    provenance += "\n# --set " + o.key + "=" + o.value;
  }

  Section top(root, "", context);
  Study study;
  {
    Section s = top.section("study");
    study.name = s.text("name", file.stem().string());
    // It names the output folder out/NAME: a name, never a path out of out/.
    const bool control = std::any_of(study.name.begin(), study.name.end(),
                                     [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; });
    const bool is_name = !study.name.empty() && study.name != "." && study.name != ".." && !control &&
                         study.name.find_first_of("/\\") == std::string::npos;
    if (!is_name) {
      s.fail("name", fmt::format("the study's name \"{}\" names its output folder out/NAME, so it must be a plain name: "
                                 "no '/' or '\\', no control character, not empty, '.' or '..'", study.name));
    }
    study.description = s.text("description", "");
    s.finish();
  }
  study.die = read_die(top.section("die", true));
  study.powder = read_powder(top.section("powder", true), study.die);
  study.dem = read_dem(top.section("dem", true), study.powder, study.die);
  check_dem_against_die(study, context);
  study.cfd = read_cfd(top.section("cfd", true), study.die);
  study.compare = read_compare(top.section("compare"), study.die);
  study.metrics = read_metrics(top.section("metrics"), study.die);
  top.finish();
  check_wall_sets(study, context);
  study.source = file;
  study.text = provenance;
  return study;
}

Study load_study(const std::filesystem::path& file, const std::vector<Override>& overrides) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) {
    throw StudyError(file.string() + ": no such study file. Give the path of a .toml study, e.g. studies/thesis-model1.toml.");
  }
  if (std::filesystem::is_directory(file, ec)) {
    throw StudyError(file.string() + ": is a folder, not a study file.");
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) throw StudyError(file.string() + ": cannot be read (check its permissions).");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parse_study(buffer.str(), file, overrides);
}

// ---------------------------------------------------------------------------

namespace {

// toml++ as built by Debian prints doubles with 17 significant digits (0.29999999999999999);
// reprint every float outside strings and comments in its shortest exact form (0.3).
std::string shortest_floats(const std::string& text) {
  std::string out;
  char quote = 0;
  bool comment = false;
  for (size_t i = 0; i < text.size();) {
    const char c = text[i];
    if (c == '\n') comment = false;
    if (quote || comment) {
      if (c == quote && text[i - 1] != '\\') quote = 0;
      out += c;
      ++i;
      continue;
    }
    if (c == '"' || c == '\'') quote = c;
    if (c == '#') comment = true;
    const bool starts_number = (std::isdigit(static_cast<unsigned char>(c)) || c == '-') &&
                               (i == 0 || std::strchr(" =[,", text[i - 1]) != nullptr);
    if (!starts_number) {
      out += c;
      ++i;
      continue;
    }
    size_t end = i + 1;
    while (end < text.size() && std::strchr("0123456789.eE+-", text[end])) ++end;
    const std::string token = text.substr(i, end - i);
    if (token.find_first_of(".eE") != std::string::npos) {
      std::string shortest = fmt::format("{}", std::stod(token));
      if (shortest.find_first_of(".e") == std::string::npos) shortest += ".0";
      out += shortest;
    } else {
      out += token;
    }
    i = end;
  }
  return out;
}

toml::array point_array(const Vec2& p) { return toml::array{p.x(), p.y()}; }

toml::table box_table(const Box& b) {
  return toml::table{{"min", point_array(b.min)}, {"max", point_array(b.max)}};
}

toml::table measure_table(const DemMeasure& m) {
  toml::array circles;
  for (const Circle& c : m.circles) circles.push_back(toml::table{{"centre", point_array(c.centre)}, {"radius", c.radius}});
  toml::table t{{"circles", circles}};
  if (m.pattern) {
    t.insert("pattern", toml::table{{"region", m.pattern->region}, {"radius", m.pattern->radius},
                                    {"spacing", m.pattern->spacing}});
  }
  return t;
}

toml::table motion_table(const Motion& m) {
  if (m.kind == Motion::Kind::none) return toml::table{{"kind", "none"}};
  if (m.kind == Motion::Kind::sine) {
    return toml::table{{"kind", "sine"}, {"start", m.start}, {"amplitude", point_array(m.amplitude)},
                       {"frequency", m.frequency}, {"cycles", static_cast<int64_t>(m.cycles)}};
  }
  toml::array legs;
  for (const MotionLeg& l : m.legs) legs.push_back(toml::table{{"velocity", point_array(l.velocity)}, {"duration", l.duration}});
  return toml::table{{"kind", "legs"}, {"start", m.start}, {"legs", legs}};
}

toml::table wall_sets_table(const std::vector<WallSet>& sets) {
  toml::table t;
  for (const WallSet& set : sets) {
    toml::array corners;
    for (const Vec2& c : set.segments) corners.push_back(point_array(c));
    toml::table w{{"segments", corners}, {"motion", motion_table(set.motion)}, {"appear", set.appear}};
    if (std::isfinite(set.vanish)) w.insert("vanish", set.vanish);
    t.insert(set.name, w);
  }
  return t;
}

toml::table history_table(const DemHistory& h) {
  toml::array ids;
  for (long id : h.ids) ids.push_back(static_cast<int64_t>(id));
  return toml::table{{"ids", ids}, {"every", static_cast<int64_t>(h.every)}, {"interval", static_cast<int64_t>(h.interval)}};
}

}  // namespace

std::string to_toml(const Study& s) {
  toml::table root;
  root.insert("study", toml::table{{"name", s.name}, {"description", s.description}});

  toml::array ring, open, vent;
  for (const Vec2& v : s.die.outline.vertices()) ring.push_back(point_array(v));
  if (!s.die.outline.vertices().empty()) ring.push_back(point_array(s.die.outline.vertices().front()));
  for (const auto& e : s.die.outline.edges()) {
    if (e.kind == geometry::EdgeKind::atmosphere) open.push_back(e.index);
    if (e.kind == geometry::EdgeKind::vent) vent.push_back(e.index);
  }
  toml::table regions;
  for (const Region& r : s.die.regions) regions.insert(r.name, box_table(r.box));
  root.insert("die", toml::table{{"outline", ring}, {"open_edges", open}, {"vent_edges", vent},
                                 {"depth", s.die.depth}, {"regions", regions}});
  if (s.die.periodic_depth) root["die"].as_table()->insert("front_back", "periodic");
  if (s.die.motion.moves()) root["die"].as_table()->insert("motion", motion_table(s.die.motion));

  const Powder& p = s.powder;
  toml::table fill{{"region", box_table(p.fill.region)}};
  if (p.fill.count) fill.insert("count", *p.fill.count);
  if (p.fill.packing) fill.insert("packing", *p.fill.packing);
  toml::table powder{{"density", p.density}, {"radius_min", p.radius_min}, {"radius_max", p.radius_max},
                     {"friction", p.friction}, {"wall_friction", p.wall_friction},
                     {"damping", toml::table{{"model", std::string(keyword(p.damping.model))},
                                             {"coefficient", p.damping.coefficient},
                                             {"restitution", p.damping.restitution}}},
                     {"fill", fill}};
  // Only the chosen contact law's keys: the other law's are refused on load.
  powder.insert("contact_model", std::string(keyword(p.contact_model)));
  switch (p.contact_model) {
    case ContactModel::hertz_mindlin:
      powder.insert("youngs_modulus", p.youngs_modulus);
      powder.insert("poisson_ratio", p.poisson_ratio);
      powder.insert("wall_youngs_modulus", p.wall_youngs_modulus);
      powder.insert("wall_poisson_ratio", p.wall_poisson_ratio);
      break;
    case ContactModel::linear:
      powder.insert("kn", p.kn);
      powder.insert("ks", p.ks);
      powder.insert("kn_wall", p.kn_wall);
      powder.insert("ks_wall", p.ks_wall);
      break;
  }
  root.insert("powder", powder);

  const DemSettings& d = s.dem;
  root.insert("dem", toml::table{
      {"seed", static_cast<int64_t>(d.seed)}, {"replicates", d.replicates}, {"skin", d.skin},
      {"time_step", toml::table{{"fixed", d.time_step.fixed}, {"fixed_cycles", static_cast<int64_t>(d.time_step.fixed_cycles)},
                                {"safety", d.time_step.safety}}},
      {"end", toml::table{{"cycles", static_cast<int64_t>(d.end.cycles)}, {"time", d.end.time},
                          {"equilibrium", d.end.equilibrium}, {"force_ratio", d.end.force_ratio},
                          {"max_force_ratio", d.end.max_force_ratio}, {"kinetic_ratio", d.end.kinetic_ratio},
                          {"weight_ratio", d.end.weight_ratio}, {"weight_window", d.end.weight_window}}},
      {"measure", measure_table(d.measure)},
      {"history", history_table(d.history)},
      {"output", toml::table{{"frame_interval", d.output.frame_interval},
                             {"checkpoint_interval", d.output.checkpoint_interval},
                             {"checkpoint_wall_seconds", d.output.checkpoint_wall_seconds}, {"vtk", d.output.vtk},
                             {"wall_force_interval", static_cast<int64_t>(d.output.wall_force_interval)}}}});
  if (!d.walls.empty()) root["dem"].as_table()->insert("walls", wall_sets_table(d.walls));

  toml::array models;
  for (const std::string& m : s.cfd.models) models.push_back(m);
  root.insert("cfd", toml::table{{"models", models}, {"cell_size", s.cfd.cell_size}, {"end_time", s.cfd.end_time},
                                 {"write_interval", s.cfd.write_interval}, {"max_courant", s.cfd.max_courant},
                                 {"viscosity", s.cfd.viscosity}, {"time_step", s.cfd.time_step},
                                 {"rheology", s.cfd.rheology},
                                 {"flow_index", s.cfd.flow_index}, {"mixing_end_time", s.cfd.mixing_end_time},
                                 {"stop_at_rest", s.cfd.stop_at_rest}, {"rest_window", s.cfd.rest_window}});
  if (s.cfd.alpha_max.value) root["cfd"].as_table()->insert("alpha_max", *s.cfd.alpha_max.value);
  if (s.cfd.bulk_packing.value) root["cfd"].as_table()->insert("bulk_packing", *s.cfd.bulk_packing.value);
  if (s.cfd.friction_angle.value) root["cfd"].as_table()->insert("friction_angle", *s.cfd.friction_angle.value);
  if (s.cfd.yield_stress.value) root["cfd"].as_table()->insert("yield_stress", *s.cfd.yield_stress.value);
  if (s.cfd.rest_speed) root["cfd"].as_table()->insert("rest_speed", *s.cfd.rest_speed);
  if (s.cfd.fill_region) root["cfd"].as_table()->insert("fill_region", box_table(*s.cfd.fill_region));
  if (s.cfd.rest_after) root["cfd"].as_table()->insert("rest_after", *s.cfd.rest_after);
  toml::array die_regions;
  for (const std::string& r : s.compare.die_regions) die_regions.push_back(r);
  root.insert("compare", toml::table{{"spacing", s.compare.spacing}, {"profile_region", s.compare.profile_region},
                                     {"die_regions", die_regions}, {"density_margin", s.compare.density_margin}});
  // The default "main" in a die without a region of that name (the whole width
  // is profiled): left out, since written out it would name a missing region.
  if (!s.region(s.compare.profile_region)) root["compare"].as_table()->erase("profile_region");
  root.insert("metrics", toml::table{{"fill_region", s.metrics.region},
                                     {"slow_fill_packing", s.metrics.slow_fill_packing},
                                     {"map_spacing", s.metrics.map_spacing}});

  std::ostringstream out;
  out << "# Resolved study " << s.name << " (every key, defaults filled in), from " << s.source.string() << "\n";
  out << root << "\n";
  return shortest_floats(out.str());
}

std::filesystem::path default_output_dir(const Study& study) { return std::filesystem::path("out") / study.name; }

}  // namespace diefill
