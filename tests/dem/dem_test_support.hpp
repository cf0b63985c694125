#pragma once
// Small builders shared by the DEM tests: a settings block, a floor, a box outline, a small bed.

#include <cmath>
#include <numbers>
#include <vector>

#include "dem/generation.hpp"
#include "dem/simulation.hpp"
#include "dem/walls.hpp"

namespace diefill::dem::test {

using Vec2 = Dimension<2>::Vec;

// Linear contacts of stiffness k everywhere, friction mu, no damping, no
// gravity, a fixed step dt for the whole run, no end criterion (2D or 3D).
template <int dim = 2>
SimulationSettings<dim> plain_settings(double k, double mu, double dt) {
  SimulationSettings<dim> s;
  s.gravity = Dimension<dim>::Vec::Zero();
  s.linear_laws().particle.normal.kn = k;
  s.linear_laws().particle.shear = {k, mu};
  s.linear_laws().wall = s.linear_laws().particle;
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

// 60 steel disks of 4-5 mm placed in `region` (seed 5).
inline GenerationSpec sixty_disks(const geometry::Box& region) {
  GenerationSpec spec;
  spec.region = region;
  spec.count = 60;
  spec.radius_min = 0.004;
  spec.radius_max = 0.005;
  spec.density = 7800.0;
  spec.seed = 5;
  return spec;
}

// Their settings: gravity, local damping 0.7, 500 fixed cycles of 2e-5 s, then adaptive.
inline SimulationSettings<2> falling_disk_settings() {
  SimulationSettings<2> s = plain_settings(1e8, 0.3, 2e-5);
  s.gravity = Vec2(0.0, -9.81);
  s.local_damping = 0.7;
  s.time_step = {2e-5, 500, 0.8};
  return s;
}

// 60 disks of 4-5 mm falling into a box 0.1 m wide onto its floor and
// settling (local damping 0.7, gravity): contacts, rebuilds, shear histories.
// `end`: its end criteria (default: plain_settings', none).
inline Simulation<2> small_bed(const DemEnd* end = nullptr) {
  const auto outline = box_outline(0.1, 0.2);
  SimulationSettings<2> s = falling_disk_settings();
  if (end) s.end = *end;
  return Simulation<2>(walls_from_outline(outline), generate_particles(outline, sixty_disks({{0.0, 0.0}, {0.1, 0.08}})),
                       s, outline);
}

}  // namespace diefill::dem::test
