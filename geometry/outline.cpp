#include "geometry/outline.hpp"

#include "geometry/polygon_clip.hpp"
#include "geometry/segment.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace diefill::geometry {

const char* to_string(EdgeKind kind) {
  switch (kind) {
    case EdgeKind::wall: return "wall";
    case EdgeKind::atmosphere: return "atmosphere";
    case EdgeKind::vent: return "vent";
  }
  return "?";
}

namespace {

std::string point_text(const Vec2& p) {
  std::ostringstream out;
  out << "(" << p.x() << ", " << p.y() << ")";
  return out.str();
}

std::string edge_text(int i, const Vec2& a, const Vec2& b) {
  return "edge " + std::to_string(i) + " from " + point_text(a) + " to " + point_text(b);
}

double cross(const Vec2& u, const Vec2& v) { return u.x() * v.y() - u.y() * v.x(); }

// Does the edge after `d0` (direction `d1`) go on along the same straight line?
bool goes_straight_on(const Vec2& d0, const Vec2& d1) {
  return d0.dot(d1) > 0.0 && std::abs(cross(d0, d1)) <= 1e-9 * d0.norm() * d1.norm();
}

// How two edges that are not neighbours meet, in words for a message ("" when
// they share no point). Points closer than `tolerance` count as one: corners
// come from decimal text, so a corner meant to lie on an edge is rarely on it
// to the last bit.
std::string how_edges_meet(int i, const Vec2& p0, const Vec2& p1, int j, const Vec2& q0, const Vec2& q1,
                           double tolerance) {
  // The corners of either edge that lie on the other.
  struct Touch {
    Vec2 at;
    int corner_of, lies_on;
  };
  std::vector<Touch> touches;
  for (const Vec2& p : {p0, p1}) {
    if (distance_to_segment(p, q0, q1) <= tolerance) touches.push_back({p, i, j});
  }
  for (const Vec2& q : {q0, q1}) {
    if (distance_to_segment(q, p0, p1) <= tolerance) touches.push_back({q, j, i});
  }
  for (size_t a = 0; a < touches.size(); ++a) {
    for (size_t b = a + 1; b < touches.size(); ++b) {
      // Two distinct points common to both straight edges: all between them is too.
      if ((touches[a].at - touches[b].at).norm() > tolerance) {
        return "overlap along one line from " + point_text(touches[a].at) + " to " + point_text(touches[b].at);
      }
    }
  }
  if (!touches.empty()) {
    const Touch& t = touches.front();
    const bool shared_corner = std::min((t.at - q0).norm(), (t.at - q1).norm()) <= tolerance &&
                               std::min((t.at - p0).norm(), (t.at - p1).norm()) <= tolerance;
    if (shared_corner) return "meet at the corner " + point_text(t.at) + ", so the outline pinches there";
    return "touch: the corner " + point_text(t.at) + " of edge " + std::to_string(t.corner_of) + " lies on edge " +
           std::to_string(t.lies_on);
  }
  // No corner on the other edge: they share a point only by crossing properly.
  const Vec2 dp = p1 - p0, dq = q1 - q0;
  const double s0 = cross(dp, q0 - p0), s1 = cross(dp, q1 - p0);
  const double t0 = cross(dq, p0 - q0), t1 = cross(dq, p1 - q0);
  if ((s0 < 0.0) != (s1 < 0.0) && (t0 < 0.0) != (t1 < 0.0)) {
    return "cross at " + point_text(p0 + t0 / (t0 - t1) * dp);
  }
  return "";
}

std::vector<double> sorted_unique(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  values.erase(std::unique(values.begin(), values.end()), values.end());
  return values;
}

}  // namespace

Outline::Outline(std::vector<Vec2> vertices, std::vector<EdgeKind> kinds)
    : vertices_(std::move(vertices)), kinds_(std::move(kinds)) {
  const int n = static_cast<int>(vertices_.size());
  if (n < 3) {
    throw OutlineError("an outline needs at least 3 corners, got " + std::to_string(n) + ".");
  }
  if (static_cast<int>(kinds_.size()) != n) {
    throw OutlineError("an outline of " + std::to_string(n) + " edges needs " + std::to_string(n) +
                       " edge kinds, got " + std::to_string(kinds_.size()) + ".");
  }
  for (const Vec2& v : vertices_) {
    if (!std::isfinite(v.x()) || !std::isfinite(v.y())) {
      throw OutlineError("corner " + point_text(v) + " is not a finite number.");
    }
  }
  auto vertex = [&](int i) -> const Vec2& { return vertices_[((i % n) + n) % n]; };
  bounds_.min = bounds_.max = vertices_[0];
  for (const Vec2& v : vertices_) {
    bounds_.min = bounds_.min.cwiseMin(v);
    bounds_.max = bounds_.max.cwiseMax(v);
  }
  // Closer than this, two points are one: a nanometre on a metre-sized die,
  // far below any particle, far above the round-off of decimal corners.
  const double tolerance = 1e-9 * (bounds_.max - bounds_.min).norm();

  for (int i = 0; i < n; ++i) {
    const Vec2 &a = vertex(i), &b = vertex(i + 1);
    if ((b - a).norm() <= tolerance) {
      throw OutlineError(edge_text(i, a, b) + " has zero length: remove the repeated corner.");
    }
    if (a.x() != b.x() && a.y() != b.y()) rectilinear_ = false;
  }
  for (int i = 0; i < n; ++i) {
    // The next edge may go on in the same direction (a split edge, e.g. for a
    // vent) or turn; going back along the same line folds the outline onto
    // itself, which shows as a far end of one edge lying on the other.
    const Vec2 &a = vertex(i), &b = vertex(i + 1), &c = vertex(i + 2);
    if (distance_to_segment(a, b, c) <= tolerance || distance_to_segment(c, a, b) <= tolerance) {
      throw OutlineError(edge_text((i + 1) % n, b, c) +
                         " doubles back over the edge before it: the outline self-intersects.");
    }
  }
  for (int i = 0; i < n; ++i) {
    const Vec2 &p0 = vertex(i), &p1 = vertex(i + 1);
    const Vec2 p_min = p0.cwiseMin(p1).array() - tolerance, p_max = p0.cwiseMax(p1).array() + tolerance;
    for (int j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // adjacent through the closing vertex
      const Vec2 &q0 = vertex(j), &q1 = vertex(j + 1);
      if ((q0.cwiseMax(q1).array() < p_min.array()).any() || (q0.cwiseMin(q1).array() > p_max.array()).any()) {
        continue;  // their bounding boxes are apart
      }
      const std::string meeting = how_edges_meet(i, p0, p1, j, q0, q1, tolerance);
      if (!meeting.empty()) {
        throw OutlineError(edge_text(i, p0, p1) + " and " + edge_text(j, q0, q1) + " " + meeting +
                           ": the outline self-intersects. List the corners in order round the die, each once.");
      }
    }
  }

  double twice_signed_area = 0.0;
  for (int i = 0; i < n; ++i) {
    twice_signed_area += vertex(i).x() * vertex(i + 1).y() - vertex(i + 1).x() * vertex(i).y();
  }
  area_ = 0.5 * std::abs(twice_signed_area);
  const bool counter_clockwise = twice_signed_area > 0.0;

  for (int i = 0; i < n; ++i) {
    Edge e;
    e.index = i;
    e.a = vertex(i);
    e.b = vertex(i + 1);
    const Vec2 t = (e.b - e.a).normalized();
    const Vec2 left(-t.y(), t.x());
    e.inward_normal = counter_clockwise ? left : Vec2(-left);
    e.kind = kinds_[i];
    edges_.push_back(e);
  }

  // Each edge's straight side: back and on while the neighbours go straight on.
  auto direction = [&](int i) -> Vec2 { return vertex(i + 1) - vertex(i); };
  for (int i = 0; i < n; ++i) {
    int first = i, last = i;
    while (first != (i + 1) % n && goes_straight_on(direction(first - 1), direction(first))) first = (first - 1 + n) % n;
    while (last != (first - 1 + n) % n && goes_straight_on(direction(last), direction(last + 1))) last = (last + 1) % n;
    double length = 0.0;
    for (int k = first;; k = (k + 1) % n) {
      length += direction(k).norm();
      if (k == last) break;
    }
    side_lengths_.push_back(length);
    side_edges_.emplace_back(first, last);
  }

  if (!rectilinear_) return;  // no rectangles tile a slanted edge
  std::vector<double> xs, ys;
  for (const Vec2& v : vertices_) {
    xs.push_back(v.x());
    ys.push_back(v.y());
  }
  x_breaks_ = sorted_unique(xs);
  y_breaks_ = sorted_unique(ys);
  // A tensor-grid cell never straddles an edge (edges lie on grid lines), so
  // its centre decides whether the whole cell is inside.
  for (size_t j = 0; j + 1 < y_breaks_.size(); ++j) {
    for (size_t i = 0; i + 1 < x_breaks_.size(); ++i) {
      const Box cell{{x_breaks_[i], y_breaks_[j]}, {x_breaks_[i + 1], y_breaks_[j + 1]}};
      if (contains(cell.centre())) rectangles_.push_back(cell);
    }
  }
}

std::vector<Edge> Outline::particle_walls() const {
  std::vector<Edge> walls;
  for (const Edge& e : edges_) {
    if (e.kind != EdgeKind::atmosphere) walls.push_back(e);
  }
  return walls;
}

std::vector<Gap> Outline::gaps_narrower_than(double width) const {
  const int n = static_cast<int>(edges_.size());
  auto sides_meet = [&](int i, int j) {
    const auto [first_i, last_i] = side_edges_[i];
    const auto [first_j, last_j] = side_edges_[j];
    return first_i == first_j || (last_i + 1) % n == first_j || (last_j + 1) % n == first_i;
  };
  std::vector<Gap> gaps;
  for (int i = 0; i < n; ++i) {
    const Edge& a = edges_[i];
    const Vec2 a_min = a.a.cwiseMin(a.b).array() - width, a_max = a.a.cwiseMax(a.b).array() + width;
    for (int j = i + 1; j < n; ++j) {
      const Edge& b = edges_[j];
      if ((b.a.cwiseMax(b.b).array() < a_min.array()).any() || (b.a.cwiseMin(b.b).array() > a_max.array()).any()) {
        continue;  // their bounding boxes are a width apart
      }
      if (sides_meet(i, j)) continue;
      // Edges of a simple polygon that do not meet: their distance is that of
      // an end of one to the other.
      Gap gap{i, j, std::numeric_limits<double>::infinity(), a.a, b.a};
      auto try_end = [&](const Vec2& end, const Edge& other, bool end_on_a) {
        const Vec2 d = other.b - other.a;
        const Vec2 foot = other.a + std::clamp((end - other.a).dot(d) / d.squaredNorm(), 0.0, 1.0) * d;
        const double distance = (end - foot).norm();
        if (distance >= gap.width) return;
        gap.width = distance;
        gap.on_a = end_on_a ? end : foot;
        gap.on_b = end_on_a ? foot : end;
      };
      try_end(a.a, b, true);
      try_end(a.b, b, true);
      try_end(b.a, a, false);
      try_end(b.b, a, false);
      if (gap.width >= width) continue;
      // Across the inside: the middle of the gap lies inside, and no other edge
      // passes nearer it than its two edges do (that edge would make a gap of its own).
      const Vec2 middle = 0.5 * (gap.on_a + gap.on_b);
      if (!contains(middle)) continue;
      const double slack = 1e-9 * (bounds_.max - bounds_.min).norm();
      const bool clear = std::all_of(edges_.begin(), edges_.end(), [&](const Edge& e) {
        return distance_to_segment(middle, e.a, e.b) >= 0.5 * gap.width - slack;
      });
      if (clear) gaps.push_back(gap);
    }
  }
  std::stable_sort(gaps.begin(), gaps.end(), [](const Gap& x, const Gap& y) { return x.width < y.width; });
  return gaps;
}

bool Outline::contains(const Vec2& p) const {
  if (!bounds_.contains(p)) return false;
  const double tolerance = 1e-12 * (bounds_.max - bounds_.min).norm();
  for (const Edge& e : edges_) {
    if (distance_to_segment(p, e.a, e.b) <= tolerance) return true;
  }
  // Crossing number along a ray towards +x; the half-open rule on y counts a
  // vertex on the ray once.
  bool inside = false;
  for (const Edge& e : edges_) {
    if ((e.a.y() > p.y()) != (e.b.y() > p.y())) {
      const double x_cross = e.a.x() + (p.y() - e.a.y()) * (e.b.x() - e.a.x()) / (e.b.y() - e.a.y());
      if (x_cross > p.x()) inside = !inside;
    }
  }
  return inside;
}

double Outline::area_inside(const Box& box) const {
  if (!rectilinear_) return area_in_box(vertices_, box);
  // The rectangle sum for a rectilinear outline: the same numbers to the last
  // bit as before slanted edges were allowed (regions, the common grid and its
  // regression results were measured with it).
  double area = 0.0;
  for (const Box& r : rectangles_) area += overlap_area(r, box);
  return area;
}

}  // namespace diefill::geometry
