#include "dem/simulation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <omp.h>
#include <stdexcept>
#include <unordered_map>

#include "dem/generation.hpp"

namespace diefill::dem {

const char* to_string(EndReason reason) {
  switch (reason) {
    case EndReason::running: return "running";
    case EndReason::cycles: return "cycle limit reached";
    case EndReason::time: return "time limit reached";
    case EndReason::equilibrium: return "equilibrium reached";
  }
  return "?";
}

template <int dim>
struct Simulation<dim>::StepMeasures {
  double min_ratio = std::numeric_limits<double>::infinity();  // smallest (critical step)^2, all particles
  double min_contact_ratio = std::numeric_limits<double>::infinity();  // particles with contacts only
  std::int32_t critical_particle = -1;
  double unbalanced_sum = 0.0;
};

template <int dim>
Simulation<dim>::Simulation(const Study& study)
  requires(dim == 2)
    : Simulation(walls_from_outline(study.die.outline), generate_particles(study), settings_from_study(study),
                 study.die.outline) {}

template <int dim>
Simulation<dim>::Simulation(std::vector<Wall<dim>> walls, Particles<dim> particles, SimulationSettings<dim> settings,
                            std::optional<geometry::Outline> outline)
    : walls_(std::move(walls)),
      particles_(std::move(particles)),
      settings_(std::move(settings)),
      outline_(std::move(outline)) {
  validate();
  derive_particle_constants();
  rebuild_neighbours();
  check_leaks(true);
  dt_ = settings_.time_step.fixed_cycles > 0 ? settings_.time_step.fixed
                                             : settings_.time_step.safety * critical_time_step();
}

template <int dim>
void Simulation<dim>::validate() const {
  const auto& s = settings_;
  if (!(s.skin > 0.0)) throw std::runtime_error("the Verlet skin must be positive (dem.skin).");
  for (const ContactLaw* law : {&s.particle_law, &s.wall_law}) {
    if (!(law->normal.kn > 0.0) || law->shear.ks < 0.0 || law->shear.friction < 0.0) {
      throw std::runtime_error("contact stiffnesses must be positive and friction not negative (powder.kn, ks, "
                               "kn_wall, ks_wall, friction, wall_friction).");
    }
  }
  if (s.time_step.fixed_cycles > 0 && !(s.time_step.fixed > 0.0)) {
    throw std::runtime_error("dem.time_step.fixed must be positive when dem.time_step.fixed_cycles > 0.");
  }
  if (!(s.time_step.safety > 0.0)) throw std::runtime_error("dem.time_step.safety must be positive.");
  const std::size_t n = particles_.size();
  const auto& p = particles_;
  if (p.velocity.size() != n || p.spin.size() != n || p.radius.size() != n || p.mass.size() != n ||
      p.inertia.size() != n || p.id.size() != n || p.force.size() != n || p.torque.size() != n) {
    throw std::runtime_error("particle arrays differ in length.");
  }
  if (n > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max())) {
    throw std::runtime_error("too many particles for 32-bit contact indices.");
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (!(p.radius[k] > 0.0) || !(p.mass[k] > 0.0) || !(p.inertia[k] > 0.0)) {
      throw std::runtime_error(fmt::format("particle {} needs a positive radius, mass and inertia.", p.id[k]));
    }
  }
}

template <int dim>
void Simulation<dim>::derive_particle_constants() {
  const std::size_t n = particles_.size();
  inverse_mass_.resize(n);
  inverse_inertia_.resize(n);
  free_step_ratio_.resize(n);
  unbalanced_.assign(n, 0.0);
  stiffness_.assign(n, Eigen::Array2d::Zero());
  const double k_max = std::max(settings_.particle_law.max_stiffness(), settings_.wall_law.max_stiffness());
  const double ks_max = std::max(settings_.particle_law.shear.ks, settings_.wall_law.shear.ks);
  double mgr = 0.0;
  for (std::size_t p = 0; p < n; ++p) {
    const double m = particles_.mass[p], inertia = particles_.inertia[p], r = particles_.radius[p];
    inverse_mass_[p] = 1.0 / m;
    inverse_inertia_[p] = 1.0 / inertia;
    double ratio = m / k_max;
    if (ks_max > 0.0) ratio = std::min(ratio, inertia / (ks_max * r * r));
    free_step_ratio_[p] = ratio;
    mgr += m * r;
  }
  mean_mgr_ = n > 0 ? settings_.gravity.norm() * mgr / static_cast<double>(n) : 0.0;
}

// ---------------------------------------------------------------------------
// Neighbour lists

template <int dim>
void Simulation<dim>::rebuild_neighbours() {
  const auto& x = particles_.position;
  const auto& radius = particles_.radius;
  const double skin = settings_.skin;
  neighbour_list_.rebuild(x, radius, skin, pairs_);

  // Wall candidates, ordered by (particle, wall); histories carry over.
  old_wall_contacts_.swap(wall_contacts_);
  wall_contacts_.clear();
  std::size_t old_cursor = 0;
  const auto n = static_cast<std::int32_t>(particles_.size());
  const auto wall_count = static_cast<std::int32_t>(walls_.size());
  for (std::int32_t p = 0; p < n; ++p) {
    for (std::int32_t w = 0; w < wall_count; ++w) {
      if (wall_distance(walls_[w], x[p]) >= radius[p] + skin) continue;
      WallContact<dim> entry;
      entry.particle = p;
      entry.wall = w;
      while (old_cursor < old_wall_contacts_.size() &&
             (old_wall_contacts_[old_cursor].particle < p ||
              (old_wall_contacts_[old_cursor].particle == p && old_wall_contacts_[old_cursor].wall < w))) {
        ++old_cursor;
      }
      if (old_cursor < old_wall_contacts_.size() && old_wall_contacts_[old_cursor].particle == p &&
          old_wall_contacts_[old_cursor].wall == w) {
        entry.normal_force = old_wall_contacts_[old_cursor].normal_force;
        entry.shear = old_wall_contacts_[old_cursor].shear;
      }
      wall_contacts_.push_back(entry);
    }
  }

  // Leak candidates: a centre moves less than half a skin between builds, so
  // only centres within a skin of an outline edge can cross one before the next.
  leak_candidates_.clear();
  if (outline_) {
    const auto& edges = outline_->edges();
    for (std::int32_t p = 0; p < n; ++p) {
      for (std::size_t e = 0; e < edges.size(); ++e) {
        if (distance_to_segment(Dimension<dim>::in_plane(x[p]), edges[e].a, edges[e].b) <= skin) {
          leak_candidates_.push_back({p, static_cast<std::int32_t>(e)});
        }
      }
    }
  }

  build_gather_index();
  position_at_build_ = x;
  wall_offset_since_build_.assign(walls_.size(), Vec::Zero());
  rebuild_due_ = false;
}

// For every particle: the pairs in which it is j (ascending i), the pairs in
// which it is i (a range of the (i, j)-ordered list) and its wall contacts (a
// range of the (particle, wall)-ordered list).
template <int dim>
void Simulation<dim>::build_gather_index() {
  const std::size_t n = particles_.size();
  pair_results_.resize(pairs_.size());
  as_i_start_.assign(n + 1, 0);
  as_j_start_.assign(n + 1, 0);
  wall_start_.assign(n + 1, 0);
  for (const auto& c : pairs_) {
    ++as_i_start_[static_cast<std::size_t>(c.i) + 1];
    ++as_j_start_[static_cast<std::size_t>(c.j) + 1];
  }
  for (const auto& c : wall_contacts_) ++wall_start_[static_cast<std::size_t>(c.particle) + 1];
  for (std::size_t p = 0; p < n; ++p) {
    as_i_start_[p + 1] += as_i_start_[p];
    as_j_start_[p + 1] += as_j_start_[p];
    wall_start_[p + 1] += wall_start_[p];
  }
  pairs_as_j_.resize(pairs_.size());
  gather_cursor_.assign(as_j_start_.begin(), as_j_start_.end() - 1);
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    pairs_as_j_[static_cast<std::size_t>(gather_cursor_[static_cast<std::size_t>(pairs_[k].j)]++)] =
        static_cast<std::int32_t>(k);
  }
}

// ---------------------------------------------------------------------------
// Contact forces and integration
//
// Two passes, both parallel when threads > 1, and bit-identical for any
// thread count and schedule:
//   1. over the pair list: each pair's force and the torques on its two
//      particles, written into that pair's own slots (no shared writes);
//   2. over the particles: each particle gathers its pair forces in a fixed
//      order (pairs (k, p) by ascending k, then pairs (p, k) by ascending k:
//      the order in which the serial loop over the (i, j)-ordered list used to
//      add them), then its wall contacts by wall, then integrates.
// Reductions are a minimum and an "or" (independent of order); the unbalanced
// force sum for the equilibrium check is taken serially from per-particle values.

template <int dim>
template <bool scatter>
void Simulation<dim>::compute_pair_forces(std::size_t begin, std::size_t end) {
  using D = Dimension<dim>;
  const Vec* x = particles_.position.data();
  const Vec* v = particles_.velocity.data();
  const Spin* w = particles_.spin.data();
  const double* radius = particles_.radius.data();
  const double* mass = particles_.mass.data();
  const double dt = dt_;
  const ContactLaw& law = settings_.particle_law;
  const bool needs_mass = law.dashpot.damping_ratio > 0.0;
  PairContact<dim>* pairs = pairs_.data();
  PairResult* results = pair_results_.data();
  Vec* force = particles_.force.data();
  Spin* torque = particles_.torque.data();
  Eigen::Array2d* stiffness = stiffness_.data();
  const Eigen::Array2d pair_stiffness(law.max_stiffness(), law.shear.ks);
  for (std::size_t k = begin; k < end; ++k) {
    PairContact<dim>& c = pairs[k];
    const Vec d = x[c.j] - x[c.i];
    const double d2 = d.squaredNorm();
    const double reach = radius[c.i] + radius[c.j];
    if (d2 >= reach * reach) {  // apart: the contact (if any) has opened
      c.normal_force = open_contact;
      c.shear.setZero();
      continue;
    }
    const double distance = std::sqrt(d2);
    const Vec n = d * (1.0 / distance);
    const double overlap = reach - distance;
    // Branch vectors to the contact point, in the middle of the overlap.
    const double bi = radius[c.i] - 0.5 * overlap, bj = radius[c.j] - 0.5 * overlap;
    ContactState<dim> s;
    s.overlap = overlap;
    s.normal = n;
    s.relative_velocity = v[c.i] - v[c.j] + D::spin_cross(w[c.i], bi * n) + D::spin_cross(w[c.j], bj * n);
    s.effective_mass = needs_mass ? mass[c.i] * mass[c.j] / (mass[c.i] + mass[c.j]) : 0.0;
    s.dt = dt;
    s.shear_force = c.shear;
    const ContactForce<dim> out = evaluate(law, s);
    c.normal_force = out.normal_force;
    c.shear = out.shear_force;
    const Vec f = out.shear_force - out.normal_force * n;
    if constexpr (scatter) {  // one thread: add into the particles' accumulators in list order
      force[c.i] += f;
      force[c.j] -= f;
      torque[c.i] += D::moment(bi * n, out.shear_force);
      torque[c.j] += D::moment(bj * n, out.shear_force);
      stiffness[c.i] += pair_stiffness;
      stiffness[c.j] += pair_stiffness;
    } else {
      PairResult& r = results[k];
      r.force = f;
      r.torque_i = D::moment(bi * n, out.shear_force);
      r.torque_j = D::moment(bj * n, out.shear_force);
    }
  }
}

template <int dim>
template <bool gather>
void Simulation<dim>::gather_and_integrate(std::size_t begin, std::size_t end, bool measure, StepMeasures& m,
                                           bool& moved_far) {
  using D = Dimension<dim>;
  Vec* x = particles_.position.data();
  Vec* v = particles_.velocity.data();
  Spin* w = particles_.spin.data();
  const double* radius = particles_.radius.data();
  const double* mass = particles_.mass.data();
  const double* inertia = particles_.inertia.data();
  const Vec* x_build = position_at_build_.data();
  const PairContact<dim>* pairs = pairs_.data();
  const PairResult* results = pair_results_.data();
  const std::int32_t* pairs_as_j = pairs_as_j_.data();
  const std::int32_t* as_j_start = as_j_start_.data();
  const std::int32_t* as_i_start = as_i_start_.data();
  const std::int32_t* wall_start = wall_start_.data();
  WallContact<dim>* wall_contacts = wall_contacts_.data();
  Vec* accumulated_force = particles_.force.data();
  Spin* accumulated_torque = particles_.torque.data();
  Eigen::Array2d* accumulated_stiffness = stiffness_.data();
  const Vec g = settings_.gravity;
  const double alpha = settings_.local_damping;
  const double dt = dt_;
  const double half_skin2 = 0.25 * settings_.skin * settings_.skin;
  const ContactLaw& law = settings_.particle_law;
  const ContactLaw& wall_law = settings_.wall_law;
  const Eigen::Array2d pair_stiffness(law.max_stiffness(), law.shear.ks);
  const Eigen::Array2d wall_stiffness(wall_law.max_stiffness(), wall_law.shear.ks);

  for (std::size_t p = begin; p < end; ++p) {
    Vec force = Vec::Zero();
    Spin torque = D::zero_spin();
    Eigen::Array2d k = Eigen::Array2d::Zero();
    if constexpr (gather) {
      for (std::int32_t a = as_j_start[p]; a < as_j_start[p + 1]; ++a) {
        const std::int32_t c = pairs_as_j[a];
        if (pairs[c].normal_force < 0.0) continue;
        force -= results[c].force;
        torque += results[c].torque_j;
        k += pair_stiffness;
      }
      for (std::int32_t c = as_i_start[p]; c < as_i_start[p + 1]; ++c) {
        if (pairs[c].normal_force < 0.0) continue;
        force += results[c].force;
        torque += results[c].torque_i;
        k += pair_stiffness;
      }
    } else {  // the pair pass scattered into the accumulators already
      force = accumulated_force[p];
      torque = accumulated_torque[p];
      k = accumulated_stiffness[p];
      accumulated_force[p].setZero();
      accumulated_torque[p] = D::zero_spin();
      accumulated_stiffness[p] = Eigen::Array2d::Zero();
    }
    for (std::int32_t a = wall_start[p]; a < wall_start[p + 1]; ++a) {
      WallContact<dim>& c = wall_contacts[a];
      const Wall<dim>& wall = walls_[static_cast<std::size_t>(c.wall)];
      const auto near = wall_proximity(wall, walls_, x[p]);
      if (!near.found || near.distance >= radius[p]) {
        c.normal_force = open_contact;
        c.shear.setZero();
        continue;
      }
      const Vec n = -near.normal;  // from the particle toward the wall
      const double overlap = radius[p] - near.distance;
      const double b = radius[p] - 0.5 * overlap;
      ContactState<dim> s;
      s.overlap = overlap;
      s.normal = n;
      s.relative_velocity = v[p] + D::spin_cross(w[p], b * n) - wall.velocity;
      s.effective_mass = mass[p];
      s.dt = dt;
      s.shear_force = c.shear;
      const ContactForce<dim> out = evaluate(wall_law, s);
      c.normal_force = out.normal_force;
      c.shear = out.shear_force;
      force += out.shear_force - out.normal_force * n;
      torque += D::moment(b * n, out.shear_force);
      k += wall_stiffness;
    }

    Vec f = force + mass[p] * g;  // the unbalanced force
    Spin t = torque;
    if (measure) unbalanced_[p] = f.norm();
    if (alpha > 0.0) {
      f += local_damping_vector(f, v[p], alpha);
      t += D::local_damping(t, w[p], alpha);
    }
    v[p] += (inverse_mass_[p] * dt) * f;
    w[p] += (inverse_inertia_[p] * dt) * t;
    x[p] += dt * v[p];

    // Not "> limit": a NaN position must count as moved far.
    moved_far |= !((x[p] - x_build[p]).squaredNorm() <= half_skin2);

    // Critical step of this particle with its current contacts, squared.
    if (k[0] > 0.0) {
      double ratio = mass[p] / k[0];
      if (k[1] > 0.0) {
        const double r = radius[p];
        ratio = std::min(ratio, inertia[p] / (k[1] * r * r));
      }
      if (ratio < m.min_contact_ratio) {  // ties: the lowest index, as the particles are visited in order
        m.min_contact_ratio = ratio;
        m.critical_particle = static_cast<std::int32_t>(p);
      }
      m.min_ratio = std::min(m.min_ratio, ratio);
    } else {
      m.min_ratio = std::min(m.min_ratio, free_step_ratio_[p]);
    }
  }
}

template <int dim>
typename Simulation<dim>::StepMeasures Simulation<dim>::forces_and_integrate(bool measure) {
  StepMeasures m;
  bool moved_far = false;
  const std::size_t n = particles_.size();
  const std::size_t pair_count = pairs_.size();
  const int threads = settings_.threads;
  if (threads <= 1) {
    // The same sums in the same order as the parallel passes, without the
    // per-pair buffer: the pairs add straight into the particles' accumulators.
    compute_pair_forces<true>(0, pair_count);
    gather_and_integrate<false>(0, n, measure, m, moved_far);
  } else {
    // Each thread takes an equal contiguous share of the pairs, then of the
    // particles; a share's result does not depend on which thread computes it.
#pragma omp parallel num_threads(threads)
    {
      const auto t = static_cast<std::size_t>(omp_get_thread_num());
      const auto count = static_cast<std::size_t>(omp_get_num_threads());
      compute_pair_forces<false>(pair_count * t / count, pair_count * (t + 1) / count);
#pragma omp barrier
      StepMeasures local;
      bool local_moved = false;
      gather_and_integrate<true>(n * t / count, n * (t + 1) / count, measure, local, local_moved);
#pragma omp critical(diefill_dem_step_measures)
      {
        moved_far = moved_far || local_moved;
        m.min_ratio = std::min(m.min_ratio, local.min_ratio);
        if (local.min_contact_ratio < m.min_contact_ratio ||
            (local.min_contact_ratio == m.min_contact_ratio && local.critical_particle >= 0 &&
             local.critical_particle < m.critical_particle)) {
          m.min_contact_ratio = local.min_contact_ratio;
          m.critical_particle = local.critical_particle;
        }
      }
    }
  }
  if (measure) {
    for (std::size_t p = 0; p < n; ++p) m.unbalanced_sum += unbalanced_[p];  // fixed order
  }
  moved_far_ = moved_far;
  return m;
}

// ---------------------------------------------------------------------------
// One cycle

template <int dim>
void Simulation<dim>::step() {
  if (rebuild_due_) rebuild_neighbours();

  const bool after_fixed_phase = cycle_ >= settings_.time_step.fixed_cycles;
  const bool measure = settings_.end.equilibrium && after_fixed_phase && cycle_ % equilibrium_check_interval == 0;
  const StepMeasures m = forces_and_integrate(measure);

  const long this_cycle = cycle_;
  if (!after_fixed_phase && m.critical_particle >= 0) {
    const double critical = std::sqrt(m.min_contact_ratio);
    if (dt_ > critical) {
      throw std::runtime_error(fmt::format(
          "at cycle {} the fixed time step {:g} s exceeds the critical step {:g} s of particle {} with its current "
          "contacts: lower dem.time_step.fixed or dem.time_step.fixed_cycles.",
          this_cycle, dt_, critical, particles_.id[static_cast<std::size_t>(m.critical_particle)]));
    }
  }

  const double half_skin = 0.5 * settings_.skin;
  for (std::size_t k = 0; k < walls_.size(); ++k) {
    if (walls_[k].velocity.isZero()) continue;
    move_wall(walls_[k], dt_);
    wall_offset_since_build_[k] += dt_ * walls_[k].velocity;
    if (wall_offset_since_build_[k].norm() > half_skin) moved_far_ = true;
  }

  time_ += dt_;
  ++cycle_;
  if (cycle_ < settings_.time_step.fixed_cycles) {
    dt_ = settings_.time_step.fixed;
  } else {
    dt_ = settings_.time_step.safety * std::sqrt(m.min_ratio);
  }
  if (moved_far_) rebuild_due_ = true;

  check_leaks(moved_far_);
  if (measure) measure_balance(m.unbalanced_sum);
  update_end_reason();
}

template <int dim>
EndReason Simulation<dim>::run(long max_cycles) {
  const DemEnd& end = settings_.end;
  if (max_cycles <= 0 && end.cycles <= 0 && end.time <= 0.0 && !end.equilibrium) {
    throw std::runtime_error("the run has no end: set dem.end.cycles, dem.end.time or dem.end.equilibrium.");
  }
  for (long k = 0; end_reason_ == EndReason::running && (max_cycles <= 0 || k < max_cycles); ++k) step();
  return end_reason_;
}

template <int dim>
void Simulation<dim>::measure_balance(double unbalanced_sum) {
  double contact_sum = 0.0;
  std::size_t contacts = 0;
  for (const auto& c : pairs_) {
    if (c.normal_force < 0.0) continue;
    contact_sum += std::sqrt(c.normal_force * c.normal_force + c.shear.squaredNorm());
    ++contacts;
  }
  for (const auto& c : wall_contacts_) {
    if (c.normal_force < 0.0) continue;
    contact_sum += std::sqrt(c.normal_force * c.normal_force + c.shear.squaredNorm());
    ++contacts;
  }
  if (contacts == 0 || particles_.size() == 0) return;  // no contacts yet: not at rest
  const double n = static_cast<double>(particles_.size());
  const double mean_contact = contact_sum / static_cast<double>(contacts);
  balance_.force_ratio = mean_contact > 0.0 ? (unbalanced_sum / n) / mean_contact
                                            : std::numeric_limits<double>::infinity();
  balance_.kinetic_ratio =
      mean_mgr_ > 0.0 ? (kinetic_energy() / n) / mean_mgr_ : std::numeric_limits<double>::infinity();
  balance_.cycle = cycle_ - 1;
}

template <int dim>
void Simulation<dim>::update_end_reason() {
  const DemEnd& end = settings_.end;
  if (end.equilibrium && balance_.cycle == cycle_ - 1 && balance_.force_ratio < end.force_ratio &&
      balance_.kinetic_ratio < end.kinetic_ratio) {
    end_reason_ = EndReason::equilibrium;
  } else if (end.cycles > 0 && cycle_ >= end.cycles) {
    end_reason_ = EndReason::cycles;
  } else if (end.time > 0.0 && time_ + 1e-6 * dt_ >= end.time) {
    end_reason_ = EndReason::time;
  }
}

// ---------------------------------------------------------------------------
// Leak detection

template <int dim>
void Simulation<dim>::check_leaks(bool full) const {
  const auto& x = particles_.position;
  if (full) {
    for (std::size_t p = 0; p < particles_.size(); ++p) {
      const bool finite = x[p].allFinite() && particles_.velocity[p].allFinite() &&
                          Dimension<dim>::finite(particles_.spin[p]);
      if (!finite || (outline_ && !outline_->contains(Dimension<dim>::in_plane(x[p])))) report_escape(p);
    }
    return;
  }
  if (!outline_) return;
  const auto& edges = outline_->edges();
  for (const EdgeCandidate& c : leak_candidates_) {
    const auto& e = edges[static_cast<std::size_t>(c.edge)];
    const Eigen::Vector2d p = Dimension<dim>::in_plane(x[static_cast<std::size_t>(c.particle)]);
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
  if (!x.allFinite() || !particles_.velocity[p].allFinite() || !Dimension<dim>::finite(particles_.spin[p])) {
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
      const double d = distance_to_segment(Dimension<dim>::in_plane(x), e.a, e.b);
      if (d < best) best = d, nearest = &e;
    }
    if (nearest) {
      through = nearest->kind == geometry::EdgeKind::atmosphere
                    ? fmt::format(" through the open edge {}", nearest->index)
                    : fmt::format(" through the {} edge {} (it passed through a solid edge: the time step or the "
                                  "wall stiffness is too low)",
                                  geometry::to_string(nearest->kind), nearest->index);
    }
  }
  throw std::runtime_error(fmt::format("particle {} left the die at ({:.6g}, {:.6g}){} at cycle {}.", id, x[0], x[1],
                                       through, cycle));
}

// ---------------------------------------------------------------------------
// Queries

template <int dim>
double Simulation<dim>::kinetic_energy() const {
  double energy = 0.0;
  for (std::size_t p = 0; p < particles_.size(); ++p) {
    energy += 0.5 * particles_.mass[p] * particles_.velocity[p].squaredNorm() +
              0.5 * particles_.inertia[p] * Dimension<dim>::squared_norm(particles_.spin[p]);
  }
  return energy;
}

template <int dim>
std::size_t Simulation<dim>::contact_count() const {
  std::size_t count = 0;
  for (const auto& c : pairs_) count += c.normal_force >= 0.0;
  for (const auto& c : wall_contacts_) count += c.normal_force >= 0.0;
  return count;
}

template <int dim>
std::vector<ContactRecord<dim>> Simulation<dim>::contacts() const {
  std::vector<ContactRecord<dim>> records;
  const auto& x = particles_.position;
  const auto& radius = particles_.radius;
  for (const auto& c : pairs_) {
    if (c.normal_force < 0.0) continue;
    ContactRecord<dim> r;
    r.id_i = particles_.id[c.i];
    r.id_j_or_wall = particles_.id[c.j];
    const Vec d = x[c.j] - x[c.i];
    const double distance = d.norm();
    r.normal = distance > 0.0 ? Vec(d / distance) : Vec(Vec::UnitX());
    const double overlap = radius[c.i] + radius[c.j] - distance;
    r.contact_point = x[c.i] + (radius[c.i] - 0.5 * overlap) * r.normal;
    r.normal_force = c.normal_force;
    r.shear_force = c.shear;
    records.push_back(r);
  }
  for (const auto& c : wall_contacts_) {
    if (c.normal_force < 0.0) continue;
    const auto& wall = walls_[static_cast<std::size_t>(c.wall)];
    ContactRecord<dim> r;
    r.wall = true;
    r.id_i = particles_.id[c.particle];
    r.id_j_or_wall = wall.index;
    const auto near = wall_proximity(wall, walls_, x[c.particle]);
    r.normal = near.found ? Vec(-near.normal) : Vec(Vec::UnitX());
    r.contact_point = x[c.particle] + near.distance * r.normal;
    r.normal_force = c.normal_force;
    r.shear_force = c.shear;
    records.push_back(r);
  }
  return records;
}

template <int dim>
double Simulation<dim>::critical_time_step() const {
  // Geometry only: which pairs and walls touch now, and their stiffness sums.
  std::vector<Eigen::Array2d> k(particles_.size(), Eigen::Array2d::Zero());
  const auto& x = particles_.position;
  const auto& radius = particles_.radius;
  const Eigen::Array2d pair_k(settings_.particle_law.max_stiffness(), settings_.particle_law.shear.ks);
  const Eigen::Array2d wall_k(settings_.wall_law.max_stiffness(), settings_.wall_law.shear.ks);
  for (const auto& c : pairs_) {
    const double reach = radius[c.i] + radius[c.j];
    if ((x[c.j] - x[c.i]).squaredNorm() < reach * reach) k[c.i] += pair_k, k[c.j] += pair_k;
  }
  for (const auto& c : wall_contacts_) {
    const auto near = wall_proximity(walls_[static_cast<std::size_t>(c.wall)], walls_, x[c.particle]);
    if (near.found && near.distance < radius[c.particle]) k[c.particle] += wall_k;
  }
  double min_ratio = std::numeric_limits<double>::infinity();
  for (std::size_t p = 0; p < particles_.size(); ++p) {
    double ratio = free_step_ratio_[p];
    if (k[p][0] > 0.0) {
      ratio = particles_.mass[p] / k[p][0];
      if (k[p][1] > 0.0) ratio = std::min(ratio, particles_.inertia[p] / (k[p][1] * radius[p] * radius[p]));
    }
    min_ratio = std::min(min_ratio, ratio);
  }
  return std::sqrt(min_ratio);
}

template <int dim>
void Simulation<dim>::set_threads(int threads) {
  if (threads < 1) throw std::runtime_error("the thread count must be at least 1.");
  settings_.threads = threads;
}

template <int dim>
void Simulation<dim>::set_wall_velocity(std::size_t wall, const Vec& velocity) {
  walls_.at(wall).velocity = velocity;
}

// ---------------------------------------------------------------------------
// Checkpoints

template <int dim>
SimulationState<dim> Simulation<dim>::snapshot() const {
  SimulationState<dim> state;
  state.particles = particles_;
  for (const auto& c : pairs_) {
    if (c.normal_force < 0.0) continue;
    state.pair_histories.push_back({particles_.id[c.i], particles_.id[c.j], c.normal_force, c.shear});
  }
  for (const auto& c : wall_contacts_) {
    if (c.normal_force < 0.0) continue;
    state.wall_histories.push_back(
        {particles_.id[c.particle], walls_[static_cast<std::size_t>(c.wall)].index, c.normal_force, c.shear});
  }
  state.walls = walls_;
  state.time = time_;
  state.cycle = cycle_;
  state.dt = dt_;
  state.end_reason = end_reason_;
  // The restored run builds its lists from these positions; so does this one.
  rebuild_due_ = true;
  return state;
}

template <int dim>
void Simulation<dim>::restore(const SimulationState<dim>& state) {
  particles_ = state.particles;
  walls_ = state.walls;
  time_ = state.time;
  cycle_ = state.cycle;
  dt_ = state.dt;
  end_reason_ = state.end_reason;
  balance_ = Balance{};
  validate();
  derive_particle_constants();
  pairs_.clear();
  wall_contacts_.clear();
  rebuild_neighbours();

  std::unordered_map<std::int64_t, std::int32_t> index_of;
  for (std::size_t p = 0; p < particles_.size(); ++p) index_of[particles_.id[p]] = static_cast<std::int32_t>(p);
  std::unordered_map<int, std::int32_t> wall_of;
  for (std::size_t w = 0; w < walls_.size(); ++w) wall_of[walls_[w].index] = static_cast<std::int32_t>(w);
  auto lookup = [](const auto& map, auto key, const char* what) {
    const auto found = map.find(key);
    if (found == map.end()) {
      throw std::runtime_error(fmt::format("the checkpoint names {} {}, which this simulation does not have.", what,
                                           static_cast<std::int64_t>(key)));
    }
    return found->second;
  };
  for (const auto& h : state.pair_histories) {
    const std::int32_t i = lookup(index_of, h.id_i, "particle"), j = lookup(index_of, h.id_j, "particle");
    const auto at = std::lower_bound(pairs_.begin(), pairs_.end(), std::pair{i, j}, [](const auto& c, const auto& key) {
      return c.i < key.first || (c.i == key.first && c.j < key.second);
    });
    if (at == pairs_.end() || at->i != i || at->j != j) {
      throw std::runtime_error(fmt::format("the checkpoint's contact between particles {} and {} is not in range "
                                           "of the restored positions: the checkpoint is inconsistent.",
                                           h.id_i, h.id_j));
    }
    at->normal_force = h.normal_force;
    at->shear = h.shear;
  }
  for (const auto& h : state.wall_histories) {
    const std::int32_t p = lookup(index_of, h.id, "particle"), w = lookup(wall_of, h.wall, "wall");
    const auto at = std::lower_bound(
        wall_contacts_.begin(), wall_contacts_.end(), std::pair{p, w}, [](const auto& c, const auto& key) {
          return c.particle < key.first || (c.particle == key.first && c.wall < key.second);
        });
    if (at == wall_contacts_.end() || at->particle != p || at->wall != w) {
      throw std::runtime_error(fmt::format("the checkpoint's contact of particle {} with wall {} is not in range "
                                           "of the restored positions: the checkpoint is inconsistent.",
                                           h.id, h.wall));
    }
    at->normal_force = h.normal_force;
    at->shear = h.shear;
  }
}

template class Simulation<2>;
template class Simulation<3>;

}  // namespace diefill::dem
