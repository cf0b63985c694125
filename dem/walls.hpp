#pragma once
// Particle walls. In 2D a wall is a straight segment AB; space around it splits
// into five regions: the two sides (contact normal = the segment's normal
// toward the particle) and the regions beyond each end point (normal from the
// end point to the particle). An end point shared by two segments belongs to
// one of them only, so a particle at a convex corner gets one contact, not two;
// a particle in a concave corner touches both sides and gets two.
// A wall may move with a prescribed velocity.

#include <algorithm>
#include <vector>

#include "dem/dimension.hpp"
#include "geometry/outline.hpp"

namespace diefill::dem {

template <int dim>
struct Wall;

template <>
struct Wall<2> {
  using Vec = Dimension<2>::Vec;
  int index = 0;  // outline edge index (for messages and output)
  Vec a = Vec::Zero(), b = Vec::Zero();
  Vec velocity = Vec::Zero();  // prescribed; enters the contact's relative velocity
  // Whether this segment answers for contacts at its end points, and the
  // segment (position in the wall list) that shares the end point, or -1.
  bool owns_a = true, owns_b = true;
  int neighbour_a = -1, neighbour_b = -1;

  bool operator==(const Wall&) const = default;
};

// Walls and vents of the outline (atmosphere edges are open), connected.
std::vector<Wall<2>> walls_from_outline(const geometry::Outline& outline);

// Fills owns_*/neighbour_*: an end point shared by several segments belongs to
// the first of them in list order.
void connect_walls(std::vector<Wall<2>>& walls);

// Where a particle centre stands relative to a wall.
struct WallProximity2 {
  bool found = false;     // false: the nearest feature is an end point this wall does not own
  double distance = 0.0;  // from the nearest point of the wall to the centre
  Dimension<2>::Vec normal = Dimension<2>::Vec::Zero();  // unit, from the wall toward the centre
};

// The nearest feature of `wall` to `centre` under the five-region rule;
// `walls` is the list `wall` belongs to (to look up neighbours).
inline WallProximity2 wall_proximity(const Wall<2>& wall, const std::vector<Wall<2>>& walls,
                                     const Dimension<2>::Vec& centre) {
  using Vec = Dimension<2>::Vec;
  const Vec ab = wall.b - wall.a;
  const double t = (centre - wall.a).dot(ab) / ab.squaredNorm();
  WallProximity2 result;
  if (t > 0.0 && t < 1.0) {  // side region
    const Vec foot = wall.a + t * ab;
    const Vec d = centre - foot;
    result.distance = d.norm();
    if (result.distance == 0.0) return result;  // centre on the wall: no defined normal
    result.found = true;
    result.normal = d / result.distance;
    return result;
  }
  const bool at_a = t <= 0.0;
  if (!(at_a ? wall.owns_a : wall.owns_b)) return result;
  // The end point is shared: the neighbour's side region takes precedence
  // (collinear split edges, reflex corners).
  const int neighbour = at_a ? wall.neighbour_a : wall.neighbour_b;
  if (neighbour >= 0) {
    const Wall<2>& other = walls[static_cast<std::size_t>(neighbour)];
    const Vec oab = other.b - other.a;
    const double ot = (centre - other.a).dot(oab) / oab.squaredNorm();
    if (ot > 0.0 && ot < 1.0) return result;
  }
  const Vec d = centre - (at_a ? wall.a : wall.b);
  result.distance = d.norm();
  if (result.distance == 0.0) return result;
  result.found = true;
  result.normal = d / result.distance;
  return result;
}

// Distance from a point to a segment (no ownership rules): for candidate lists.
inline double distance_to_segment(const Dimension<2>::Vec& p, const Dimension<2>::Vec& a,
                                  const Dimension<2>::Vec& b) {
  const Dimension<2>::Vec ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

}  // namespace diefill::dem

namespace diefill::dem {

// Distance from a particle centre to a wall, for candidate lists.
inline double wall_distance(const Wall<2>& wall, const Dimension<2>::Vec& centre) {
  return distance_to_segment(centre, wall.a, wall.b);
}

inline void move_wall(Wall<2>& wall, double dt) {
  wall.a += wall.velocity * dt;
  wall.b += wall.velocity * dt;
}

}  // namespace diefill::dem
