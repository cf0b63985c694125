// [die] drawing = { file, units, layer | id }: the die's outline read from a
// DXF or SVG drawing instead of listed corner by corner.
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>

#include "geometry/drawing_outline.hpp"
#include "geometry/study_readers.hpp"

namespace diefill::geometry {

std::string DrawnOutline::invalid_outline(const std::string& what) const {
  return fmt::format(
      "{}, read as the die's outline, is not a valid outline: {} Change the drawing (the corners here "
      "are in metres; edge i runs from its corner i to corner i + 1, in the drawing's order, from 0).",
      source, what);
}

namespace {

// An SVG whose page has an absolute size says how large its user unit is: a
// `units` that disagrees (px read as mm, 3.78 times too large) is refused as
// a DXF's $INSUNITS that disagrees is.
void refuse_units_the_drawing_contradicts(StudySection& d, const std::filesystem::path& file, const std::string& unit,
                                          double per_metre, const UserUnitSize& drawn) {
  auto agrees = [&](double unit_per_metre) {
    return std::abs(drawn.metres * unit_per_metre - 1.0) <= UserUnitSize::rounding;
  };
  if (agrees(per_metre)) return;
  std::string fix;
  for (const DrawingUnit& u : drawing_units) {
    if (agrees(u.per_metre)) fix = fmt::format("Set units = \"{}\"", u.name);
  }
  if (fix.empty()) {
    std::string names;
    for (const DrawingUnit& u : drawing_units) names += fmt::format("{}{}", names.empty() ? "" : ", ", u.name);
    fix = fmt::format(
        "No unit that units takes ({}) is that size: scale the drawing so that its width and height are its "
        "viewBox's size in one of them (Inkscape: Document Properties, scale 1 user unit per mm)",
        names);
  }
  d.fail("units", fmt::format("the drawing {} gives its page a size: its {} makes one user unit {:.4g} {} ({:.4g} m), "
                              "not 1 {}. {}.",
                              file.string(), drawn.source, drawn.metres * per_metre, unit, drawn.metres, unit, fix));
}

}  // namespace

std::optional<DrawnOutline> read_die_drawing(StudySection& die) {
  const bool drawn = die.has("drawing");
  if (drawn == die.has("outline")) {
    die.fail_section(
        "give exactly one of outline = [[x, y], ...] (the corners in metres) and drawing = { file = \"die.dxf\", "
        "units = \"mm\" } (the outline read from a DXF or SVG drawing).");
  }
  if (!drawn) return std::nullopt;
  StudySection d = die.section("drawing", true);
  const std::string written = d.text("file", std::nullopt);
  // Relative to the study file, so that a study and its drawing move together.
  const std::filesystem::path file = std::filesystem::path(die.context().file).parent_path() / written;
  std::string type = file.extension().string();
  std::transform(type.begin(), type.end(), type.begin(), [](unsigned char c) { return std::tolower(c); });
  if (type != ".dxf" && type != ".svg") {
    d.fail("file", "must name a DXF (.dxf) or SVG (.svg) drawing, relative to the study file's folder.");
  }
  const bool dxf = type == ".dxf";

  std::string allowed_units;
  std::vector<std::string> unit_names;
  for (const DrawingUnit& u : drawing_units) unit_names.push_back(u.name);
  for (const std::string& u : unit_names) allowed_units += (allowed_units.empty() ? "\"" : ", \"") + u + "\"";
  // Required: a drawing's numbers carry no reliable unit, and mm read as m is a die 1000 times too large.
  if (!d.has("units")) d.fail_missing("units", "the unit of the drawing's numbers, " + allowed_units);
  const std::string unit = d.choice("units", "mm", unit_names);

  if (dxf && d.has("id"))
    d.fail("id", "chooses an SVG element; a DXF drawing's outline is chosen by layer = \"NAME\".");
  if (!dxf && d.has("layer"))
    d.fail("layer", "chooses a DXF layer; an SVG drawing's outline is chosen by id = \"ID\".");
  const std::string choice = d.text(dxf ? "layer" : "id", "");
  if (d.has(dxf ? "layer" : "id") && choice.empty()) d.fail(dxf ? "layer" : "id", "must not be empty.");

  DrawnPolygon polygon;
  try {
    polygon = dxf ? read_dxf_outline(file, choice) : read_svg_outline(file, choice);
  } catch (const DrawingError& e) {
    d.fail("file", fmt::format("the drawing {}: {}", file.string(), e.what()));
  }
  if (polygon.declared_unit && *polygon.declared_unit != unit) {
    d.fail("units", fmt::format("the drawing {} declares its unit as {} ($INSUNITS), not {}: give the drawing's unit "
                                "({}), or change the drawing's.",
                                file.string(), *polygon.declared_unit, unit, allowed_units));
  }
  const double per_metre = std::find_if(std::begin(drawing_units), std::end(drawing_units), [&](const DrawingUnit& u) {
                             return u.name == unit;
                           })->per_metre;
  if (polygon.user_unit) refuse_units_the_drawing_contradicts(d, file, unit, per_metre, *polygon.user_unit);
  d.finish();

  DrawnOutline result;
  result.source = fmt::format("{} of {}", polygon.name, file.string());
  // Divided, not multiplied by 1 / per_metre: 120 mm / 1000 is 0.12 to the last bit.
  for (const Vec2& c : polygon.corners) result.corners.push_back(c / per_metre);
  return result;
}

}  // namespace diefill::geometry
