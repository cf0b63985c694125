#pragma once
// An axis-aligned box: named regions, the fill region, CFD blocks, grid cells.

#include <Eigen/Core>
#include <algorithm>

namespace diefill::geometry {

using Vec2 = Eigen::Vector2d;

struct Box {
  Vec2 min{0.0, 0.0};
  Vec2 max{0.0, 0.0};

  double width() const { return max.x() - min.x(); }
  double height() const { return max.y() - min.y(); }
  double area() const { return width() * height(); }
  Vec2 centre() const { return 0.5 * (min + max); }
  bool contains(const Vec2& p) const {
    return p.x() >= min.x() && p.x() <= max.x() && p.y() >= min.y() && p.y() <= max.y();
  }
  bool operator==(const Box& other) const { return min == other.min && max == other.max; }
};

// Area of the intersection of two boxes (0 when they do not overlap).
inline double overlap_area(const Box& a, const Box& b) {
  const double w = std::min(a.max.x(), b.max.x()) - std::max(a.min.x(), b.min.x());
  const double h = std::min(a.max.y(), b.max.y()) - std::max(a.min.y(), b.min.y());
  return (w > 0.0 && h > 0.0) ? w * h : 0.0;
}

}  // namespace diefill::geometry
