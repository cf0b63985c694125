#pragma once
// Particle walls. In 2D a wall is a straight segment AB; space around it splits
// into five regions: the two sides (contact normal = the segment's normal
// toward the particle) and the regions beyond each end point (normal from the
// end point to the particle). One rule decides where walls meet, for every
// pair of segments in the list, whichever wall set each belongs to (the
// outline, a baffle, a feed shoe) and wherever the sets have moved: a
// contact at an end point V is dropped when another active segment passes
// through V and either has the particle's centre in its side region (that
// side answers) or has V as an end point too and comes first in the list
// (one owner per shared end point). So a particle at a convex corner gets one
// contact, not two; a particle in a concave corner touches both sides and
// gets two; at a collinear joint or a T-junction (an end point in the middle
// of another segment) the other segment's side answers instead of the end
// point. See segment_proximity.
// A wall may move with a prescribed velocity.

#include <algorithm>
#include <array>
#include <functional>
#include <limits>
#include <vector>

#include "dem/dimension.hpp"
#include "geometry/outline.hpp"
#include "geometry/segment.hpp"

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
  // segment (position in the wall list) that shares the end point, or -1,
  // among the segments connect_walls was given (one set: its joints are
  // rigid). Joints with other walls are found when a contact is evaluated.
  bool owns_a = true, owns_b = true;
  int neighbour_a = -1, neighbour_b = -1;
  // The wall set it moves with (SimulationSettings::wall_sets; -1: none) and
  // whether it is there now (a set appears and vanishes at given times).
  int set = -1;
  bool active = true;

  bool operator==(const Wall&) const = default;
};

// Walls and vents of the outline (atmosphere edges are open), connected.
std::vector<Wall<2>> walls_from_outline(const geometry::Outline& outline);

// Fills owns_*/neighbour_*: an end point shared by several segments (exactly
// equal coordinates) belongs to the first of them in list order. Only the
// precomputed part of the rule, for segments that never move apart;
// segment_proximity applies the rest to the whole list.
void connect_walls(std::vector<Wall<2>>& walls);

// Where a particle centre stands relative to a wall.
struct WallProximity2 {
  bool found = false;     // false: an end point that another wall answers for (or a centre on the wall)
  double distance = 0.0;  // from the nearest point of the wall to the centre
  Dimension<2>::Vec normal = Dimension<2>::Vec::Zero();  // unit, from the wall toward the centre
};

namespace detail {

// Whether a wall of the list is a segment under the five-region rule: every
// Wall<2>, the faces among Wall<3> (not planes or triangles).
template <typename W>
bool is_segment(const W& w) {
  if constexpr (requires { typename W::Kind; }) {
    return w.kind == W::Kind::face;
  } else {
    return true;
  }
}

// A point lies on another segment, or is its end point, within this share of
// the longer segment's length: round-off of walls placed at rest + d(t) only
// (1e-16 of the coordinates), far below any gap a particle could resolve.
inline constexpr double joint_tolerance = 1e-9;

// Whether another active segment of `walls` (not `self`, not `skip`) answers
// for the contact of walls[self] at its end point v, `length2` that wall's
// squared length: one passes through v (within joint_tolerance) and either
// has the centre in its side region or, v being its end point too, comes
// before `self` in the list.
template <typename W>
bool end_point_answered_elsewhere(const std::vector<W>& walls, std::size_t self, std::size_t skip,
                                  const Eigen::Vector2d& v, const Eigen::Vector2d& centre, double length2) {
  using Vec = Eigen::Vector2d;
  for (std::size_t o = 0; o < walls.size(); ++o) {
    const W& other = walls[o];
    if (o == self || o == skip || !other.active || !is_segment(other)) continue;
    const Vec oab = other.b - other.a;
    const double olength2 = oab.squaredNorm();
    if (!(olength2 > 0.0)) continue;  // a point, not a segment
    const double tolerance2 = joint_tolerance * joint_tolerance * std::max(length2, olength2);
    const Vec av = v - other.a;
    const double s = std::clamp(av.dot(oab) / olength2, 0.0, 1.0);
    if ((av - s * oab).squaredNorm() > tolerance2) continue;  // v is not on it
    const double ot = (centre - other.a).dot(oab) / olength2;
    if (ot > 0.0 && ot < 1.0) return true;  // its side answers
    if (o < self && (av.squaredNorm() <= tolerance2 || (v - other.b).squaredNorm() <= tolerance2)) return true;
  }
  return false;
}

}  // namespace detail

// The five-region rule for a segment a-b in the xy plane (a Wall<2>, or the
// outline edge of a Wall<3> face), `walls` the list it belongs to (`wall` one
// of its elements). A centre in the side region gets the side contact. A
// centre beyond an end point V gets the end point's contact unless another
// active segment of the list passes through V (within detail::joint_tolerance)
// and either has the centre in its side region (it answers with its side) or
// has V as an end point too and comes first in the list (one owner per shared
// end point). Decided from the walls' current positions, so it holds for wall
// sets that move, appear and vanish, whichever sets the walls belong to.
// Among the segments of one set (rigid, so their joints never change) the
// owns_*/neighbour_* of connect_walls answer first; the other segments are
// searched only for an end-point contact nearer than `reach` (a contact at or
// beyond reach is returned unchecked: the caller has no use for it).
template <typename W>
inline WallProximity2 segment_proximity(const W& wall, const std::vector<W>& walls, const Eigen::Vector2d& centre,
                                        double reach = std::numeric_limits<double>::infinity()) {
  using Vec = Eigen::Vector2d;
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
  // The segment of the same set that shares the end point (connect_walls):
  // the first in the list, which owns it; else it may take precedence with its
  // side region (collinear split edges, reflex corners).
  const int neighbour = at_a ? wall.neighbour_a : wall.neighbour_b;
  const bool neighbour_active = neighbour >= 0 && walls[static_cast<std::size_t>(neighbour)].active;
  if (!(at_a ? wall.owns_a : wall.owns_b) && neighbour_active) return result;
  if (neighbour_active) {
    const W& other = walls[static_cast<std::size_t>(neighbour)];
    const Vec oab = other.b - other.a;
    const double ot = (centre - other.a).dot(oab) / oab.squaredNorm();
    if (ot > 0.0 && ot < 1.0) return result;
  }
  const Vec d = centre - (at_a ? wall.a : wall.b);
  result.distance = d.norm();
  if (result.distance == 0.0) return result;
  // Any other segment through the end point (another set, the outline).
  if (result.distance < reach && !walls.empty() && !std::less<const W*>{}(&wall, walls.data()) &&
      std::less<const W*>{}(&wall, walls.data() + walls.size())) {
    const auto self = static_cast<std::size_t>(&wall - walls.data());
    const std::size_t skip = neighbour >= 0 ? static_cast<std::size_t>(neighbour) : walls.size();
    if (detail::end_point_answered_elsewhere(walls, self, skip, at_a ? wall.a : wall.b, centre, ab.squaredNorm())) {
      return WallProximity2{};
    }
  }
  result.found = true;
  result.normal = d / result.distance;
  return result;
}

// The nearest feature of `wall` to `centre` under the five-region rule;
// `walls` is the list `wall` belongs to (to look up neighbours and walls
// through its end points); `reach` as for segment_proximity.
inline WallProximity2 wall_proximity(const Wall<2>& wall, const std::vector<Wall<2>>& walls,
                                     const Dimension<2>::Vec& centre,
                                     double reach = std::numeric_limits<double>::infinity()) {
  return segment_proximity(wall, walls, centre, reach);
}

}  // namespace diefill::dem

namespace diefill::dem {

// Distance from a particle centre to a wall, for candidate lists.
inline double wall_distance(const Wall<2>& wall, const Dimension<2>::Vec& centre) {
  return geometry::distance_to_segment(centre, wall.a, wall.b);
}

inline void move_wall(Wall<2>& wall, double dt) {
  wall.a += wall.velocity * dt;
  wall.b += wall.velocity * dt;
}

}  // namespace diefill::dem

// ---------------------------------------------------------------------------
// 3D: the die is the outline extruded along z over [0, depth]. A wall is
// either a face, one outline edge a-b extruded over [z_min, z_max] (a
// rectangle; the five-region rule of its edge in xy decides side, vertical
// edge or corner, so convex vertical edges give one contact and concave ones
// two, as in 2D, also where faces of different sets meet; the xy rule takes
// no account of z, the faces of a study share one z range; beyond
// z_min/z_max the nearest point is on the rectangle's horizontal edge), a
// plane (the front and back walls), one-sided: a
// centre behind it has no contact, or a triangle (a piece of a surface mesh,
// two-sided). Triangles of one mesh share edges and corners; as in 2D, a
// shared feature answers once: a contact at a triangle's edge or corner
// counts only if that triangle owns the feature and no neighbour has the
// centre over its face (or, for a corner, over its face or one of its edges).
// Between triangles and faces or planes there is no such rule: a particle at
// a convex junction of a triangle's edge or corner and a face gets a contact
// from each.

namespace diefill::dem {

template <>
struct Wall<3> {
  using Vec = Dimension<3>::Vec;
  enum class Kind { face, plane, triangle };
  Kind kind = Kind::face;
  int index = 0;  // outline edge index (faces); edge count + 0 / + 1 (front / back planes)
  // Face: the edge in the xy plane and its extent in z.
  Eigen::Vector2d a = Eigen::Vector2d::Zero(), b = Eigen::Vector2d::Zero();
  double z_min = 0.0, z_max = 0.0;
  bool owns_a = true, owns_b = true;
  int neighbour_a = -1, neighbour_b = -1;
  // Plane: a point on it and its unit normal, toward the particles.
  Vec point = Vec::Zero(), normal = Vec::UnitZ();
  Vec velocity = Vec::Zero();
  int set = -1;         // as Wall<2>::set
  bool active = true;   // as Wall<2>::active
  // Triangle: its corners (edge k runs from corner k to corner k + 1), the
  // triangle (position in the wall list) across each edge or -1, and which
  // edges and corners it answers for (connect_triangles fills these).
  std::array<Vec, 3> corner{Vec::Zero(), Vec::Zero(), Vec::Zero()};
  std::array<int, 3> edge_neighbour{-1, -1, -1};
  std::array<bool, 3> owns_edge{true, true, true}, owns_corner{true, true, true};

  bool operator==(const Wall&) const = default;
};

// Faces of the outline's wall and vent edges over z in [0, depth], connected;
// with front_and_back also the planes z = 0 and z = depth.
std::vector<Wall<3>> walls_from_outline(const geometry::Outline& outline, double depth, bool front_and_back);
// Connects the faces' vertical edges (as connect_walls does in 2D) and the
// triangles' shared edges and corners (connect_triangles).
void connect_walls(std::vector<Wall<3>>& walls);

// A triangle wall with corners a, b, c (give index and velocity after).
Wall<3> triangle_wall(const Dimension<3>::Vec& a, const Dimension<3>::Vec& b, const Dimension<3>::Vec& c);
// Edges and corners that triangles share (exactly equal coordinates) belong to
// the first triangle in list order; each edge learns its neighbour across.
void connect_triangles(std::vector<Wall<3>>& walls);

// The nearest point of triangle abc to p, and which feature it lies on:
// 0 the face, 1 + k edge k (corner k to k + 1), 4 + k corner k (Ericson,
// Real-Time Collision Detection, 5.1.5).
struct TrianglePoint {
  Dimension<3>::Vec point;
  int feature;
};
TrianglePoint closest_point_on_triangle(const Dimension<3>::Vec& p, const std::array<Dimension<3>::Vec, 3>& corner);

struct WallProximity3 {
  bool found = false;
  double distance = 0.0;
  Dimension<3>::Vec normal = Dimension<3>::Vec::Zero();  // unit, from the wall toward the centre
};

WallProximity3 triangle_proximity(const Wall<3>& wall, const std::vector<Wall<3>>& walls,
                                  const Dimension<3>::Vec& centre);

// `reach` as for segment_proximity (faces only).
inline WallProximity3 wall_proximity(const Wall<3>& wall, const std::vector<Wall<3>>& walls,
                                     const Dimension<3>::Vec& centre,
                                     double reach = std::numeric_limits<double>::infinity()) {
  using Vec = Dimension<3>::Vec;
  WallProximity3 result;
  if (wall.kind == Wall<3>::Kind::triangle) return triangle_proximity(wall, walls, centre);
  if (wall.kind == Wall<3>::Kind::plane) {
    result.distance = (centre - wall.point).dot(wall.normal);
    if (!(result.distance > 0.0)) return result;
    result.found = true;
    result.normal = wall.normal;
    return result;
  }
  // The in-plane distance is at most the distance: at or beyond reach in the plane, beyond it.
  const WallProximity2 in_plane = segment_proximity(wall, walls, Eigen::Vector2d(centre.x(), centre.y()), reach);
  if (!in_plane.found) return result;
  const double dz = centre.z() - std::clamp(centre.z(), wall.z_min, wall.z_max);
  if (dz == 0.0) {  // beside the rectangle
    result.found = true;
    result.distance = in_plane.distance;
    result.normal = Vec(in_plane.normal.x(), in_plane.normal.y(), 0.0);
    return result;
  }
  const Vec d(in_plane.distance * in_plane.normal.x(), in_plane.distance * in_plane.normal.y(), dz);
  result.distance = d.norm();
  result.found = true;
  result.normal = d / result.distance;
  return result;
}

inline double wall_distance(const Wall<3>& wall, const Dimension<3>::Vec& centre) {
  if (wall.kind == Wall<3>::Kind::plane) return std::abs((centre - wall.point).dot(wall.normal));
  if (wall.kind == Wall<3>::Kind::triangle) return (centre - closest_point_on_triangle(centre, wall.corner).point).norm();
  const double in_plane = geometry::distance_to_segment(Eigen::Vector2d(centre.x(), centre.y()), wall.a, wall.b);
  const double dz = centre.z() - std::clamp(centre.z(), wall.z_min, wall.z_max);
  return std::sqrt(in_plane * in_plane + dz * dz);
}

inline void move_wall(Wall<3>& wall, double dt) {
  const Dimension<3>::Vec step = wall.velocity * dt;
  wall.point += step;
  for (auto& c : wall.corner) c += step;
  wall.a += step.head<2>();
  wall.b += step.head<2>();
  wall.z_min += step.z();
  wall.z_max += step.z();
}

}  // namespace diefill::dem
