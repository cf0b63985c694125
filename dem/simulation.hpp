#pragma once
// The DEM solver: particles, walls and contact laws advanced by centred
// differences (velocities at half steps), with a fixed-then-adaptive time
// step, Verlet-list neighbour search, leak detection and bit-exact checkpoints.
//
// One cycle (step()):
//   1. rebuild the neighbour lists if due (a particle or wall moved more than
//      half the skin since the last build, or a snapshot was taken);
//   2. contact forces from the laws, shear histories updated;
//   3. gravity, local damping, v(t+dt/2) = v(t-dt/2) + a(t) dt, x(t+dt) = x(t) + v(t+dt/2) dt;
//      the critical step of the current contacts is measured on the way;
//   4. walls move (a wall set's velocity becomes its displacement over this
//      step over dt: the next cycle's contacts see it at the particles' time
//      level, t + dt/2); time and cycle advance; the next step is chosen;
//   5. leak check (a particle whose centre left through an open edge is
//      removed, one through a wall or vent stops the run); end criteria.

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "dem/contacts.hpp"
#include "dem/neighbour_list.hpp"
#include "dem/particles.hpp"
#include "dem/settings.hpp"
#include "dem/spatial_sort.hpp"
#include "dem/state.hpp"
#include "dem/walls.hpp"
#include "geometry/outline.hpp"
#include "geometry/study.hpp"

namespace diefill::dem {

// The equilibrium measures of the last check (every equilibrium_check_interval
// cycles), all from the forces of that cycle's force pass.
struct Balance {
  double force_ratio = 0.0;  // mean |F_unbalanced| / mean |contact force|
  // PFC's maximum ratio: the largest |F_unbalanced| over the mean applied
  // force per particle (the magnitudes of its contact forces and its weight).
  double max_force_ratio = 0.0;
  double kinetic_ratio = 0.0;  // mean kinetic energy / mean (m |g| r)
  // |sum of the wall reactions - total weight| / |total weight|: the share of
  // the particles' weight that no wall carries (the walls' reactions are the
  // forces the particles exert on them). At rest it is 0.
  double weight_ratio = 0.0;
  // Whether the weight test applies: every wall at rest in the measured
  // cycle and a weight to carry (gravity on). Otherwise it is skipped.
  bool weight_tested = false;
  // For how long (s) weight_ratio has been below dem.end.weight_ratio at
  // every check without a break; 0 where it is not now. A bed that rings
  // passes the weight test at each crossing of its mean load, and only a
  // hold over dem.end.weight_window (more than half a period) tells it from
  // a bed at rest.
  double weight_held = 0.0;
  long cycle = -1;  // when measured; -1: not yet
};

template <int dim>
class Simulation {
 public:
  using Vec = typename Dimension<dim>::Vec;
  using Spin = typename Dimension<dim>::Spin;

  // Equilibrium is checked every this many cycles (it costs a pass over all
  // particles and contacts).
  static constexpr long equilibrium_check_interval = 10;

  // The study's die, powder fill and DEM settings: disks in the outline (2D),
  // or spheres in the outline extruded by die.depth (3D), with front and back
  // walls or periodic along z (die.front_back).
  explicit Simulation(const Study& study);
  // Explicit parts, for tests and tools. With an outline, particles that leave
  // it through an open edge are removed, through a wall or vent stop the run;
  // without one, nothing is checked.
  Simulation(std::vector<Wall<dim>> walls, Particles<dim> particles, SimulationSettings<dim> settings,
             std::optional<geometry::Outline> outline = std::nullopt);

  // One cycle. Throws std::runtime_error on a leak, a non-finite state, or a
  // fixed step above the critical step.
  void step();
  // Steps until an end criterion is met, or `max_cycles` more cycles when > 0.
  EndReason run(long max_cycles = 0);

  double time() const { return time_; }
  long cycle() const { return cycle_; }
  // Neighbour list builds by this object (LAMMPS: "Neighbor list builds"):
  // at construction, at every rebuild and sort, and at restore(), which does
  // not carry the count of the run that wrote the checkpoint.
  long neighbour_builds() const { return neighbour_builds_; }
  double dt() const { return dt_; }  // the step the next cycle takes
  EndReason end_reason() const { return end_reason_; }
  // After restore(): the run's end judged again by this simulation's end limits,
  // which may lie past the checkpoint's (a finished run extended): running unless
  // its cycle or time limit is already reached. Equilibrium is judged at the next step.
  void reconsider_end();
  const Balance& balance() const { return balance_; }
  // Translational plus rotational, from the half-step velocities.
  double kinetic_energy() const;
  // The particles in the die now (those that left are gone from it).
  const Particles<dim>& particles() const { return particles_; }
  // The particles that left through open edges, in the order they left.
  const std::vector<Departure>& departures() const { return departures_; }
  const std::vector<Wall<dim>>& walls() const { return walls_; }
  const SimulationSettings<dim>& settings() const { return settings_; }
  // Touching contacts (geometry from the current positions, forces from the
  // last force pass).
  std::vector<ContactRecord<dim>> contacts() const;
  std::size_t contact_count() const;       // touching pairs and particle-wall contacts
  std::size_t pair_contact_count() const;  // touching pairs only
  // The critical step (no safety factor) of the current contacts: the
  // smallest over particles of sqrt(m / sum k) and sqrt(I / sum k_s R^2); a
  // particle without contacts counts with one contact of the stiffest law.
  double critical_time_step() const;
  void set_wall_velocity(std::size_t wall, const Vec& velocity);
  // The force the particles exert on each wall (by position in walls()): the
  // touching wall contacts' forces of the last force pass, their normals from
  // the current positions (as in contacts()).
  std::vector<Vec> wall_forces() const;
  // Threads for the step (>= 1). Results do not depend on it, bit for bit.
  void set_threads(int threads);
  // Every this many cycles (at cycles that are multiples of it) the particles
  // are reordered in memory along a space-filling curve, so that neighbours sit
  // close in memory; 0: never. The memory order is part of the state (the
  // checkpoint keeps it); outputs are written by particle id.
  void set_sort_interval(long cycles);
  static constexpr long default_sort_interval = 1000;
  // How the sort orders the cells (spatial_sort.hpp; default rows). Part of
  // the run's definition, as the interval is: a restored run must use the same.
  void set_cell_order(CellOrder order) { sorting_.cell_order = order; }

  // The state to resume from. Taking a snapshot makes this simulation rebuild
  // its neighbour lists at the next cycle, exactly as restore() does, so a run
  // that goes on and a run restored from the snapshot stay bit-identical.
  SimulationState<dim> snapshot() const;
  // Replaces the whole state (particles, histories, walls, time, step) with
  // one from snapshot() of a simulation built the same way.
  void restore(const SimulationState<dim>& state);

 private:
  // x[to] - x[from], to the nearest periodic image along z when the die is periodic.
  Vec separation(std::size_t from, std::size_t to) const {
    Vec d = particles_.position[to] - particles_.position[from];
    if constexpr (dim == 3) {
      d.z() = nearest_image_z(d.z(), settings_.period_z);
    }
    return d;
  }
  void wrap_periodic_positions();
  // Wall sets (settings_.wall_sets): each set's walls at rest + d(t) and
  // active or not at time t; returns whether any wall appeared or vanished.
  bool place_wall_sets(double t);
  // The moving sets' walls' velocities to (d(t + dt) - d(t)) / dt: their
  // displacement over the step from t, divided by it. Set after the cycle at t
  // (t = time_, dt = dt_), it is the displacement the skin test adds and the
  // velocity the next cycle's contacts see: at t + dt/2, the time level of the
  // particles' velocities then (v(t' - dt/2) in the cycle at t' = t + dt).
  void set_wall_set_velocities(double t, double dt);
  // A particle's in-plane position in the frame of the outline (which moves
  // with the die's wall set).
  Eigen::Vector2d in_outline_frame(const Vec& x) const {
    return Dimension<dim>::in_plane(x) - outline_offset_;
  }
  void validate() const;
  void derive_particle_constants();
  void rebuild_neighbours();
  void build_gather_index();
  void split_into_shares(std::size_t shares);
  struct StepMeasures {
    // The largest 1 / (critical step)^2 (contact_rate): of all particles, and
    // of the particles with contacts only.
    double max_rate = 0.0;
    double max_contact_rate = 0.0;
    std::int32_t critical_particle = -1;
    double max_speed2 = 0.0;  // the largest |v|^2 after the step
    double max_moved2 = 0.0;  // the largest |x - x_build|^2 after the step, where the step tested it
  };
  // The pair passes of a step: with one share, the whole list; with several,
  // the pairs that cross between shares into slots, then each share's block.
  enum class PairPass { whole_list, crossing_slots, share_block };
  // integrate_upto(p): every particle before p has all its pair forces (the
  // list and share passes move them on at once; the slot pass calls nothing).
  template <PairPass pass, typename Law, typename Integrate>
  void compute_pair_forces(const Law& law, std::size_t begin, std::size_t end, std::size_t particle_end,
                           std::size_t slot, Integrate&& integrate_upto);
  void gather_incoming(std::size_t first, std::size_t last);
  template <typename Law>
  void gather_and_integrate(const ContactLaws<Law>& laws, std::size_t begin, std::size_t end, bool measure,
                            StepMeasures& m, bool& moved_far);
  void test_moves_now();
  // The step's forces and moves under the settings' law, and (_with) under one law.
  StepMeasures forces_and_integrate(bool measure);
  template <typename Law>
  StepMeasures forces_and_integrate_with(const ContactLaws<Law>& laws, bool measure);
  void sort_particles();
  // The contact histories carried to new particle indices (new_index[old],
  // -1 for a particle that is gone), in (i, j) and (particle, wall) order;
  // the lists must be rebuilt after it.
  void renumber_contacts(const std::vector<std::int32_t>& new_index);
  // Which particles check_leaks looks at: every one at the start (one outside
  // the outline starts outside, reported before a non-finite state or a centre
  // behind a front or back wall), every one, or the candidates near an edge.
  enum class LeakScan { start, all, candidates };
  // The particles whose centres left the outline through an open edge, in
  // index order; throws through report_escape for one that left through a wall
  // or vent, or whose state is not finite, and for one whose centre (3D) is
  // behind a front or back wall. `step_dt`: the step just taken (0: none).
  std::vector<std::size_t> check_leaks(LeakScan scan, double step_dt) const;
  // Throws for particle p, whose state is not finite or whose centre is behind a front or back wall.
  [[noreturn]] void report_solid_escape(std::size_t p) const;
  // (3D) The first active front or back wall (a plane) that particle p's centre is behind; nullptr: none.
  const Wall<dim>* plane_wall_behind(std::size_t p) const;
  // plane_walls_ from the walls' kinds (at construction and restore, where walls_ is set).
  void find_plane_walls();
  // The outline edge particle p's centre crossed over the step just taken (the
  // first along its path x - step_dt v to x; ties go to an open edge), or,
  // where that finds none, the edge nearest to it (in the outline's frame).
  const geometry::Edge* crossed_edge(std::size_t p, double step_dt) const;
  const geometry::Edge* nearest_edge(std::size_t p) const;
  // Removes the leaving particles (in index order), keeping the others' order,
  // and records their departures.
  void remove_particles(const std::vector<std::size_t>& leaving, double step_dt);
  bool state_is_finite(std::size_t p) const {
    return particles_.position[p].allFinite() && particles_.velocity[p].allFinite() &&
           Dimension<dim>::finite(particles_.spin[p]);
  }
  // Throws the message for particle p outside the die through `through` (nullptr: the nearest edge).
  [[noreturn]] void report_escape(std::size_t p, const geometry::Edge* through = nullptr) const;
  // The Balance of this cycle, from the per-particle values the force pass
  // left in unbalanced_ and wall_force_on_ (summed serially, in particle
  // order, so that it is the same for any thread count).
  void measure_balance();
  void update_end_reason();

  // --- The walls and particles, and what is derived from them once.
  std::vector<Wall<dim>> walls_;
  std::vector<Wall<dim>> wall_rest_;  // the walls as built: wall sets at zero displacement
  std::vector<std::size_t> plane_walls_;  // (3D) the positions in walls_ of the planes (front and back walls)
  Eigen::Vector2d outline_offset_ = Eigen::Vector2d::Zero();  // the die set's displacement now
  double quiet_after_ = -std::numeric_limits<double>::infinity();  // no wall set changes after this
  Particles<dim> particles_;
  SimulationSettings<dim> settings_;
  std::optional<geometry::Outline> outline_;

  // 1 / (critical step)^2 of a particle under the normal and shear stiffness
  // sums k: max(k_n / m, k_s R^2 / I). Products, not the ratios m / k_n and
  // I / (k_s R^2): the step takes it for every particle, every cycle.
  static double contact_rate(const Eigen::Array2d& k, double inverse_mass, double inverse_inertia, double radius) {
    return std::max(k[0] * inverse_mass, k[1] * radius * radius * inverse_inertia);
  }
  // Per-particle constants (derive_particle_constants), fixed while the particles are.
  struct ParticleConstants {
    std::vector<double> inverse_mass, inverse_inertia;
    std::vector<double> free_step_rate;  // contact_rate with one stiffest contact (hertz_mindlin: 1 / Rayleigh step^2)
    double mean_mgr = 0.0;    // mean m |g| r, the kinetic ratio's scale
    double total_mass = 0.0;  // of all particles, for the weight the walls must carry
  };
  ParticleConstants constants_;

  // --- Neighbour lists and contact histories.
  NeighbourList<dim> neighbour_list_;
  // The list entries and, beside them, their histories and whether their
  // bodies touched at the last step (pair_touched_[k] is
  // pair_histories_[k].normal_force >= 0: the step tests it for every entry,
  // and reads a history only where it is set or the bodies touch now).
  std::vector<PairEntry> pairs_;
  std::vector<ContactHistory<dim>> pair_histories_;
  std::vector<std::uint8_t> pair_touched_;
  std::vector<std::int32_t> pair_order_;  // sort_particles' scratch
  std::vector<WallContact<dim>> wall_contacts_;
  std::vector<WallContact<dim>> old_wall_contacts_;
  struct EdgeCandidate {
    std::int32_t particle, edge;
  };
  std::vector<EdgeCandidate> leak_candidates_;  // centres within a skin of an outline edge
  // Per particle: its first pair as i and its first wall contact (CSR over the lists).
  std::vector<std::int32_t> as_i_start_, wall_start_;
  mutable bool rebuild_due_ = true;
  long neighbour_builds_ = 0;

  // --- When the lists are due: how far particles and walls moved since the last build.
  struct MovesSinceBuild {
    // The positions at the last list build, in single precision (half the
    // bytes that the step's moved-far test streams through the cache), and the
    // largest distance that rounding put between a stored and a true
    // position: the test allows half the skin less that, so it never misses a
    // particle that moved half a skin.
    std::vector<Eigen::Matrix<float, dim, 1>> position_at_build;
    double build_rounding = 0.0;
    // The moved-far test reads position_at_build only on steps where a move
    // of half a skin is possible: `bound` bounds every |x - x_build| from
    // above (the largest measured at the last test, plus each step's largest
    // |v| dt since), and the step tests when the bound, with two more steps
    // like the last, reaches the limit. The lists are rebuilt on the same
    // steps as with a test every step.
    double bound = 0.0;
    double last_increment = 0.0;
    double position_rounding = 0.0;  // what rounding may add to a step's move, at most
    bool test = true;                // whether this step tests the moves
    std::vector<Vec> wall_offset_since_build;
  };
  MovesSinceBuild moves_;
  double move_limit() const { return 0.5 * settings_.skin - moves_.build_rounding; }
  // Its square; below zero where the limit is (every particle then counts as
  // moved far, and the lists are rebuilt each step).
  double move_limit2() const {
    const double limit = move_limit();
    return limit > 0.0 ? limit * limit : -1.0;
  }
  void bound_the_moves(const StepMeasures& m);

  // --- Threads: particles in equal contiguous shares; the pairs that cross
  // from one share into a later one are evaluated first, into slots (in list
  // order, share by share: cross_start), and gathered by their j (incoming, by
  // j then slot, share by share: incoming_start).
  struct PairResult {
    Vec force = Vec::Zero();  // on i (j gets minus it)
    Spin torque_i = Dimension<dim>::zero_spin(), torque_j = Dimension<dim>::zero_spin();
  };
  struct Incoming {
    std::int32_t particle, slot;
  };
  struct ThreadShares {
    int count = 0;  // the shares the index below was built for; 0: not built for the current lists
    std::vector<std::int32_t> start, cross_start, incoming_start, cross_pairs;
    std::vector<double> particle_cost;  // split_into_shares' scratch
    std::vector<Incoming> incoming;
    std::vector<PairResult> pair_results;  // one per crossing pair
    std::vector<StepMeasures> measures;    // each share's, combined in share order
    std::vector<char> moved;               // each share's moved-far flag
  };
  ThreadShares shares_;
  static int share_count_for(int threads) { return std::max(threads, 1); }  // one share per thread

  // --- Reordering by cells (spatial_sort.hpp), with its scratch arrays (kept).
  struct Sorting {
    long interval = default_sort_interval;
    CellOrder cell_order = CellOrder::rows;
    SpatialSort<dim> sort;
    std::vector<std::int32_t> new_index;
    std::vector<Vec> scratch_vec;        // also for spins in 3D
    std::vector<double> scratch_double;  // also for spins in 2D
    std::vector<std::int64_t> scratch_id;
  };
  Sorting sorting_;

  // --- What a force pass leaves per particle.
  std::vector<double> unbalanced_;  // |F_unbalanced| per particle, on measuring cycles
  std::vector<Vec> wall_force_on_;  // the walls' force on each particle, on measuring cycles
  // Per particle, what the pair passes add up and the integrator empties: the
  // contact force and torque, and the touching pairs (the stiffness sums for
  // the critical step are this count times the law's, plus the walls').
  // Packed, not one record to a cache line: a step's j lie within two planes
  // of cells of i, so the whole array streams through the cache once a step
  // and its bytes, not its lines, are what the step pays for (56 bytes in 3D
  // ran faster than 64).
  struct PairSums {
    Vec force = Vec::Zero();
    Spin torque = Dimension<dim>::zero_spin();
    std::int32_t contacts = 0;
  };
  std::vector<PairSums> pair_sums_;

  // --- The clock and the run's end.
  double time_ = 0.0;
  long cycle_ = 0;
  double dt_ = 0.0;
  bool moved_far_ = false;
  EndReason end_reason_ = EndReason::running;
  Balance balance_;
  double weight_held_since_ = -1.0;  // SimulationState::weight_held_since
  std::vector<Departure> departures_;
};

extern template class Simulation<2>;
extern template class Simulation<3>;

}  // namespace diefill::dem
