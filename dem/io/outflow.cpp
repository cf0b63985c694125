#include "dem/io/outflow.hpp"

#include <fmt/format.h>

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
    totals.push_back({e.index, 0, 0.0});
  }
  for (const Departure& d : departures) {
    EdgeOutflow& t = totals.at(row_of_edge.at(d.edge));
    ++t.count;
    t.mass += d.mass;
  }
  return totals;
}

void write_outflow_csv(const std::filesystem::path& dem_dir, const std::vector<Departure>& departures) {
  std::string csv = "time,cycle,particle_id,edge,mass,radius,edge_count,edge_mass,total_count,total_mass\n";
  std::map<int, EdgeOutflow> edge_totals;
  EdgeOutflow total;
  for (const Departure& d : departures) {
    EdgeOutflow& e = edge_totals[d.edge];
    ++e.count;
    e.mass += d.mass;
    ++total.count;
    total.mass += d.mass;
    csv += fmt::format("{},{},{},{},{},{},{},{},{},{}\n", d.time, d.cycle, d.id, d.edge, d.mass, d.radius, e.count,
                       e.mass, total.count, total.mass);
  }
  io::write_file_atomically(dem_dir / "outflow.csv", csv);
}

}  // namespace diefill::dem
