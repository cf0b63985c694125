// The LIGGGHTS deck of an exported study (decks.hpp).
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "dem/laws/linear_law.hpp"
#include "engines/data_file.hpp"
#include "engines/decks.hpp"
#include "engines/dump_commands.hpp"
#include "geometry/surface_stl.hpp"

namespace diefill::engines {
namespace {

// LIGGGHTS's hooke/stiffness dashpot is gamma m_eff per atom-type pair, where
// DieFill's is 2 zeta sqrt(kn m_eff) for every pair: exact for one m_eff
// only. The particles are put in radius classes of equal radius ratio
// (EngineStudy::radius_classes), each an atom type, and each type pair gets
// the gamma of its classes' geometric middle radii (the walls are the last
// type; a wall's m_eff is the particle's mass).
struct Classes {
  int count = 1;
  std::vector<double> mass;  // of each class's middle radius (kg per metre in 2D)
  std::vector<int> type;     // per particle, from 1
};

double particle_mass(const EngineStudy& s, double r) {
  return s.dimension == 2 ? s.density * std::numbers::pi * r * r : s.density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
}

Classes radius_classes_of(const EngineStudy& s) {
  Classes c;
  c.count = s.radius_classes;
  const double ratio = s.radius_max > s.radius_min ? std::log(s.radius_max / s.radius_min) : 0.0;
  for (int k = 0; k < c.count; ++k) {
    c.mass.push_back(particle_mass(s, s.radius_min * std::exp((k + 0.5) / c.count * ratio)));
  }
  for (const auto& p : s.particles) {
    const int k =
        ratio > 0.0 ? std::clamp(static_cast<int>(std::log(p.radius / s.radius_min) / ratio * c.count), 0, c.count - 1)
                    : 0;
    c.type.push_back(k + 1);
  }
  return c;
}

// A peratomtypepair matrix of `types` x `types` values, row by row.
template <typename F>
std::string type_pair_matrix(int types, F value) {
  std::string out;
  for (int i = 1; i <= types; ++i) {
    for (int j = 1; j <= types; ++j) out += fmt::format(" {:.17g}", value(i, j));
  }
  return out;
}

double effective_mass(double a, double b) { return a * b / (a + b); }

// The restitution LIGGGHTS's hertz gives a pair for DieFill's zeta: it sets
// zeta = -sqrt(5/6) beta with beta = ln e / sqrt(ln^2 e + pi^2).
double liggghts_hertz_restitution(double zeta) {
  if (zeta == 0.0) return 1.0;
  const double beta = -zeta / std::sqrt(5.0 / 6.0);
  if (!(beta > -1.0)) {
    throw std::runtime_error(
        fmt::format("the Hertz dashpot's damping ratio {:.4g} exceeds what LIGGGHTS's "
                    "coefficientRestitution gives (sqrt(5/6))",
                    zeta));
  }
  return std::exp(beta * std::numbers::pi / std::sqrt(1.0 - beta * beta));
}

// The die's walls and vents extruded over z, one mesh. In 2D beyond the
// particles' reach on both sides of z = 0; in 3D over [0, depth], with the
// front and back as rectangles over the die in the same mesh (a primitive
// plane's contacts are missing from wall/gran/local, which reports the last
// mesh wall fix only, and its forces from the mesh's total).
std::string die_surface(const EngineStudy& s, const geometry::Outline& outline) {
  const bool planar = s.dimension == 2;
  const double slab = 1.5 * s.radius_max;
  std::string stl = geometry::extruded_edges_stl(outline, {geometry::EdgeKind::wall, geometry::EdgeKind::vent}, "die",
                                                 planar ? -slab : 0.0, planar ? slab : s.depth);
  if (planar) return stl;
  const std::string end = "endsolid die\n";
  stl.resize(stl.size() - end.size());
  // Over the box's x-y extent exactly: LIGGGHTS deletes mesh elements with a node outside the box.
  const double x0 = s.box_lo.x(), y0 = s.box_lo.y(), x1 = s.box_hi.x(), y1 = s.box_hi.y();
  for (const auto& [z, normal] : {std::pair{0.0, -1.0}, std::pair{s.depth, 1.0}}) {
    // Counter-clockwise seen from outside the die (normal -z at the front, +z at the back).
    const std::array<std::array<double, 2>, 4> corner =
        normal < 0 ? std::array<std::array<double, 2>, 4>{{{x0, y0}, {x0, y1}, {x1, y1}, {x1, y0}}}
                   : std::array<std::array<double, 2>, 4>{{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}};
    for (const auto& tri : {std::array<int, 3>{0, 1, 2}, std::array<int, 3>{0, 2, 3}}) {
      stl += fmt::format("  facet normal 0 0 {}\n    outer loop\n", normal);
      for (int k : tri) stl += fmt::format("      vertex {} {} {}\n", corner[k][0], corner[k][1], z);
      stl += "    endloop\n  endfacet\n";
    }
  }
  return stl + end;
}

}  // namespace

Deck liggghts_deck(const EngineStudy& s, const geometry::Outline& outline) {
  if (s.dimension == 3 && s.periodic_z) {
    throw std::runtime_error(
        s.study_name +
        ": die.front_back = \"periodic\": LIGGGHTS 3.8's mesh walls fail in a periodic box (an assertion in "
        "region_neighbor_list); export this study to lammps, or set die.front_back = \"walls\".");
  }
  Deck deck;
  const bool planar = s.dimension == 2;
  const Classes classes = radius_classes_of(s);
  const int types = classes.count + 1, wall_type = types;

  // The box: the die's bounding box in x and y (particles leaving through an
  // open edge leave it); in z the slab of the 2D disks, or the die's depth.
  DataFileLayout layout;
  layout.title = fmt::format("{}: exported by diefill for LIGGGHTS (atom_style granular)", s.study_name);
  layout.atom_types = types;
  layout.type = classes.type;
  for (const auto& p : s.particles) {
    // 2D runs as spheres held in the plane: a density that gives each the disk's mass per metre.
    layout.density.push_back(planar ? 3.0 * s.density / (4.0 * p.radius) : s.density);
  }
  const double slab = 2.0 * s.radius_max;
  layout.lo = {s.box_lo.x(), s.box_lo.y(), planar ? -slab : -0.5 * s.radius_max};
  layout.hi = {s.box_hi.x(), s.box_hi.y(), planar ? slab : s.depth + 0.5 * s.radius_max};
  deck.files.push_back({"data.diefill", lammps_data_file(s, layout)});
  deck.files.push_back({"die.stl", die_surface(s, outline)});

  std::string in = fmt::format(
      "# {} for LIGGGHTS-PUBLIC (written for 3.8.0), by `diefill export`: docs/engines.md.\n"
      "# Run: ./run.sh [RANKS]   (or: liggghts -in in.diefill; mpirun -np N liggghts -in in.diefill)\n"
      "# SI units. {} {} of density {:g} kg/m^3, radii {:g} to {:g} m, as DieFill generates them;\n"
      "# atom types 1-{} are radius classes (their dashpots), type {} the walls.\n"
      "# Time step {:.6g} s: {}.\n# Differences from DieFill:\n",
      s.study_name, s.particles.size(), planar ? "disks (unit thickness, run as spheres in z = 0)" : "spheres",
      s.density, s.radius_min, s.radius_max, classes.count, wall_type, s.time_step, s.time_step_reason);
  for (const auto& d : s.differences) in += "#  - " + d + "\n";
  in += fmt::format("\nvariable dfsteps index {}   # override: -var dfsteps N\n", s.steps);
  in +=
      "atom_style granular\natom_modify map array\nboundary f f f\nnewton off\ncommunicate single vel yes\nunits si\n";
  if (planar) in += "processors * * 1   # the 2D study's thin slab: no split along z\n";
  in += "read_data data.diefill\n";
  in += fmt::format("neighbor {:.17g} bin\nneigh_modify delay 0\n\n", s.skin);

  std::string model;
  if (s.hertz) {
    const auto e_pair = liggghts_hertz_restitution(s.hertz_particle.damping_ratio);
    const auto e_wall = liggghts_hertz_restitution(s.hertz_wall.damping_ratio);
    std::string youngs, poisson;
    for (int t = 1; t <= types; ++t) {
      youngs += fmt::format(" {:.17g}", t == wall_type ? s.wall_youngs_modulus : s.youngs_modulus);
      poisson += fmt::format(" {:.17g}", t == wall_type ? s.wall_poisson_ratio : s.poisson_ratio);
    }
    in += fmt::format("fix dfm1 all property/global youngsModulus peratomtype{}\n", youngs);
    in += fmt::format("fix dfm2 all property/global poissonsRatio peratomtype{}\n", poisson);
    in += fmt::format(
        "# coefficientRestitution: what LIGGGHTS's beta needs to give DieFill's zeta {:.6g} (contacts that never "
        "pull)\n",
        s.hertz_particle.damping_ratio);
    in += fmt::format(
        "fix dfm3 all property/global coefficientRestitution peratomtypepair {}{}\n", types,
        type_pair_matrix(types, [&](int i, int j) { return i == wall_type || j == wall_type ? e_wall : e_pair; }));
    in += fmt::format("fix dfm4 all property/global coefficientFriction peratomtypepair {}{}\n", types,
                      type_pair_matrix(types, [&](int i, int j) {
                        return i == wall_type || j == wall_type ? s.hertz_wall.friction : s.hertz_particle.friction;
                      }));
    model = "hertz tangential history";
  } else {
    auto pick = [&](int i, int j, double particle, double wall) {
      return i == wall_type || j == wall_type ? wall : particle;
    };
    auto gamma = [&](int i, int j) {
      if (i == wall_type && j == wall_type) return 0.0;
      const double m = i == wall_type   ? classes.mass[static_cast<std::size_t>(j - 1)]
                       : j == wall_type ? classes.mass[static_cast<std::size_t>(i - 1)]
                                        : effective_mass(classes.mass[static_cast<std::size_t>(i - 1)],
                                                         classes.mass[static_cast<std::size_t>(j - 1)]);
      const LinearContact& c = i == wall_type || j == wall_type ? s.linear_wall : s.linear_particle;
      return 2.0 * c.damping_ratio * std::sqrt(c.kn / m);
    };
    in += fmt::format(
        "fix dfm1 all property/global kn peratomtypepair {}{}\n", types,
        type_pair_matrix(types, [&](int i, int j) { return pick(i, j, s.linear_particle.kn, s.linear_wall.kn); }));
    in += fmt::format(
        "fix dfm2 all property/global kt peratomtypepair {}{}\n", types,
        type_pair_matrix(types, [&](int i, int j) { return pick(i, j, s.linear_particle.kt, s.linear_wall.kt); }));
    in += fmt::format(
        "# gamman: 2 zeta sqrt(kn / m_eff) at the classes' middle radii (zeta {:.6g}, contacts that never pull)\n",
        s.linear_particle.damping_ratio);
    in += fmt::format("fix dfm3 all property/global gamman peratomtypepair {}{}\n", types,
                      type_pair_matrix(types, gamma));
    in += fmt::format("fix dfm4 all property/global gammat peratomtypepair {}{}\n", types,
                      type_pair_matrix(types, [](int, int) { return 0.0; }));
    in += fmt::format("fix dfm5 all property/global coefficientFriction peratomtypepair {}{}\n", types,
                      type_pair_matrix(types, [&](int i, int j) {
                        return pick(i, j, s.linear_particle.friction, s.linear_wall.friction);
                      }));
    model = "hooke/stiffness tangential history";
  }
  const std::string options = s.hertz ? "limitForce on" : "limitForce on tangential_damping off";
  in += fmt::format("pair_style gran model {} {}\npair_coeff * *\n\n", model, options);
  in += fmt::format("timestep {:.17g}\n", s.time_step);
  in += fmt::format("fix dfmesh all mesh/surface/stress file die.stl type {}\n", wall_type);
  in += fmt::format("fix dfwalls all wall/gran model {} mesh n_meshes 1 meshes dfmesh {}\n", model, options);
  deck.walls.push_back({"dfwalls", {}});
  for (const auto& e : outline.edges()) {
    if (e.kind != geometry::EdgeKind::atmosphere) deck.walls.back().edges.push_back(e.index);
  }
  if (!planar) deck.walls.back().edges.insert(deck.walls.back().edges.end(), {-1, -2});  // the front and back
  in +=
      fmt::format("fix dfgravity all gravity {:.17g} vector 0.0 -1.0 0.0\nfix dfintegrate all nve/sphere\n", s.gravity);
  // LIGGGHTS 3.8's mesh walls fail with the periodic z that `dimension 2`
  // needs: the 2D study runs in 3D, the spheres held in the plane z = 0.
  if (planar) in += "fix dfplane all setforce NULL NULL 0.0\n";
  in += "\n";
  in += fmt::format(
      "fix dfloads all ave/time {0} 1 {0} f_dfmesh[1] f_dfmesh[2] f_dfmesh[3] file wall_forces.txt   # on the mesh\n",
      s.dump_every);
  in += fmt::format(
      "compute dfrot all erotate/sphere\nthermo_style custom step atoms ke c_dfrot\nthermo {}\n"
      "thermo_modify lost ignore norm no\n\n",
      s.dump_every);
  std::vector<std::string> fix_ids;
  for (const auto& w : deck.walls) fix_ids.push_back(w.id);
  in += liggghts_dump_commands({s.dimension, s.dump_every, "dump", fix_ids});
  in += "\nrun ${dfsteps}\nwrite_data end.data\nwrite_restart end.restart\n";
  deck.files.push_back({"in.diefill", in});
  return deck;
}

}  // namespace diefill::engines
