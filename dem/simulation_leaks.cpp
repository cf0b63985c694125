// Leaks: particles that left the outline through an open edge (removed, their
// departures kept) or through a wall or vent (the message that stops the run). Members of Simulation (simulation.hpp).
#include "dem/simulation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

namespace diefill::dem {

template <int dim>
void Simulation<dim>::find_plane_walls() {
  plane_walls_.clear();
  if constexpr (dim == 3) {
    for (std::size_t k = 0; k < walls_.size(); ++k) {
      if (walls_[k].kind == Wall<3>::Kind::plane) plane_walls_.push_back(k);
    }
  }
}

template <int dim>
const Wall<dim>* Simulation<dim>::plane_wall_behind(std::size_t p) const {
  // The front and back walls (a die with walls along z): a centre behind one passed through it.
  if constexpr (dim == 3) {
    for (std::size_t k : plane_walls_) {
      const Wall<3>& w = walls_[k];
      if (w.active && (particles_.position[p] - w.point).dot(w.normal) < 0.0) return &w;
    }
  }
  return nullptr;
}

template <int dim>
void Simulation<dim>::report_solid_escape(std::size_t p) const {
  if (!state_is_finite(p)) report_escape(p);
  if constexpr (dim == 3) {
    if (const Wall<3>* w = plane_wall_behind(p)) {
      const Vec& x = particles_.position[p];
      throw std::runtime_error(
          fmt::format("particle {} left the die through the {} wall at ({:.6g}, {:.6g}, {:.6g}) at cycle {} (it passed "
                      "through a solid wall: the time step is too large or the wall stiffness too low).",
                      particles_.id[p], w->normal.z() > 0.0 ? "front" : "back", x.x(), x.y(), x.z(), cycle_));
    }
  }
  throw std::logic_error("report_solid_escape: the particle's state is finite and it is behind no wall.");
}

template <int dim>
std::vector<std::size_t> Simulation<dim>::check_leaks(LeakScan scan, double step_dt) const {
  std::vector<std::size_t> leaving;
  // Outside the outline: through an open edge it leaves the die; through a
  // wall or a vent it passed a solid edge, and the run cannot go on.
  const auto judge = [&](std::size_t p) {
    const geometry::Edge* edge = crossed_edge(p, step_dt);
    if (edge == nullptr || edge->kind != geometry::EdgeKind::atmosphere) report_escape(p, edge);
    leaving.push_back(p);
  };
  const auto& x = particles_.position;
  if (scan != LeakScan::candidates) {
    // At the start a particle outside the outline is reported first, before
    // the first with a non-finite state or behind a front or back wall.
    const bool start = scan == LeakScan::start;
    std::optional<std::size_t> first_solid_escape;
    for (std::size_t p = 0; p < particles_.size(); ++p) {
      if (!first_solid_escape && (!state_is_finite(p) || plane_wall_behind(p) != nullptr)) {
        if (!start) report_solid_escape(p);
        first_solid_escape = p;
      }
      if (!outline_ || outline_->contains(in_outline_frame(x[p]))) continue;
      if (start) {
        throw std::runtime_error(
            fmt::format("particle {} starts outside the die, at ({:.6g}, {:.6g}): place the powder inside the outline.",
                        particles_.id[p], x[p][0], x[p][1]));
      }
      judge(p);
    }
    if (first_solid_escape) report_solid_escape(*first_solid_escape);
    return leaving;
  }
  if (!outline_) return leaving;
  const auto& edges = outline_->edges();
  for (const EdgeCandidate& c : leak_candidates_) {
    const auto& e = edges[static_cast<std::size_t>(c.edge)];
    const Eigen::Vector2d p = in_outline_frame(x[static_cast<std::size_t>(c.particle)]);
    // Behind the edge's line: look closer (a reflex corner may still be inside).
    if ((p - e.a).dot(e.inward_normal) < 0.0 && !outline_->contains(p)) judge(static_cast<std::size_t>(c.particle));
  }
  // A particle near two edges is a candidate of each (the candidates are in particle order).
  leaving.erase(std::unique(leaving.begin(), leaving.end()), leaving.end());
  return leaving;
}

template <int dim>
const geometry::Edge* Simulation<dim>::crossed_edge(std::size_t p, double step_dt) const {
  if (!outline_) return nullptr;
  const Eigen::Vector2d to = in_outline_frame(particles_.position[p]);
  const Eigen::Vector2d from = in_outline_frame(particles_.position[p] - step_dt * particles_.velocity[p]);
  const Eigen::Vector2d path = to - from;
  const auto cross = [](const Eigen::Vector2d& u, const Eigen::Vector2d& v) { return u.x() * v.y() - u.y() * v.x(); };
  const geometry::Edge* first = nullptr;
  double first_t = std::numeric_limits<double>::infinity();
  if (step_dt > 0.0 && outline_->contains(from)) {
    for (const auto& e : outline_->edges()) {
      // from + t path = a + u (b - a), t and u in [0, 1].
      const Eigen::Vector2d edge = e.b - e.a;
      const double denominator = cross(path, edge);
      if (denominator == 0.0) continue;  // parallel: it cannot cross this edge's line
      const double t = cross(e.a - from, edge) / denominator, u = cross(e.a - from, path) / denominator;
      if (t < 0.0 || t > 1.0 || u < 0.0 || u > 1.0) continue;
      const bool open = e.kind == geometry::EdgeKind::atmosphere;
      if (t < first_t || (t == first_t && open)) first_t = t, first = &e;
    }
  }
  return first ? first : nearest_edge(p);
}

template <int dim>
const geometry::Edge* Simulation<dim>::nearest_edge(std::size_t p) const {
  if (!outline_) return nullptr;
  const geometry::Edge* nearest = nullptr;
  double best = std::numeric_limits<double>::infinity();
  const Eigen::Vector2d x = in_outline_frame(particles_.position[p]);
  for (const auto& e : outline_->edges()) {
    const double d = geometry::distance_to_segment(x, e.a, e.b);
    if (d < best) best = d, nearest = &e;
  }
  return nearest;
}

namespace {

// Keeps element p at new_index[p] (>= 0) and drops those at -1; the kept keep their order.
template <typename T>
void compact(std::vector<T>& values, const std::vector<std::int32_t>& new_index, std::size_t kept) {
  for (std::size_t p = 0; p < values.size(); ++p) {
    if (new_index[p] >= 0) values[static_cast<std::size_t>(new_index[p])] = values[p];
  }
  values.resize(kept);
}

}  // namespace

template <int dim>
void Simulation<dim>::remove_particles(const std::vector<std::size_t>& leaving, double step_dt) {
  if (leaving.empty()) return;
  const std::size_t n = particles_.size();
  std::vector<std::int32_t>& new_index = sorting_.new_index;
  new_index.assign(n, 0);
  for (std::size_t p : leaving) {
    const Eigen::Vector3d x = as_3d(particles_.position[p]), v = as_3d(particles_.velocity[p]);
    departures_.push_back({particles_.id[p], crossed_edge(p, step_dt)->index, cycle_, time_, particles_.mass[p],
                           particles_.radius[p], x, v});
    new_index[p] = -1;
  }
  std::size_t kept = 0;
  for (std::size_t p = 0; p < n; ++p) {
    if (new_index[p] >= 0) new_index[p] = static_cast<std::int32_t>(kept++);
  }
  Particles<dim>& particles = particles_;
  compact(particles.position, new_index, kept);
  compact(particles.velocity, new_index, kept);
  compact(particles.spin, new_index, kept);
  compact(particles.radius, new_index, kept);
  compact(particles.mass, new_index, kept);
  compact(particles.inertia, new_index, kept);
  compact(particles.id, new_index, kept);
  // The weight the walls must carry, the kinetic scale and the step's free
  // rates are the remaining particles' from now on.
  derive_particle_constants();
  renumber_contacts(new_index);
  rebuild_neighbours();
}

template <int dim>
void Simulation<dim>::report_escape(std::size_t p, const geometry::Edge* through_edge) const {
  const Vec& x = particles_.position[p];
  const std::int64_t id = particles_.id[p];
  const long cycle = cycle_;
  if (!state_is_finite(p)) {
    throw std::runtime_error(fmt::format(
        "particle {} has a non-finite state (position ({}, {})) at cycle {}: the time step is too large for the "
        "contact stiffness; lower dem.time_step.safety or dem.time_step.fixed.",
        id, x[0], x[1], cycle));
  }
  std::string through;
  if (outline_) {
    if (const geometry::Edge* edge = through_edge ? through_edge : nearest_edge(p)) {
      through = edge->kind == geometry::EdgeKind::atmosphere
                    ? fmt::format(" through the open edge {}", edge->index)
                    : fmt::format(" through the {} edge {} (it passed through a solid edge: the time step is "
                                  "too large or the wall stiffness too low)",
                                  geometry::to_string(edge->kind), edge->index);
    }
  }
  throw std::runtime_error(fmt::format("particle {} left the die at ({:.6g}, {:.6g}){} at cycle {}.", id, x[0], x[1],
                                       through, cycle));
}

template void Simulation<2>::find_plane_walls();
template const Wall<2>* Simulation<2>::plane_wall_behind(std::size_t p) const;
template void Simulation<2>::report_solid_escape(std::size_t p) const;
template std::vector<std::size_t> Simulation<2>::check_leaks(LeakScan scan, double step_dt) const;
template const geometry::Edge* Simulation<2>::crossed_edge(std::size_t p, double step_dt) const;
template const geometry::Edge* Simulation<2>::nearest_edge(std::size_t p) const;
template void Simulation<2>::remove_particles(const std::vector<std::size_t>& leaving, double step_dt);
template void Simulation<2>::report_escape(std::size_t p, const geometry::Edge* through_edge) const;
template void Simulation<3>::find_plane_walls();
template const Wall<3>* Simulation<3>::plane_wall_behind(std::size_t p) const;
template void Simulation<3>::report_solid_escape(std::size_t p) const;
template std::vector<std::size_t> Simulation<3>::check_leaks(LeakScan scan, double step_dt) const;
template const geometry::Edge* Simulation<3>::crossed_edge(std::size_t p, double step_dt) const;
template const geometry::Edge* Simulation<3>::nearest_edge(std::size_t p) const;
template void Simulation<3>::remove_particles(const std::vector<std::size_t>& leaving, double step_dt);
template void Simulation<3>::report_escape(std::size_t p, const geometry::Edge* through_edge) const;

}  // namespace diefill::dem
