#include "dem/io/outflow.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "io/atomic_write.hpp"

namespace diefill::dem {

std::vector<EdgeOutflow> outflow_by_edge(const geometry::Outline& outline, const std::vector<Departure>& departures) {
  std::vector<EdgeOutflow> totals;
  std::map<int, std::size_t> row_of_edge;
  for (const geometry::Edge& e : outline.edges()) {
    if (e.kind != geometry::EdgeKind::atmosphere) continue;
    row_of_edge[e.index] = totals.size();
    totals.push_back({e.index, e.length(), 0, 0.0});
  }
  for (const Departure& d : departures) {
    EdgeOutflow& t = totals.at(row_of_edge.at(d.edge));
    ++t.count;
    t.mass += d.mass;
  }
  return totals;
}

void write_outflow_csv(const std::filesystem::path& dem_dir, const std::vector<Departure>& departures) {
  std::string csv =
      "time,cycle,particle_id,edge,mass,radius,edge_count,edge_mass,total_count,total_mass,x,y,z,vx,vy,vz\n";
  std::map<int, EdgeOutflow> edge_totals;
  EdgeOutflow total;
  for (const Departure& d : departures) {
    EdgeOutflow& e = edge_totals[d.edge];
    ++e.count;
    e.mass += d.mass;
    ++total.count;
    total.mass += d.mass;
    csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", d.time, d.cycle, d.id, d.edge, d.mass,
                       d.radius, e.count, e.mass, total.count, total.mass, d.position.x(), d.position.y(),
                       d.position.z(), d.velocity.x(), d.velocity.y(), d.velocity.z());
  }
  io::write_file_atomically(dem_dir / "outflow.csv", csv);
}

SteadyDischarge steady_discharge(const std::vector<Departure>& departures, double mass_remaining,
                                 const SteadyWindowRule& rule) {
  SteadyDischarge s;
  if (departures.empty()) return s;
  // The running total after each departure, as outflow.csv's total_mass.
  std::vector<double> departed(departures.size());
  double total = 0.0;
  for (std::size_t i = 0; i < departures.size(); ++i) departed[i] = total += departures[i].mass;
  const auto first_reaching = [&](double m) {
    return static_cast<std::size_t>(std::lower_bound(departed.begin(), departed.end(), m * (1.0 - 1e-12)) -
                                    departed.begin());
  };
  const double inventory = total + mass_remaining;
  const std::size_t first = first_reaching(rule.start_fraction * total);
  const std::size_t last = std::min(
      first_reaching(std::min(rule.end_fraction * total, rule.inventory_fraction * inventory)), departures.size() - 1);
  if (last <= first) return s;
  s.window_start = departures[first].time;
  s.window_end = departures[last].time;
  s.particles_in_window = static_cast<long>(last - first + 1);
  s.mass_in_window = departed[last] - departed[first];
  double diameters = 0.0;
  for (std::size_t i = first; i <= last; ++i) diameters += 2.0 * departures[i].radius;
  s.mean_diameter = diameters / static_cast<double>(s.particles_in_window);
  if (s.particles_in_window < rule.min_departures || s.window_end <= s.window_start) return s;

  // Least squares of the departed mass on time over the window (centred sums).
  double mean_t = 0.0, mean_m = 0.0;
  for (std::size_t i = first; i <= last; ++i) {
    mean_t += departures[i].time;
    mean_m += departed[i];
  }
  const double n = static_cast<double>(s.particles_in_window);
  mean_t /= n;
  mean_m /= n;
  double stt = 0.0, stm = 0.0;
  for (std::size_t i = first; i <= last; ++i) {
    stt += (departures[i].time - mean_t) * (departures[i].time - mean_t);
    stm += (departures[i].time - mean_t) * (departed[i] - mean_m);
  }
  s.rate = stm / stt;

  // Each block's rate: the mass that left in (t_k, t_k+1] over its duration, the
  // window's first departure counted as the start (its own mass before it).
  const int blocks = std::max(rule.blocks, 2);
  const double span = s.window_end - s.window_start;
  std::vector<double> block_mass(static_cast<std::size_t>(blocks), 0.0);
  for (std::size_t i = first + 1; i <= last; ++i) {
    const double at = (departures[i].time - s.window_start) / span * blocks;
    const int k = std::clamp(static_cast<int>(std::ceil(at)) - 1, 0, blocks - 1);
    block_mass[static_cast<std::size_t>(k)] += departures[i].mass;
  }
  double mean_rate = 0.0, square = 0.0;
  for (const double m : block_mass) mean_rate += m / (span / blocks);
  mean_rate /= blocks;
  for (const double m : block_mass) square += std::pow(m / (span / blocks) - mean_rate, 2);
  s.rate_standard_error = std::sqrt(square / (blocks - 1)) / std::sqrt(static_cast<double>(blocks));
  s.has_rate = true;
  return s;
}

}  // namespace diefill::dem
