// [dem]: the time step, end criteria, measurements, histories, output and wall sets; checks of [dem] against the die.
#include "geometry/study_readers.hpp"

#include "geometry/segment.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace diefill::geometry {

namespace {

// The fixed step is for the first cycles, while the particles fall towards the
// die. A particle that moves more than its radius in one step can pass a wall
// before its contact is seen, and leave the die. Refused on load (check and dem
// alike) when, within the fixed cycles, the particles can fall onto a solid edge
// below the fill region (a wall or vent edge under it, at the speed of a fall
// from the fill region's top, capped by g times the fixed phase's length) and
// would cross more than the smallest radius in one step there.
void refuse_fixed_step_past_contacts(StudySection& t, const DemTimeStep& step, const Powder& powder, const Die& die) {
  if (step.fixed_cycles <= 0) return;
  const Box& fill = powder.fill.region;
  // The highest point of a solid edge under the fill region: of each edge's
  // part over the fill region's width, the highest point no higher than its
  // bottom (a horizontal edge: its height; a vertical one has no such part).
  double floor = -std::numeric_limits<double>::infinity();
  for (const Edge& e : die.outline.edges()) {
    if (e.kind == EdgeKind::atmosphere) continue;
    const Vec2 &left = e.a.x() < e.b.x() ? e.a : e.b, &right = e.a.x() < e.b.x() ? e.b : e.a;
    const double x0 = std::max(left.x(), fill.min.x()), x1 = std::min(right.x(), fill.max.x());
    if (!(x0 < x1)) continue;  // not under the fill region
    auto height_at = [&](double x) {
      return x == left.x() ? left.y() : x == right.x() ? right.y()
                                      : left.y() + (x - left.x()) * (right.y() - left.y()) / (right.x() - left.x());
    };
    const double y0 = height_at(x0), y1 = height_at(x1);
    if (std::min(y0, y1) > fill.min.y()) continue;  // above the fill region's bottom
    floor = std::max(floor, std::min(std::max(y0, y1), fill.min.y()));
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

// A circle lies in the outline when its centre does and no edge comes nearer
// than its radius (one part in 1e9 of slack, for a circle that touches a wall).
bool circle_inside(const Outline& outline, const Circle& c) {
  if (!outline.contains(c.centre)) return false;
  for (const Edge& e : outline.edges()) {
    if (distance_to_segment(c.centre, e.a, e.b) < c.radius * (1.0 - 1e-9)) return false;
  }
  return true;
}

}  // namespace

DemSettings read_dem(StudySection s, const Powder& powder, const Die& die) {
  DemSettings d;
  d.seed = static_cast<unsigned>(s.integer("seed", d.seed, 0, 4294967295L, "a whole number in [0, 2^32)"));
  d.replicates = static_cast<int>(s.integer("replicates", d.replicates, 1, 32, "a number of DEM runs in [1, 32] (1: no replicates)"));
  d.skin = s.number("skin", d.skin, non_negative, "a Verlet skin >= 0 in metres (0: half the smallest radius)");
  {
    StudySection t = s.section("time_step");
    d.time_step.fixed = t.number("fixed", d.time_step.fixed, positive, "a time step > 0 in seconds");
    d.time_step.fixed_cycles = t.integer("fixed_cycles", d.time_step.fixed_cycles, 0, 1'000'000'000'000L, "a cycle count >= 0");
    // Absent: the contact law's own default (its critical step is of another kind).
    const double law_safety = std::visit([](const auto& law) { return law.default_safety; }, powder.contact_law);
    d.time_step.safety = t.number("safety", law_safety, [](double v) { return v > 0.0 && v <= 1.0; },
                                  "a safety factor in (0, 1] on the critical time step");
    refuse_fixed_step_past_contacts(t, d.time_step, powder, die);
    t.finish();
  }
  {
    StudySection e = s.section("end");
    d.end.cycles = e.integer("cycles", d.end.cycles, 0, 1'000'000'000'000L, "a cycle count >= 0 (0: no limit)");
    d.end.time = e.number("time", d.end.time, non_negative, "a simulated time >= 0 in seconds (0: no limit)");
    d.end.equilibrium = e.boolean("equilibrium", d.end.equilibrium);
    d.end.force_ratio = e.number("force_ratio", d.end.force_ratio, positive, "a mean unbalanced force ratio > 0");
    d.end.max_force_ratio = e.number("max_force_ratio", d.end.max_force_ratio, positive,
                                     "a largest unbalanced force ratio > 0");
    d.end.kinetic_ratio = e.number("kinetic_ratio", d.end.kinetic_ratio, positive, "a kinetic energy ratio > 0");
    d.end.weight_ratio = e.number("weight_ratio", d.end.weight_ratio, positive,
                                  "a share > 0 of the weight that the walls may leave uncarried");
    d.end.weight_window = e.number("weight_window", d.end.weight_window, non_negative,
                                   "a simulated time >= 0 in seconds for which the walls must carry the weight");
    if (d.end.cycles == 0 && d.end.time == 0.0) {
      e.fail_section("give cycles or time (or both) as a limit, so that a run that never settles still ends.");
    }
    e.finish();
  }
  {
    StudySection m = s.section("measure");
    if (m.has("circles")) {
      for (const toml::node& n : m.array("circles")) {
        const toml::table* t = n.as_table();
        if (!t) m.fail("circles", "each circle must be a table { centre = [x, y], radius = r }.");
        StudySection c(*t, m.key_path("circles"), m.context());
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
      StudySection c(*node->as_table(), m.key_path("pattern"), m.context());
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
    StudySection h = s.section("history");
    if (h.has("ids")) {
      for (const toml::node& n : h.array("ids")) {
        if (!n.is_integer() || *n.value<int64_t>() < 0) h.fail("ids", "must list particle ids, whole numbers >= 0.");
        d.history.ids.push_back(static_cast<long>(*n.value<int64_t>()));
      }
    }
    d.history.every = h.integer("every", d.history.every, 0, 1'000'000'000L, "a stride >= 0 (0: none)");
    d.history.interval = h.integer("interval", d.history.interval, 1, 1'000'000'000L, "a number of cycles >= 1");
    h.finish();
  }
  {
    StudySection o = s.section("output");
    d.output.frame_interval = o.number("frame_interval", d.output.frame_interval, positive, "a simulated time > 0 in seconds");
    d.output.checkpoint_interval = o.number("checkpoint_interval", d.output.checkpoint_interval, positive, "a simulated time > 0 in seconds");
    d.output.checkpoint_wall_seconds = o.number("checkpoint_wall_seconds", d.output.checkpoint_wall_seconds, positive,
                                                "a wall-clock time > 0 in seconds between checkpoints");
    d.output.vtk = o.boolean("vtk", d.output.vtk);
    d.output.wall_force_interval =
        o.integer("wall_force_interval", d.output.wall_force_interval, 1, 1'000'000'000L, "a number of cycles >= 1 between wall force samples");
    o.finish();
  }
  d.walls = read_wall_sets(s.section("walls"));
  s.finish();
  return d;
}
// What the [dem] section names must exist in the die and the fill.
void check_dem_against_die(const Study& study, const StudyFileContext& context) {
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
    if (!circle_inside(study.die.outline, c)) {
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
void check_wall_sets(const Study& study, const StudyFileContext& context) {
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

}  // namespace diefill::geometry
