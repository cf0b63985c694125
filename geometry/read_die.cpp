// [die]: the outline, its edges, regions and motion; motions and [dem.walls] sets.
#include "geometry/study_readers.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace diefill::geometry {

namespace {

std::vector<int> edge_list(StudySection& die, const std::string& key, int edge_count) {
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

}  // namespace

Die read_die(StudySection die) {
  const std::optional<DrawnOutline> drawn = read_die_drawing(die);
  std::vector<Vec2> corners;
  if (drawn) {
    corners = drawn->corners;
  } else {
    const toml::array& ring = die.array("outline");
    for (const toml::node& n : ring) corners.push_back(die.point(n, "outline", "each corner of the outline"));
    if (corners.size() < 2 || corners.front() != corners.back()) {
      die.fail("outline", fmt::format("the outline is not closed: the last corner must repeat the first ({}, {}), "
                                      "so that the ring of corners is closed.",
                                      corners.empty() ? 0.0 : corners.front().x(),
                                      corners.empty() ? 0.0 : corners.front().y()));
    }
    corners.pop_back();
  }
  const int edge_count = static_cast<int>(corners.size());

  std::vector<EdgeKind> kinds(edge_count, EdgeKind::wall);
  for (int e : edge_list(die, "open_edges", edge_count)) kinds[e] = EdgeKind::atmosphere;
  for (int e : edge_list(die, "vent_edges", edge_count)) {
    if (kinds[e] != EdgeKind::wall) die.fail("vent_edges", fmt::format("edge {} is also in open_edges; an edge is one or the other.", e));
    kinds[e] = EdgeKind::vent;
  }

  Die result;
  try {
    result.outline = Outline(corners, kinds);
  } catch (const OutlineError& e) {
    if (drawn) die.fail("drawing", drawn->invalid_outline(e.what()));
    die.fail("outline", e.what());
  }
  if (std::none_of(kinds.begin(), kinds.end(), [](auto k) { return k != EdgeKind::wall; })) {
    die.fail("open_edges", "the die has no edge open to the atmosphere or vent: list at least one edge in "
                           "open_edges or vent_edges so that air can leave.");
  }
  result.depth = die.number("depth", result.depth, non_negative, "an extrusion depth >= 0 in metres (0: 2D)");
  const bool periodic = die.choice("front_back", result.periodic_depth ? "periodic" : "walls", {"walls", "periodic"}) == "periodic";
  if (periodic && result.depth == 0.0) {
    die.fail("front_back", "a periodic front and back needs a 3D die: give die.depth > 0.");
  }
  result.periodic_depth = periodic;
  result.motion = read_motion(die, "motion");

  StudySection regions = die.section("regions");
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

// A prescribed motion, `key` = { kind = ..., ... } (geometry/motion.hpp); only
// the keys of its kind are allowed. Absent: no motion.
Motion read_motion(StudySection& parent, const std::string& key) {
  Motion m;
  const toml::node* node = parent.find(key);
  if (!node) return m;
  const std::string kinds = "\"legs\", \"stroke\", \"pass\", \"sine\" or \"none\"";
  if (!node->is_table()) parent.fail(key, "must be a table { kind = " + kinds + ", ... }.");
  StudySection s(*node->as_table(), parent.key_path(key), parent.context());
  if (!s.table().get("kind")) s.fail_missing("kind", kinds);
  const std::string kind = s.choice("kind", "none", {"none", "legs", "stroke", "pass", "sine"});
  if (kind == "none") {
    s.finish();
    return m;
  }
  m.start = s.number("start", m.start, non_negative, "a start time >= 0 in seconds (at rest before)");
  if (kind == "legs") {
    m.kind = Motion::Kind::legs;
    const toml::array& legs = s.array("legs");
    if (legs.empty()) s.fail("legs", "needs at least one leg { velocity = [vx, vy], duration = s }.");
    for (const toml::node& n : legs) {
      const toml::table* t = n.as_table();
      if (!t) s.fail("legs", "each leg must be a table { velocity = [vx, vy], duration = s }.");
      StudySection l(*t, s.key_path("legs"), s.context());
      const toml::node* v = l.find("velocity");
      if (!v) l.fail("velocity", "missing; each leg needs velocity = [vx, vy] in m/s and a duration in s.");
      MotionLeg leg;
      leg.velocity = l.vector(*v, "velocity", " in m/s");
      leg.duration = l.number("duration", std::nullopt, positive, "a leg duration > 0 in seconds");
      l.finish();
      m.legs.push_back(leg);
    }
  } else if (kind == "stroke" || kind == "pass") {
    // One leg out (pass), or out, an optional pause and back (stroke).
    m.kind = Motion::Kind::legs;
    Vec2 direction(1.0, 0.0);
    if (const toml::node* n = s.find("direction")) direction = s.vector(*n, "direction", "");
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
    m.amplitude = s.vector(*a, "amplitude", " in metres");
    if (!(m.amplitude.norm() > 0.0)) s.fail("amplitude", "must not be zero: give [ax, ay] in metres.");
    m.frequency = s.number("frequency", std::nullopt, positive, "a frequency > 0 in Hz");
    m.cycles = s.integer("cycles", m.cycles, 0, 1'000'000'000L, "a whole number of periods >= 0 (0: for ever)");
  }
  s.finish();
  return m;
}

// [dem.walls.NAME]: sets of walls with a motion, appearing and vanishing at given times.
std::vector<WallSet> read_wall_sets(StudySection w) {
  std::vector<WallSet> sets;
  for (auto&& [k, v] : w.table()) {
    const std::string name(k.str());
    w.find(name);
    if (!v.is_table()) {
      w.fail(name, "each wall set must be a section [dem.walls." + name + "] with segments or box, and a motion.");
    }
    StudySection ws(*v.as_table(), w.key_path(name), w.context());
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
    set.appear = ws.number("appear", set.appear, non_negative, "a time >= 0 in seconds (no wall before)");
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

}  // namespace diefill::geometry
