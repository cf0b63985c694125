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
  }
  return "?";
}

namespace {

// The outline's walls are wall set 0 (the die, die.motion); the study's
// dem.walls sets follow, each connected among its own segments only.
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
  check_leaks(true);
  dt_ = settings_.time_step.fixed_cycles > 0 ? settings_.time_step.fixed
                                             : settings_.time_step.safety * critical_time_step();
}

template <int dim>
void Simulation<dim>::validate() const {
  const auto& s = settings_;
  if (!(s.skin > 0.0)) throw std::runtime_error("the Verlet skin must be positive (dem.skin).");
  const bool hertz = s.particle_law.model == ContactModel::hertz_mindlin;
  for (const ContactLaw* law : {&s.particle_law, &s.wall_law}) {
    if (law->model != s.particle_law.model) {
      throw std::runtime_error("particle-particle and particle-wall contacts must follow the same contact law "
                               "(powder.contact_model).");
    }
    if (!hertz && (!(law->normal.kn > 0.0) || law->shear.ks < 0.0 || law->shear.friction < 0.0)) {
      throw std::runtime_error("contact stiffnesses must be positive and friction not negative (powder.kn, ks, "
                               "kn_wall, ks_wall, friction, wall_friction).");
    }
    if (hertz && (!(law->hertz.effective_youngs_modulus > 0.0) || !(law->hertz.effective_shear_modulus > 0.0) ||
                  !std::isfinite(law->hertz.effective_youngs_modulus + law->hertz.effective_shear_modulus) ||
                  law->normal.kn != 0.0 || law->shear.ks != 0.0 || law->shear.friction < 0.0)) {
      throw std::runtime_error("hertz_mindlin contacts need positive finite effective moduli E* and G*, no linear "
                               "stiffness (kn = ks = 0) and friction not negative (powder.youngs_modulus, "
                               "poisson_ratio, wall_youngs_modulus, wall_poisson_ratio, friction, wall_friction).");
    }
  }
  if (hertz && (!(s.particle_material.youngs_modulus > 0.0) || !std::isfinite(s.particle_material.youngs_modulus) ||
                !(s.particle_material.poisson_ratio > -1.0 && s.particle_material.poisson_ratio < 0.5))) {
    throw std::runtime_error("hertz_mindlin needs the particles' Young's modulus > 0 and Poisson ratio in (-1, 0.5) "
                             "(powder.youngs_modulus, powder.poisson_ratio).");
  }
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
  // hertz_mindlin's critical step, the Rayleigh step, does not depend on the
  // contacts: a fixed step above it is refused before the first cycle.
  if (hertz && s.time_step.fixed_cycles > 0 && n > 0) {
    std::size_t critical = 0;
    double rayleigh = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < n; ++k) {
      const double step = rayleigh_time_step_of<dim>(p.radius[k], p.mass[k], s.particle_material);
      if (step < rayleigh) rayleigh = step, critical = k;
    }
    if (s.time_step.fixed > rayleigh) {
      throw std::runtime_error(fmt::format(
          "the fixed time step {:g} s exceeds the Rayleigh time step {:g} s of particle {} (the critical step of "
          "hertz_mindlin contacts): lower dem.time_step.fixed below it.",
          s.time_step.fixed, rayleigh, p.id[critical]));
    }
  }
}

template <int dim>
void Simulation<dim>::derive_particle_constants() {
  const std::size_t n = particles_.size();
  inverse_mass_.resize(n);
  inverse_inertia_.resize(n);
  free_step_rate_.resize(n);
  unbalanced_.assign(n, 0.0);
  wall_force_on_.assign(n, Vec::Zero());
  pair_sums_.assign(n, PairSums{});
  const double k_max = std::max(settings_.particle_law.max_stiffness(), settings_.wall_law.max_stiffness());
  const double ks_max = std::max(settings_.particle_law.shear.ks, settings_.wall_law.shear.ks);
  // hertz_mindlin: the laws add no linear stiffness, so every particle's
  // critical step, with or without contacts, is its Rayleigh step.
  const bool hertz = settings_.particle_law.model == ContactModel::hertz_mindlin;
  double mgr = 0.0;
  total_mass_ = 0.0;
  for (std::size_t p = 0; p < n; ++p) {
    const double m = particles_.mass[p], r = particles_.radius[p];
    total_mass_ += m;
    inverse_mass_[p] = 1.0 / m;
    inverse_inertia_[p] = 1.0 / particles_.inertia[p];
    if (hertz) {
      const double rayleigh = rayleigh_time_step_of<dim>(r, m, settings_.particle_material);
      free_step_rate_[p] = 1.0 / (rayleigh * rayleigh);
    } else {
      free_step_rate_[p] = contact_rate(Eigen::Array2d(k_max, ks_max), inverse_mass_[p], inverse_inertia_[p], r);
    }
    mgr += m * r;
  }
  mean_mgr_ = n > 0 ? settings_.gravity.norm() * mgr / static_cast<double>(n) : 0.0;
}

// ---------------------------------------------------------------------------
// Neighbour lists

namespace {
// a[q] = old a[order[q]] and b[q] = old b[order[q]] for every q, in place:
// each cycle of the permutation is followed once (order is used up).
template <typename A, typename B>
void permute_in_place(std::vector<std::int32_t>& order, std::vector<A>& a, std::vector<B>& b) {
  for (std::size_t start = 0; start < order.size(); ++start) {
    if (order[start] < 0) continue;  // moved with an earlier cycle
    const A first_a = a[start];
    const B first_b = b[start];
    std::size_t q = start;
    while (true) {
      const auto from = static_cast<std::size_t>(order[q]);
      order[q] = -1;
      if (from == start) {
        a[q] = first_a;
        b[q] = first_b;
        break;
      }
      a[q] = a[from];
      b[q] = b[from];
      q = from;
    }
  }
}
}  // namespace

template <int dim>
void Simulation<dim>::rebuild_neighbours() {
  const auto& x = particles_.position;
  const auto& radius = particles_.radius;
  const double skin = settings_.skin;
  neighbour_list_.rebuild(x, radius, skin, pairs_, pair_histories_, settings_.period_z, settings_.threads);
  ++neighbour_builds_;
  pair_touched_.resize(pairs_.size());
  for (std::size_t k = 0; k < pairs_.size(); ++k) pair_touched_[k] = pair_histories_[k].normal_force >= 0.0;

  // Wall candidates, ordered by (particle, wall); histories carry over.
  old_wall_contacts_.swap(wall_contacts_);
  wall_contacts_.clear();
  std::size_t old_cursor = 0;
  const auto n = static_cast<std::int32_t>(particles_.size());
  const auto wall_count = static_cast<std::int32_t>(walls_.size());
  for (std::int32_t p = 0; p < n; ++p) {
    for (std::int32_t w = 0; w < wall_count; ++w) {
      if (!walls_[w].active || wall_distance(walls_[w], x[p]) >= radius[p] + skin) continue;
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
        if (distance_to_segment(in_outline_frame(x[p]), edges[e].a, edges[e].b) <= skin) {
          leak_candidates_.push_back({p, static_cast<std::int32_t>(e)});
        }
      }
    }
  }

  share_count_ = 0;  // the gather index is built by the next step, from the contacts it starts with
  position_at_build_.resize(x.size());
  build_rounding_ = 0.0;
  double extent = 0.0;
  bool finite = true;
  for (std::size_t p = 0; p < x.size(); ++p) {
    position_at_build_[p] = x[p].template cast<float>();
    build_rounding_ = std::max(build_rounding_, (x[p] - position_at_build_[p].template cast<double>()).norm());
    extent = std::max(extent, x[p].cwiseAbs().maxCoeff());
    finite = finite && x[p].allFinite();
  }
  // x + dt v rounds each coordinate by half an ulp of x: allow 8 ulps of the
  // farthest coordinate a particle can reach before the next build (the
  // extent, twice over, plus a skin) per step.
  position_rounding_ =
      8.0 * std::numeric_limits<double>::epsilon() * std::sqrt(double(dim)) * (2.0 * extent + settings_.skin);
  // (The last step's move is kept: the next steps move about as much.) A
  // position that is not finite is tested at once, and reported.
  move_bound_ = finite ? build_rounding_ : std::numeric_limits<double>::infinity();
  test_moves_ = !(move_bound_ + 2.0 * last_move_increment_ < move_limit());
  wall_offset_since_build_.assign(walls_.size(), Vec::Zero());
  rebuild_due_ = false;
}

// Periodic z: centres into [0, period), for the particles a simulation is
// built or restored with; the step keeps them there as they move (so a
// checkpoint's positions need nothing, bit for bit).
template <int dim>
void Simulation<dim>::wrap_periodic_positions() {
  if constexpr (dim == 3) {
    const double period = settings_.period_z;
    if (!(period > 0.0)) return;
    for (Vec& x : particles_.position) {
      x.z() -= period * std::floor(x.z() / period);
      if (x.z() >= period) x.z() = 0.0;  // -tiny + period rounds to period
    }
  }
}

// Share boundaries for `shares` threads, of equal work rather than of equal
// particle counts: a share's particles are a region, and regions differ (a
// free surface, the walls, the bed under a pour). Any boundaries give the same
// result, bit for bit; they only decide how long one thread waits for the
// other. The modelled cost of a particle, in units of about 10 instructions:
// its integration (10), its wall candidates (20 each), its list entries (3
// each) and the entries that touched at the last step (13 more each). (Taking
// each share's measured time into the next cut was tried: on a machine shared
// with other work the clock misleads it, and the 2-thread runs got slower.)
template <int dim>
void Simulation<dim>::split_into_shares(std::size_t shares) {
  const std::size_t n = particles_.size();
  particle_cost_.resize(n);
  double total = 0.0;
  for (std::size_t p = 0; p < n; ++p) {
    std::int64_t cost = 10 + 20 * static_cast<std::int64_t>(wall_start_[p + 1] - wall_start_[p]);
    for (auto k = static_cast<std::size_t>(as_i_start_[p]); k < static_cast<std::size_t>(as_i_start_[p + 1]); ++k) {
      cost += pair_touched_[k] != 0 ? 16 : 3;
    }
    particle_cost_[p] = static_cast<double>(cost);
    total += particle_cost_[p];
  }
  share_start_.assign(shares + 1, static_cast<std::int32_t>(n));
  share_start_[0] = 0;
  double done = 0.0;
  for (std::size_t p = 0, t = 0; p < n; ++p) {  // t: the share p falls in
    done += particle_cost_[p];
    while (t + 1 < shares && done * static_cast<double>(shares) >= total * static_cast<double>(t + 1)) {
      share_start_[++t] = static_cast<std::int32_t>(p + 1);
    }
  }
}

// For every particle: the pairs in which it is i (a range of the (i, j)-ordered
// list) and its wall contacts (a range of the (particle, wall)-ordered list).
// For `shares` > 1 threads also the shares (see forces_and_integrate): each
// share's particles and pair block, the pairs that cross into a later share
// (in list order) and, per share, the crossing pairs that end in it (by j,
// then list order).
template <int dim>
void Simulation<dim>::build_gather_index() {
  const std::size_t n = particles_.size();
  as_i_start_.assign(n + 1, 0);
  wall_start_.assign(n + 1, 0);
  for (const auto& c : pairs_) ++as_i_start_[static_cast<std::size_t>(c.i) + 1];
  for (const auto& c : wall_contacts_) ++wall_start_[static_cast<std::size_t>(c.particle) + 1];
  for (std::size_t p = 0; p < n; ++p) {
    as_i_start_[p + 1] += as_i_start_[p];
    wall_start_[p + 1] += wall_start_[p];
  }

  const auto shares = static_cast<std::size_t>(share_count_for(settings_.threads));
  share_count_ = static_cast<int>(shares);
  split_into_shares(shares);
  cross_pairs_.clear();
  incoming_.clear();
  cross_start_.assign(shares + 1, 0);
  incoming_start_.assign(shares + 1, 0);
  if (shares > 1) {
    std::size_t share_of_j = 0;
    for (std::size_t t = 0; t < shares; ++t) {
      const auto end = static_cast<std::size_t>(share_start_[t + 1]);
      for (auto k = static_cast<std::size_t>(as_i_start_[static_cast<std::size_t>(share_start_[t])]);
           k < static_cast<std::size_t>(as_i_start_[end]); ++k) {
        const auto j = static_cast<std::size_t>(pairs_[k].j);
        if (j < end) continue;
        share_of_j = t + 1;
        while (j >= static_cast<std::size_t>(share_start_[share_of_j + 1])) ++share_of_j;
        ++incoming_start_[share_of_j + 1];
        incoming_.push_back({static_cast<std::int32_t>(j), static_cast<std::int32_t>(cross_pairs_.size())});
        cross_pairs_.push_back(static_cast<std::int32_t>(k));
      }
      cross_start_[t + 1] = static_cast<std::int32_t>(cross_pairs_.size());
    }
    for (std::size_t t = 0; t < shares; ++t) incoming_start_[t + 1] += incoming_start_[t];
    // By j, then by slot (= list order = ascending i): the order the serial loop adds them in.
    std::sort(incoming_.begin(), incoming_.end(),
              [](const Incoming& a, const Incoming& b) { return a.particle < b.particle || (a.particle == b.particle && a.slot < b.slot); });
  }
  pair_results_.resize(cross_pairs_.size());
}

// ---------------------------------------------------------------------------
// Contact forces and integration
//
// One thread: one pass over the (i, j)-ordered pair list adds each pair's
// force and torques into its two particles' accumulators, then one pass over
// the particles adds their wall contacts and integrates.
//
// T threads: the particles are split into T equal contiguous shares (after
// the spatial sort, each a compact region), and a share's pair block is the
// pairs whose i is in it. Two parallel passes, bit-identical to the one-thread
// loop for any thread count and schedule:
//   1. the pairs that cross from one share into a later one (few: the shares'
//      boundaries) are evaluated into per-pair slots;
//   2. each share, on its own: its particles first take the crossing pairs in
//      which they are j (by ascending i), then the share's pair block runs the
//      one-thread loop (pairs inside the share add into both particles, a
//      crossing pair's slot into i, at its place in the list), then its
//      particles add their wall contacts and integrate.
// So every particle adds its pair forces in the one-thread order: pairs
// (k, p) by ascending k, then pairs (p, k) by ascending k. Reductions are
// maxima and an "or", combined in share order; the unbalanced force sum for
// the equilibrium check is taken serially from per-particle values.

// The list path runs in chunks of PairLanes' capacity, in three passes over
// each: the first finds the entries that touch now or touched last step (a
// branch-free append: whether an entry touches is a pattern no branch
// predictor learns), the second runs the contact law over those entries as
// vector lanes (pair_lanes.hpp), the third adds the forces in list order.
template <int dim>
template <typename Simulation<dim>::PairPass pass, typename Integrate>
void Simulation<dim>::compute_pair_forces(std::size_t begin, std::size_t end, std::size_t particle_end,
                                          std::size_t slot, Integrate&& integrate_upto) {
  constexpr bool to_slots = pass == PairPass::crossing_slots;
  // Whether a list entry may cross into another share (and must be looked up in the slots).
  constexpr bool may_cross = pass == PairPass::share_block;
  const auto crosses = [particle_end](const PairEntry& c) {
    return may_cross && static_cast<std::size_t>(c.j) >= particle_end;
  };
  using Lanes = PairLanes<dim>;
  constexpr std::size_t chunk = Lanes::capacity;
  const Vec* x = particles_.position.data();
  const Vec* v = particles_.velocity.data();
  const Spin* w = particles_.spin.data();
  const double* radius = particles_.radius.data();
  const double* inverse_mass = inverse_mass_.data();
  const PairEntry* pairs = pairs_.data();
  ContactHistory<dim>* histories = pair_histories_.data();
  std::uint8_t* touched = pair_touched_.data();
  PairResult* results = pair_results_.data();
  PairSums* sums = pair_sums_.data();
  const std::int32_t* cross_pairs = cross_pairs_.data();
  const double period_z = settings_.period_z;

  Lanes lanes;
  std::size_t entry[chunk];  // the list entry of each lane
  const auto separation = [&](const PairEntry& c) {
    Vec d = x[c.j] - x[c.i];
    if constexpr (dim == 3) d.z() = nearest_image_z(d.z(), period_z);
    return d;
  };
  // Lane m from list entry entry[m], whose separation and radii are already in place.
  const auto gather = [&](std::size_t m) {
    const PairEntry& c = pairs[entry[m]];
    const auto i = static_cast<std::size_t>(c.i), j = static_cast<std::size_t>(c.j);
    Lanes::put(lanes.velocity, m, v[i] - v[j]);
    Lanes::put_spin(lanes.spin_i, m, w[i]);
    Lanes::put_spin(lanes.spin_j, m, w[j]);
    Lanes::put(lanes.shear, m, histories[entry[m]].shear);
    lanes.inverse_mass_sum[m] = inverse_mass[i] + inverse_mass[j];
  };
  const auto run_law = [&](std::size_t count) {
    switch (settings_.particle_law.model) {  // no default: each law its own loop
      case ContactModel::linear:
        evaluate_lanes<dim, ContactModel::linear>(lanes, count, settings_.particle_law, dt_);
        break;
      case ContactModel::hertz_mindlin:
        evaluate_lanes<dim, ContactModel::hertz_mindlin>(lanes, count, settings_.particle_law, dt_);
        break;
    }
  };
  // The entry's new history; false if its bodies are apart.
  const auto store_history = [&](std::size_t m) {
    ContactHistory<dim>& h = histories[entry[m]];
    h.normal_force = lanes.normal_force[m];
    h.shear = Lanes::get(lanes.shear_history, m);
    const bool touching = h.normal_force >= 0.0;
    touched[entry[m]] = touching;
    return touching;
  };

  // Entry k's separation and radii into lane m, and whether it goes through
  // the law: its bodies touch, or touched at the last step (the law then
  // opens the contact). The others are apart and were: nothing changes for
  // them, and the next entry takes lane m.
  const auto stage = [&](std::size_t m, std::size_t k) {
    const PairEntry& c = pairs[k];
    const Vec d = separation(c);
    const double ri = radius[c.i], rj = radius[c.j], reach = ri + rj;
    Lanes::put(lanes.separation, m, d);
    lanes.radius_i[m] = ri;
    lanes.radius_j[m] = rj;
    return (d.squaredNorm() < reach * reach) | (touched[k] != 0);  // "|": no branch
  };

  if constexpr (to_slots) {  // [begin, end) are slots of crossing pairs
    std::size_t slot_of[chunk];
    for (std::size_t first = begin; first < end; first += chunk) {
      const std::size_t last = std::min(end, first + chunk);
      std::size_t count = 0;
      for (std::size_t at = first; at < last; ++at) {
        entry[count] = static_cast<std::size_t>(cross_pairs[at]);
        slot_of[count] = at;
        count += stage(count, entry[count]);
      }
      for (std::size_t m = 0; m < count; ++m) gather(m);
      run_law(count);
      for (std::size_t m = 0; m < count; ++m) {
        if (!store_history(m)) continue;  // (the slots of open entries are not read)
        PairResult& r = results[slot_of[m]];
        r.force = Lanes::get(lanes.force, m);
        r.torque_i = Lanes::get_spin(lanes.torque_i, m);
        r.torque_j = Lanes::get_spin(lanes.torque_j, m);
      }
    }
    return;
  }

  // [begin, end) are list entries, ordered by (i, j). Each touching entry
  // adds into i's and j's sums in list order (the order does not depend on
  // the shares). i's sums are added in memory, not kept in registers while i's
  // entries run: the test "is this still i" would be a branch mispredicted at
  // every change of i, and cost more than the stores (measured: 3-8 %).
  for (std::size_t first = begin; first < end; first += chunk) {
    const std::size_t last = std::min(end, first + chunk);
    // 1. The entries that touch or did (their separation and radii into the lanes).
    std::size_t count = 0;
    for (std::size_t k = first; k < last; ++k) {
      entry[count] = k;
      // A crossing pair always takes a lane: its slot is read at its place in the list.
      count += crosses(pairs[k]) || stage(count, k);
    }
    // 2. The law, lane by lane.
    for (std::size_t m = 0; m < count; ++m) {
      if (crosses(pairs[entry[m]])) {
        lanes.set_apart(m);
      } else {
        gather(m);
      }
    }
    run_law(count);
    // 3. The forces, in list order.
    for (std::size_t m = 0; m < count; ++m) {
      const PairEntry& c = pairs[entry[m]];
      PairSums& sums_i = sums[c.i];
      if (crosses(c)) {
        // A crossing pair, evaluated in the first pass: its i side.
        const PairResult& r = results[slot++];
        if (touched[entry[m]] == 0) continue;
        sums_i.force += r.force;
        sums_i.torque += r.torque_i;
        ++sums_i.contacts;
        continue;
      }
      if (!store_history(m)) continue;
      const Vec f = Lanes::get(lanes.force, m);
      PairSums& sums_j = sums[c.j];
      sums_i.force += f;
      sums_j.force -= f;
      sums_i.torque += Lanes::get_spin(lanes.torque_i, m);
      sums_j.torque += Lanes::get_spin(lanes.torque_j, m);
      ++sums_i.contacts;
      ++sums_j.contacts;
    }
    // The particles before the next entry's i have all their pair forces
    // now (every later entry has i and j beyond them): they move on at once,
    // while their data are still in cache.
    integrate_upto(last < end ? static_cast<std::size_t>(pairs[last].i) : particle_end);
  }
  integrate_upto(particle_end);
}

// The crossing pairs that end in particles [begin, end) (incoming_ entries
// [first, last)), into those particles' accumulators: by j, then ascending i.
template <int dim>
void Simulation<dim>::gather_incoming(std::size_t first, std::size_t last) {
  const std::uint8_t* touched = pair_touched_.data();
  const std::int32_t* cross_pairs = cross_pairs_.data();
  const PairResult* results = pair_results_.data();
  PairSums* sums = pair_sums_.data();
  for (std::size_t a = first; a < last; ++a) {
    const Incoming& in = incoming_[a];
    if (touched[cross_pairs[in.slot]] == 0) continue;
    const PairResult& r = results[in.slot];
    PairSums& into = sums[in.particle];
    into.force -= r.force;
    into.torque += r.torque_j;
    ++into.contacts;
  }
}

template <int dim>
void Simulation<dim>::gather_and_integrate(std::size_t begin, std::size_t end, bool measure,
                                           StepMeasures& measures, bool& moved_far_out) {
  using D = Dimension<dim>;
  StepMeasures m = measures;  // locals: no stores through the references in the loop
  bool moved_far = false;
  Vec* x = particles_.position.data();
  Vec* v = particles_.velocity.data();
  Spin* w = particles_.spin.data();
  const double* radius = particles_.radius.data();
  const double* mass = particles_.mass.data();
  const Eigen::Matrix<float, dim, 1>* x_build = position_at_build_.data();
  const std::int32_t* wall_start = wall_start_.data();
  WallContact<dim>* wall_contacts = wall_contacts_.data();
  PairSums* sums = pair_sums_.data();
  const Vec g = settings_.gravity;
  const double alpha = settings_.local_damping;
  const double dt = dt_;
  const double limit2 = move_limit2();
  const bool test_moves = test_moves_;
  [[maybe_unused]] const double period_z = settings_.period_z;  // 3D only
  const ContactLaw& law = settings_.particle_law;
  const ContactLaw& wall_law = settings_.wall_law;
  const Eigen::Array2d pair_stiffness(law.max_stiffness(), law.shear.ks);
  const Eigen::Array2d wall_stiffness(wall_law.max_stiffness(), wall_law.shear.ks);

  for (std::size_t p = begin; p < end; ++p) {
    // The pair passes added into the sums already; empty them for the next step.
    Vec force = sums[p].force;
    Spin torque = sums[p].torque;
    Eigen::Array2d k = static_cast<double>(sums[p].contacts) * pair_stiffness;
    sums[p] = PairSums{};
    const Vec pair_force = force;  // the walls' share is what their loop adds (the weight test)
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
      s.root_effective_mass = std::sqrt(mass[p]);
      s.effective_radius = radius[p];
      s.dt = dt;
      s.shear_force = c.shear;
      const ContactForce<dim> out = evaluate(wall_law, s);
      c.normal_force = out.normal_force;
      c.shear = out.shear_history;
      force += out.shear_force - out.normal_force * n;
      torque += D::moment(b * n, out.shear_force);
      k += wall_stiffness;
    }

    Vec f = force + mass[p] * g;  // the unbalanced force
    Spin t = torque;
    if (measure) {
      unbalanced_[p] = f.norm();
      wall_force_on_[p] = force - pair_force;
    }
    if (alpha > 0.0) {
      f += local_damping_vector(f, v[p], alpha);
      t += D::local_damping(t, w[p], alpha);
    }
    v[p] += (inverse_mass_[p] * dt) * f;
    w[p] += (inverse_inertia_[p] * dt) * t;
    x[p] += dt * v[p];
    if constexpr (dim == 3) {
      // Periodic z: a centre that crossed z = 0 or z = period is put back at
      // once, in this step, not at the next neighbour rebuild: when the lists
      // are rebuilt (a checkpoint forces one) must not change the rounding of
      // any position, or a resumed run would part from an uninterrupted one.
      if (period_z > 0.0) {
        if (x[p].z() < 0.0) {
          x[p].z() += period_z;
          moved_far = true;  // by a period
        } else if (x[p].z() >= period_z) {
          x[p].z() -= period_z;
          moved_far = true;
        }
      }
    }

    // Not "< infinity" or "> limit": a NaN must count as moved far (the step
    // then looks at every particle, and reports it).
    const double speed2 = v[p].squaredNorm();
    moved_far |= !(speed2 < std::numeric_limits<double>::infinity());
    m.max_speed2 = std::max(m.max_speed2, speed2);
    if (test_moves) {
      const double moved2 = (x[p] - x_build[p].template cast<double>()).squaredNorm();
      moved_far |= !(moved2 <= limit2);
      m.max_moved2 = std::max(m.max_moved2, moved2);
    }

    // 1 / (critical step)^2 of this particle with its current contacts.
    if (k[0] > 0.0) {
      const double rate = contact_rate(k, inverse_mass_[p], inverse_inertia_[p], radius[p]);
      if (rate > m.max_contact_rate) {  // ties: the lowest index, as the particles are visited in order
        m.max_contact_rate = rate;
        m.critical_particle = static_cast<std::int32_t>(p);
      }
      m.max_rate = std::max(m.max_rate, rate);
    } else {
      m.max_rate = std::max(m.max_rate, free_step_rate_[p]);
    }
  }
  measures = m;
  moved_far_out = moved_far_out || moved_far;
}

template <int dim>
typename Simulation<dim>::StepMeasures Simulation<dim>::forces_and_integrate(bool measure) {
  // Every sort_interval cycles (a function of the cycle, not of when lists are
  // rebuilt or snapshots taken) the particles are reordered along the curve.
  if (sort_interval_ > 0 && cycle_ % sort_interval_ == 0) sort_particles();
  const int threads = settings_.threads;
  if (share_count_ != share_count_for(threads)) build_gather_index();  // after a list build, or on new threads

  StepMeasures m;
  bool moved_far = false;
  const std::size_t n = particles_.size();
  // The particles [done, upto) through the wall contacts and the integrator
  // (in order: the first of a tie keeps the critical particle).
  const auto integration = [this, measure](std::size_t first, StepMeasures& measures, bool& moved) {
    return [this, measure, done = first, &measures, &moved](std::size_t upto) mutable {
      if (upto <= done) return;
      gather_and_integrate(done, upto, measure, measures, moved);
      done = upto;
    };
  };
  if (threads <= 1) {
    compute_pair_forces<PairPass::whole_list>(0, pairs_.size(), n, 0, integration(0, m, moved_far));
  } else {
    // One share per thread, always on the same thread (static): a share's
    // particles and pairs then stay in its core's cache from step to step.
    // (Shares handed out dynamically moved between cores every step: on the
    // dense 3D bed, 2 threads ran 1.3x one thread instead of 1.7x.) The
    // crossing pairs are split evenly by count, not by share: they all
    // start in the earlier shares.
    const auto shares = static_cast<std::ptrdiff_t>(share_count_);
    const std::size_t slots = cross_pairs_.size();
    share_measures_.assign(static_cast<std::size_t>(shares), StepMeasures{});
    share_moved_.assign(static_cast<std::size_t>(shares), 0);
#pragma omp parallel num_threads(threads)
    {
#pragma omp for schedule(static)
      for (std::ptrdiff_t t = 0; t < shares; ++t) {
        const auto part = static_cast<std::size_t>(t), parts = static_cast<std::size_t>(shares);
        compute_pair_forces<PairPass::crossing_slots>(slots * part / parts, slots * (part + 1) / parts, 0, 0,
                                                      [](std::size_t) {});
      }
      // (implicit barrier: every crossing pair's slot is written)
#pragma omp for schedule(static)
      for (std::ptrdiff_t t = 0; t < shares; ++t) {
        const auto first = static_cast<std::size_t>(share_start_[t]), last = static_cast<std::size_t>(share_start_[t + 1]);
        gather_incoming(static_cast<std::size_t>(incoming_start_[t]), static_cast<std::size_t>(incoming_start_[t + 1]));
        // The share's measures in locals, stored once: the shares' records
        // share cache lines, and storing them chunk by chunk made the
        // threads fight over those lines.
        StepMeasures measures;
        bool moved = false;
        compute_pair_forces<PairPass::share_block>(
            static_cast<std::size_t>(as_i_start_[first]), static_cast<std::size_t>(as_i_start_[last]), last,
            static_cast<std::size_t>(cross_start_[t]), integration(first, measures, moved));
        share_measures_[static_cast<std::size_t>(t)] = measures;
        share_moved_[static_cast<std::size_t>(t)] = moved;
      }
    }
    for (std::size_t t = 0; t < share_measures_.size(); ++t) {  // in share order: ties go to the lowest index
      const StepMeasures& local = share_measures_[t];
      moved_far = moved_far || share_moved_[t] != 0;
      m.max_rate = std::max(m.max_rate, local.max_rate);
      m.max_speed2 = std::max(m.max_speed2, local.max_speed2);
      m.max_moved2 = std::max(m.max_moved2, local.max_moved2);
      if (local.max_contact_rate > m.max_contact_rate) {
        m.max_contact_rate = local.max_contact_rate;
        m.critical_particle = local.critical_particle;
      }
    }
  }
  moved_far_ = moved_far;
  bound_the_moves(m);
  return m;
}

// After a step: the bound on every particle's move since the list build (see
// move_bound_), and whether the next step tests the moves. Where the bound
// passed the limit in a step that did not test, the moves are tested here, so
// that no step that moved a particle half a skin goes unseen.
template <int dim>
void Simulation<dim>::bound_the_moves(const StepMeasures& m) {
  const double limit = move_limit();
  last_move_increment_ = dt_ * std::sqrt(m.max_speed2) * (1.0 + 1e-12) + position_rounding_;
  if (test_moves_) {
    move_bound_ = std::sqrt(m.max_moved2) * (1.0 + 1e-12);
  } else {
    move_bound_ = (move_bound_ + last_move_increment_) * (1.0 + 4.0 * std::numeric_limits<double>::epsilon());
    if (!(move_bound_ < limit)) test_moves_now();
  }
  test_moves_ = !(move_bound_ + 2.0 * last_move_increment_ < limit);
}

template <int dim>
void Simulation<dim>::test_moves_now() {
  const double limit2 = move_limit2();
  const auto& x = particles_.position;
  double max_moved2 = 0.0;
  bool moved_far = false;
  for (std::size_t p = 0; p < x.size(); ++p) {
    const double moved2 = (x[p] - position_at_build_[p].template cast<double>()).squaredNorm();
    moved_far |= !(moved2 <= limit2);
    max_moved2 = std::max(max_moved2, moved2);
  }
  moved_far_ = moved_far_ || moved_far;
  move_bound_ = std::sqrt(max_moved2) * (1.0 + 1e-12);
}

// Reorders the particles by their neighbour cells (SpatialSort, in
// cell_order_), carries the contact histories over to the new indices, and
// rebuilds the lists. The order depends on the positions and the current order
// only, so a run restored from a checkpoint sorts as the run that wrote it.
template <int dim>
void Simulation<dim>::sort_particles() {
  const std::size_t n = particles_.size();
  if (n < 2) return;
  const double r_max = *std::max_element(particles_.radius.begin(), particles_.radius.end());
  const std::vector<std::int32_t>& order = spatial_sort_.order(particles_.position, 2.0 * r_max + settings_.skin, cell_order_);
  new_index_.resize(n);
  bool identity = true;
  for (std::size_t k = 0; k < n; ++k) {
    new_index_[static_cast<std::size_t>(order[k])] = static_cast<std::int32_t>(k);
    identity = identity && order[k] == static_cast<std::int32_t>(k);
  }
  if (identity) return;
  using Sort = SpatialSort<dim>;
  Particles<dim>& p = particles_;
  Sort::permute(p.position, order, scratch_vec_);
  Sort::permute(p.velocity, order, scratch_vec_);
  if constexpr (dim == 3) {  // a spin is a vector
    Sort::permute(p.spin, order, scratch_vec_);
  } else {
    Sort::permute(p.spin, order, scratch_double_);
  }
  Sort::permute(p.radius, order, scratch_double_);
  Sort::permute(p.mass, order, scratch_double_);
  Sort::permute(p.inertia, order, scratch_double_);
  Sort::permute(p.id, order, scratch_id_);
  derive_particle_constants();  // in the new order, as restore() computes them

  // Histories to the new indices, i < j (the shear force is stored on i), in
  // (i, j) order: the touching entries, renumbered, then sorted in place
  // through a permutation (4 bytes a contact; a sorted copy of the records
  // would take 36 or 44).
  std::size_t kept = 0;
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    if (pair_touched_[k] == 0) continue;
    PairEntry c{new_index_[static_cast<std::size_t>(pairs_[k].i)], new_index_[static_cast<std::size_t>(pairs_[k].j)]};
    ContactHistory<dim> h = pair_histories_[k];
    if (c.i > c.j) {
      std::swap(c.i, c.j);
      h.shear = -h.shear;
    }
    pairs_[kept] = c;
    pair_histories_[kept] = h;
    ++kept;
  }
  pairs_.resize(kept);
  pair_histories_.resize(kept);
  pair_touched_.assign(kept, 1);
  pair_order_.resize(kept);
  std::iota(pair_order_.begin(), pair_order_.end(), 0);
  std::sort(pair_order_.begin(), pair_order_.end(), [this](std::int32_t a, std::int32_t b) {
    const PairEntry &pa = pairs_[static_cast<std::size_t>(a)], &pb = pairs_[static_cast<std::size_t>(b)];
    return pa.i < pb.i || (pa.i == pb.i && pa.j < pb.j);
  });
  permute_in_place(pair_order_, pairs_, pair_histories_);
  std::erase_if(wall_contacts_, [](const WallContact<dim>& c) { return c.normal_force < 0.0; });
  for (WallContact<dim>& c : wall_contacts_) c.particle = new_index_[static_cast<std::size_t>(c.particle)];
  std::sort(wall_contacts_.begin(), wall_contacts_.end(), [](const WallContact<dim>& a, const WallContact<dim>& b) {
    return a.particle < b.particle || (a.particle == b.particle && a.wall < b.wall);
  });
  rebuild_neighbours();
}

template <int dim>
void Simulation<dim>::set_sort_interval(long cycles) {
  if (cycles < 0) throw std::runtime_error("the sort interval must not be negative (0: never sort).");
  sort_interval_ = cycles;
}

// ---------------------------------------------------------------------------
// One cycle

template <int dim>
void Simulation<dim>::step() {
  if (rebuild_due_) rebuild_neighbours();
  set_wall_set_velocities();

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

  const double half_skin = 0.5 * settings_.skin;
  for (std::size_t k = 0; k < walls_.size(); ++k) {
    if (walls_[k].velocity.isZero()) continue;
    const int set = walls_[k].set;
    // A wall set's walls are placed from the closed form below, the others integrated.
    if (set < 0 || !settings_.wall_sets[static_cast<std::size_t>(set)].motion.moves()) move_wall(walls_[k], dt_);
    wall_offset_since_build_[k] += dt_ * walls_[k].velocity;
    if (wall_offset_since_build_[k].norm() > half_skin) moved_far_ = true;
  }
  // (time_ + dt_ is the time_ of the next cycle, to the bit.)
  const bool appeared_or_vanished = place_wall_sets(time_ + dt_);

  time_ += dt_;
  ++cycle_;
  if (cycle_ < settings_.time_step.fixed_cycles) {
    dt_ = settings_.time_step.fixed;
  } else {
    dt_ = settings_.time_step.safety * std::sqrt(1.0 / m.max_rate);
  }
  if (moved_far_ || appeared_or_vanished) rebuild_due_ = true;

  check_leaks(moved_far_);
  if (measure) measure_balance();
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
void Simulation<dim>::measure_balance() {
  // Contact force magnitudes: over all contacts, and over the pairs alone (a
  // pair loads two particles, a wall contact one).
  double contact_sum = 0.0, pair_sum = 0.0;
  std::size_t contacts = 0;
  for (const auto& h : pair_histories_) {
    if (h.normal_force < 0.0) continue;
    const double magnitude = std::sqrt(h.normal_force * h.normal_force + h.shear.squaredNorm());
    contact_sum += magnitude;
    pair_sum += magnitude;
    ++contacts;
  }
  for (const auto& c : wall_contacts_) {
    if (c.normal_force < 0.0) continue;
    contact_sum += std::sqrt(c.normal_force * c.normal_force + c.shear.squaredNorm());
    ++contacts;
  }
  if (contacts == 0 || particles_.size() == 0) {  // no contacts yet: not at rest
    weight_held_since_ = -1.0;
    return;
  }
  double unbalanced_sum = 0.0, unbalanced_max = 0.0;
  Vec wall_reaction = Vec::Zero();  // the force the particles exert on all walls together
  for (std::size_t p = 0; p < particles_.size(); ++p) {  // fixed order: the same for any thread count
    unbalanced_sum += unbalanced_[p];
    unbalanced_max = std::max(unbalanced_max, unbalanced_[p]);
    wall_reaction -= wall_force_on_[p];
  }
  const double n = static_cast<double>(particles_.size());
  const double infinity = std::numeric_limits<double>::infinity();
  const double mean_contact = contact_sum / static_cast<double>(contacts);
  balance_.force_ratio = mean_contact > 0.0 ? (unbalanced_sum / n) / mean_contact : infinity;
  // PFC's maximum ratio (docs/dem.md, "Equilibrium"): the largest unbalanced force
  // over the mean applied force per particle, "the maximum unbalanced
  // mechanical force magnitude ... divided by the average applied mechanical
  // force magnitude" (Itasca, PFC 6.0, `zone ratio` and `model solve
  // ratio-maximum`). A ball's unbalanced force is the sum of its contact
  // forces and its weight (PFC's ball.force.unbal), so its applied force is
  // the sum of their magnitudes.
  const Vec weight = total_mass_ * settings_.gravity;
  const double mean_applied = (contact_sum + pair_sum + weight.norm()) / n;
  balance_.max_force_ratio = mean_applied > 0.0 ? unbalanced_max / mean_applied : infinity;
  balance_.kinetic_ratio = mean_mgr_ > 0.0 ? (kinetic_energy() / n) / mean_mgr_ : infinity;
  // At rest the walls carry the whole weight: every pair force cancels in the
  // sum over the particles, so what the walls do not carry accelerates the
  // bed as a whole (a bed still settling onto its floor, however slowly).
  // While a wall moves that need not be so, and the test is skipped.
  const bool walls_at_rest = std::all_of(walls_.begin(), walls_.end(),
                                         [](const Wall<dim>& w) { return !w.active || w.velocity.isZero(); });
  balance_.weight_tested = walls_at_rest && weight.norm() > 0.0;
  balance_.weight_ratio = weight.norm() > 0.0 ? (wall_reaction - weight).norm() / weight.norm() : 0.0;
  // The hold: since the first check of the present run of checks that passed.
  if (!balance_.weight_tested || !(balance_.weight_ratio < settings_.end.weight_ratio)) {
    weight_held_since_ = -1.0;
  } else if (weight_held_since_ < 0.0) {
    weight_held_since_ = time_;
  }
  balance_.weight_held = weight_held_since_ < 0.0 ? 0.0 : time_ - weight_held_since_;
  balance_.cycle = cycle_ - 1;
}

template <int dim>
void Simulation<dim>::reconsider_end() {
  end_reason_ = EndReason::running;
  const DemEnd& end = settings_.end;
  if (end.cycles > 0 && cycle_ >= end.cycles) {
    end_reason_ = EndReason::cycles;
  } else if (end.time > 0.0 && time_ + 1e-6 * dt_ >= end.time) {
    end_reason_ = EndReason::time;
  }
}

template <int dim>
void Simulation<dim>::update_end_reason() {
  const DemEnd& end = settings_.end;
  const Balance& b = balance_;
  // Static by every measure of this cycle: the mean and the largest
  // unbalanced force, the motion, and the walls carrying the weight.
  const bool weight_carried =
      !b.weight_tested || (weight_held_since_ >= 0.0 && time_ - weight_held_since_ >= end.weight_window);
  const bool at_rest = b.cycle == cycle_ - 1 && b.force_ratio < end.force_ratio &&
                       b.max_force_ratio < end.max_force_ratio && b.kinetic_ratio < end.kinetic_ratio &&
                       weight_carried;
  // Not at rest while a wall set still has a motion, an appearance or a vanishing ahead.
  if (end.equilibrium && time_ >= quiet_after_ && at_rest) {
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
std::size_t Simulation<dim>::pair_contact_count() const {
  std::size_t count = 0;
  for (const auto& h : pair_histories_) count += h.normal_force >= 0.0;
  return count;
}

template <int dim>
std::size_t Simulation<dim>::contact_count() const {
  std::size_t count = pair_contact_count();
  for (const auto& c : wall_contacts_) count += c.normal_force >= 0.0;
  return count;
}

template <int dim>
std::vector<ContactRecord<dim>> Simulation<dim>::contacts() const {
  std::vector<ContactRecord<dim>> records;
  const auto& x = particles_.position;
  const auto& radius = particles_.radius;
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    const PairEntry& c = pairs_[k];
    const ContactHistory<dim>& h = pair_histories_[k];
    if (h.normal_force < 0.0) continue;
    ContactRecord<dim> r;
    r.id_i = particles_.id[c.i];
    r.id_j_or_wall = particles_.id[c.j];
    const Vec d = separation(static_cast<std::size_t>(c.i), static_cast<std::size_t>(c.j));
    const double distance = d.norm();
    r.normal = distance > 0.0 ? Vec(d / distance) : Vec(Vec::UnitX());
    const double overlap = radius[c.i] + radius[c.j] - distance;
    r.contact_point = x[c.i] + (radius[c.i] - 0.5 * overlap) * r.normal;
    r.normal_force = h.normal_force;
    r.shear_force = h.shear;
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
  // hertz_mindlin laws add none (max_stiffness() = ks = 0): every particle
  // counts with its Rayleigh step (free_step_rate_).
  std::vector<Eigen::Array2d> k(particles_.size(), Eigen::Array2d::Zero());
  const auto& x = particles_.position;
  const auto& radius = particles_.radius;
  const Eigen::Array2d pair_k(settings_.particle_law.max_stiffness(), settings_.particle_law.shear.ks);
  const Eigen::Array2d wall_k(settings_.wall_law.max_stiffness(), settings_.wall_law.shear.ks);
  for (const auto& c : pairs_) {
    const double reach = radius[c.i] + radius[c.j];
    if (separation(static_cast<std::size_t>(c.i), static_cast<std::size_t>(c.j)).squaredNorm() < reach * reach) {
      k[c.i] += pair_k, k[c.j] += pair_k;
    }
  }
  for (const auto& c : wall_contacts_) {
    const auto near = wall_proximity(walls_[static_cast<std::size_t>(c.wall)], walls_, x[c.particle]);
    if (near.found && near.distance < radius[c.particle]) k[c.particle] += wall_k;
  }
  double max_rate = 0.0;
  for (std::size_t p = 0; p < particles_.size(); ++p) {
    max_rate = std::max(max_rate, k[p][0] > 0.0 ? contact_rate(k[p], inverse_mass_[p], inverse_inertia_[p], radius[p])
                                                : free_step_rate_[p]);
  }
  return std::sqrt(1.0 / max_rate);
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

template <int dim>
std::vector<typename Simulation<dim>::Vec> Simulation<dim>::wall_forces() const {
  std::vector<Vec> forces(walls_.size(), Vec::Zero());
  for (const auto& c : wall_contacts_) {
    if (c.normal_force < 0.0) continue;
    const auto& wall = walls_[static_cast<std::size_t>(c.wall)];
    const auto near = wall_proximity(wall, walls_, particles_.position[static_cast<std::size_t>(c.particle)]);
    if (!near.found) continue;
    // On the particle: shear - F_n n, n from the particle toward the wall; the wall takes minus it.
    forces[static_cast<std::size_t>(c.wall)] -= c.shear + c.normal_force * near.normal;
  }
  return forces;
}

// ---------------------------------------------------------------------------
// Wall sets

template <int dim>
bool Simulation<dim>::place_wall_sets(double t) {
  const auto& sets = settings_.wall_sets;
  if (sets.empty()) return false;
  std::vector<Vec> displacement(sets.size(), Vec::Zero());
  for (std::size_t s = 0; s < sets.size(); ++s) displacement[s] = set_displacement<dim>(sets[s], t);
  bool changed = false;
  for (std::size_t k = 0; k < walls_.size(); ++k) {
    const int set = wall_rest_[k].set;
    if (set < 0) continue;
    const WallSetMotion& s = sets[static_cast<std::size_t>(set)];
    if (s.motion.moves()) {
      const Vec velocity = walls_[k].velocity;
      walls_[k] = translated<dim>(wall_rest_[k], displacement[static_cast<std::size_t>(set)]);
      walls_[k].velocity = velocity;
    }
    const bool active = s.active(t);
    changed = changed || active != walls_[k].active;
    walls_[k].active = active;
  }
  for (std::size_t s = 0; s < sets.size(); ++s) {
    if (sets[s].outline) outline_offset_ = Dimension<dim>::in_plane(displacement[s]);
  }
  return changed;
}

template <int dim>
void Simulation<dim>::set_wall_set_velocities() {
  const auto& sets = settings_.wall_sets;
  if (sets.empty()) return;
  std::vector<Vec> velocity(sets.size(), Vec::Zero());
  for (std::size_t s = 0; s < sets.size(); ++s) {
    if (!sets[s].motion.moves()) continue;
    velocity[s] = (set_displacement<dim>(sets[s], time_ + dt_) - set_displacement<dim>(sets[s], time_)) / dt_;
  }
  for (Wall<dim>& w : walls_) {
    if (w.set >= 0 && sets[static_cast<std::size_t>(w.set)].motion.moves()) {
      w.velocity = velocity[static_cast<std::size_t>(w.set)];
    }
  }
}

// ---------------------------------------------------------------------------
// Checkpoints

template <int dim>
SimulationState<dim> Simulation<dim>::snapshot() const {
  SimulationState<dim> state;
  state.particles = particles_;
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    const PairEntry& c = pairs_[k];
    const ContactHistory<dim>& h = pair_histories_[k];
    if (h.normal_force < 0.0) continue;
    state.pair_histories.push_back({particles_.id[c.i], particles_.id[c.j], h.normal_force, h.shear});
  }
  for (const auto& c : wall_contacts_) {
    // A wall that vanished this cycle drops its contacts at the next build (a restored run builds without it).
    if (c.normal_force < 0.0 || !walls_[static_cast<std::size_t>(c.wall)].active) continue;
    state.wall_histories.push_back(
        {particles_.id[c.particle], walls_[static_cast<std::size_t>(c.wall)].index, c.normal_force, c.shear});
  }
  state.walls = walls_;
  state.time = time_;
  state.cycle = cycle_;
  state.dt = dt_;
  state.end_reason = end_reason_;
  state.weight_held_since = weight_held_since_;
  // The restored run builds its lists from these positions; so does this one.
  rebuild_due_ = true;
  return state;
}

template <int dim>
void Simulation<dim>::restore(const SimulationState<dim>& state) {
  particles_ = state.particles;
  if (state.walls.size() != wall_rest_.size()) {
    throw std::runtime_error(fmt::format("the checkpoint has {} walls, this simulation {}: it belongs to another "
                                         "die or set of walls.", state.walls.size(), wall_rest_.size()));
  }
  walls_ = state.walls;
  for (std::size_t k = 0; k < walls_.size(); ++k) {
    if (walls_[k].index != wall_rest_[k].index) {
      throw std::runtime_error(fmt::format("the checkpoint's wall {} is wall {} here: it belongs to another die or "
                                           "set of walls.", walls_[k].index, wall_rest_[k].index));
    }
    walls_[k].set = wall_rest_[k].set;  // from the study (a checkpoint of before wall sets has none)
  }
  time_ = state.time;
  cycle_ = state.cycle;
  dt_ = state.dt;
  end_reason_ = state.end_reason;
  // The measures are taken afresh at every check; only the weight test's hold
  // spans checks, and goes on from where the checkpoint left it.
  balance_ = Balance{};
  weight_held_since_ = state.weight_held_since;
  validate();
  for (std::size_t p = 0; p < particles_.size(); ++p) {
    if (!state_is_finite(p)) {
      throw std::runtime_error(fmt::format("the checkpoint's particle {} has a non-finite position, velocity or spin: "
                                           "the checkpoint is damaged.", particles_.id[p]));
    }
  }
  derive_particle_constants();
  place_wall_sets(time_);  // the closed form gives the checkpoint's positions and active flags again
  pairs_.clear();
  pair_histories_.clear();
  wall_contacts_.clear();
  wrap_periodic_positions();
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
    const auto k = static_cast<std::size_t>(at - pairs_.begin());
    pair_histories_[k] = {h.normal_force, h.shear};
    pair_touched_[k] = h.normal_force >= 0.0;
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
