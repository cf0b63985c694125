#include "dem/spatial_sort.hpp"

#include <algorithm>
#include <cmath>

namespace diefill::dem {

namespace {

// The low `bits` bits of v, spread out to every `stride`-th bit.
std::uint64_t spread_bits(std::uint64_t v, int bits, int stride) {
  std::uint64_t out = 0;
  for (int b = 0; b < bits; ++b) out |= ((v >> b) & 1u) << (b * stride);
  return out;
}

// Bits per cell coordinate in a 64-bit key, and a coordinate clamped to them.
int key_bits(int dim) { return dim == 3 ? 21 : 32; }
std::uint64_t key_coordinate(std::int64_t c, int bits) {
  return static_cast<std::uint64_t>(std::clamp<std::int64_t>(c, 0, (std::int64_t{1} << bits) - 1));
}

}  // namespace

const char* to_string(CellOrder order) { return order == CellOrder::rows ? "rows" : "morton"; }

std::optional<CellOrder> parse_cell_order(std::string_view name) {
  if (name == "rows") return CellOrder::rows;
  if (name == "morton") return CellOrder::morton;
  return std::nullopt;
}

std::uint64_t morton_key(const std::int64_t* cell, int dim) {
  const int bits = key_bits(dim);
  std::uint64_t key = 0;
  for (int d = 0; d < dim; ++d) key |= spread_bits(key_coordinate(cell[d], bits), bits, dim) << d;
  return key;
}

std::uint64_t row_key(const std::int64_t* cell, const int* axes, int dim) {
  const int bits = key_bits(dim);
  std::uint64_t key = 0;
  for (int a = 0; a < dim; ++a) key = (key << bits) | key_coordinate(cell[axes[a]], bits);
  return key;
}

template <int dim>
const std::vector<std::int32_t>& SpatialSort<dim>::order(const std::vector<Vec>& position, double cell,
                                                         CellOrder cell_order) {
  const std::size_t n = position.size();
  keys_.resize(n);
  order_.resize(n);
  if (n == 0) return order_;
  Vec lo = position[0], hi = position[0];
  for (const Vec& x : position) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  // Rows: the longest axis slowest, so that a plane (the reach of a
  // particle's neighbours in memory) holds as few particles as can be.
  int axes[dim];
  for (int d = 0; d < dim; ++d) axes[d] = d;
  Vec extent = hi - lo;
  for (int d = 0; d < dim; ++d) extent[d] = extent[d] >= 0.0 ? extent[d] : 0.0;  // NaN: 0
  std::stable_sort(axes, axes + dim, [&extent](int a, int b) { return extent[a] > extent[b]; });
  const double inverse_cell = cell > 0.0 ? 1.0 / cell : 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    std::int64_t c[dim];
    for (int d = 0; d < dim; ++d) {
      const double u = (position[k][d] - lo[d]) * inverse_cell;
      c[d] = std::isfinite(u) ? static_cast<std::int64_t>(std::min(u, 1e15)) : 0;  // a NaN is caught by the leak check
    }
    const std::uint64_t key = cell_order == CellOrder::rows ? row_key(c, axes, dim) : morton_key(c, dim);
    keys_[k] = {key, static_cast<std::int32_t>(k)};
  }
  // (key, current index) is a strict total order: the result is unique.
  std::sort(keys_.begin(), keys_.end());
  for (std::size_t k = 0; k < n; ++k) order_[k] = keys_[k].second;
  return order_;
}

template class SpatialSort<2>;
template class SpatialSort<3>;

}  // namespace diefill::dem
