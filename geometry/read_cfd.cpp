// [cfd], [compare] and [metrics].
#include "geometry/study_readers.hpp"

#include "geometry/read_model.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>

namespace diefill::geometry {

CfdSettings read_cfd(StudySection s, const Die& die) {
  CfdSettings c;
  const std::vector<std::string> known = model_keywords<CfdModelSettings>();
  if (s.has("models")) {  // absent: the struct's default list
    c.models.clear();
    for (const toml::node& n : s.array("models")) {
      const auto name = n.value<std::string>();
      if (!name || std::find(known.begin(), known.end(), *name) == known.end()) {
        s.fail("models", fmt::format("lists an unknown model; allowed: {}.", fmt::join(known, ", ")));
      }
      if (std::find(c.models.begin(), c.models.end(), *name) != c.models.end()) {
        s.fail("models", "lists " + *name + " twice.");
      }
      c.models.push_back(*name);
    }
    if (c.models.empty()) s.fail("models", fmt::format("is empty; list at least one of {}.", fmt::join(known, ", ")));
  }
  c.cell_size = s.number("cell_size", std::nullopt, positive, "a cell size > 0 in metres");
  c.end_time = s.number("end_time", c.end_time, positive, "a simulated time > 0 in seconds");
  c.write_interval = s.number("write_interval", c.write_interval, [&](double v) { return v > 0.0 && v <= c.end_time; },
                              "a time > 0 and <= end_time in seconds");
  c.max_courant = s.number("max_courant", c.max_courant, [](double v) { return v > 0.0 && v <= 5.0; },
                           "a Courant number in (0, 5]");
  c.time_step = s.number("time_step", c.time_step, [&](double v) { return v >= 0.0 && v <= c.end_time; },
                         "a time step in seconds, 0 (adaptive, limited by max_courant) or fixed in (0, end_time]");
  // Every model's own keys, whether it runs or not (cfd_models.hpp).
  std::apply([&](auto&... model) { ((model = read_model_keys<std::decay_t<decltype(model)>>(s, "cfd")), ...); },
             c.model_settings);
  c.stop_at_rest = s.boolean("stop_at_rest", c.stop_at_rest);
  if (s.has("rest_speed")) c.rest_speed = s.number("rest_speed", std::nullopt, positive, "an rms powder speed > 0 in m/s");
  c.rest_window = s.number("rest_window", c.rest_window, positive, "a time > 0 in seconds to average the powder's speed over");
  if (s.has("rest_after")) {
    c.rest_after = s.number("rest_after", std::nullopt, [&](double v) { return v >= 0.0 && v < c.end_time; },
                            "a time >= 0 and below end_time in seconds");
  }
  if (s.has("fill_region")) {
    c.fill_region = s.box("fill_region", "the CFD start region");
    const double inside = die.outline.area_inside(*c.fill_region);
    const Box bounds = die.outline.bounding_box();
    if (die.outline.is_rectilinear() && inside < c.fill_region->area() * (1.0 - 1e-9)) {
      s.fail("fill_region", fmt::format("the CFD start region reaches outside the die: only {:.4g} of its {:.4g} m^2 "
                                        "lie inside the outline. Move it inside.", inside, c.fill_region->area()));
    }
    // A box cannot follow a slanted wall: it may reach past one (only the cells
    // inside the die are filled), but not past the die's bounding box.
    if (!die.outline.is_rectilinear() &&
        (!(inside > 0.0) || overlap_area(*c.fill_region, bounds) < c.fill_region->area() * (1.0 - 1e-9))) {
      s.fail("fill_region", fmt::format("the CFD start region must lie within the die's bounding box [{:g}, {:g}] x "
                                        "[{:g}, {:g}] m and overlap the die (a die with slanted edges: the cells of the "
                                        "die inside the box are filled).", bounds.min.x(), bounds.max.x(),
                                        bounds.min.y(), bounds.max.y()));
    }
  }
  s.finish();
  return c;
}


CompareSettings read_compare(StudySection s, const Die& die) {
  CompareSettings c;
  c.spacing = s.number("spacing", c.spacing, non_negative, "a grid spacing >= 0 in metres (0: the CFD cell size)");
  auto known_region = [&](const std::string& name) {
    return std::any_of(die.regions.begin(), die.regions.end(), [&](const Region& r) { return r.name == name; });
  };
  std::string names;
  for (const Region& r : die.regions) names += (names.empty() ? "" : ", ") + r.name;
  // The default names the thesis dies' main section; a die without one profiles its whole width.
  c.profile_region = s.text("profile_region", c.profile_region);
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
  c.density_margin = s.number("density_margin", c.density_margin, [](double v) { return v > 0.0 && v < 1.0; },
                              "a relative tolerance in (0, 1), e.g. 0.02 for 2 %");
  s.finish();
  return c;
}


FillMetrics read_metrics(StudySection s, const Die& die) {
  FillMetrics m;
  std::string names;
  for (const Region& r : die.regions) names += (names.empty() ? "" : ", ") + r.name;
  m.region = s.text("fill_region", m.region);
  if (!m.region.empty() &&
      std::none_of(die.regions.begin(), die.regions.end(), [&](const Region& r) { return r.name == m.region; })) {
    s.fail("fill_region", "names no region of the die; it has: " + (names.empty() ? "none" : names) + ".");
  }
  m.slow_fill_packing = s.number("slow_fill_packing", m.slow_fill_packing, [](double v) { return v >= 0.0 && v <= 1.0; },
                                 "a solid fraction in [0, 1] (0: no fill ratio)");
  if (m.slow_fill_packing > 0.0 && m.region.empty()) {
    s.fail("slow_fill_packing", "needs fill_region, the region (the die cavity) whose fill it measures.");
  }
  m.map_spacing = s.number("map_spacing", m.map_spacing, non_negative, "a cell size >= 0 in metres (0: 4 radius_max)");
  m.bulk_region = s.text("bulk_region", m.bulk_region);
  if (!m.bulk_region.empty() &&
      std::none_of(die.regions.begin(), die.regions.end(), [&](const Region& r) { return r.name == m.bulk_region; })) {
    s.fail("bulk_region", "names no region of the die; it has: " + (names.empty() ? "none" : names) + ".");
  }
  s.finish();
  return m;
}

}  // namespace diefill::geometry
