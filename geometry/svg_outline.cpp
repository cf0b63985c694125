// A die outline from an SVG drawing: tinyxml2 reads the XML, svg_path_data
// the geometry of the one <path>, <polygon> or <polyline> chosen.
#include <fmt/format.h>
#include <tinyxml2.h>

#include <cmath>
#include <cstring>
#include <numbers>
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

struct Candidate {
  const tinyxml2::XMLElement* element;
  Affine to_root;
};

void collect(const tinyxml2::XMLElement& parent, const Affine& to_root, std::vector<Candidate>& found) {
  for (const tinyxml2::XMLElement* e = parent.FirstChildElement(); e; e = e->NextSiblingElement()) {
    const std::string name = local_name(*e);
    if (is_not_drawn(name)) continue;
    if (name == "svg") {
      throw DrawingError(
          fmt::format("{} is an <svg> inside the drawing, which is not read: draw the outline in the "
                      "top-level <svg>.",
                      describe(*e)));
    }
    const Affine here = to_root.then_inner(parse_transform(*e));
    if (name == "path" || name == "polygon" || name == "polyline") found.push_back({e, here});
    collect(*e, here, found);
  }
}

// The corners of the chosen element, each once, in its own coordinates.
std::vector<Vec2> element_corners(const tinyxml2::XMLElement& e) {
  const std::string name = local_name(e);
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
  // y points down in SVG: mirror it about the viewBox's bottom edge, so that
  // the bottom-left corner of the drawing's page is the origin.
  double bottom = 0.0;
  if (const char* view_box = root->Attribute("viewBox")) {
    std::vector<double> box;
    try {
      box = parse_svg_numbers(view_box);
    } catch (const SvgPathError&) {
    }
    if (box.size() != 4) {
      throw DrawingError(fmt::format("its viewBox \"{}\" is not four numbers min-x min-y width height.", view_box));
    }
    bottom = box[1] + box[3];
  }

  std::vector<Candidate> found;
  collect(*root, Affine{}, found);
  std::vector<Candidate> chosen;
  for (const Candidate& c : found) {
    const char* own = c.element->Attribute("id");
    if (id.empty() || (own && id == own)) chosen.push_back(c);
  }
  if (chosen.empty()) {
    if (id.empty()) throw DrawingError("it holds no <path>, <polygon> or <polyline>: draw the die's outline as one.");
    std::string ids;
    for (const Candidate& c : found) {
      if (const char* own = c.element->Attribute("id")) ids += fmt::format("{}\"{}\"", ids.empty() ? "" : ", ", own);
    }
    throw DrawingError(fmt::format("it has no <path>, <polygon> or <polyline> with id \"{}\"; {}.", id,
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
  for (const Vec2& p : element_corners(*outline.element)) {
    const Vec2 q = outline.to_root(p);
    result.corners.emplace_back(q.x(), bottom - q.y());
  }
  return result;
}

}  // namespace diefill::geometry
