#include "dem/neighbour_list.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace diefill::dem {

template <int dim>
void NeighbourList<dim>::rebuild(const std::vector<Vec>& position, const std::vector<double>& radius,
                                 double skin, std::vector<PairEntry>& pairs,
                                 std::vector<ContactHistory<dim>>& histories, double period_z, int threads) {
  old_pairs_.swap(pairs);
  old_histories_.swap(histories);
  pairs.clear();
  histories.clear();
  threads = std::max(threads, 1);
  const auto n = static_cast<std::int32_t>(position.size());
  if (n == 0) return;

  Vec lo = position[0], hi = position[0];
  double r_max = 0.0;
  for (std::int32_t p = 0; p < n; ++p) {
    lo = lo.cwiseMin(position[p]);
    hi = hi.cwiseMax(position[p]);
    r_max = std::max(r_max, radius[p]);
  }
  const double cell = 2.0 * r_max + skin;
  std::array<std::int64_t, dim> cells{};
  std::array<double, dim> cell_size{};
  std::int64_t total = 1;
  for (int d = 0; d < dim; ++d) {
    cells[d] = std::max<std::int64_t>(1, static_cast<std::int64_t>((hi[d] - lo[d]) / cell) + 1);
    cell_size[d] = cell;
  }
  // Periodic z: whole cells of at least `cell` across one period, which wrap.
  const int z = dim - 1;
  const bool periodic = dim == 3 && period_z > 0.0;
  if (periodic) {
    lo[z] = 0.0;
    cells[z] = std::max<std::int64_t>(1, static_cast<std::int64_t>(period_z / cell));
    cell_size[z] = period_z / static_cast<double>(cells[z]);
  }
  for (int d = 0; d < dim; ++d) total *= cells[d];
  if (total > 8 * static_cast<std::int64_t>(n) + 1024) {
    // A particle flew far away: the cells over its span would be mostly empty.
    // The leak check normally stops such a run first.
    throw std::runtime_error("the particles spread over " + std::to_string(total) +
                             " neighbour cells; a particle has probably escaped the die.");
  }

  auto cell_coords = [&](const Vec& x) {
    std::array<std::int64_t, dim> c{};
    for (int d = 0; d < dim; ++d) {
      c[d] = std::clamp<std::int64_t>(static_cast<std::int64_t>((x[d] - lo[d]) / cell_size[d]), 0, cells[d] - 1);
    }
    return c;
  };
  auto flat = [&](const std::array<std::int64_t, dim>& c) {
    std::int64_t f = 0;
    for (int d = dim - 1; d >= 0; --d) f = f * cells[d] + c[d];
    return f;
  };

  // Counting sort of particles by cell (stable: deterministic).
  cell_start_.assign(static_cast<std::size_t>(total) + 1, 0);
  particle_cell_.resize(static_cast<std::size_t>(n));
  for (std::int32_t p = 0; p < n; ++p) {
    particle_cell_[p] = static_cast<std::int32_t>(flat(cell_coords(position[p])));
    ++cell_start_[particle_cell_[p] + 1];
  }
  for (std::int64_t c = 0; c < total; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_particle_.resize(static_cast<std::size_t>(n));
  fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (std::int32_t p = 0; p < n; ++p) cell_particle_[fill_[particle_cell_[p]]++] = p;

  // Every i's partners j > i, sorted, for the i of one block.
  const auto find_candidates = [&](Block& block, std::int32_t first_i, std::int32_t last_i) {
    block.candidates.clear();
    block.start.resize(static_cast<std::size_t>(last_i - first_i) + 1);
    for (std::int32_t i = first_i; i < last_i; ++i) {
      block.start[static_cast<std::size_t>(i - first_i)] = block.candidates.size();
      const auto ci = cell_coords(position[i]);
      // Visit the 3^dim cells around i's cell.
      std::array<std::int64_t, dim> offset;
      offset.fill(-1);
      while (true) {
        std::array<std::int64_t, dim> c;
        bool inside = true;
        for (int d = 0; d < dim; ++d) {
          c[d] = ci[d] + offset[d];
          inside = inside && c[d] >= 0 && c[d] < cells[d];
        }
        if (periodic) {
          // Wrap z; with fewer than 3 cells across the period the offsets -1 and
          // +1 reach the same cell (or i's own), which must be visited once.
          c[z] = (ci[z] + offset[z] + cells[z]) % cells[z];
          inside = true;
          for (int d = 0; d < z; ++d) inside = inside && c[d] >= 0 && c[d] < cells[d];
          if (cells[z] == 1) inside = inside && offset[z] == 0;
          if (cells[z] == 2) inside = inside && offset[z] != -1;
        }
        if (inside) {
          const std::int64_t f = flat(c);
          for (std::int32_t k = cell_start_[f]; k < cell_start_[f + 1]; ++k) {
            const std::int32_t j = cell_particle_[k];
            if (j <= i) continue;
            const double reach = radius[i] + radius[j] + skin;
            Vec d = position[j] - position[i];
            if (periodic) d[z] = nearest_image_z(d[z], period_z);
            if (d.squaredNorm() < reach * reach) block.candidates.push_back(j);
          }
        }
        int d = 0;
        while (d < dim && ++offset[d] > 1) offset[d++] = -1;
        if (d == dim) break;
      }
      std::sort(block.candidates.begin() + static_cast<std::ptrdiff_t>(block.start[static_cast<std::size_t>(i - first_i)]),
                block.candidates.end());
    }
    block.start.back() = block.candidates.size();
  };

  // The block's entries, with the histories of the old list (both lists are
  // ordered by (i, j): the old one is walked alongside from i's first entry).
  const auto fill_pairs = [&](const Block& block, std::int32_t first_i, std::int32_t last_i) {
    auto old_cursor = static_cast<std::size_t>(
        std::lower_bound(old_pairs_.begin(), old_pairs_.end(), first_i,
                         [](const PairEntry& c, std::int32_t i) { return c.i < i; }) -
        old_pairs_.begin());
    std::size_t out = block.first_pair;
    for (std::int32_t i = first_i; i < last_i; ++i) {
      const std::size_t a_end = block.start[static_cast<std::size_t>(i - first_i) + 1];
      for (std::size_t a = block.start[static_cast<std::size_t>(i - first_i)]; a < a_end; ++a) {
        const std::int32_t j = block.candidates[a];
        ContactHistory<dim> history;
        while (old_cursor < old_pairs_.size() &&
               (old_pairs_[old_cursor].i < i || (old_pairs_[old_cursor].i == i && old_pairs_[old_cursor].j < j))) {
          ++old_cursor;
        }
        if (old_cursor < old_pairs_.size() && old_pairs_[old_cursor].i == i && old_pairs_[old_cursor].j == j) {
          history = old_histories_[old_cursor];
        }
        pairs[out] = PairEntry{i, j};
        histories[out++] = history;
      }
    }
  };

  // Blocks of i, one per thread. The list is sized exactly: the pair buffers
  // never hold more than about the largest list seen (a doubling vector would
  // hold up to twice).
  const int block_count = std::max(1, std::min(threads, static_cast<int>(n)));
  blocks_.resize(static_cast<std::size_t>(block_count));
  const auto block_first = [&](int b) {
    return static_cast<std::int32_t>(static_cast<std::int64_t>(n) * b / block_count);
  };
#pragma omp parallel for schedule(static) num_threads(block_count) if (block_count > 1)
  for (int b = 0; b < block_count; ++b) find_candidates(blocks_[static_cast<std::size_t>(b)], block_first(b), block_first(b + 1));
  std::size_t total_pairs = 0;
  for (Block& block : blocks_) {
    block.first_pair = total_pairs;
    total_pairs += block.candidates.size();
  }
  if (pairs.capacity() < total_pairs) pairs.reserve(total_pairs + total_pairs / 16);
  if (histories.capacity() < total_pairs) histories.reserve(total_pairs + total_pairs / 16);
  pairs.resize(total_pairs);
  histories.resize(total_pairs);
#pragma omp parallel for schedule(static) num_threads(block_count) if (block_count > 1)
  for (int b = 0; b < block_count; ++b) fill_pairs(blocks_[static_cast<std::size_t>(b)], block_first(b), block_first(b + 1));
}

template class NeighbourList<2>;
template class NeighbourList<3>;

}  // namespace diefill::dem
