#pragma once
// What differs between 2D (disks) and 3D (spheres), in one small trait: the
// vector type, the spin (a scalar in 2D, a vector in 3D), cross products and
// the mass and inertia of a particle. Everything else is written once as
// `template <int dim>`.

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products (3D)
#include <cmath>
#include <numbers>

namespace diefill::dem {

template <int dim>
struct Dimension;

// 2D: disks of unit thickness (PFC2D's convention), spin about z.
template <>
struct Dimension<2> {
  using Vec = Eigen::Vector2d;
  using Spin = double;

  // Mass per metre of thickness and the moment of inertia of a uniform disk.
  static double mass(double density, double radius) { return density * std::numbers::pi * radius * radius; }
  static double inertia(double mass, double radius) { return 0.5 * mass * radius * radius; }

  static Spin zero_spin() { return 0.0; }
  // The point in the outline's plane (3D: the die is the outline extruded along z).
  static Eigen::Vector2d in_plane(const Vec& x) { return x; }
  // omega x r for omega along z.
  static Vec spin_cross(Spin omega, const Vec& r) { return Vec(-omega * r.y(), omega * r.x()); }
  // r x f, the z component.
  static Spin moment(const Vec& r, const Vec& f) { return r.x() * f.y() - r.y() * f.x(); }
  static double squared_norm(Spin omega) { return omega * omega; }
  static bool finite(Spin s) { return std::isfinite(s); }
  // PFC local damping per degree of freedom: -alpha |F| sign(v).
  static Spin local_damping(Spin torque, Spin omega, double alpha) {
    return -alpha * std::abs(torque) * ((omega > 0.0) - (omega < 0.0));
  }
  // The stored shear force turned into the current contact plane. In 2D the
  // plane is a line: keep the tangential component only (the rotation per
  // step is tiny, so the magnitude lost, ~angle^2/2, is negligible).
  template <typename V>
  static V rotate_into_plane(const V& shear, const V& normal) {
    return shear - shear.dot(normal) * normal;
  }
};

// 3D: spheres.
template <>
struct Dimension<3> {
  using Vec = Eigen::Vector3d;
  using Spin = Eigen::Vector3d;

  static double mass(double density, double radius) {
    return density * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
  }
  static double inertia(double mass, double radius) { return 0.4 * mass * radius * radius; }

  static Spin zero_spin() { return Spin::Zero(); }
  static Eigen::Vector2d in_plane(const Vec& x) { return x.head<2>(); }
  static Vec spin_cross(const Spin& omega, const Vec& r) { return omega.cross(r); }
  static Spin moment(const Vec& r, const Vec& f) { return r.cross(f); }
  static double squared_norm(const Spin& omega) { return omega.squaredNorm(); }
  static bool finite(const Spin& s) { return s.allFinite(); }
  static Spin local_damping(const Spin& torque, const Spin& omega, double alpha) {
    return -alpha * torque.cwiseAbs().cwiseProduct(omega.cwiseSign());
  }
  // Project onto the tangent plane and restore the magnitude (a rotation).
  template <typename V>
  static V rotate_into_plane(const V& shear, const V& normal) {
    const double before = shear.squaredNorm();
    V rotated = shear - shear.dot(normal) * normal;
    const double after = rotated.squaredNorm();
    return rotated * (after > 0.0 ? std::sqrt(before / after) : 1.0);  // a select, no branch (pair_lanes.hpp)
  }
};

// The z component of a separation taken to the nearest periodic image, for a
// die that repeats along z with period `period` (<= 0: not periodic). The one
// place the minimum-image rule is written: pairs, neighbour search, contact
// branches and measurements all take it from here.
inline double nearest_image_z(double dz, double period) {
  return period > 0.0 ? dz - period * std::round(dz / period) : dz;
}

// Local damping of a force vector, per component (works for any dim).
template <typename Vec>
Vec local_damping_vector(const Vec& force, const Vec& velocity, double alpha) {
  return -alpha * force.cwiseAbs().cwiseProduct(velocity.cwiseSign());
}

// A point or vector in 3D (2D: z = 0): for departures and ParaView.
template <typename Vec>
Eigen::Vector3d as_3d(const Vec& v) {
  if constexpr (Vec::RowsAtCompileTime == 2) {
    return Eigen::Vector3d(v.x(), v.y(), 0.0);
  } else {
    return v;
  }
}

}  // namespace diefill::dem
