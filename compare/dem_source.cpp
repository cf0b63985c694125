#include "compare/dem_source.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

#include "compare/engine_dump.hpp"
#include "dem/measure.hpp"
#include "io/hdf5.hpp"

namespace diefill::compare {

namespace fs = std::filesystem;

namespace {

engines::Engine engine_of(const DemSource& s) {
  return s.kind == DemSource::Kind::lammps ? engines::Engine::lammps : engines::Engine::liggghts;
}

// DieFill's frames, in order.
std::vector<fs::path> frame_files(const fs::path& dem_dir) {
  std::vector<fs::path> frames;
  if (fs::is_directory(dem_dir / "frames")) {
    for (const auto& e : fs::directory_iterator(dem_dir / "frames")) {
      if (e.path().extension() == ".h5" && e.path().filename().string().starts_with("frame_"))
        frames.push_back(e.path());
    }
  }
  std::sort(frames.begin(), frames.end());
  return frames;
}

// The regions' fill of one frame, measured as `diefill dem` measures its own (dem/measure.hpp).
void measure_regions(const Study& study, const DemFrame& frame, RegionFillSeries& series) {
  for (const Region& r : study.die.regions) {
    const dem::RegionFill fill = frame.dimension == 3 ? dem::measure_region(r.box, frame.particles_3d, frame.depth)
                                                      : dem::measure_region(r.box, frame.particles);
    series.solid_fraction.push_back(fill.solid_fraction);
    series.empty_fraction.push_back(fill.empty_fraction);
  }
}

}  // namespace

std::string DemSource::engine_title() const {
  return kind == Kind::lammps ? "LAMMPS" : kind == Kind::liggghts ? "LIGGGHTS" : "DieFill";
}

DemSource parse_dem_from(const std::string& text) {
  const auto colon = text.find(':');
  const std::string prefix = colon == std::string::npos ? "" : text.substr(0, colon);
  DemSource s;
  if (prefix == "lammps") {
    s.kind = DemSource::Kind::lammps;
  } else if (prefix == "liggghts") {
    s.kind = DemSource::Kind::liggghts;
  } else {
    throw std::runtime_error(
        fmt::format("--dem-from '{}': give ENGINE:DIR, ENGINE lammps or liggghts and DIR the "
                    "folder `diefill export --out` wrote (e.g. --dem-from lammps:out/run)",
                    text));
  }
  s.dir = text.substr(colon + 1);
  if (s.dir.empty())
    throw std::runtime_error(fmt::format("--dem-from '{}': the folder after '{}:' is missing", text, prefix));
  return s;
}

void check_source(const DemSource& source, const Study& study) {
  if (source.is_engine()) (void)open_engine_dump(source.dir, engine_of(source), study);
}

DemFrame read_source_frame(const DemSource& source, const Study& study, double time) {
  if (!source.is_engine()) return read_dem_frame(source.dir, time);
  const EngineDump dump = open_engine_dump(source.dir, engine_of(source), study);
  return read_engine_frame(dump, study, engine_step_near(dump, time));
}

RegionFillSeries region_fill_series(const DemSource& source, const Study& study) {
  RegionFillSeries series;
  const std::size_t regions = study.die.regions.size();
  if (source.is_engine()) {
    const EngineDump dump = open_engine_dump(source.dir, engine_of(source), study);
    for (std::size_t k = 0; k < dump.steps.size(); ++k) {
      const DemFrame frame = read_engine_frame(dump, study, k);
      series.times.push_back(frame.time);
      measure_regions(study, frame, series);
    }
    return series;
  }
  for (const fs::path& frame : frame_files(source.dir)) {
    const io::Hdf5File f = io::Hdf5File::open_read(frame);
    if (!f.exists("regions/solid_fraction")) continue;
    const auto solid = f.read_doubles("regions/solid_fraction");
    const auto empty = f.read_doubles("regions/empty_fraction");
    if (solid.size() != regions) continue;
    series.times.push_back(f.double_attribute("/", "time"));
    series.solid_fraction.insert(series.solid_fraction.end(), solid.begin(), solid.end());
    series.empty_fraction.insert(series.empty_fraction.end(), empty.begin(), empty.end());
  }
  return series;
}

MethodRest source_rest(const DemSource& source, const DemFrame& frame, double rest_speed) {
  if (!source.is_engine()) return dem_rest(source.dir, frame, rest_speed);
  // The dumps do not say how the run ended: the speed alone is known.
  MethodRest r;
  r.threshold = rest_speed;
  r.rms_speed = dem_rms_speed(frame);
  return r;
}

}  // namespace diefill::compare
