// to_toml: the resolved study, every key with its value, as a study file that
// loads back to the same Study.
#include <fmt/format.h>
#include <toml++/toml.h>

#include <cctype>
#include <cmath>
#include <cstring>
#include <sstream>

#include "geometry/study_file.hpp"

namespace diefill {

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

// A model's own keys (model_keys.hpp), each with its value.
template <typename Model>
void insert_model_keys(toml::table& table, const Model& model) {
  for (const NumberKey<Model>& key : Model::keys()) table.insert(key.name, model.*key.member);
  if constexpr (requires { Model::constant_keys(); }) {
    for (const ConstantKey<Model>& key : Model::constant_keys()) {
      if ((model.*key.member).value) table.insert(key.name, *(model.*key.member).value);  // unset stays unset
    }
  }
  if constexpr (requires { Model::choice_keys(); }) {
    for (const auto& key : Model::choice_keys()) table.insert(key.name, std::string(key.word_of(model.*key.member)));
  }
}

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
  toml::table fill;
  if (p.fill.region_given) fill.insert("region", box_table(p.fill.region));  // else derived from the file's particles
  if (p.fill.count) fill.insert("count", *p.fill.count);
  if (p.fill.packing) fill.insert("packing", *p.fill.packing);
  // The path absolute (the resolved study lies elsewhere), and the digest that
  // pins the bytes it was resolved with (a resumed run compares it).
  if (!p.fill.from.empty()) fill.insert("from", p.fill.from.string());
  if (p.fill.initial) fill.insert("from_digest", p.fill.initial->digest);
  toml::table powder{{"density", p.density}, {"radius_min", p.radius_min}, {"radius_max", p.radius_max},
                     {"friction", p.friction}, {"wall_friction", p.wall_friction},
                     {"wall_friction_rule", std::string(wall_friction_rule_key.word_of(p.wall_friction_rule))},
                     {"fill", fill}};
  // Only the chosen models' keys: another model's are refused on load.
  toml::table damping{{"model", std::string(keyword_of(p.damping.model))}, {"restitution", p.damping.restitution}};
  std::visit([&](const auto& model) { insert_model_keys(damping, model); }, p.damping.model);
  powder.insert("damping", damping);
  powder.insert("contact_model", std::string(keyword_of(p.contact_law)));
  std::visit([&](const auto& law) { insert_model_keys(powder, law); }, p.contact_law);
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
  toml::table cfd{{"models", models}, {"cell_size", s.cfd.cell_size}, {"end_time", s.cfd.end_time},
                  {"write_interval", s.cfd.write_interval}, {"max_courant", s.cfd.max_courant},
                  {"time_step", s.cfd.time_step}, {"stop_at_rest", s.cfd.stop_at_rest}, {"rest_window", s.cfd.rest_window}};
  std::apply([&](const auto&... model) { (insert_model_keys(cfd, model), ...); }, s.cfd.model_settings);
  root.insert("cfd", cfd);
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
  // Printed only when set, so the resolved text of a study without it (and the
  // sweeps and checkpoints that compare it) stays as before the key existed.
  if (!s.metrics.bulk_region.empty()) root["metrics"].as_table()->insert("bulk_region", s.metrics.bulk_region);

  std::ostringstream out;
  out << "# Resolved study " << s.name << " (every key, defaults filled in), from " << s.source.string() << "\n";
  out << root << "\n";
  return shortest_floats(out.str());
}

}  // namespace diefill
