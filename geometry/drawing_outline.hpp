#pragma once
// A die outline read from a drawing, so that a user starts from the drawing
// they have: one closed polyline of a DXF file (dxf_outline.cpp, read with
// dxflib) or one path, polygon, polyline or rect of an SVG file (svg_outline.cpp,
// read with tinyxml2). Only straight edges: a curve is refused, not flattened,
// since the outline's edges are numbered and an arc would become many.

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "geometry/box.hpp"

namespace diefill::geometry {

// A drawing that holds no usable outline; the message is about the drawing
// alone (the study reader adds the study file and key) and says what to change.
struct DrawingError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The length units a drawing may be in, and how many of each make a metre.
struct DrawingUnit {
  const char* name;
  double per_metre;
};
inline constexpr DrawingUnit drawing_units[] = {{"m", 1.0}, {"cm", 100.0}, {"mm", 1000.0}, {"in", 1.0 / 0.0254}};

// The size of one of a drawing's units as the drawing itself gives it (an
// SVG's root width or height against its viewBox), to check `units` against.
struct UserUnitSize {
  double metres = 0.0;
  // Where it comes from, for messages ("width=\"210mm\" over its viewBox's width 793.7").
  std::string source;
  // Drawing programs round the page size and the viewBox to a few digits (210 mm is
  // 793.7007 px, written 793.7); a wrong unit is off by a factor 2.54 or more.
  static constexpr double rounding = 0.01;
};

struct DrawnPolygon {
  // Each corner once, in the drawing's order (edge i runs from corner i to
  // i + 1), in the drawing's units, y up.
  std::vector<Vec2> corners;
  // Which entity or element it is, for messages ("the LWPOLYLINE on layer 'die'").
  std::string name;
  // The unit the drawing declares for itself, where it does (DXF's $INSUNITS).
  std::optional<std::string> declared_unit;
  // The size of its unit, where the drawing gives it (SVG).
  std::optional<UserUnitSize> user_unit;
};

// The one LWPOLYLINE or POLYLINE of `file` (on `layer`, compared without case,
// where it is not empty). Throws DrawingError.
DrawnPolygon read_dxf_outline(const std::filesystem::path& file, const std::string& layer);

// The one <path>, <polygon>, <polyline> or <rect> of `file` (the one with id
// `id` where it is not empty), its transforms applied and y flipped so that it
// points up: y is measured up from the bottom edge of the viewBox (from the
// SVG's origin without one). A <use> that could draw the outline and a
// transform on the root <svg> are refused. Throws DrawingError.
DrawnPolygon read_svg_outline(const std::filesystem::path& file, const std::string& id);

}  // namespace diefill::geometry
