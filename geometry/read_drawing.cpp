// [die] drawing = { file, units, layer | id }: the die's outline read from a
// DXF or SVG drawing instead of listed corner by corner.
#include <fmt/format.h>

#include <algorithm>
#include <cctype>

#include "geometry/drawing_outline.hpp"
#include "geometry/study_readers.hpp"

namespace diefill::geometry {

std::string DrawnOutline::invalid_outline(const std::string& what) const {
  return fmt::format(
      "{}, read as the die's outline, is not a valid outline: {} Change the drawing (the corners here "
      "are in metres; edge i runs from its corner i to corner i + 1, in the drawing's order, from 0).",
      source, what);
}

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
  d.finish();

  const double per_metre = std::find_if(std::begin(drawing_units), std::end(drawing_units), [&](const DrawingUnit& u) {
                             return u.name == unit;
                           })->per_metre;
  DrawnOutline result;
  result.source = fmt::format("{} of {}", polygon.name, file.string());
  // Divided, not multiplied by 1 / per_metre: 120 mm / 1000 is 0.12 to the last bit.
  for (const Vec2& c : polygon.corners) result.corners.push_back(c / per_metre);
  return result;
}

}  // namespace diefill::geometry
