// The quantities a Study derives from its keys.
#include "geometry/study.hpp"

#include <algorithm>
#include <cmath>

namespace diefill {

double Powder::mean_disk_area() const {
  // E[r^2] for r uniform in [a, b] is (a^2 + ab + b^2) / 3.
  const double a = radius_min, b = radius_max;
  return M_PI * (a * a + a * b + b * b) / 3.0;
}

double Powder::mean_sphere_volume() const {
  // E[r^3] for r uniform in [a, b] is (a + b)(a^2 + b^2) / 4.
  const double a = radius_min, b = radius_max;
  return 4.0 / 3.0 * M_PI * (a + b) * (a * a + b * b) / 4.0;
}

int Powder::generated_count(double depth) const {
  if (fill.count) return *fill.count;
  const double packing = fill.packing.value_or(0.0);
  if (depth > 0.0) return static_cast<int>(std::floor(packing * fill.region.area() * depth / mean_sphere_volume()));
  return static_cast<int>(std::floor(packing * fill.region.area() / mean_disk_area()));
}

double Study::dem_rest_speed() const {
  // Radii uniform in [a, b]: r_m = E[r^(k+1)] / E[r^k], k = 2 (disks) or 3 (spheres).
  const double a = powder.radius_min, b = powder.radius_max;
  const int k = die.is_3d() ? 3 : 2;
  auto moment = [&](int n) { return b > a ? (std::pow(b, n + 1) - std::pow(a, n + 1)) / ((n + 1) * (b - a)) : std::pow(a, n); };
  const double mass_mean_radius = moment(k + 1) / moment(k);
  return std::sqrt(2.0 * dem.end.kinetic_ratio * standard_gravity * mass_mean_radius);
}

double Study::solid_area() const {
  const int generated = powder.generated_count(die.depth);
  // The file's particles by their own radii, the lattice's by the mean of theirs.
  double from_file = 0.0;
  if (powder.fill.initial) {
    for (const InitialParticle& p : powder.fill.initial->particles) {
      from_file += die.is_3d() ? 4.0 / 3.0 * M_PI * std::pow(p.radius, 3) : M_PI * p.radius * p.radius;
    }
  }
  if (die.is_3d()) return (generated * powder.mean_sphere_volume() + from_file) / die.depth;
  return generated * powder.mean_disk_area() + from_file;
}

const Region* Study::region(const std::string& wanted) const {
  for (const Region& r : die.regions) {
    if (r.name == wanted) return &r;
  }
  return nullptr;
}

std::vector<Circle> Study::measurement_circles() const {
  std::vector<Circle> circles = dem.measure.circles;
  if (!dem.measure.pattern) return circles;
  const CirclePattern& p = *dem.measure.pattern;
  const Region* r = region(p.region);
  if (!r) return circles;
  // Centres from one radius inside the region's corner, `spacing` apart, each circle wholly inside.
  const double slack = 1e-12 * (r->box.width() + r->box.height());
  for (double y = r->box.min.y() + p.radius; y <= r->box.max.y() - p.radius + slack; y += p.spacing) {
    for (double x = r->box.min.x() + p.radius; x <= r->box.max.x() - p.radius + slack; x += p.spacing) {
      circles.push_back({{x, y}, p.radius});
    }
  }
  return circles;
}

std::vector<long> Study::history_ids() const {
  std::vector<long> ids = dem.history.ids;
  if (dem.history.every > 0) {
    for (long id = 0; id < particle_count(); id += dem.history.every) ids.push_back(id);
  }
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  return ids;
}

}  // namespace diefill
