#pragma once
// Plain records the solver hands out: contacts for output, the end reason,
// and the checkpoint state from which a run resumes bit for bit.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "dem/particles.hpp"
#include "dem/walls.hpp"

namespace diefill::dem {

enum class EndReason {
  running,      // no end criterion met yet
  cycles,       // end.cycles reached
  time,         // end.time reached
  equilibrium,  // static: force, kinetic-energy and weight measures below their thresholds (DemEnd)
  emptied,      // every particle left through the open edges
};

const char* to_string(EndReason reason);

// One touching contact, for output (force chains, HDF5 frames).
template <int dim>
struct ContactRecord {
  using Vec = typename Dimension<dim>::Vec;
  bool wall = false;
  std::int64_t id_i = 0;          // particle id
  std::int64_t id_j_or_wall = 0;  // the other particle's id, or the wall's outline edge index
  Vec contact_point = Vec::Zero();
  Vec normal = Vec::Zero();  // unit, from particle i toward the other body
  double normal_force = 0.0;  // >= 0, compressive
  Vec shear_force = Vec::Zero();  // on particle i
};

// A particle that left the die through an open edge (and was removed, as
// LIGGGHTS drops an atom that leaves its box): what it was and where and when
// it went, so outflow can be counted per edge and over time.
struct Departure {
  std::int64_t id = 0;
  int edge = 0;     // the outline edge it crossed (an atmosphere edge)
  long cycle = 0;   // the cycle at whose end its centre was found outside
  double time = 0.0;
  double mass = 0.0, radius = 0.0;
  // Where its centre was and how fast it moved when found outside (z = 0 in 2D).
  Eigen::Vector3d position = Eigen::Vector3d::Zero(), velocity = Eigen::Vector3d::Zero();
  bool operator==(const Departure&) const = default;
};

// Everything a run needs to go on exactly where it stopped.
template <int dim>
struct SimulationState {
  using Vec = typename Dimension<dim>::Vec;
  struct PairHistory {
    std::int64_t id_i = 0, id_j = 0;
    double normal_force = 0.0;
    Vec shear = Vec::Zero();
    bool operator==(const PairHistory&) const = default;
  };
  struct WallHistory {
    std::int64_t id = 0;
    int wall = 0;  // the wall's outline edge index
    double normal_force = 0.0;
    Vec shear = Vec::Zero();
    bool operator==(const WallHistory&) const = default;
  };

  Particles<dim> particles;  // in memory order
  std::vector<PairHistory> pair_histories;  // touching contacts only
  std::vector<WallHistory> wall_histories;
  std::vector<Wall<dim>> walls;  // current positions and velocities
  double time = 0.0;
  long cycle = 0;
  double dt = 0.0;  // the step the next cycle takes
  EndReason end_reason = EndReason::running;
  // Since when the walls have carried the weight at every check (dem.end.weight_window);
  // < 0: not at the last check. Part of the state so that a resumed run stops at the same cycle.
  double weight_held_since = -1.0;
  std::vector<Departure> departures;  // in the order they left

  bool operator==(const SimulationState&) const = default;
};

}  // namespace diefill::dem
