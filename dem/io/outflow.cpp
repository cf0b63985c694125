#include "dem/io/outflow.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string>

#include "io/atomic_write.hpp"

namespace diefill::dem {

namespace {

// The running totals of each edge and of all edges, one departure at a time, in
// the order they happened: what outflow.csv lists and outflow_by_edge sums.
struct RunningOutflow {
  std::map<int, EdgeOutflow> edges;
  EdgeOutflow total;
  const EdgeOutflow& add(const Departure& d) {
    EdgeOutflow& e = edges[d.edge];
    e.edge = d.edge;
    ++e.count;
    e.mass += d.mass;
    ++total.count;
    total.mass += d.mass;
    return e;
  }
};

// The two-sided p value of Student's t with `dof` degrees of freedom, in closed
// form for whole degrees of freedom (Abramowitz and Stegun 26.7.3 and 26.7.4).
double student_t_two_sided_p(double t, int dof) {
  const double theta = std::atan(std::abs(t) / std::sqrt(static_cast<double>(dof)));
  const double c2 = std::cos(theta) * std::cos(theta);
  double inside = 0.0;  // P(|T| < |t|)
  if (dof % 2 == 1) {
    double sum = 0.0, term = std::cos(theta);
    if (dof > 1) sum = term;
    for (int k = 3; k <= dof - 2; k += 2) sum += term *= c2 * (k - 1) / k;
    inside = 2.0 / std::numbers::pi * (theta + std::sin(theta) * sum);
  } else {
    double sum = 1.0, term = 1.0;
    for (int k = 2; k <= dof - 2; k += 2) sum += term *= c2 * (k - 1) / k;
    inside = std::sin(theta) * sum;
  }
  return std::clamp(1.0 - inside, 0.0, 1.0);
}

// The blocks' rates regressed on the blocks' mid-times (equal blocks: their
// indices): the trend's relative change across the window, t and p.
void trend_of_blocks(SteadyDischarge& s, double level) {
  const auto blocks = static_cast<double>(s.block_rates.size());
  if (s.block_rates.size() < 3) return;
  const double mean_k = (blocks - 1.0) / 2.0;
  double mean_rate = 0.0, skk = 0.0, skr = 0.0;
  for (const double r : s.block_rates) mean_rate += r / blocks;
  for (std::size_t k = 0; k < s.block_rates.size(); ++k) {
    skk += (static_cast<double>(k) - mean_k) * (static_cast<double>(k) - mean_k);
    skr += (static_cast<double>(k) - mean_k) * (s.block_rates[k] - mean_rate);
  }
  const double slope = skr / skk;  // per block
  double residual = 0.0;
  for (std::size_t k = 0; k < s.block_rates.size(); ++k) {
    residual += std::pow(s.block_rates[k] - mean_rate - slope * (static_cast<double>(k) - mean_k), 2);
  }
  const int dof = static_cast<int>(s.block_rates.size()) - 2;
  const double slope_error = std::sqrt(residual / dof / skk);
  s.trend_relative_change = mean_rate > 0.0 ? slope * blocks / mean_rate : 0.0;
  if (slope_error > 0.0) {
    s.trend_t = slope / slope_error;
    s.trend_p = student_t_two_sided_p(s.trend_t, dof);
  } else {
    s.trend_t = slope == 0.0 ? 0.0 : std::copysign(std::numeric_limits<double>::infinity(), slope);
    s.trend_p = slope == 0.0 ? 1.0 : 0.0;
  }
  s.steady = !(s.trend_p < level);
}

}  // namespace

std::vector<EdgeOutflow> outflow_by_edge(const geometry::Outline& outline, const std::vector<Departure>& departures) {
  RunningOutflow running;
  for (const Departure& d : departures) running.add(d);
  std::vector<EdgeOutflow> totals;
  for (const geometry::Edge& e : outline.edges()) {
    if (e.kind != geometry::EdgeKind::atmosphere) continue;
    const auto left = running.edges.find(e.index);
    totals.push_back(left == running.edges.end() ? EdgeOutflow{e.index, 0.0, 0, 0.0} : left->second);
    totals.back().length = e.length();
  }
  for (const auto& [edge, left] : running.edges) {
    if (std::none_of(totals.begin(), totals.end(), [&](const EdgeOutflow& t) { return t.edge == edge; })) {
      throw std::out_of_range(fmt::format("outflow_by_edge: departures through edge {}, which is not open", edge));
    }
  }
  return totals;
}

void write_outflow_csv(const std::filesystem::path& dem_dir, const std::vector<Departure>& departures) {
  std::string csv =
      "time,cycle,particle_id,edge,mass,radius,edge_count,edge_mass,total_count,total_mass,x,y,z,vx,vy,vz\n";
  RunningOutflow running;
  for (const Departure& d : departures) {
    const EdgeOutflow& e = running.add(d);
    csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", d.time, d.cycle, d.id, d.edge, d.mass,
                       d.radius, e.count, e.mass, running.total.count, running.total.mass, d.position.x(),
                       d.position.y(), d.position.z(), d.velocity.x(), d.velocity.y(), d.velocity.z());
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
  const auto block_of = [&](std::size_t i) {
    const double at = (departures[i].time - s.window_start) / span * blocks;
    return static_cast<std::size_t>(std::clamp(static_cast<int>(std::ceil(at)) - 1, 0, blocks - 1));
  };
  std::vector<double> block_mass(static_cast<std::size_t>(blocks), 0.0);
  for (std::size_t i = first + 1; i <= last; ++i) block_mass[block_of(i)] += departures[i].mass;
  double mean_rate = 0.0, square = 0.0;
  for (const double m : block_mass) s.block_rates.push_back(m / (span / blocks));
  for (const double r : s.block_rates) mean_rate += r / blocks;
  for (const double r : s.block_rates) square += std::pow(r - mean_rate, 2);
  s.block_rate_standard_error = std::sqrt(square / (blocks - 1)) / std::sqrt(static_cast<double>(blocks));

  // The slope's standard error by batch means: the slope is sum_j Omega_j u_j
  // (outflow.hpp); the blocks' sums of u_j give the increments' variance.
  std::vector<double> block_residual(static_cast<std::size_t>(blocks), 0.0);
  double omega = 0.0, omega_squares = 0.0;  // Omega_j, from the last departure back
  for (std::size_t i = last; i > first; --i) {
    omega += (departures[i].time - mean_t) / stt;
    omega_squares += omega * omega;
    block_residual[block_of(i)] += departures[i].mass - s.rate * (departures[i].time - departures[i - 1].time);
  }
  double residual_squares = 0.0;
  for (const double u : block_residual) residual_squares += u * u;
  const double increment_variance =
      residual_squares / static_cast<double>(last - first) * blocks / static_cast<double>(blocks - 1);
  s.rate_standard_error = std::sqrt(increment_variance * omega_squares);
  trend_of_blocks(s, rule.trend_level);
  s.has_rate = true;
  return s;
}

Clogging clogging(const std::vector<Departure>& departures, const SteadyDischarge& window, double end_time,
                  bool ended_at_rest, long particles_above_opening, const CloggingRule& rule) {
  Clogging c;
  c.particles_above_opening = particles_above_opening;
  c.quiet_needed = rule.min_quiet_time;
  if (departures.empty()) return c;
  double interval = 0.0;
  if (window.particles_in_window >= 2 && window.window_end > window.window_start) {
    interval = (window.window_end - window.window_start) / static_cast<double>(window.particles_in_window - 1);
  } else if (departures.size() >= 2) {
    interval = (departures.back().time - departures.front().time) / static_cast<double>(departures.size() - 1);
  }
  c.quiet_needed = std::max(rule.min_quiet_time, rule.quiet_intervals * interval);
  c.quiet_time = end_time - departures.back().time;
  c.clogged = particles_above_opening > 0 && (ended_at_rest || c.quiet_time >= c.quiet_needed);
  return c;
}

long particles_above_opening(const geometry::Outline& outline, const std::vector<geometry::Vec2>& centres,
                             const geometry::Vec2& gravity) {
  if (gravity.norm() == 0.0) return 0;
  const geometry::Vec2 down = gravity.normalized();
  const auto cross = [](const geometry::Vec2& a, const geometry::Vec2& b) { return a.x() * b.y() - a.y() * b.x(); };
  long above = 0;
  for (const geometry::Vec2& p : centres) {
    // The nearest edge that the ray p + s down (s > 0) crosses.
    double nearest = std::numeric_limits<double>::infinity();
    bool open = false;
    for (const geometry::Edge& e : outline.edges()) {
      const geometry::Vec2 along = e.b - e.a;
      const double denominator = cross(down, along);
      if (std::abs(denominator) <= 1e-12 * along.norm()) continue;  // parallel to gravity
      const double s = cross(e.a - p, along) / denominator;
      const double u = cross(e.a - p, down) / denominator;
      if (s > 0.0 && u >= 0.0 && u <= 1.0 && s < nearest) {
        nearest = s;
        open = e.kind == geometry::EdgeKind::atmosphere;
      }
    }
    above += open;
  }
  return above;
}

}  // namespace diefill::dem
