#pragma once
// SVG's path data (the d attribute of <path>) and point lists (the points of
// <polygon> and <polyline>), straight segments only. Written here because no
// parser of path data is packaged for Debian 12 (nanosvg is not; librsvg only
// renders): the XML around them is tinyxml2's.

#include <stdexcept>
#include <string_view>
#include <vector>

#include "geometry/box.hpp"

namespace diefill::geometry {

// Path data or a point list that cannot be read; the message says where and why.
struct SvgPathError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// One subpath: from a moveto to the next moveto or the end.
struct SvgSubpath {
  std::vector<Vec2> points;  // as drawn; a closepath adds no point
  bool closed = false;       // ends with Z or z
};

// M, L, H, V and Z, absolute and relative, with SVG's implicit repetitions
// (pairs after a moveto are linetos). A curve (C, S, Q, T, A) or anything
// else throws SvgPathError.
std::vector<SvgSubpath> parse_svg_path_data(std::string_view d);

// "x1,y1 x2,y2 ...": an even count of numbers.
std::vector<Vec2> parse_svg_points(std::string_view points);

// Every number of a list (viewBox, a transform's arguments), separated by
// white space or commas.
std::vector<double> parse_svg_numbers(std::string_view text);

}  // namespace diefill::geometry
