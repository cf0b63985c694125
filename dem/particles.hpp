#pragma once
// Particle state as a structure of arrays (one array per field, all the same
// length, index = memory order). Velocities and spins are the half-step values
// v(t - dt/2) of the centred-difference scheme.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "dem/dimension.hpp"

namespace diefill::dem {

template <int dim>
struct Particles {
  using Vec = typename Dimension<dim>::Vec;
  using Spin = typename Dimension<dim>::Spin;

  std::vector<Vec> position;
  std::vector<Vec> velocity;
  std::vector<Spin> spin;  // angular velocity
  std::vector<double> radius;
  std::vector<double> mass;
  std::vector<double> inertia;
  std::vector<std::int64_t> id;
  // (The contact forces and torques are summed inside the solver, in
  // Simulation's per-particle PairSums: they are not part of the state.)

  std::size_t size() const { return position.size(); }

  // Appends a particle of the given density; mass and inertia follow from dim.
  void add(std::int64_t particle_id, const Vec& x, double r, double density, const Vec& v = Vec::Zero(),
           Spin omega = Dimension<dim>::zero_spin()) {
    const double m = Dimension<dim>::mass(density, r);
    id.push_back(particle_id);
    position.push_back(x);
    velocity.push_back(v);
    spin.push_back(omega);
    radius.push_back(r);
    mass.push_back(m);
    inertia.push_back(Dimension<dim>::inertia(m, r));
  }

  bool operator==(const Particles&) const = default;
};

}  // namespace diefill::dem
