#include "engines/dump_commands.hpp"

#include <fmt/format.h>

namespace diefill::engines {

namespace {

constexpr const char* particle_columns = "id type radius mass x y z vx vy vz fx fy fz omegax omegay omegaz";

// "c_ID[1] c_ID[2] ... c_ID[n]": LIGGGHTS' dump local takes no [*].
std::string indexed(const std::string& prefix, int n) {
  std::string s;
  for (int k = 1; k <= n; ++k) s += fmt::format("{}{}[{}]", k > 1 ? " " : "", prefix, k);
  return s;
}

// LIGGGHTS' dump_modify format takes the whole line: `ints` integers, then `floats` at 17 digits.
std::string line_format(int ints, int floats) {
  std::string s;
  for (int k = 0; k < ints + floats; ++k) s += k < ints ? (k ? " %d" : "%d") : (k ? " %.17g" : "%.17g");
  return s;
}

}  // namespace

std::string lammps_dump_commands(const DumpRequest& r) {
  std::string s;
  s += fmt::format("dump dfparticles all custom {} {}/particles.*.dump {}\n", r.every, r.folder, particle_columns);
  s += "dump_modify dfparticles format float %.17g sort id\n";
  // pair granular's single(): fx fy fz the central force only; p1-p3 the tangential force, p10-p12 x_I - x_J.
  s += fmt::format("compute {} all pair/local fx fy fz p1 p2 p3 p10 p11 p12\n", pair_compute);
  s += fmt::format("compute {} all property/local patom1 patom2\n", pair_ids_compute);
  s += fmt::format("dump dfpairs all local {} {}/pairs.*.dump c_{}[1] c_{}[2] {}\n", r.every, r.folder,
                   pair_ids_compute, pair_ids_compute, indexed(std::string("c_") + pair_compute, lammps_pair_columns));
  s += "dump_modify dfpairs format float %.17g\n";
  for (const std::string& fix : r.wall_fixes) {
    // The fix's `contacts` array for the atoms it touches (column 1 is 1 for them).
    s += fmt::format("dump dfw_{0} all custom {1} {2}/walls-{0}.*.dump id {3}\n", fix, r.every, r.folder,
                     indexed("f_" + fix, lammps_wall_columns));
    s += fmt::format("dump_modify dfw_{0} format float %.17g sort id thresh f_{0}[1] > 0.5\n", fix);
  }
  return s;
}

std::string liggghts_dump_commands(const DumpRequest& r) {
  std::string s;
  s += fmt::format("dump dfparticles all custom {} {}/particles.*.dump {}\n", r.every, r.folder, particle_columns);
  s += fmt::format("dump_modify dfparticles format \"{}\" sort id\n", line_format(2, 14));
  // Every mesh wall's contacts come from the last fix wall/gran with meshes: the deck has one.
  s += fmt::format("compute {} all pair/gran/local pos id force\n", pair_compute);
  s += fmt::format("compute {} all wall/gran/local pos id force\n", wall_compute);
  s += fmt::format("dump dfpairs all local {} {}/pairs.*.dump {}\n", r.every, r.folder,
                   indexed(std::string("c_") + pair_compute, liggghts_local_columns));
  s += fmt::format("dump_modify dfpairs format \"{}\"\n", line_format(0, liggghts_local_columns));
  s += fmt::format("dump dfwalls all local {} {}/walls.*.dump {}\n", r.every, r.folder,
                   indexed(std::string("c_") + wall_compute, liggghts_local_columns));
  s += fmt::format("dump_modify dfwalls format \"{}\"\n", line_format(0, liggghts_local_columns));
  return s;
}

}  // namespace diefill::engines
