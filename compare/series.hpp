#pragma once
// The fill over time, for the snapshots and the fill-history plots: the CFD
// powder fraction, pressure and velocity on the common grid at every time the
// case wrote, and each named region's solid fraction over time by both methods
// (the DEM's from its frames or an engine's dumps). Written to series.h5.

#include <filesystem>

#include "compare/dem_source.hpp"
#include "compare/grid_fields.hpp"

namespace diefill::compare {

void write_series(const std::filesystem::path& path, const Study& study, const DemSource& dem,
                  const std::filesystem::path& cfd_case, const CfdPhases& phases, const geometry::UniformGrid& grid,
                  const std::vector<double>& inside);

}  // namespace diefill::compare
