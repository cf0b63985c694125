#pragma once
// The dump commands an exported deck runs, and the files they write: what
// `diefill compare --dem-from ENGINE:DIR` reads back (compare/engine_dump.hpp).
//
// Every file is one step's, named KIND.STEP.dump in the dump folder (the
// engine puts the step for the '*'), and holds whole rows at 17 digits:
//   particles.STEP.dump   dump custom: id type radius mass x y z vx vy vz fx fy fz omegax omegay omegaz
//   pairs.STEP.dump       particle-particle contacts, dump local (columns below)
//   LAMMPS walls-FIX.STEP.dump   one per wall fix: dump custom of the fix's `contacts` array, touching atoms only
//   LIGGGHTS walls.STEP.dump     dump local of compute wall/gran/local (the mesh wall's contacts)

#include <string>
#include <vector>

namespace diefill::engines {

struct DumpRequest {
  int dimension = 2;
  long every = 1;                       // steps between dumps
  std::string folder = "dump";          // relative to the deck's folder
  std::vector<std::string> wall_fixes;  // LAMMPS: the wall fix ids, each with `contacts` (LIGGGHTS: unused)
};

// The compute ids the dump columns name; the reader finds its columns by them.
inline constexpr const char* pair_compute = "dfpair";         // LAMMPS pair/local; LIGGGHTS pair/gran/local
inline constexpr const char* pair_ids_compute = "dfpairids";  // LAMMPS property/local patom1 patom2
inline constexpr const char* wall_compute = "dfwallc";        // LIGGGHTS wall/gran/local

// LAMMPS pairs.STEP.dump columns: c_dfpairids[1..2] = atom I, J;
// c_dfpair[1..3] = fx fy fz, the normal (central) force on I (pair granular's
// single() gives only that); c_dfpair[4..6] = p1 p2 p3, the tangential force
// on I; c_dfpair[7..9] = p10 p11 p12, x_I - x_J (the minimum image).
inline constexpr int lammps_pair_columns = 9;
// LIGGGHTS pairs.STEP.dump columns (pair/gran/local pos id force):
// c_dfpair[1..3] x_I, [4..6] x_J (remapped into the box), [7..8] ids I, J,
// [9] 1 if across a periodic boundary, [10..12] the force on I.
// walls.STEP.dump (wall/gran/local pos id force): c_dfwallc[1..3] the
// contact point, [4..6] the atom's centre, [7] the mesh's index in the wall
// fix, [8] the triangle's id, [9] the atom's id, [10..12] the force on the atom.
inline constexpr int liggghts_local_columns = 12;
// LAMMPS walls-FIX.STEP.dump columns: id, f_FIX[1] 1 when touching,
// f_FIX[2..4] the force on the atom, [5..7] the contact point, [8] the atom's radius.
inline constexpr int lammps_wall_columns = 8;

// Deck lines (each ending in a newline) that write the particles, the
// particle-particle contacts and the wall contacts every `every` steps.
std::string lammps_dump_commands(const DumpRequest& request);
std::string liggghts_dump_commands(const DumpRequest& request);

}  // namespace diefill::engines
