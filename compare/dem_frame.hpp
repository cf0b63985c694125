#pragma once
// Reading a DEM frame written by `diefill dem` (docs/dem.md): the particles and
// contacts at one time, as the coarse-graining in dem/ takes them. A 3D frame
// (spheres in the extruded die) is compared through its depth averages.

#include <filesystem>
#include <vector>

#include "dem/particles.hpp"
#include "dem/state.hpp"

namespace diefill::compare {

struct DemFrame {
  std::filesystem::path path;
  int index = 0;
  double time = 0.0;
  long cycle = 0;
  int dimension = 2;
  // 2D frames fill these,
  dem::Particles<2> particles;
  std::vector<dem::ContactRecord<2>> contacts;
  // 3D frames these, with the die's depth (and its period along z when periodic, else 0).
  dem::Particles<3> particles_3d;
  std::vector<dem::ContactRecord<3>> contacts_3d;
  double depth = 0.0, period_z = 0.0;
  // What had left through the open edges by this frame (0 in frames of earlier versions).
  long particles_departed = 0;
  double mass_departed = 0.0;

  double max_radius() const;
};


// The frame of `dem_dir` (out/STUDY/dem) closest to `time`, or the last one
// when `time` < 0. Throws std::runtime_error naming what is missing: no DEM
// output, no frames, or an unreadable (half-written) frame.
DemFrame read_dem_frame(const std::filesystem::path& dem_dir, double time = -1.0);

}  // namespace diefill::compare
