#pragma once
// Study -> an ordinary OpenFOAM case folder that runs with OpenFOAM alone
// (./Allrun): system/blockMeshDict from the die outline, the model's templates
// filled from the study, the resolved study in diefill-study.toml, and a
// summary for readers in diefill-case.json.

#include <filesystem>
#include <string>

#include "cfd_cases/block_mesh.hpp"
#include "cfd_cases/models.hpp"
#include "geometry/study.hpp"

namespace diefill::cfd {

struct CaseOptions {
  int processors = 1;  // > 1: Allrun and decomposeParDict for a parallel run
};

// What was written, for running and reading the case.
struct CaseInfo {
  std::filesystem::path dir;
  std::string model, solver, powder_field;
  double powder_density = 0.0;  // kg/m^3 of the powder's phase
  double end_time = 0.0, write_interval = 0.0;
  double thickness = 0.0;       // z extent of the mesh (one cell in 2D)
  long cells = 0;
  int processors = 1;
};

// Writes the case for `model` into `case_dir`. An existing DieFill case there
// is replaced; any other non-empty folder is refused. Throws std::runtime_error.
CaseInfo write_case(const Study& study, const std::string& model, const std::filesystem::path& case_dir,
                    const CaseOptions& options = {});

// Reads back diefill-case.json of a written case.
CaseInfo read_case_info(const std::filesystem::path& case_dir);

}  // namespace diefill::cfd
