#include "geometry/outline.hpp"

#include <algorithm>
#include <cmath>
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

// Do two axis-parallel segments share at least one point?
bool segments_touch(const Vec2& a0, const Vec2& a1, const Vec2& b0, const Vec2& b1) {
  const double ax0 = std::min(a0.x(), a1.x()), ax1 = std::max(a0.x(), a1.x());
  const double ay0 = std::min(a0.y(), a1.y()), ay1 = std::max(a0.y(), a1.y());
  const double bx0 = std::min(b0.x(), b1.x()), bx1 = std::max(b0.x(), b1.x());
  const double by0 = std::min(b0.y(), b1.y()), by1 = std::max(b0.y(), b1.y());
  return ax0 <= bx1 && bx0 <= ax1 && ay0 <= by1 && by0 <= ay1;
}

double distance_to_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * ab)).norm();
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
  if (n < 4) {
    throw OutlineError("an outline needs at least 4 corners, got " + std::to_string(n) + ".");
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

  for (int i = 0; i < n; ++i) {
    const Vec2 &a = vertex(i), &b = vertex(i + 1);
    if (a == b) {
      throw OutlineError(edge_text(i, a, b) + " has zero length: remove the repeated corner.");
    }
    if (a.x() != b.x() && a.y() != b.y()) {
      throw OutlineError(edge_text(i, a, b) +
                         " is not axis-parallel: each edge must keep either x or y constant.");
    }
  }
  for (int i = 0; i < n; ++i) {
    // The next edge may go on in the same direction (a split edge, e.g. for a
    // vent) or turn; going back along the same line folds the outline onto itself.
    const Vec2 d0 = vertex(i + 1) - vertex(i), d1 = vertex(i + 2) - vertex(i + 1);
    const double cross = d0.x() * d1.y() - d0.y() * d1.x();
    if (cross == 0.0 && d0.dot(d1) < 0.0) {
      throw OutlineError(edge_text((i + 1) % n, vertex(i + 1), vertex(i + 2)) +
                         " doubles back over the edge before it: the outline self-intersects.");
    }
  }
  for (int i = 0; i < n; ++i) {
    for (int j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // adjacent through the closing vertex
      if (segments_touch(vertex(i), vertex(i + 1), vertex(j), vertex(j + 1))) {
        throw OutlineError(edge_text(i, vertex(i), vertex(i + 1)) + " and " +
                           edge_text(j, vertex(j), vertex(j + 1)) +
                           " cross or touch: the outline self-intersects.");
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

  bounds_.min = bounds_.max = vertices_[0];
  std::vector<double> xs, ys;
  for (const Vec2& v : vertices_) {
    bounds_.min = bounds_.min.cwiseMin(v);
    bounds_.max = bounds_.max.cwiseMax(v);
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
  double area = 0.0;
  for (const Box& r : rectangles_) area += overlap_area(r, box);
  return area;
}

}  // namespace diefill::geometry
