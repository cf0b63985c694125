#pragma once
// Clipping a polygon to an axis-aligned band or box, and its area: what gives
// the share of a box (a region, a grid cell) inside an outline with slanted edges.

#include <vector>

#include "geometry/box.hpp"

namespace diefill::geometry {

// A closed ring of corners, each listed once, either way round.
using Ring = std::vector<Vec2>;

// The signed area by the shoelace sum: positive for a counter-clockwise ring.
double signed_area(const Ring& ring);

// The part of `ring` with lo <= coordinate `axis` (0: x, 1: y) <= hi, by
// Sutherland-Hodgman. The ring may be concave: the result may then run along
// the band's sides twice in opposite directions (zero-width bridges), which
// adds nothing to its area. Empty when nothing lies in the band.
Ring clip_to_band(const Ring& ring, int axis, double lo, double hi);

// The part of `ring` inside `box` (a band in x, then one in y).
Ring clip_to_box(const Ring& ring, const Box& box);

// Area of the part of the simple polygon `ring` inside `box`. Exact up to
// round-off for any simple polygon, convex or not (see polygon_clip.cpp).
double area_in_box(const Ring& ring, const Box& box);

}  // namespace diefill::geometry
