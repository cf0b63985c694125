// The LAMMPS deck of an exported study (decks.hpp).
#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "engines/data_file.hpp"
#include "engines/decks.hpp"
#include "engines/dump_commands.hpp"

namespace diefill::engines {

double tsuji_alpha(double e) {
  return 1.2728 - 4.2783 * e + 11.087 * e * e - 22.348 * e * e * e + 27.467 * std::pow(e, 4) - 18.022 * std::pow(e, 5) +
         4.8218 * std::pow(e, 6);
}

double tsuji_restitution_for_alpha(double alpha) {
  if (!(alpha <= tsuji_alpha(0.0) && alpha >= tsuji_alpha(1.0))) {
    throw std::runtime_error(
        fmt::format("no restitution in [0, 1] gives Tsuji's damping coefficient {:.6g}: it "
                    "spans [{:.6g}, {:.6g}]",
                    alpha, tsuji_alpha(1.0), tsuji_alpha(0.0)));
  }
  double lo = 0.0, hi = 1.0;  // alpha falls monotonically over [0, 1]
  for (int k = 0; k < 200 && hi - lo > 1e-17; ++k) {
    const double mid = 0.5 * (lo + hi);
    (tsuji_alpha(mid) > alpha ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

namespace {

// pair_coeff / fix wall/gran arguments of one kind of linear contact: hooke
// with Tsuji's damping eta_n = alpha sqrt(m_eff kn), alpha = 2 zeta (DieFill's
// dashpot c = 2 zeta sqrt(kn m_eff)), given to LAMMPS as the restitution whose
// polynomial gives that alpha; no tangential dashpot; never pulling.
std::string linear_model(const LinearContact& c, const std::string& who) {
  if (c.damping_ratio == 0.0) {
    return fmt::format("hooke {:.17g} 0 tangential linear_history {:.17g} 0 {:.17g} damping mass_velocity", c.kn, c.kt,
                       c.friction);
  }
  double e = 0.0;
  try {
    e = tsuji_restitution_for_alpha(2.0 * c.damping_ratio);
  } catch (const std::runtime_error& err) {
    throw std::runtime_error(fmt::format(
        "the {} dashpot (damping ratio {:.4g}, from powder.damping.restitution) cannot be given to LAMMPS's Tsuji "
        "damping: {}; its polynomial covers restitutions from 0.234 to 0.9995 (and 1, no dashpot) for contacts "
        "that never pull",
        who, c.damping_ratio, err.what()));
  }
  return fmt::format("hooke {:.17g} {:.17g} tangential linear_history {:.17g} 0 {:.17g} damping tsuji limit_damping",
                     c.kn, e, c.kt, c.friction);
}

std::string header(const EngineStudy& s) {
  std::string out = fmt::format(
      "# {} for LAMMPS (written for 29 Sep 2021), by `diefill export`: docs/engines.md.\n"
      "# Run: ./run.sh [RANKS]   (or: lmp -in in.diefill; mpirun -np N lmp -in in.diefill)\n"
      "# SI units. {} {} of density {:g} kg/m^3, radii {:g} to {:g} m, as DieFill generates them.\n"
      "# Time step {:.6g} s: {}.\n# Differences from DieFill:\n",
      s.study_name, s.particles.size(), s.dimension == 2 ? "disks (unit thickness)" : "spheres", s.density,
      s.radius_min, s.radius_max, s.time_step, s.time_step_reason);
  for (const auto& d : s.differences) out += "#  - " + d + "\n";
  return out + "\n";
}

}  // namespace

Deck lammps_deck(const EngineStudy& s, const geometry::Outline& outline) {
  if (s.hertz) {
    throw std::runtime_error(
        s.study_name +
        ": powder.contact_model = \"hertz_mindlin\" is exported to liggghts only (its `gran model hertz tangential "
        "history` is DieFill's law); export with --to liggghts.");
  }
  Deck deck;
  const bool planar = s.dimension == 2;
  // Blocks as deep as two of the largest particles, or as the solid allows;
  // checked against DieFill's walls on centres half the smallest radius apart.
  std::vector<SolidBlock> blocks;
  try {
    blocks = solid_blocks(outline, 4.0 * s.radius_max);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(s.study_name + ": die.outline: " + e.what());
  }
  const std::string mismatch = blocks_mismatch(outline, blocks, s.radius_max, 0.5 * s.radius_min);
  if (!mismatch.empty()) {
    throw std::runtime_error(s.study_name +
                             ": die.outline: the die's walls cannot be represented exactly by LAMMPS "
                             "region blocks (" +
                             mismatch + "); export this die to liggghts (its walls a surface mesh).");
  }

  DataFileLayout layout;
  layout.title = fmt::format("{}: exported by diefill for LAMMPS (atom_style sphere)", s.study_name);
  layout.type.assign(s.particles.size(), 1);
  // 2D: the deck sets each disk's mass with `set density/disc` (LAMMPS 29 Sep
  // 2021's read_data takes a sphere's even in 2D); 3D: spheres of the density.
  layout.density.assign(s.particles.size(), s.density);
  layout.lo = {s.box_lo.x(), s.box_lo.y(), planar ? -s.radius_max : 0.0};
  layout.hi = {s.box_hi.x(), s.box_hi.y(), planar ? s.radius_max : s.depth};
  deck.files.push_back({"data.diefill", lammps_data_file(s, layout)});

  std::string in = header(s);
  in += fmt::format("variable dfsteps index {}   # override: -var dfsteps N\n", s.steps);
  in += "units si\n";
  if (planar) in += "dimension 2\n";
  in += "atom_style sphere\natom_modify map array\n";
  in += fmt::format("boundary f f {}\n", planar || s.periodic_z ? "p" : "f");
  in += "newton off\ncomm_modify vel yes\nread_data data.diefill\n";
  if (planar)
    in += fmt::format("set type 1 density/disc {:.17g}   # m = rho pi r^2: disks of unit thickness\n", s.density);
  in += fmt::format("neighbor {:.17g} bin\nneigh_modify delay 0 every 1 check yes\n\n", s.skin);
  in += fmt::format(
      "# hooke KN DAMP: DAMP is not the study's restitution ({:g}) but the one whose Tsuji polynomial gives\n"
      "# alpha = 2 zeta = {:.6g}, so that eta_n = alpha sqrt(m_eff kn) is DieFill's dashpot for every pair "
      "(docs/engines.md).\n",
      s.restitution, 2.0 * s.linear_particle.damping_ratio);
  in += "pair_style granular\n";
  in += "pair_coeff * * " + linear_model(s.linear_particle, "particle-particle") + "\n\n";

  const std::string wall_model = linear_model(s.linear_wall, "particle-wall");
  in +=
      "# The die's walls: blocks of solid, each its own wall fix (a union region gives NaN forces on\n"
      "# exterior contacts in LAMMPS 29 Sep 2021); each block carries the outline edges named.\n";
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const std::string id = fmt::format("dfwall{}", b);
    in += fmt::format("# {}: edges {}\n", id, fmt::join(blocks[b].edges, " "));
    in += fmt::format("region dfblock{} block {:.17g} {:.17g} {:.17g} {:.17g} INF INF side out units box\n", b,
                      blocks[b].lo.x(), blocks[b].hi.x(), blocks[b].lo.y(), blocks[b].hi.y());
    in += fmt::format("fix {} all wall/gran/region granular {} region dfblock{} contacts\n", id, wall_model, b);
    deck.walls.push_back({id, blocks[b].edges});
  }
  if (!planar && !s.periodic_z) {
    in += fmt::format("fix dffront all wall/gran granular {} zplane 0.0 NULL contacts\n", wall_model);
    in += fmt::format("fix dfback all wall/gran granular {} zplane NULL {:.17g} contacts\n", wall_model, s.depth);
    deck.walls.push_back({"dffront", {-1}});
    deck.walls.push_back({"dfback", {-2}});
  }
  in += fmt::format("\nfix dfgravity all gravity {:.17g} vector 0 -1 0\n", s.gravity);
  in +=
      planar ? "fix dfintegrate all nve/sphere disc\nfix dfplane all enforce2d\n" : "fix dfintegrate all nve/sphere\n";
  in += fmt::format("timestep {:.17g}\n\n", s.time_step);

  // Wall loads: the force the walls exert on the particles, per wall fix.
  std::string loads;
  for (const auto& w : deck.walls) {
    in += fmt::format("compute {0}load all reduce sum f_{0}[2] f_{0}[3] f_{0}[4]\n", w.id);
    loads += fmt::format(" c_{}load[*]", w.id);
  }
  in += fmt::format("fix dfloads all ave/time {0} 1 {0}{1} file wall_forces.txt   # on the particles, N{2}\n\n",
                    s.dump_every, loads, planar ? " per metre" : "");
  in += "compute dfrot all erotate/sphere\nthermo_style custom step time atoms ke c_dfrot\n";
  in += fmt::format("thermo {}\nthermo_modify lost ignore norm no\n", s.dump_every);
  if (planar) in += "compute_modify thermo_temp dynamic/dof yes\n";
  in += "\n";
  std::vector<std::string> fix_ids;
  for (const auto& w : deck.walls) fix_ids.push_back(w.id);
  in += lammps_dump_commands({s.dimension, s.dump_every, "dump", fix_ids});
  // The end state: a data file (powder.fill.from can start a study from it) and a
  // restart, which also keeps the contacts' shear history.
  in += "\nrun ${dfsteps}\nwrite_data end.data\nwrite_restart end.restart\n";
  deck.files.push_back({"in.diefill", in});
  return deck;
}

}  // namespace diefill::engines
