#pragma once
// The state each method was compared in: at rest or still moving, by one
// measure for both, the powder's rms speed sqrt(sum m |v|^2 / sum m) (DEM: over
// the particles of the frame; CFD: alpha-weighted over the cells, from the
// case's powderMotion record), beside how each run ended.

#include <filesystem>
#include <string>

#include "cfd_cases/case_writer.hpp"
#include "compare/dem_frame.hpp"

namespace diefill::compare {

struct MethodRest {
  bool known = false;        // the run's record was there to say
  bool at_rest = false;      // the compared state is the run's final, resting one
  std::string run_end;       // how the run ended (DEM: its end reason; CFD: "at rest" or "end time (cap)")
  double run_end_time = 0.0;  // s
  double rms_speed = 0.0;     // m/s, at the compared time
  // m/s: the rest speed (DEM: its kinetic_ratio test as a speed, shown beside; its
  // whole equilibrium test decides; CFD: the speed its run stopped below).
  double threshold = 0.0;
};

// sqrt(sum m |v|^2 / sum m) over the frame's particles, m/s.
double dem_rms_speed(const DemFrame& frame);

// The DEM's: summary.json of `dem_dir` and the frame compared; `rest_speed`
// (Study::dem_rest_speed: its own rest test as a speed) shown as its threshold.
MethodRest dem_rest(const std::filesystem::path& dem_dir, const DemFrame& frame, double rest_speed);

// The CFD's: the case's powder motion record and its diefill-case.json
// (`info`; null for a case DieFill did not write), at the compared time. Not
// known for a case without the record, or one whose phase is not the powder
// (mixing's heavy gas).
MethodRest cfd_rest(const cfd::CaseInfo* info, double compared_time);

}  // namespace diefill::compare
