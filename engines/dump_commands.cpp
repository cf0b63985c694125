#include "engines/dump_commands.hpp"

#include <fmt/format.h>

namespace diefill::engines {

std::string lammps_dump_commands(const DumpRequest& r) {
  return fmt::format("dump dfparticles all custom {} {}/particles.*.dump id type radius mass x y z vx vy vz fx fy fz\n",
                     r.every, r.folder);
}

std::string liggghts_dump_commands(const DumpRequest& r) {
  return fmt::format("dump dfparticles all custom {} {}/particles.*.dump id type radius mass x y z vx vy vz fx fy fz\n",
                     r.every, r.folder);
}

}  // namespace diefill::engines
