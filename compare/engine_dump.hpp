#pragma once
// The result of a deck `diefill export` wrote for LAMMPS or LIGGGHTS, read as
// the study's DEM result: the folder's diefill-export.json and the dumps the
// deck's lines wrote (engines/dump_commands.hpp), one DemFrame per dumped step.
// Contacts become dem::ContactRecords as `diefill dem` records its own: pairs
// with id_i < id_j, the normal from i toward the other body, the normal force
// compressive, the shear force on i; a wall contact's id_j is the outline edge
// nearest its contact point among those its wall fix carries (3D: edge count
// + 0 for the front wall at z = 0, + 1 for the back wall).

#include <filesystem>
#include <vector>

#include "compare/dem_frame.hpp"
#include "engines/manifest.hpp"
#include "geometry/study.hpp"

namespace diefill::compare {

struct EngineDump {
  std::filesystem::path dir;
  engines::ExportManifest manifest;
  std::vector<long> steps;  // the dumped steps, ascending (those with a particle dump)
};

// Reads DIR/diefill-export.json and lists the dumped steps. Throws
// std::runtime_error naming the folder or file: no manifest, a manifest of the
// other engine than `engine`, of another study (die, powder or particle count
// differ from `study`'s: each key named), no particle dumps.
EngineDump open_engine_dump(const std::filesystem::path& dir, engines::Engine engine, const Study& study);

// The frame of the dumped step `steps[index]`; time = step x the manifest's time
// step. Throws naming the file: a missing column (and those needed), a truncated
// file, a contact of a particle the particle dump lacks, a wall dump the manifest
// has no fix for.
DemFrame read_engine_frame(const EngineDump& dump, const Study& study, std::size_t index);

// The index of the step whose time is nearest `time`; the last when `time` < 0.
std::size_t engine_step_near(const EngineDump& dump, double time);

}  // namespace diefill::compare
