#pragma once
// Study -> an ordinary OpenFOAM case folder that runs with OpenFOAM alone
// (./Allrun): system/blockMeshDict from the die outline (a rectilinear one;
// with slanted edges the background box, the die's STL surface and the
// snappyHexMesh, extrudeMesh and createPatch dictionaries), the model's templates
// filled from the study, the resolved study in diefill-study.toml, and a
// summary for readers in diefill-case.json.

#include <filesystem>
#include <string>

#include "cfd_cases/block_mesh.hpp"
#include "cfd_cases/models.hpp"
#include "cfd_cases/snappy_mesh.hpp"
#include "cfd_cases/start_fill.hpp"
#include "geometry/study.hpp"

namespace diefill::cfd {

struct CaseOptions {
  int processors = 1;  // > 1: Allrun and decomposeParDict for a parallel run
  // The DEM's powder as solid area in the outline's plane (3D: volume per metre
  // of depth), m^2, from the particles it generates; 0: the study's expected
  // value (count x mean particle size, Study::solid_area).
  double powder_solid_area = 0.0;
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
  // The powder the case starts with: solid area in the x-y plane (3D: per metre
  // of depth), m^2, and mass (a 2D die: per metre of thickness, kg/m; a 3D die:
  // kg, a periodic one's 2D case counted over the die's depth, as its DEM slice
  // is). Zero for a model that does not stand for the particles (mixing).
  double start_solid_area = 0.0, start_mass = 0.0;
  // The stop at rest (cfd.stop_at_rest, the rest speed, rest_after and rest_window as resolved).
  bool stop_at_rest = false;
  bool two_d = true;  // one cell thick, front and back empty (case_depth 0)
  bool snapped = false;  // meshed by snappyHexMesh (slanted edges); `cells` is then the estimate case_cells gives
  double rest_speed = 0.0, rest_after = 0.0, rest_window = 0.0;  // m/s, s, s
};

// The depth of the case's mesh: the die's depth for a 3D die with front and
// back walls (the outline extruded, walls front and back where the DEM has them); 0, a 2D case,
// for a 2D die and for a periodic 3D one: a slice of a die much wider than deep
// has no front or back walls, and a 2D case's empty front and back stand for
// exactly that.
double case_depth(const Study& study);

// What the case stands for, in words: "2D", "2D, a slice of the DEM's periodic
// depth" or "3D, front and back walls".
std::string case_geometry(const Study& study);

// The case's cells as the start fill and the cell count see them: blockMesh's
// plan for a rectilinear outline (exact), else the snappyHexMesh background's
// cells whose centre lies inside the outline (snappy_mesh.hpp).
BlockMesh case_cells(const Study& study);

// Whether `dir` holds a case DieFill wrote (its diefill-study.toml).
bool is_case_folder(const std::filesystem::path& dir);

// Writes the case for `model` into `case_dir`. An existing DieFill case there
// is replaced; any other non-empty folder is refused. Throws std::runtime_error.
CaseInfo write_case(const Study& study, const std::string& model, const std::filesystem::path& case_dir,
                    const CaseOptions& options = {});

// The start column of `model` on the case's mesh (start_fill.hpp), holding
// `powder_solid_area` (0: Study::solid_area()) at the model's start fraction.
StartFill plan_start(const Study& study, const ModelSetup& setup, const BlockMesh& mesh, double powder_solid_area = 0.0);

// Reads back diefill-case.json of a written case.
CaseInfo read_case_info(const std::filesystem::path& case_dir);

}  // namespace diefill::cfd
