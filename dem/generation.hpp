#pragma once
// Initial particles: those of the file powder.fill.from names, then lattice
// particles at rest, without overlap, on a triangular lattice in the fill
// region, filled from the top row down, on the sites clear of the file's.
// Radii are uniform in [r_min, r_max] from a seeded std::mt19937_64 through our
// own uniform mapping, so the same seed gives the same particles on every
// standard library.

#include <Eigen/Core>

#include <cstdint>
#include <vector>

#include "dem/particles.hpp"
#include "geometry/study.hpp"

namespace diefill::dem {

struct GenerationSpec {
  geometry::Box region;
  int count = 0;
  double radius_min = 0.0, radius_max = 0.0;
  double density = 0.0;
  std::uint64_t seed = 1;
  // Clearance between lattice neighbours and to the outline, as a fraction of radius_min.
  double gap_fraction = 0.1;
  // Particles already there (a 2D one at z = 0) that the lattice keeps the
  // same clearance from: a site that would overlap one is skipped.
  struct Occupied {
    Eigen::Vector3d centre;
    double radius = 0.0;
  };
  std::vector<Occupied> occupied{};
  std::int64_t first_id = 0;  // the generated particles' ids count up from it
};

// Throws std::runtime_error when the region holds fewer lattice sites than
// `count` (saying how many fit), or when a generated particle would lie
// outside the outline or overlap another.
Particles<2> generate_particles(const geometry::Outline& outline, const GenerationSpec& spec);

// 3D: the same planar lattice in layers along z over the die's depth (the
// outline extruded over z in [0, depth]), kept clear of the front and back.
Particles<3> generate_particles(const geometry::Outline& outline, const GenerationSpec& spec, double depth);

// The study's fill: study.particle_count() particles, seed study.dem.seed: the
// file's (powder.fill.from; ids 0 to M - 1 in the file's id order, masses from
// powder.density), then the lattice's (ids from M).
Particles<2> generate_particles(const Study& study);
// 3D: spheres in the fill region extruded over the die's depth.
Particles<3> generate_particles_3d(const Study& study);

// The study's initial powder as solid area in the outline's plane (3D: the
// spheres' volume per metre of depth), m^2: the mass the CFD cases start with
// over the solid density.
double generated_solid_area(const Study& study);

// A number in [0, 1) from the top 53 bits of one draw (identical everywhere).
inline double uniform01(std::uint64_t draw) { return static_cast<double>(draw >> 11) * 0x1.0p-53; }

}  // namespace diefill::dem
