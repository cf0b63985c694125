// Neighbour lists: their builds, the thread shares and gather index built on them, the
// bound on how far particles moved since a build, and the spatial sort. Members of Simulation (simulation.hpp).
#include "dem/simulation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <omp.h>

#include "dem/spatial_sort.hpp"

namespace diefill::dem {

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
        if (geometry::distance_to_segment(in_outline_frame(x[p]), edges[e].a, edges[e].b) <= skin) {
          leak_candidates_.push_back({p, static_cast<std::int32_t>(e)});
        }
      }
    }
  }

  shares_.count = 0;  // the gather index is built by the next step, from the contacts it starts with
  moves_.position_at_build.resize(x.size());
  moves_.build_rounding = 0.0;
  double extent = 0.0;
  bool finite = true;
  for (std::size_t p = 0; p < x.size(); ++p) {
    moves_.position_at_build[p] = x[p].template cast<float>();
    moves_.build_rounding = std::max(moves_.build_rounding, (x[p] - moves_.position_at_build[p].template cast<double>()).norm());
    extent = std::max(extent, x[p].cwiseAbs().maxCoeff());
    finite = finite && x[p].allFinite();
  }
  // x + dt v rounds each coordinate by half an ulp of x: allow 8 ulps of the
  // farthest coordinate a particle can reach before the next build (the
  // extent, twice over, plus a skin) per step.
  moves_.position_rounding =
      8.0 * std::numeric_limits<double>::epsilon() * std::sqrt(double(dim)) * (2.0 * extent + settings_.skin);
  // (The last step's move is kept: the next steps move about as much.) A
  // position that is not finite is tested at once, and reported.
  moves_.bound = finite ? moves_.build_rounding : std::numeric_limits<double>::infinity();
  moves_.test = !(moves_.bound + 2.0 * moves_.last_increment < move_limit());
  moves_.wall_offset_since_build.assign(walls_.size(), Vec::Zero());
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
  shares_.particle_cost.resize(n);
  double total = 0.0;
  for (std::size_t p = 0; p < n; ++p) {
    std::int64_t cost = 10 + 20 * static_cast<std::int64_t>(wall_start_[p + 1] - wall_start_[p]);
    for (auto k = static_cast<std::size_t>(as_i_start_[p]); k < static_cast<std::size_t>(as_i_start_[p + 1]); ++k) {
      cost += pair_touched_[k] != 0 ? 16 : 3;
    }
    shares_.particle_cost[p] = static_cast<double>(cost);
    total += shares_.particle_cost[p];
  }
  shares_.start.assign(shares + 1, static_cast<std::int32_t>(n));
  shares_.start[0] = 0;
  double done = 0.0;
  for (std::size_t p = 0, t = 0; p < n; ++p) {  // t: the share p falls in
    done += shares_.particle_cost[p];
    while (t + 1 < shares && done * static_cast<double>(shares) >= total * static_cast<double>(t + 1)) {
      shares_.start[++t] = static_cast<std::int32_t>(p + 1);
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
  shares_.count = static_cast<int>(shares);
  split_into_shares(shares);
  shares_.cross_pairs.clear();
  shares_.incoming.clear();
  shares_.cross_start.assign(shares + 1, 0);
  shares_.incoming_start.assign(shares + 1, 0);
  if (shares > 1) {
    std::size_t share_of_j = 0;
    for (std::size_t t = 0; t < shares; ++t) {
      const auto end = static_cast<std::size_t>(shares_.start[t + 1]);
      for (auto k = static_cast<std::size_t>(as_i_start_[static_cast<std::size_t>(shares_.start[t])]);
           k < static_cast<std::size_t>(as_i_start_[end]); ++k) {
        const auto j = static_cast<std::size_t>(pairs_[k].j);
        if (j < end) continue;
        share_of_j = t + 1;
        while (j >= static_cast<std::size_t>(shares_.start[share_of_j + 1])) ++share_of_j;
        ++shares_.incoming_start[share_of_j + 1];
        shares_.incoming.push_back({static_cast<std::int32_t>(j), static_cast<std::int32_t>(shares_.cross_pairs.size())});
        shares_.cross_pairs.push_back(static_cast<std::int32_t>(k));
      }
      shares_.cross_start[t + 1] = static_cast<std::int32_t>(shares_.cross_pairs.size());
    }
    for (std::size_t t = 0; t < shares; ++t) shares_.incoming_start[t + 1] += shares_.incoming_start[t];
    // By j, then by slot (= list order = ascending i): the order the serial loop adds them in.
    std::sort(shares_.incoming.begin(), shares_.incoming.end(),
              [](const Incoming& a, const Incoming& b) { return a.particle < b.particle || (a.particle == b.particle && a.slot < b.slot); });
  }
  shares_.pair_results.resize(shares_.cross_pairs.size());
}

// After a step: the bound on every particle's move since the list build (see
// moves_.bound), and whether the next step tests the moves. Where the bound
// passed the limit in a step that did not test, the moves are tested here, so
// that no step that moved a particle half a skin goes unseen.
template <int dim>
void Simulation<dim>::bound_the_moves(const StepMeasures& m) {
  const double limit = move_limit();
  moves_.last_increment = dt_ * std::sqrt(m.max_speed2) * (1.0 + 1e-12) + moves_.position_rounding;
  if (moves_.test) {
    moves_.bound = std::sqrt(m.max_moved2) * (1.0 + 1e-12);
  } else {
    moves_.bound = (moves_.bound + moves_.last_increment) * (1.0 + 4.0 * std::numeric_limits<double>::epsilon());
    if (!(moves_.bound < limit)) test_moves_now();
  }
  moves_.test = !(moves_.bound + 2.0 * moves_.last_increment < limit);
}

template <int dim>
void Simulation<dim>::test_moves_now() {
  const double limit2 = move_limit2();
  const auto& x = particles_.position;
  double max_moved2 = 0.0;
  bool moved_far = false;
  for (std::size_t p = 0; p < x.size(); ++p) {
    const double moved2 = (x[p] - moves_.position_at_build[p].template cast<double>()).squaredNorm();
    moved_far |= !(moved2 <= limit2);
    max_moved2 = std::max(max_moved2, moved2);
  }
  moved_far_ = moved_far_ || moved_far;
  moves_.bound = std::sqrt(max_moved2) * (1.0 + 1e-12);
}

// Reorders the particles by their neighbour cells (SpatialSort, in
// sorting_.cell_order), carries the contact histories over to the new indices, and
// rebuilds the lists. The order depends on the positions and the current order
// only, so a run restored from a checkpoint sorts as the run that wrote it.
template <int dim>
void Simulation<dim>::sort_particles() {
  const std::size_t n = particles_.size();
  if (n < 2) return;
  const double r_max = *std::max_element(particles_.radius.begin(), particles_.radius.end());
  const std::vector<std::int32_t>& order = sorting_.sort.order(particles_.position, 2.0 * r_max + settings_.skin, sorting_.cell_order);
  sorting_.new_index.resize(n);
  bool identity = true;
  for (std::size_t k = 0; k < n; ++k) {
    sorting_.new_index[static_cast<std::size_t>(order[k])] = static_cast<std::int32_t>(k);
    identity = identity && order[k] == static_cast<std::int32_t>(k);
  }
  if (identity) return;
  using Sort = SpatialSort<dim>;
  Particles<dim>& p = particles_;
  Sort::permute(p.position, order, sorting_.scratch_vec);
  Sort::permute(p.velocity, order, sorting_.scratch_vec);
  if constexpr (dim == 3) {  // a spin is a vector
    Sort::permute(p.spin, order, sorting_.scratch_vec);
  } else {
    Sort::permute(p.spin, order, sorting_.scratch_double);
  }
  Sort::permute(p.radius, order, sorting_.scratch_double);
  Sort::permute(p.mass, order, sorting_.scratch_double);
  Sort::permute(p.inertia, order, sorting_.scratch_double);
  Sort::permute(p.id, order, sorting_.scratch_id);
  derive_particle_constants();  // in the new order, as restore() computes them
  renumber_contacts(sorting_.new_index);
  rebuild_neighbours();
}

template <int dim>
void Simulation<dim>::renumber_contacts(const std::vector<std::int32_t>& new_index) {
  // Histories to the new indices, i < j (the shear force is stored on i), in
  // (i, j) order: the touching entries of particles still here, renumbered,
  // then sorted in place through a permutation (4 bytes a contact; a sorted
  // copy of the records would take 36 or 44).
  std::size_t kept = 0;
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    if (pair_touched_[k] == 0) continue;
    PairEntry c{new_index[static_cast<std::size_t>(pairs_[k].i)], new_index[static_cast<std::size_t>(pairs_[k].j)]};
    if (c.i < 0 || c.j < 0) continue;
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
  std::erase_if(wall_contacts_, [&new_index](const WallContact<dim>& c) {
    return c.normal_force < 0.0 || new_index[static_cast<std::size_t>(c.particle)] < 0;
  });
  for (WallContact<dim>& c : wall_contacts_) c.particle = new_index[static_cast<std::size_t>(c.particle)];
  std::sort(wall_contacts_.begin(), wall_contacts_.end(), [](const WallContact<dim>& a, const WallContact<dim>& b) {
    return a.particle < b.particle || (a.particle == b.particle && a.wall < b.wall);
  });
}

template <int dim>
void Simulation<dim>::set_sort_interval(long cycles) {
  if (cycles < 0) throw std::runtime_error("the sort interval must not be negative (0: never sort).");
  sorting_.interval = cycles;
}

template void Simulation<2>::rebuild_neighbours();
template void Simulation<2>::wrap_periodic_positions();
template void Simulation<2>::split_into_shares(std::size_t shares);
template void Simulation<2>::build_gather_index();
template void Simulation<2>::bound_the_moves(const StepMeasures& m);
template void Simulation<2>::test_moves_now();
template void Simulation<2>::sort_particles();
template void Simulation<2>::renumber_contacts(const std::vector<std::int32_t>& new_index);
template void Simulation<2>::set_sort_interval(long cycles);
template void Simulation<3>::rebuild_neighbours();
template void Simulation<3>::wrap_periodic_positions();
template void Simulation<3>::split_into_shares(std::size_t shares);
template void Simulation<3>::build_gather_index();
template void Simulation<3>::bound_the_moves(const StepMeasures& m);
template void Simulation<3>::test_moves_now();
template void Simulation<3>::sort_particles();
template void Simulation<3>::renumber_contacts(const std::vector<std::int32_t>& new_index);
template void Simulation<3>::set_sort_interval(long cycles);

}  // namespace diefill::dem
