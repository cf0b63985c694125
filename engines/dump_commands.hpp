#pragma once
// The dump commands an exported deck runs, and the files they write: what
// `diefill compare --dem-from ENGINE:DIR` reads back (compare/engine_dump.hpp).

#include <string>
#include <vector>

namespace diefill::engines {

struct DumpRequest {
  int dimension = 2;
  long every = 1;                       // steps between dumps
  std::string folder = "dump";          // relative to the deck's folder
  std::vector<std::string> wall_fixes;  // the deck's wall fix ids (their contacts, where the engine gives them)
};

// Deck lines (each ending in a newline) that write the particles, the
// particle-particle contacts and the wall contacts every `every` steps.
std::string lammps_dump_commands(const DumpRequest& request);
std::string liggghts_dump_commands(const DumpRequest& request);

}  // namespace diefill::engines
