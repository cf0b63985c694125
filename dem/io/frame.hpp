#pragma once
// One output frame of a DEM run: the particles and their contacts at one
// instant, written as an HDF5 file (the data the compare tool and the plots
// read) and as ParaView files (particles, and contact force chains as lines).
//
// Frames are separate files, frames/frame_NNNNNN.h5, each written whole under a
// temporary name and renamed: a killed run leaves only complete frames, and a
// resumed run rewrites frames after its checkpoint under the same names, so no
// frame is missing or duplicated. docs/dem.md describes the layout.
// Everything is for disks (dim 2) or spheres (dim 3).

#include <filesystem>
#include <string>
#include <type_traits>
#include <vector>

#include "dem/io/outflow.hpp"
#include "dem/measure.hpp"
#include "dem/particles.hpp"
#include "dem/state.hpp"
#include "geometry/study.hpp"

namespace diefill::dem {

struct FrameInfo {
  int index = 0;
  double time = 0.0;
  long cycle = 0;
  double dt = 0.0;
  double kinetic_energy = 0.0;
  std::string end_reason;  // "running" except in the last frame
  std::vector<EdgeOutflow> outflow;  // what left through each open edge up to this frame
};

// What a frame measures of its packing (dem/measure.hpp), in study order:
// measurement circles in 2D; in 3D the study's circles become spheres of the
// same radius centred at half the depth.
template <int dim>
struct FrameMeasurements {
  using Ball = std::conditional_t<dim == 2, MeasurementCircle, MeasurementSphere>;
  using BallResult = std::conditional_t<dim == 2, CircleMeasurement, SphereMeasurement>;
  std::vector<Ball> balls;
  std::vector<BallResult> ball_results;
  std::vector<std::string> region_names;
  std::vector<geometry::Box> region_boxes;
  std::vector<RegionFill> region_results;
};

template <int dim>
FrameMeasurements<dim> measure_frame(const Study& study, const Particles<dim>& particles,
                                     const std::vector<ContactRecord<dim>>& contacts);

std::filesystem::path frame_path(const std::filesystem::path& dem_dir, int index);

// Writes frames/frame_NNNNNN.h5 (particles in id order) with the study's text as provenance.
template <int dim>
void write_frame_hdf5(const std::filesystem::path& dem_dir, const Study& study, const FrameInfo& info,
                      const Particles<dim>& particles, const std::vector<ContactRecord<dim>>& contacts,
                      const FrameMeasurements<dim>& measurements);

// The final state's measurements as CSV: measurements.csv (one row per circle
// or sphere) and regions.csv (one row per named region).
template <int dim>
void write_measurement_csvs(const std::filesystem::path& dem_dir, const FrameInfo& info,
                            const FrameMeasurements<dim>& measurements);

// Writes vtk/particles_NNNNNN.vtp and vtk/contacts_NNNNNN.vtp, and rewrites the
// two .pvd series files listing every frame up to this one.
template <int dim>
void write_frame_vtk(const std::filesystem::path& dem_dir, const FrameInfo& info, const Particles<dim>& particles,
                     const std::vector<ContactRecord<dim>>& contacts, const std::vector<double>& frame_times);

}  // namespace diefill::dem
