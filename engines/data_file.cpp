#include "engines/data_file.hpp"

#include <fmt/format.h>

namespace diefill::engines {

std::string lammps_data_file(const EngineStudy& s, const DataFileLayout& layout) {
  std::string out =
      fmt::format("{}\n\n{} atoms\n{} atom types\n\n", layout.title, s.particles.size(), layout.atom_types);
  out += fmt::format("{:.17g} {:.17g} xlo xhi\n{:.17g} {:.17g} ylo yhi\n{:.17g} {:.17g} zlo zhi\n\nAtoms # sphere\n\n",
                     layout.lo.x(), layout.hi.x(), layout.lo.y(), layout.hi.y(), layout.lo.z(), layout.hi.z());
  bool moving = false;
  for (std::size_t k = 0; k < s.particles.size(); ++k) {
    const EngineParticle& p = s.particles[k];
    out += fmt::format("{} {} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", p.id, layout.type[k], 2.0 * p.radius,
                       layout.density[k], p.position.x(), p.position.y(), p.position.z());
    moving = moving || !p.velocity.isZero(0.0) || !p.spin.isZero(0.0);
  }
  if (moving) {
    out += "\nVelocities\n\n";
    for (const EngineParticle& p : s.particles) {
      out += fmt::format("{} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", p.id, p.velocity.x(), p.velocity.y(),
                         p.velocity.z(), p.spin.x(), p.spin.y(), p.spin.z());
    }
  }
  return out;
}

}  // namespace diefill::engines
