// A die outline from an SVG drawing: tinyxml2 reads the XML, svg_path_data
// the geometry of the one <path>, <polygon>, <polyline> or <rect> chosen.
#include <fmt/format.h>
#include <tinyxml2.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <map>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "geometry/drawing_outline.hpp"
#include "geometry/svg_path_data.hpp"

namespace diefill::geometry {

namespace {

// x' = linear x + shift, the map from an element's coordinates to the root's.
struct Affine {
  Eigen::Matrix2d linear = Eigen::Matrix2d::Identity();
  Vec2 shift = Vec2::Zero();
  Affine then_inner(const Affine& inner) const { return {linear * inner.linear, linear * inner.shift + shift}; }
  Vec2 operator()(const Vec2& p) const { return linear * p + shift; }
};

// An element's name without a namespace prefix ("svg:path" is a path).
std::string local_name(const tinyxml2::XMLElement& e) {
  const char* name = e.Name();
  const char* colon = std::strrchr(name, ':');
  return colon ? colon + 1 : name;
}

std::string describe(const tinyxml2::XMLElement& e) {
  const char* id = e.Attribute("id");
  return fmt::format("<{}{}> (line {})", local_name(e), id ? fmt::format(" id=\"{}\"", id) : "", e.GetLineNum());
}

// The transform attribute, a list of matrix, translate, scale, rotate, skewX
// and skewY applied right to left (SVG 1.1, 7.6).
Affine parse_transform(const tinyxml2::XMLElement& e) {
  Affine result;
  const char* attribute = e.Attribute("transform");
  if (!attribute) return result;
  const std::string text(attribute);
  std::size_t at = 0;
  auto fail = [&](const std::string& what) {
    throw DrawingError(fmt::format("{} has a transform \"{}\" that cannot be read: {}.", describe(e), text, what));
  };
  while (true) {
    at = text.find_first_not_of(" \t\r\n,", at);
    if (at == std::string::npos) break;
    const std::size_t open = text.find('(', at), close = text.find(')', at);
    if (open == std::string::npos || close == std::string::npos || close < open) fail("a '(' or ')' is missing");
    std::string kind = text.substr(at, open - at);
    kind.erase(kind.find_last_not_of(" \t\r\n") + 1);
    std::vector<double> a;
    try {
      a = parse_svg_numbers(std::string_view(text).substr(open + 1, close - open - 1));
    } catch (const SvgPathError& error) {
      fail(error.what());
    }
    auto count = [&](std::initializer_list<std::size_t> allowed) {
      for (std::size_t n : allowed) {
        if (a.size() == n) return;
      }
      fail(fmt::format("{} takes a different count of numbers than {}", kind, a.size()));
    };
    const double degree = std::numbers::pi / 180.0;
    Affine step;
    if (kind == "matrix") {
      count({6});
      step.linear << a[0], a[2], a[1], a[3];
      step.shift = Vec2(a[4], a[5]);
    } else if (kind == "translate") {
      count({1, 2});
      step.shift = Vec2(a[0], a.size() == 2 ? a[1] : 0.0);
    } else if (kind == "scale") {
      count({1, 2});
      step.linear = Vec2(a[0], a.size() == 2 ? a[1] : a[0]).asDiagonal();
    } else if (kind == "rotate") {
      count({1, 3});
      double c = std::cos(a[0] * degree), s = std::sin(a[0] * degree);
      // A quarter turn exactly, so that axis-parallel edges stay so (cos 90 degrees is 6e-17).
      if (std::fmod(a[0], 90.0) == 0.0) c = std::round(c), s = std::round(s);
      step.linear << c, -s, s, c;
      if (a.size() == 3) step.shift = Vec2(a[1], a[2]) - step.linear * Vec2(a[1], a[2]);
    } else if (kind == "skewX" || kind == "skewY") {
      count({1});
      step.linear(kind == "skewX" ? 0 : 1, kind == "skewX" ? 1 : 0) = std::tan(a[0] * degree);
    } else {
      fail(fmt::format("'{}' is no SVG transform", kind));
    }
    result = result.then_inner(step);
    at = close + 1;
  }
  return result;
}

// Elements whose content is not drawn where it stands.
bool is_not_drawn(const std::string& name) {
  for (const char* skip : {"defs", "clipPath", "mask", "symbol", "marker", "pattern", "metadata"}) {
    if (name == skip) return true;
  }
  return false;
}

bool is_shape(const std::string& name) {
  return name == "path" || name == "polygon" || name == "polyline" || name == "rect";
}

struct Candidate {
  const tinyxml2::XMLElement* element;
  Affine to_root;
};

void collect(const tinyxml2::XMLElement& parent, const Affine& to_root, std::vector<Candidate>& found,
             std::vector<const tinyxml2::XMLElement*>& uses) {
  for (const tinyxml2::XMLElement* e = parent.FirstChildElement(); e; e = e->NextSiblingElement()) {
    const std::string name = local_name(*e);
    if (is_not_drawn(name)) continue;
    if (name == "svg") {
      throw DrawingError(
          fmt::format("{} is an <svg> inside the drawing, which is not read: draw the outline in the "
                      "top-level <svg>.",
                      describe(*e)));
    }
    if (name == "use") uses.push_back(e);
    const Affine here = to_root.then_inner(parse_transform(*e));
    if (is_shape(name)) found.push_back({e, here});
    collect(*e, here, found, uses);
  }
}

// `e` or an element inside it that is a shape (with id `id`, where it is not empty).
const tinyxml2::XMLElement* shape_within(const tinyxml2::XMLElement& e, const std::string& id) {
  const char* own = e.Attribute("id");
  if (is_shape(local_name(e)) && (id.empty() || (own && id == own))) return &e;
  for (const tinyxml2::XMLElement* child = e.FirstChildElement(); child; child = child->NextSiblingElement()) {
    if (const tinyxml2::XMLElement* shape = shape_within(*child, id)) return shape;
  }
  return nullptr;
}

void index_ids(const tinyxml2::XMLElement& e, std::map<std::string, const tinyxml2::XMLElement*>& by_id) {
  if (const char* id = e.Attribute("id")) by_id.emplace(id, &e);
  for (const tinyxml2::XMLElement* child = e.FirstChildElement(); child; child = child->NextSiblingElement()) {
    index_ids(*child, by_id);
  }
}

// A <use> draws a copy of another element elsewhere, which is not read: where
// that copy could be the outline, which of the two is meant is unclear.
void refuse_uses_of_the_outline(const tinyxml2::XMLElement& root, const std::vector<const tinyxml2::XMLElement*>& uses,
                                const std::string& id) {
  if (uses.empty()) return;
  std::map<std::string, const tinyxml2::XMLElement*> by_id;
  index_ids(root, by_id);
  for (const tinyxml2::XMLElement* use : uses) {
    const char* href = use->Attribute("href");
    if (!href) href = use->Attribute("xlink:href");
    const char* own = use->Attribute("id");
    const bool chosen_itself = !id.empty() && own && id == own;
    const auto target = href && href[0] == '#' ? by_id.find(href + 1) : by_id.end();
    const tinyxml2::XMLElement* shape = target == by_id.end() ? nullptr : shape_within(*target->second, id);
    if (!chosen_itself && !shape) continue;
    throw DrawingError(fmt::format(
        "{} draws a copy of {}, and copies (<use>, an Inkscape clone) are not read: replace it by the shape "
        "itself (Inkscape: Edit > Clone > Unlink Clone){}.",
        describe(*use), shape ? describe(*shape) : fmt::format("\"{}\"", href ? href : ""),
        chosen_itself ? "" : ", or choose the outline by an id that the copy does not draw"));
  }
}

// A length attribute of a shape in user units: a number, "px" allowed (one px
// is one user unit there).
double user_length(const tinyxml2::XMLElement& e, const char* name, double otherwise) {
  const char* attribute = e.Attribute(name);
  if (!attribute) return otherwise;
  std::string text(attribute);
  text.erase(0, text.find_first_not_of(" \t\r\n"));
  text.erase(text.find_last_not_of(" \t\r\n") + 1);
  if (text.size() > 2 && text.compare(text.size() - 2, 2, "px") == 0) text.resize(text.size() - 2);
  double value = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || !std::isfinite(value)) {
    throw DrawingError(fmt::format("{} has {}=\"{}\", which is not a number in user units: give it as a plain number.",
                                   describe(e), name, attribute));
  }
  return value;
}

// A <rect>'s corners in its own coordinates: (x, y), (x + w, y), (x + w, y + h),
// (x, y + h), so that after the y flip edge 0 is its top, 1 its right side, 2 its
// bottom and 3 its left side (as drawn, before any mirroring transform).
std::vector<Vec2> rect_corners(const tinyxml2::XMLElement& e) {
  const double x = user_length(e, "x", 0.0), y = user_length(e, "y", 0.0);
  const double width = user_length(e, "width", 0.0), height = user_length(e, "height", 0.0);
  if (width <= 0.0 || height <= 0.0) {
    throw DrawingError(fmt::format("{} has width {:g} and height {:g}: a rectangle outline needs both > 0.",
                                   describe(e), width, height));
  }
  // rx and ry: "auto" (SVG 2's default) or 0 leave the corners square.
  auto radius = [&](const char* name) {
    const char* attribute = e.Attribute(name);
    return attribute && std::string_view(attribute) != "auto" ? user_length(e, name, 0.0) : 0.0;
  };
  if (radius("rx") > 0.0 || radius("ry") > 0.0) {
    throw DrawingError(fmt::format(
        "{} has rounded corners (rx, ry), and curves are not read (each straight piece would be an edge of "
        "its own): draw it with square corners (rx and ry unset or 0), or as a <path> of the straight edges "
        "you mean.",
        describe(e)));
  }
  return {{x, y}, {x + width, y}, {x + width, y + height}, {x, y + height}};
}

// The corners of the chosen element, each once, in its own coordinates.
std::vector<Vec2> element_corners(const tinyxml2::XMLElement& e) {
  const std::string name = local_name(e);
  if (name == "rect") return rect_corners(e);
  const char* attribute = e.Attribute(name == "path" ? "d" : "points");
  if (!attribute) {
    throw DrawingError(fmt::format("{} has no {} attribute.", describe(e), name == "path" ? "d" : "points"));
  }
  std::vector<Vec2> corners;
  bool closed = name == "polygon";
  try {
    if (name == "path") {
      const std::vector<SvgSubpath> subpaths = parse_svg_path_data(attribute);
      if (subpaths.size() != 1) {
        throw DrawingError(
            fmt::format("{} holds {} subpaths (one per moveto M or m); the outline is one closed ring: "
                        "draw it as one subpath, with holes and other shapes in other elements.",
                        describe(e), subpaths.size()));
      }
      corners = subpaths.front().points;
      closed = subpaths.front().closed;
    } else {
      corners = parse_svg_points(attribute);
    }
  } catch (const SvgPathError& error) {
    throw DrawingError(fmt::format("{} cannot be read: {}.", describe(e), error.what()));
  }
  // A ring drawn back to its start is closed, and its start is listed once.
  if (corners.size() > 1 && corners.front() == corners.back()) {
    corners.pop_back();
    closed = true;
  }
  if (!closed) {
    throw DrawingError(
        fmt::format("{} is open: it ends at ({:g}, {:g}), not where it starts ({:g}, {:g}). Close it "
                    "(a path ends with Z; a polygon is always closed).",
                    describe(e), corners.empty() ? 0.0 : corners.back().x(), corners.empty() ? 0.0 : corners.back().y(),
                    corners.empty() ? 0.0 : corners.front().x(), corners.empty() ? 0.0 : corners.front().y()));
  }
  return corners;
}

// The size of a root width or height in metres where it is absolute: CSS's
// units (a px is 1/96 in, a plain number is px); none for %, em, ex and the like,
// whose size depends on where the drawing is shown.
std::optional<double> absolute_length_metres(const char* attribute) {
  if (!attribute) return std::nullopt;
  const std::string text(attribute);
  const std::size_t start = text.find_first_not_of(" \t\r\n");
  if (start == std::string::npos) return std::nullopt;
  double value = 0.0;
  const auto [end, error] = std::from_chars(text.data() + start, text.data() + text.size(), value);
  if (error != std::errc() || !std::isfinite(value) || value <= 0.0) return std::nullopt;
  std::string unit(end, text.data() + text.size());
  unit.erase(0, unit.find_first_not_of(" \t\r\n"));
  unit.erase(unit.find_last_not_of(" \t\r\n") + 1);
  const double inch = 0.0254;
  const std::pair<const char*, double> units[] = {{"", inch / 96},  {"px", inch / 96}, {"pt", inch / 72},
                                                  {"pc", inch / 6}, {"in", inch},      {"cm", 0.01},
                                                  {"mm", 0.001}};
  for (const auto& [name, metres] : units) {
    if (unit == name) return value * metres;
  }
  return std::nullopt;
}

// The size of one user unit in metres, where the root's width or height is
// absolute and a viewBox maps user units onto it.
std::optional<UserUnitSize> user_unit_size(const tinyxml2::XMLElement& root, const std::vector<double>& view_box) {
  if (view_box.size() != 4) return std::nullopt;
  const char* width = root.Attribute("width");
  const char* height = root.Attribute("height");
  const std::optional<double> width_metres = absolute_length_metres(width);
  const std::optional<double> height_metres = absolute_length_metres(height);
  if (!width_metres && !height_metres) return std::nullopt;
  const std::optional<double> x_scale = width_metres ? std::optional(*width_metres / view_box[2]) : std::nullopt;
  const std::optional<double> y_scale = height_metres ? std::optional(*height_metres / view_box[3]) : std::nullopt;
  UserUnitSize size;
  if (x_scale && y_scale) {
    // preserveAspectRatio: "none" stretches x and y apart; otherwise the viewBox
    // is scaled evenly to fit inside the page ("meet", the default) or to cover it ("slice").
    const char* aspect = root.Attribute("preserveAspectRatio");
    const std::string_view aspect_text = aspect ? aspect : "";
    if (aspect_text.find("none") != std::string_view::npos &&
        std::abs(*x_scale / *y_scale - 1.0) > UserUnitSize::rounding) {
      throw DrawingError(
          fmt::format("its width=\"{}\" and height=\"{}\" stretch its viewBox by different amounts in x and y "
                      "(preserveAspectRatio=\"{}\"): make the page's width and height proportional to the viewBox's.",
                      width, height, aspect));
    }
    const bool slice = aspect_text.find("slice") != std::string_view::npos;
    size.metres = slice ? std::max(*x_scale, *y_scale) : std::min(*x_scale, *y_scale);
  } else {
    size.metres = x_scale ? *x_scale : *y_scale;
  }
  const bool by_width = x_scale && size.metres == *x_scale;
  size.source = by_width ? fmt::format("width=\"{}\" over its viewBox's width {:g}", width, view_box[2])
                         : fmt::format("height=\"{}\" over its viewBox's height {:g}", height, view_box[3]);
  return size;
}

}  // namespace

DrawnPolygon read_svg_outline(const std::filesystem::path& file, const std::string& id) {
  if (!std::filesystem::is_regular_file(file)) throw DrawingError("there is no such file.");
  tinyxml2::XMLDocument document;
  if (document.LoadFile(file.c_str()) != tinyxml2::XML_SUCCESS) {
    throw DrawingError(
        fmt::format("it is not an XML file that can be read ({}, line {}); save the drawing as plain SVG.",
                    document.ErrorIDToName(document.ErrorID()), document.ErrorLineNum()));
  }
  const tinyxml2::XMLElement* root = document.RootElement();
  if (!root || local_name(*root) != "svg") {
    throw DrawingError(
        fmt::format("its root element is <{}>, not <svg>: it is no SVG drawing.", root ? root->Name() : ""));
  }
  if (const char* transform = root->Attribute("transform")) {
    // SVG 2 applies it outside the viewBox, in the page's coordinates, and
    // viewers differ on its origin (the page's corner or its centre).
    throw DrawingError(fmt::format(
        "its root <svg> has transform=\"{}\", whose meaning viewers do not agree on: move the transform onto a "
        "<g> around the drawing.",
        transform));
  }
  // y points down in SVG: mirror it about the viewBox's bottom edge, so that
  // the bottom-left corner of the drawing's page is the origin.
  double bottom = 0.0;
  std::vector<double> view_box;
  if (const char* view_box_text = root->Attribute("viewBox")) {
    try {
      view_box = parse_svg_numbers(view_box_text);
    } catch (const SvgPathError&) {
    }
    if (view_box.size() != 4 || view_box[2] <= 0.0 || view_box[3] <= 0.0) {
      throw DrawingError(fmt::format(
          "its viewBox \"{}\" is not four numbers min-x min-y width height, width and height > 0.", view_box_text));
    }
    bottom = view_box[1] + view_box[3];
  }

  std::vector<Candidate> found;
  std::vector<const tinyxml2::XMLElement*> uses;
  collect(*root, Affine{}, found, uses);
  refuse_uses_of_the_outline(*root, uses, id);
  std::vector<Candidate> chosen;
  for (const Candidate& c : found) {
    const char* own = c.element->Attribute("id");
    if (id.empty() || (own && id == own)) chosen.push_back(c);
  }
  if (chosen.empty()) {
    if (id.empty()) {
      throw DrawingError("it holds no <path>, <polygon>, <polyline> or <rect>: draw the die's outline as one.");
    }
    std::string ids;
    for (const Candidate& c : found) {
      if (const char* own = c.element->Attribute("id")) ids += fmt::format("{}\"{}\"", ids.empty() ? "" : ", ", own);
    }
    throw DrawingError(fmt::format("it has no <path>, <polygon>, <polyline> or <rect> with id \"{}\"; {}.", id,
                                   ids.empty() ? "none of its elements has an id" : "the ids it has: " + ids));
  }
  if (chosen.size() > 1) {
    std::string list;
    for (std::size_t i = 0; i < chosen.size() && i < 10; ++i) list += "\n  " + describe(*chosen[i].element);
    if (chosen.size() > 10) list += fmt::format("\n  and {} more", chosen.size() - 10);
    throw DrawingError(
        fmt::format("it holds {} shapes that could be the outline:{}\nChoose one with id = \"...\" "
                    "(give the outline's element an id in the drawing if it has none).",
                    chosen.size(), list));
  }
  const Candidate& outline = chosen.front();
  DrawnPolygon result;
  result.name = describe(*outline.element);
  result.user_unit = user_unit_size(*root, view_box);
  for (const Vec2& p : element_corners(*outline.element)) {
    const Vec2 q = outline.to_root(p);
    result.corners.emplace_back(q.x(), bottom - q.y());
  }
  return result;
}

}  // namespace diefill::geometry
