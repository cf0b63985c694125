#pragma once
// The start fill of a snapped mesh, refitted on the mesh's own cells. The
// start column is planned on the background cells' boxes (start_fill.hpp), but
// a snapped cell cut by a slanted wall has its own volume (tapered-die: two
// cells of the kinetic column's bottom (partial) row are 1.34e-6 m^3 against 9.7e-7 for
// their boxes, so the mesh held 0.28 % more powder than the DEM). Once the
// mesh is made, the runner measures each start row's cells (those whose centre
// lies in the row's box: what setFields' boxToCell selects, from 0/C and 0/V)
// and re-solves the share of the one row that holds a share of the start
// fraction, so the mesh holds the planned solid area exactly.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cfd_cases/models.hpp"
#include "cfd_cases/start_fill.hpp"

namespace diefill::cfd {

// What the refit needs, kept in diefill-case.json ("start_fill"): the rows,
// their shares, the start solid fraction, the planned solid area and the
// fields' values at full and empty.
nlohmann::json start_fill_record(const StartFill& start, const ModelSetup& setup);

struct StartRefit {
  bool changed = false;
  double planned_share = 1.0, share = 1.0;                 // of the partial row
  double planned_solid_area = 0.0;                         // m^2 (the DEM's powder)
  double solid_area_before = 0.0, solid_area_after = 0.0;  // what the mesh's cells hold, m^2
  std::string message;                                     // one line for the log: what was done, or why not
};

// Rewrites system/setFieldsDict of the case at `case_dir` (its 0/C and 0/V
// written; the dictionary as written is kept as setFieldsDict.planned, which
// a second refit starts from) so that its partial row's share fills the planned solid area on
// the mesh's cells; `thickness` is the case's (0/V over it is area). Leaves
// the file as it is, saying why, where the refit share would leave (0, 1].
// Throws std::runtime_error naming the file it cannot read or match.
StartRefit refit_start_fill(const std::filesystem::path& case_dir, double thickness, const nlohmann::json& record);

}  // namespace diefill::cfd
