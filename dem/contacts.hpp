#pragma once
// The per-pair records the force loop walks, one per Verlet-list entry, in
// two arrays: the pair itself (read every step, written only at a rebuild)
// and its contact history (which a step reads and writes only where the
// bodies touch or touched; a byte per entry, beside them, says which). Split
// so that a step streams 9 bytes for an entry whose bodies are apart, not the
// whole record, and writes back only the histories it changed.
// Entries whose bodies do not touch carry no history (normal_force =
// open_contact, shear zero).

#include <cstdint>

#include "dem/dimension.hpp"

namespace diefill::dem {

// normal_force value of a list entry whose bodies are apart.
inline constexpr double open_contact = -1.0;

struct PairEntry {
  std::int32_t i = 0, j = 0;  // memory indices, i < j
};

template <int dim>
struct ContactHistory {
  using Vec = typename Dimension<dim>::Vec;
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
