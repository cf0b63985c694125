#pragma once
// The per-pair records the force loop walks: one per Verlet-list entry, with
// the contact's shear history. Entries whose bodies do not touch carry no
// history (normal_force = open_contact, shear zero).

#include <cstdint>

#include "dem/dimension.hpp"

namespace diefill::dem {

// normal_force value of a list entry whose bodies are apart.
inline constexpr double open_contact = -1.0;

template <int dim>
struct PairContact {
  using Vec = typename Dimension<dim>::Vec;
  std::int32_t i = 0, j = 0;  // memory indices, i < j
  double normal_force = open_contact;
  Vec shear = Vec::Zero();  // shear force on i
};

template <int dim>
struct WallContact {
  using Vec = typename Dimension<dim>::Vec;
  std::int32_t particle = 0;
  std::int32_t wall = 0;  // position in the wall list
  double normal_force = open_contact;
  Vec shear = Vec::Zero();  // shear force on the particle
};

}  // namespace diefill::dem
