#include "compare/cfd_mass.hpp"

#include <cmath>

#include "geometry/polygon_clip.hpp"

namespace diefill::compare {

std::vector<double> cfd_cell_areas(const CfdResult& cfd) {
  std::vector<double> areas(cfd.cells.size());
  for (size_t c = 0; c < areas.size(); ++c) {
    const bool polygon = c < cfd.sections.size() && !cfd.sections[c].empty();
    const double share = cfd.depth_share.empty() ? 1.0 : cfd.depth_share[c];
    areas[c] = (polygon ? std::abs(geometry::signed_area(cfd.sections[c])) : cfd.cells[c].area()) * share;
  }
  return areas;
}

double cfd_powder_mass(const CfdResult& cfd, const CfdPhases& phases, double depth) {
  const std::vector<double> areas = cfd_cell_areas(cfd);
  const auto it = cfd.scalars.find(phases.powder_field);
  if (it == cfd.scalars.end()) return std::nan("");
  double mass = 0.0;
  for (size_t c = 0; c < areas.size(); ++c) mass += it->second[c] * phases.powder_density * areas[c];
  return mass * depth;
}

}  // namespace diefill::compare
