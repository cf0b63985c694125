#include "compare/cell_mapping.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "geometry/polygon_clip.hpp"

namespace diefill::compare {

double clipped_area(const std::vector<geometry::Vec2>& polygon, const geometry::Box& box) {
  return geometry::area_in_box(polygon, box);
}

CellMapping::CellMapping(const std::vector<geometry::Box>& cells, const geometry::UniformGrid& g,
                         const std::vector<double>& depth_share,
                         const std::vector<std::vector<geometry::Vec2>>& sections)
    : covered_(static_cast<size_t>(g.cell_count()), 0.0) {
  if (!depth_share.empty() && depth_share.size() != cells.size()) {
    throw std::invalid_argument("CellMapping: one depth share per cell, or none.");
  }
  if (!sections.empty() && sections.size() != cells.size()) {
    throw std::invalid_argument("CellMapping: one cross-section per cell, or none.");
  }
  for (size_t c = 0; c < cells.size(); ++c) {
    const geometry::Box& b = cells[c];
    const double share = depth_share.empty() ? 1.0 : depth_share[c];
    const int i0 = std::max(0, static_cast<int>(std::floor((b.min.x() - g.origin.x()) / g.spacing)));
    const int i1 = std::min(g.nx - 1, static_cast<int>(std::floor((b.max.x() - g.origin.x()) / g.spacing)));
    const int j0 = std::max(0, static_cast<int>(std::floor((b.min.y() - g.origin.y()) / g.spacing)));
    const int j1 = std::min(g.ny - 1, static_cast<int>(std::floor((b.max.y() - g.origin.y()) / g.spacing)));
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        const bool polygon = !sections.empty() && !sections[c].empty();
        const double overlap = polygon ? clipped_area(sections[c], g.cell(i, j)) : geometry::overlap_area(b, g.cell(i, j));
        // Slivers from coordinates read back in single precision are not overlaps.
        if (overlap <= 1e-6 * g.cell_area()) continue;
        const double a = overlap * share;
        weights_.push_back({g.index(i, j), static_cast<int>(c), a});
        covered_[static_cast<size_t>(g.index(i, j))] += a;
      }
    }
  }
}

std::vector<double> CellMapping::apply(const std::vector<double>& values) const {
  std::vector<double> sum(covered_.size(), 0.0);
  for (const Weight& w : weights_) sum[static_cast<size_t>(w.grid_cell)] += w.area * values[static_cast<size_t>(w.source_cell)];
  for (size_t k = 0; k < sum.size(); ++k) {
    sum[k] = covered_[k] > 0.0 ? sum[k] / covered_[k] : std::numeric_limits<double>::quiet_NaN();
  }
  return sum;
}

}  // namespace diefill::compare
