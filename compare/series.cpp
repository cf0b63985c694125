#include "compare/series.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "compare/cell_mapping.hpp"
#include "compare/writers.hpp"
#include "io/atomic_write.hpp"
#include "io/hdf5.hpp"

namespace diefill::compare {

namespace fs = std::filesystem;

namespace {

// Every common-grid field at each CFD time beside the DEM frame nearest it, as
// a ParaView time series: series/compare_NNNN.vti and series.pvd. Written into
// a new folder that replaces the old one whole, the .pvd last.
class ParaviewSeries {
 public:
  explicit ParaviewSeries(const fs::path& dir) : dir_(dir), staging_(dir / "series.tmp") {
    fs::remove_all(staging_);
    fs::create_directories(staging_);
  }
  ~ParaviewSeries() {
    std::error_code ec;
    fs::remove_all(staging_, ec);  // a series that failed part-way leaves nothing
  }
  void add(const GridFields& fields, double time, double dem_time) {
    const std::string name = fmt::format("compare_{:04d}.vti", steps_.size());
    write_vti(staging_ / name, fields);
    steps_.push_back({time, dem_time, name});
  }
  void finish() {
    std::string pvd =
        "<?xml version=\"1.0\"?>\n<!-- DieFill: the common grid at each CFD time, with the DEM frame nearest it -->\n"
        "<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
    for (const Step& step : steps_) {
      pvd += fmt::format("    <DataSet timestep=\"{}\" part=\"0\" file=\"series/{}\"/>  <!-- DEM frame at {} s -->\n",
                         step.time, step.file, step.dem_time);
    }
    pvd += "  </Collection>\n</VTKFile>\n";
    fs::remove_all(dir_ / "series");
    fs::rename(staging_, dir_ / "series");
    io::write_file_atomically(dir_ / "series.pvd", pvd);
  }

 private:
  struct Step {
    double time, dem_time;
    std::string file;
  };
  fs::path dir_, staging_;
  std::vector<Step> steps_;
};

}  // namespace

void write_series(const fs::path& path, const Study& study, const DemSource& dem, const fs::path& cfd_case,
                  const CfdPhases& phases, const geometry::UniformGrid& grid, const std::vector<double>& inside) {
  const size_t cells = static_cast<size_t>(grid.cell_count()), regions = study.die.regions.size();
  // Each region's area of die per grid cell, to average fields over regions.
  std::vector<std::vector<double>> region_weight(regions, std::vector<double>(cells, 0.0));
  for (size_t r = 0; r < regions; ++r) {
    for (int j = 0; j < grid.ny; ++j) {
      for (int i = 0; i < grid.nx; ++i) {
        const size_t c = static_cast<size_t>(grid.index(i, j));
        region_weight[r][c] = geometry::overlap_area(grid.cell(i, j), study.die.regions[r].box) * inside[c];
      }
    }
  }

  const CfdResult first = read_openfoam_case(cfd_case, 0.0);
  const CellMapping mapping(first.cells, grid, first.depth_share);
  std::vector<double> cfd_times, alpha_all, pressure_all, velocity_all, cfd_region_fraction;
  ParaviewSeries paraview(path.parent_path());
  for (double t : first.times) {
    const CfdResult cfd = read_openfoam_case(cfd_case, t);
    if (cfd.cells.size() != first.cells.size() || !cfd.scalars.count(phases.powder_field)) continue;
    cfd_times.push_back(cfd.time);
    // The start (time 0) has no p yet: the series begins at the first time the solver wrote.
    if (cfd.scalars.count("p")) {
      const DemFrame frame = read_source_frame(dem, study, cfd.time);
      paraview.add(build_grid_fields(study, frame, cfd, phases), cfd.time, frame.time);
    }
    const auto alpha = mapping.apply(cfd.scalars.at(phases.powder_field));
    const auto p = cfd.scalars.count("p") ? mapping.apply(cfd.scalars.at("p")) : std::vector<double>(cells, NAN);
    std::vector<double> ux(cfd.cells.size(), NAN), uy(cfd.cells.size(), NAN);
    const std::string u_name = powder_velocity_field(cfd, phases);
    if (auto it = cfd.vectors.find(u_name); it != cfd.vectors.end()) {
      for (size_t c = 0; c < ux.size(); ++c) {
        ux[c] = it->second[c].x();
        uy[c] = it->second[c].y();
      }
    }
    const auto mx = mapping.apply(ux), my = mapping.apply(uy);
    for (size_t c = 0; c < cells; ++c) {
      const bool in = inside[c] > 0.0;
      alpha_all.push_back(in ? alpha[c] : NAN);
      pressure_all.push_back(in ? p[c] : NAN);
      velocity_all.push_back(in ? mx[c] : NAN);
      velocity_all.push_back(in ? my[c] : NAN);
    }
    // Region solid fraction by CFD: the powder's volume fraction times its packing.
    const double packing = phases.solid_fraction_per_unit;
    for (size_t r = 0; r < regions; ++r) {
      double sum = 0.0, weight = 0.0;
      for (size_t c = 0; c < cells; ++c) {
        if (region_weight[r][c] > 0.0 && std::isfinite(alpha[c])) {
          sum += region_weight[r][c] * alpha[c] * packing;
          weight += region_weight[r][c];
        }
      }
      cfd_region_fraction.push_back(weight > 0.0 ? sum / weight : NAN);
    }
  }

  const RegionFillSeries fill = region_fill_series(dem, study);
  const std::vector<double>& dem_times = fill.times;
  const std::vector<double>& dem_region_fraction = fill.solid_fraction;
  const std::vector<double>& dem_region_empty = fill.empty_fraction;

  std::string names;
  for (const Region& r : study.die.regions) names += (names.empty() ? "" : ",") + r.name;
  const hsize_t nt = cfd_times.size(), nf = dem_times.size(), ny = static_cast<hsize_t>(grid.ny),
                nx = static_cast<hsize_t>(grid.nx), nr = regions;
  paraview.finish();
  io::write_hdf5_atomically(path, [&](io::Hdf5File& h5) {
    h5.set_attribute("/", "format", std::string("diefill-compare-series-1"));
    h5.set_attribute("/", "region_names", names);
    h5.set_attribute("grid", "spacing", grid.spacing);
    h5.set_attribute("grid", "origin_x", grid.origin.x());
    h5.set_attribute("grid", "origin_y", grid.origin.y());
    h5.write("cfd/time", cfd_times);
    h5.write("cfd/alpha", alpha_all, {nt, ny, nx});
    h5.write("cfd/p", pressure_all, {nt, ny, nx});
    h5.write("cfd/velocity", velocity_all, {nt, ny, nx, 2});
    h5.write("cfd/region_solid_fraction", cfd_region_fraction, {nt, nr});
    h5.write("dem/time", dem_times);
    h5.write("dem/region_solid_fraction", dem_region_fraction, {nf, nr});
    h5.write("dem/region_empty_fraction", dem_region_empty, {nf, nr});
  });
}

}  // namespace diefill::compare
