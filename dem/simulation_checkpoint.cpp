// Checkpoints: the state to resume from, and a simulation restored from it. Members of Simulation (simulation.hpp).
#include "dem/simulation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>
#include <unordered_map>

namespace diefill::dem {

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
  state.departures = departures_;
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
  find_plane_walls();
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
  departures_ = state.departures;
  validate();
  std::unordered_map<std::int64_t, int> departed;
  for (const Departure& d : departures_) {
    const bool open_edge = outline_ && d.edge >= 0 && d.edge < static_cast<int>(outline_->edges().size()) &&
                           outline_->edges()[static_cast<std::size_t>(d.edge)].kind == geometry::EdgeKind::atmosphere;
    if (!open_edge || !departed.emplace(d.id, d.edge).second) {
      throw std::runtime_error(fmt::format("the checkpoint's departure of particle {} through edge {} does not fit "
                                           "this die (no open edge {}, or the particle left twice): the checkpoint is "
                                           "damaged or of another study.", d.id, d.edge, d.edge));
    }
  }
  for (const std::int64_t id : particles_.id) {
    if (departed.count(id)) {
      throw std::runtime_error(fmt::format("the checkpoint's particle {} is both in the die and among those that "
                                           "left: the checkpoint is damaged.", id));
    }
  }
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

template SimulationState<2> Simulation<2>::snapshot() const;
template void Simulation<2>::restore(const SimulationState<2>& state);
template SimulationState<3> Simulation<3>::snapshot() const;
template void Simulation<3>::restore(const SimulationState<3>& state);

}  // namespace diefill::dem
