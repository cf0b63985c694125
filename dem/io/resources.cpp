#include "dem/io/resources.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <stdexcept>
#include <string>

#include "io/machine.hpp"

namespace diefill::dem {

namespace {

// Per particle, measured from the data layout with a margin: state and
// accumulators (~100 B), derived constants and rebuild bookkeeping (~60 B),
// about four neighbour-list entries of ~40 B, generation scratch.
constexpr double kMemoryPerParticle = 400.0;
// 3D: measured by bench_memory at a million spheres in a packed bed (about 10
// contacts each): 818 B while stepping, 1.6 kB at the peak of writing a frame
// (its contact records): with a margin.
constexpr double kMemoryPerSphere = 1800.0;
// Per particle and frame: the HDF5 frame (~64 B of particle data, ~2 contacts of
// ~120 B) and the ParaView particles and force-chain files (~150 B).
constexpr double kDiskPerParticleFrame = 450.0;
constexpr double kCheckpointPerParticle = 2 * 150.0;  // the checkpoint and the one before

}  // namespace

ResourceEstimate estimate_resources(const Study& study) {
  ResourceEstimate e;
  e.particles = study.particle_count();
  e.memory_bytes = e.particles * (study.die.is_3d() ? kMemoryPerSphere : kMemoryPerParticle);
  if (study.dem.end.time > 0.0) {
    e.frames = static_cast<long>(std::ceil(study.dem.end.time / study.dem.output.frame_interval)) + 2;
    const double per_frame = study.dem.output.vtk ? kDiskPerParticleFrame : kDiskPerParticleFrame / 2.0;
    e.disk_bytes = e.particles * (e.frames * per_frame + kCheckpointPerParticle);
  }
  return e;
}

void check_resources(const Study& study, const std::filesystem::path& out_dir) {
  const ResourceEstimate e = estimate_resources(study);
  const double memory = io::available_memory();
  if (e.memory_bytes > memory) {
    throw std::runtime_error(fmt::format(
        "study {} needs about {} of memory for {} particles, but {} is available: use fewer particles "
        "(powder.fill.count or packing) or larger ones (powder.radius_min, radius_max).",
        study.name, io::gib(e.memory_bytes), e.particles, io::gib(memory)));
  }
  const double disk = io::free_disk(out_dir);
  if (e.disk_bytes > disk) {
    throw std::runtime_error(fmt::format(
        "study {} would write about {} ({} frames of {} particles) under {}, but {} is free there: raise "
        "dem.output.frame_interval, set dem.output.vtk = false, or give another --out.",
        study.name, io::gib(e.disk_bytes), e.frames, e.particles, out_dir.string(), io::gib(disk)));
  }
}

}  // namespace diefill::dem
