#pragma once
// Particles reordered by their cells, so that particles close in space sit
// close in memory: the contact loop then reads its neighbours' data from
// cache, and an equal contiguous share of the particles (one thread's) is a
// compact region with few pairs crossing into another share.
//
// Two orders of the cells (particles in one cell keep their current relative
// order):
//   rows    plane by plane along the longest axis of the particles' bounding
//           box, row by row within a plane (the default). Every neighbour of a
//           particle lies within two planes of it in memory, and the contact
//           loop, walking the particles in order, reads its neighbours in the
//           next row and plane as steady streams the processor prefetches.
//   morton  a Morton (Z-order) space-filling curve. Its neighbours are closer
//           in memory on average but scattered: some lie across the curve's
//           large jumps, far away. Measured on the dense 3D bed (50 000
//           spheres) and the FCC bench (256 000 and 1 million) rows ran
//           10-25 % faster (bench/RESULTS.md).
// The order is a function of the positions and the current order only, so a
// run restored from a checkpoint (which stores particles in memory order)
// sorts exactly as the run that wrote it, and the thread count plays no part.

#include <cstdint>
#include <optional>
#include <string_view>
#include <utility>
#include <vector>

#include "dem/dimension.hpp"

namespace diefill::dem {

enum class CellOrder { rows, morton };
const char* to_string(CellOrder order);
// "rows" or "morton" (as bench options spell it); nothing for anything else.
std::optional<CellOrder> parse_cell_order(std::string_view name);

// Morton key of a cell: the bits of its coordinates interleaved (21 bits per
// coordinate in 3D, 32 in 2D; coordinates beyond that are clamped).
std::uint64_t morton_key(const std::int64_t* cell, int dim);
// Row key of a cell: its coordinates along axes[0] (the slowest), axes[1], ...
// one after the other (21 bits each in 3D, 32 in 2D; beyond that clamped).
std::uint64_t row_key(const std::int64_t* cell, const int* axes, int dim);

template <int dim>
class SpatialSort {
 public:
  using Vec = typename Dimension<dim>::Vec;

  // The new order: order[k] is the current index of the particle that goes to
  // position k. Cells of size `cell` from the lowest corner of the positions.
  // No allocation once the buffers have grown to size.
  const std::vector<std::int32_t>& order(const std::vector<Vec>& position, double cell,
                                         CellOrder cell_order = CellOrder::rows);

  // values[k] = old values[order[k]], for the order of the last order() call,
  // through a scratch array of the same type (kept: no allocation next time).
  template <typename T>
  static void permute(std::vector<T>& values, const std::vector<std::int32_t>& order, std::vector<T>& scratch) {
    scratch.resize(values.size());
    for (std::size_t k = 0; k < order.size(); ++k) scratch[k] = values[static_cast<std::size_t>(order[k])];
    values.swap(scratch);
  }

 private:
  std::vector<std::pair<std::uint64_t, std::int32_t>> keys_;
  std::vector<std::int32_t> order_;
};

extern template class SpatialSort<2>;
extern template class SpatialSort<3>;

}  // namespace diefill::dem
