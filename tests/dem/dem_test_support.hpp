#pragma once
// Small builders shared by the DEM tests: a settings block, a floor, a box outline.

#include <cmath>
#include <numbers>
#include <vector>

#include "dem/simulation.hpp"

namespace diefill::dem::test {

using Vec2 = Dimension<2>::Vec;

// Linear contacts of stiffness k everywhere, friction mu, no damping, no
// gravity, a fixed step dt for the whole run, no end criterion (2D or 3D).
template <int dim = 2>
SimulationSettings<dim> plain_settings(double k, double mu, double dt) {
  SimulationSettings<dim> s;
  s.gravity = Dimension<dim>::Vec::Zero();
  s.particle_law.normal.kn = k;
  s.particle_law.shear = {k, mu};
  s.wall_law = s.particle_law;
  s.skin = 0.001;
  s.time_step = {dt, 1L << 40, 0.8};
  s.end.equilibrium = false;
  return s;
}

inline Wall<2> segment(int index, Vec2 a, Vec2 b) {
  Wall<2> w;
  w.index = index;
  w.a = a;
  w.b = b;
  return w;
}

// A long horizontal floor at y = 0.
inline std::vector<Wall<2>> floor_wall() {
  std::vector<Wall<2>> walls{segment(0, {-10.0, 0.0}, {10.0, 0.0})};
  connect_walls(walls);
  return walls;
}

// A box [0, w] x [0, h], counter-clockwise from the origin: edge 0 floor,
// 1 right wall, 2 top (open to the atmosphere when open_top), 3 left wall.
inline geometry::Outline box_outline(double w, double h, bool open_top = true) {
  using geometry::EdgeKind;
  return geometry::Outline({{0.0, 0.0}, {w, 0.0}, {w, h}, {0.0, h}},
                           {EdgeKind::wall, EdgeKind::wall, open_top ? EdgeKind::atmosphere : EdgeKind::wall,
                            EdgeKind::wall});
}

inline Particles<2> one_disk(Vec2 x, double r, Vec2 v = Vec2::Zero(), double spin = 0.0, double density = 7800.0) {
  Particles<2> p;
  p.add(0, x, r, density, v, spin);
  return p;
}

}  // namespace diefill::dem::test
