// The simulation's setup (walls and particles from a study, validation, the
// per-particle constants) and its cycle. The rest of Simulation's members are
// in files named for what they do: simulation_lists.cpp (neighbour lists,
// thread shares, sort), simulation_forces.cpp (forces and integration),
// simulation_wall_sets.cpp, simulation_leaks.cpp, simulation_end.cpp (end
// criteria), simulation_queries.cpp, simulation_checkpoint.cpp.
#include "dem/simulation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <numeric>
#include <cmath>
#include <limits>
#include <omp.h>
#include <stdexcept>
#include <unordered_map>

#include "dem/generation.hpp"
#include "dem/pair_lanes.hpp"
#include "dem/spatial_sort.hpp"

namespace diefill::dem {

const char* to_string(EndReason reason) {
  switch (reason) {
    case EndReason::running: return "running";
    case EndReason::cycles: return "cycle limit reached";
    case EndReason::time: return "time limit reached";
    case EndReason::equilibrium: return "equilibrium reached";
    case EndReason::emptied: return "every particle left";
  }
  return "?";
}

namespace {

// The outline's walls are wall set 0 (the die, die.motion); the study's
// dem.walls sets follow, each connected among its own segments only (rigid
// joints); where walls of different sets meet, segment_proximity decides at
// each contact from where they are then (dem/walls.hpp).
std::vector<Wall<2>> study_walls(const Study& study, std::integral_constant<int, 2>) {
  std::vector<Wall<2>> walls = walls_from_outline(study.die.outline);
  for (Wall<2>& w : walls) w.set = 0;
  int index = first_wall_set_index(study);
  for (std::size_t k = 0; k < study.dem.walls.size(); ++k) {
    const std::vector<Wall<2>> set = wall_set_walls(study.dem.walls[k], static_cast<int>(k) + 1, index);
    index += static_cast<int>(set.size());
    append_walls(walls, set);
  }
  return walls;
}

std::vector<Wall<3>> study_walls(const Study& study, std::integral_constant<int, 3>) {
  if (!study.die.is_3d()) {
    throw std::runtime_error("a 3D run needs a die depth: set die.depth > 0 (the outline is extruded along z).");
  }
  std::vector<Wall<3>> walls = walls_from_outline(study.die.outline, study.die.depth, !study.die.periodic_depth);
  if (study.die.periodic_depth) {
    // The faces have no front or back edge: the die repeats along z.
    for (Wall<3>& w : walls) {
      w.z_min = -std::numeric_limits<double>::infinity();
      w.z_max = std::numeric_limits<double>::infinity();
    }
  }
  for (Wall<3>& w : walls) w.set = 0;
  const double z_min = study.die.periodic_depth ? -std::numeric_limits<double>::infinity() : 0.0;
  const double z_max = study.die.periodic_depth ? std::numeric_limits<double>::infinity() : study.die.depth;
  int index = first_wall_set_index(study);
  for (std::size_t k = 0; k < study.dem.walls.size(); ++k) {
    const std::vector<Wall<3>> set = wall_set_walls(study.dem.walls[k], static_cast<int>(k) + 1, index, z_min, z_max);
    index += static_cast<int>(set.size());
    append_walls(walls, set);
  }
  return walls;
}

Particles<2> study_particles(const Study& study, std::integral_constant<int, 2>) { return generate_particles(study); }

Particles<3> study_particles(const Study& study, std::integral_constant<int, 3>) {
  return generate_particles_3d(study);
}

}  // namespace

template <int dim>
Simulation<dim>::Simulation(const Study& study)
    : Simulation(study_walls(study, std::integral_constant<int, dim>{}),
                 study_particles(study, std::integral_constant<int, dim>{}), settings_from_study<dim>(study),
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
  wall_rest_ = walls_;
  for (const WallSetMotion& set : settings_.wall_sets) quiet_after_ = std::max(quiet_after_, set.quiet_after());
  place_wall_sets(time_);
  wrap_periodic_positions();
  rebuild_neighbours();
  find_plane_walls();
  // A particle outside the outline, a non-finite state, or (3D) a centre behind the front or back wall.
  check_leaks(LeakScan::start, 0.0);
  dt_ = settings_.time_step.fixed_cycles > 0 ? settings_.time_step.fixed
                                             : settings_.time_step.safety * critical_time_step();
  // The first cycle's contacts take the particles' velocities as v(t - dt/2):
  // the moving walls' are theirs over the step before, from the closed form.
  set_wall_set_velocities(time_ - dt_, dt_);
}

template <int dim>
void Simulation<dim>::validate() const {
  const auto& s = settings_;
  std::visit([](const auto& laws) {
    if (dim == 2 && laws.particle.spheres_only) {
      throw std::runtime_error(fmt::format(
          "contact_model = \"{}\" is a law for spheres and cannot run on disks (2D): use the linear law in 2D.",
          laws.particle.keyword));
    }
  }, s.laws);
  if (!(s.skin > 0.0)) throw std::runtime_error("the Verlet skin must be positive (dem.skin).");
  std::visit(
      [](const auto& laws) {
        laws.particle.check();
        laws.wall.check();
      },
      s.laws);
  if (s.time_step.fixed_cycles > 0 && !(s.time_step.fixed > 0.0)) {
    throw std::runtime_error("dem.time_step.fixed must be positive when dem.time_step.fixed_cycles > 0.");
  }
  if (!(s.time_step.safety > 0.0)) throw std::runtime_error("dem.time_step.safety must be positive.");
  for (const Wall<dim>& w : walls_) {
    if (w.set < -1 || w.set >= static_cast<int>(s.wall_sets.size())) {
      throw std::runtime_error(fmt::format("wall {} moves with wall set {}, which the settings do not have ({} sets).",
                                           w.index, w.set, s.wall_sets.size()));
    }
  }
  if (s.period_z > 0.0) {
    // Nearest images are unique only while a contact's reach is under half the period.
    const double r_max = particles_.size() ? *std::max_element(particles_.radius.begin(), particles_.radius.end()) : 0.0;
    if (!(s.period_z > 2.0 * (2.0 * r_max + s.skin))) {
      throw std::runtime_error(fmt::format(
          "a periodic depth of {:g} m is too thin for particles of radius up to {:g} m with a skin of {:g} m: it must "
          "exceed 2 (2 r_max + skin) = {:g} m (die.depth).",
          s.period_z, r_max, s.skin, 2.0 * (2.0 * r_max + s.skin)));
    }
  }
  const std::size_t n = particles_.size();
  const auto& p = particles_;
  if (p.velocity.size() != n || p.spin.size() != n || p.radius.size() != n || p.mass.size() != n ||
      p.inertia.size() != n || p.id.size() != n) {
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
  // A law's critical step that does not depend on the contacts (hertz_mindlin:
  // the Rayleigh step): a fixed step above it is refused before the first cycle.
  if (s.time_step.fixed_cycles > 0 && n > 0) {
    std::visit([&](const auto& laws) {
      std::size_t critical = 0;
      double free_step = std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k < n; ++k) {
        const double step = laws.particle.template free_critical_step<dim>(p.radius[k], p.mass[k]);
        if (step < free_step) free_step = step, critical = k;
      }
      if (s.time_step.fixed > free_step) {
        throw std::runtime_error(fmt::format(
            "the fixed time step {:g} s exceeds the {} {:g} s of particle {} (the critical step of {} contacts): "
            "lower dem.time_step.fixed below it.",
            s.time_step.fixed, laws.particle.free_step_name, free_step, p.id[critical], laws.particle.keyword));
      }
    }, s.laws);
  }
}

template <int dim>
void Simulation<dim>::derive_particle_constants() {
  const std::size_t n = particles_.size();
  constants_.inverse_mass.resize(n);
  constants_.inverse_inertia.resize(n);
  constants_.free_step_rate.resize(n);
  unbalanced_.assign(n, 0.0);
  wall_force_on_.assign(n, Vec::Zero());
  pair_sums_.assign(n, PairSums{});
  // 1 / (critical step)^2 with one stiffest contact, or the law's own step
  // without contacts where it has one (hertz_mindlin: the Rayleigh step; its
  // contacts add no linear stiffness). Each term is 0 where the other sets it.
  std::visit([&](const auto& laws) {
    const Eigen::Array2d k_max = laws.particle.contact_stiffness().max(laws.wall.contact_stiffness());
    double mgr = 0.0;
    constants_.total_mass = 0.0;
    for (std::size_t p = 0; p < n; ++p) {
      const double m = particles_.mass[p], r = particles_.radius[p];
      constants_.total_mass += m;
      constants_.inverse_mass[p] = 1.0 / m;
      constants_.inverse_inertia[p] = 1.0 / particles_.inertia[p];
      const double free_step = laws.particle.template free_critical_step<dim>(r, m);
      constants_.free_step_rate[p] = std::max(
          contact_rate(k_max, constants_.inverse_mass[p], constants_.inverse_inertia[p], r), 1.0 / (free_step * free_step));
      mgr += m * r;
    }
    constants_.mean_mgr = n > 0 ? settings_.gravity.norm() * mgr / static_cast<double>(n) : 0.0;
  }, settings_.laws);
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
    const double critical = std::sqrt(1.0 / m.max_contact_rate);
    if (dt_ > critical) {
      throw std::runtime_error(fmt::format(
          "at cycle {} the fixed time step {:g} s exceeds the critical step {:g} s of particle {} with its current "
          "contacts: lower dem.time_step.fixed or dem.time_step.fixed_cycles.",
          this_cycle, dt_, critical, particles_.id[static_cast<std::size_t>(m.critical_particle)]));
    }
  }

  // The contacts above saw each wall set at its velocity over the last step,
  // at t - dt/2 as the particles' velocities; now it is set to the
  // displacement over this step (the skin test's), for the next cycle.
  set_wall_set_velocities(time_, dt_);
  const double half_skin = 0.5 * settings_.skin;
  for (std::size_t k = 0; k < walls_.size(); ++k) {
    if (walls_[k].velocity.isZero()) continue;
    const int set = walls_[k].set;
    // A wall set's walls are placed from the closed form below, the others integrated.
    if (set < 0 || !settings_.wall_sets[static_cast<std::size_t>(set)].motion.moves()) move_wall(walls_[k], dt_);
    moves_.wall_offset_since_build[k] += dt_ * walls_[k].velocity;
    if (moves_.wall_offset_since_build[k].norm() > half_skin) moved_far_ = true;
  }
  // (time_ + dt_ is the time_ of the next cycle, to the bit.)
  const bool appeared_or_vanished = place_wall_sets(time_ + dt_);

  const double step_dt = dt_;  // the step just taken, for the leak check's paths
  time_ += dt_;
  ++cycle_;
  if (cycle_ < settings_.time_step.fixed_cycles) {
    dt_ = settings_.time_step.fixed;
  } else {
    dt_ = settings_.time_step.safety * std::sqrt(1.0 / m.max_rate);
  }
  if (moved_far_ || appeared_or_vanished) rebuild_due_ = true;

  // The balance is of this cycle's force pass, the leaving particles with it.
  const std::vector<std::size_t> leaving = check_leaks(moved_far_ ? LeakScan::all : LeakScan::candidates, step_dt);
  if (measure) measure_balance();
  remove_particles(leaving, step_dt);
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
void Simulation<dim>::set_threads(int threads) {
  if (threads < 1) throw std::runtime_error("the thread count must be at least 1.");
  settings_.threads = threads;
}

template <int dim>
void Simulation<dim>::set_wall_velocity(std::size_t wall, const Vec& velocity) {
  walls_.at(wall).velocity = velocity;
}

template class Simulation<2>;
template class Simulation<3>;

}  // namespace diefill::dem