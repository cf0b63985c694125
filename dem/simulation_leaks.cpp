// Leak detection: particles that left the outline through a wall, a vent or an
// open edge, and the message that stops the run. Members of Simulation (simulation.hpp).
#include "dem/simulation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace diefill::dem {

template <int dim>
void Simulation<dim>::check_leaks(bool full) const {
  const auto& x = particles_.position;
  if (full) {
    for (std::size_t p = 0; p < particles_.size(); ++p) {
      if (!state_is_finite(p) || (outline_ && !outline_->contains(in_outline_frame(x[p])))) report_escape(p);
    }
    return;
  }
  if (!outline_) return;
  const auto& edges = outline_->edges();
  for (const EdgeCandidate& c : leak_candidates_) {
    const auto& e = edges[static_cast<std::size_t>(c.edge)];
    const Eigen::Vector2d p = in_outline_frame(x[static_cast<std::size_t>(c.particle)]);
    // Behind the edge's line: look closer (a reflex corner may still be inside).
    if ((p - e.a).dot(e.inward_normal) < 0.0 && !outline_->contains(p)) {
      report_escape(static_cast<std::size_t>(c.particle));
    }
  }
}

template <int dim>
void Simulation<dim>::report_escape(std::size_t p) const {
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
    const geometry::Edge* nearest = nullptr;
    double best = std::numeric_limits<double>::infinity();
    for (const auto& e : outline_->edges()) {
      const double d = distance_to_segment(in_outline_frame(x), e.a, e.b);
      if (d < best) best = d, nearest = &e;
    }
    if (nearest) {
      through = nearest->kind == geometry::EdgeKind::atmosphere
                    ? fmt::format(" through the open edge {}", nearest->index)
                    : fmt::format(" through the {} edge {} (it passed through a solid edge: the time step is "
                                  "too large or the wall stiffness too low)",
                                  geometry::to_string(nearest->kind), nearest->index);
    }
  }
  throw std::runtime_error(fmt::format("particle {} left the die at ({:.6g}, {:.6g}){} at cycle {}.", id, x[0], x[1],
                                       through, cycle));
}

template void Simulation<2>::check_leaks(bool full) const;
template void Simulation<2>::report_escape(std::size_t p) const;
template void Simulation<3>::check_leaks(bool full) const;
template void Simulation<3>::report_escape(std::size_t p) const;

}  // namespace diefill::dem
