#pragma once
// The distance from a point to a segment, for the outline's checks, the DEM's
// candidate lists and leak reports, and the CFD mesh's location in the die.
// Inline: the DEM's neighbour search takes it for every particle near a wall.

#include <Eigen/Core>
#include <algorithm>

namespace diefill::geometry {

// Distance from p to the segment ab (a != b), no ownership rules at the end points.
inline double distance_to_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

}  // namespace diefill::geometry
