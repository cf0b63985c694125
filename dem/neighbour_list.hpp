#pragma once
// Linked cells + Verlet skin: at a rebuild every particle is binned into cells
// of size >= 2 r_max + skin, and each pair closer than r_i + r_j + skin becomes a
// list entry. Entries are ordered by (i, j), so the order in which contact
// forces are summed depends only on which pairs touch, not on when the list
// was built. Contact histories of pairs that stay in the list carry over.

#include <cstdint>
#include <vector>

#include "dem/contacts.hpp"
#include "dem/dimension.hpp"

namespace diefill::dem {

template <int dim>
class NeighbourList {
 public:
  using Vec = typename Dimension<dim>::Vec;

  // Rebuilds `pairs` for the given particles, and `histories` beside it (one
  // per entry); the histories of entries of the old `pairs` that are still in
  // range are kept. No allocation once the
  // buffers have grown to size. With period_z > 0 (3D) space repeats along z
  // with that period: positions must lie in [0, period_z), distances are
  // taken to the nearest image.
  // With threads > 1 the search runs on that many threads, each over a
  // contiguous block of i; the list is the same for any thread count.
  void rebuild(const std::vector<Vec>& position, const std::vector<double>& radius, double skin,
               std::vector<PairEntry>& pairs, std::vector<ContactHistory<dim>>& histories, double period_z = 0.0,
               int threads = 1);

 private:
  std::vector<std::int32_t> cell_start_;     // CSR over cells: first particle of each cell
  std::vector<std::int32_t> cell_particle_;  // particles sorted by cell
  std::vector<std::int32_t> particle_cell_;
  std::vector<std::int32_t> fill_;           // counting-sort cursors
  // Per block of i: every i's partners j > i, i by i, and where each i's start.
  struct Block {
    std::vector<std::int32_t> candidates;
    std::vector<std::size_t> start;  // per i of the block, into candidates
    std::size_t first_pair = 0;      // where the block's entries begin in the list
  };
  std::vector<Block> blocks_;
  std::vector<PairEntry> old_pairs_;
  std::vector<ContactHistory<dim>> old_histories_;
};

extern template class NeighbourList<2>;
extern template class NeighbourList<3>;

}  // namespace diefill::dem
