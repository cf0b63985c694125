#pragma once
// Where a comparison takes its DEM result from: the frames of `diefill dem`
// (out/STUDY/dem), or the dumps of a deck `diefill export` wrote for LAMMPS or
// LIGGGHTS (`--dem-from ENGINE:DIR`, compare/engine_dump.hpp). What compare
// needs of either: a frame at a time, each region's fill over time, and how
// the run ended.

#include <filesystem>
#include <string>
#include <vector>

#include "compare/dem_frame.hpp"
#include "compare/rest.hpp"
#include "geometry/study.hpp"

namespace diefill::compare {

struct DemSource {
  enum class Kind { diefill, lammps, liggghts };
  Kind kind = Kind::diefill;
  std::filesystem::path dir;  // out/STUDY/dem, or the export folder; empty: the study's dem folder

  bool is_engine() const { return kind != Kind::diefill; }
  // "DieFill", "LAMMPS", "LIGGGHTS": what the report says the DEM result came from.
  std::string engine_title() const;
};

// "lammps:DIR" or "liggghts:DIR". Throws std::runtime_error naming the allowed prefixes.
DemSource parse_dem_from(const std::string& text);

// Throws, as reading would, where an engine's folder is not this study's dumps
// (engine_dump.hpp: before anything else is read or written); nothing for DieFill's frames.
void check_source(const DemSource& source, const Study& study);

// The frame nearest `time` (the last when `time` < 0). Throws naming what is
// missing or wrong (dem_frame.hpp, engine_dump.hpp).
DemFrame read_source_frame(const DemSource& source, const Study& study, double time = -1.0);

// Each named region's solid and empty fraction at each frame (frames x regions,
// row by row): what DieFill's frames recorded, measured from the dumps alike.
struct RegionFillSeries {
  std::vector<double> times, solid_fraction, empty_fraction;
};
RegionFillSeries region_fill_series(const DemSource& source, const Study& study);

// How the run ended and whether the frame is its resting end: from DieFill's
// summary.json; not recorded for an engine's dumps (only the rms speed is known).
MethodRest source_rest(const DemSource& source, const DemFrame& frame, double rest_speed);

}  // namespace diefill::compare
