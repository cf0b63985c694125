#pragma once
// Exact areas of overlap of a disk with the shapes measurements use: another
// disk (a measurement circle) and an axis-aligned rectangle (a grid cell or a
// region). Counting the exact area, not particle centres, is what makes a
// porosity of a measurement circle or a grid cell meaningful.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "geometry/box.hpp"

namespace diefill::dem {

// Area common to two disks of radii r1, r2 whose centres are d apart.
inline double disk_disk_overlap(double r1, double r2, double d) {
  if (d >= r1 + r2) return 0.0;
  const double small = std::min(r1, r2), large = std::max(r1, r2);
  if (d <= large - small) return std::numbers::pi * small * small;  // one inside the other
  // Two circular segments, one cut from each disk by the common chord.
  const double a1 = std::acos(std::clamp((d * d + r1 * r1 - r2 * r2) / (2.0 * d * r1), -1.0, 1.0));
  const double a2 = std::acos(std::clamp((d * d + r2 * r2 - r1 * r1) / (2.0 * d * r2), -1.0, 1.0));
  return r1 * r1 * (a1 - std::sin(2.0 * a1) / 2.0) + r2 * r2 * (a2 - std::sin(2.0 * a2) / 2.0);
}

namespace detail {

// Integral of sqrt(R^2 - u^2) from 0 to u (|u| <= R).
inline double half_chord_integral(double u, double R) {
  return 0.5 * (u * std::sqrt(std::max(0.0, R * R - u * u)) + R * R * std::asin(std::clamp(u / R, -1.0, 1.0)));
}

// Area of the part of a disk of radius R centred at the origin with X <= x and Y <= y.
inline double disk_quadrant_area(double x, double y, double R) {
  x = std::clamp(x, -R, R);
  if (y <= -R || x <= -R) return 0.0;
  y = std::min(y, R);
  const double xy = std::sqrt(std::max(0.0, R * R - y * y));  // where the line Y = y meets the circle
  // Over [a, b] of X: integral of the full chord 2 s(X), or of y + s(X) (the
  // chord below Y = y where the line cuts the disk), s(X) = sqrt(R^2 - X^2).
  auto chord = [&](double a, double b) {
    return b > a ? 2.0 * (half_chord_integral(b, R) - half_chord_integral(a, R)) : 0.0;
  };
  auto cut = [&](double a, double b) {
    return b > a ? y * (b - a) + half_chord_integral(b, R) - half_chord_integral(a, R) : 0.0;
  };
  if (y >= 0.0) {
    return chord(-R, std::min(x, -xy)) + cut(-xy, std::min(x, xy)) + chord(xy, x);
  }
  return cut(-xy, std::min(x, xy));  // below the centre only the middle X range reaches under y
}

}  // namespace detail

// Area common to a disk (centre c, radius R) and an axis-aligned box.
inline double disk_box_overlap(const Eigen::Vector2d& c, double R, const geometry::Box& box) {
  const double x0 = box.min.x() - c.x(), x1 = box.max.x() - c.x();
  const double y0 = box.min.y() - c.y(), y1 = box.max.y() - c.y();
  if (x0 >= R || y0 >= R || x1 <= -R || y1 <= -R) return 0.0;
  if (x0 <= -R && y0 <= -R && x1 >= R && y1 >= R) return std::numbers::pi * R * R;  // disk inside
  using detail::disk_quadrant_area;
  const double area = disk_quadrant_area(x1, y1, R) - disk_quadrant_area(x0, y1, R) -
                      disk_quadrant_area(x1, y0, R) + disk_quadrant_area(x0, y0, R);
  return std::clamp(area, 0.0, std::min(std::numbers::pi * R * R, box.area()));
}

}  // namespace diefill::dem
