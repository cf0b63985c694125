#pragma once
// Running a written case: blockMesh (and, for a die with slanted edges,
// snappyHexMesh, extrudeMesh in 2D, createPatch), checkMesh, setFields, cell centres and
// volumes, the solver (serial, or decomposePar + mpirun + reconstructPar),
// each tool's output kept in the case as log.TOOL. The solver's log is read
// while it runs for progress and for the signs of a failing run (a Courant
// number or residual blow-up, a collapsing time step), which stop it early.

#include <chrono>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "cfd_cases/case_writer.hpp"

namespace diefill::cfd {

// An OpenFOAM tool failed; what() names the tool, the case, the cause and the
// log's last error lines.
struct CfdRunError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// A tool ended by SIGINT or SIGTERM: the user stopped the run.
struct CfdInterrupted : CfdRunError {
  using CfdRunError::CfdRunError;
};

// $DIEFILL_OPENFOAM_BASHRC, else Debian's /usr/share/openfoam/etc/bashrc.
std::filesystem::path openfoam_bashrc();
bool openfoam_available();

// What the solver's log said last.
struct SolverProgress {
  double time = 0.0;         // simulated time, s
  double delta_t = 0.0;      // last time step, s
  double courant_max = 0.0;  // last maximum Courant number
  long steps = 0;
  bool not_a_number = false;  // a residual or field value printed as nan/inf
  bool ended = false;         // the solver printed End
};

// Reads solver log text line by line (feed it in any chunks).
class SolverLogParser {
 public:
  void feed(const std::string& chunk);
  const SolverProgress& progress() const { return progress_; }

 private:
  void line(const std::string& text);
  std::string partial_;
  SolverProgress progress_;
};

struct RunOptions {
  bool quiet = false;  // no progress output
  // Stop the solver when the Courant number exceeds this (a blow-up)...
  double courant_blow_up = 1000.0;
  // ...or its step falls below end_time times this (a collapse).
  double collapse_fraction = 1e-9;
  // Called with each progress line (default: stderr, a live line on a terminal).
  std::function<void(const std::string&)> on_progress;
};

struct ToolTiming {
  std::string tool;
  double wall_seconds = 0.0;
};

struct RunSummary {
  std::vector<ToolTiming> tools;
  double wall_seconds = 0.0;         // all tools
  double solver_wall_seconds = 0.0;
  SolverProgress solver;
  std::string last_time;             // the latest time folder written
};

// Runs every step of the case; throws CfdRunError on the first failure.
RunSummary run_case(const CaseInfo& info, const RunOptions& options = {});

// Runs one OpenFOAM tool in `case_dir` with OpenFOAM's environment, output to
// case_dir/log.<log_name>; throws CfdRunError when it fails. Returns seconds.
double run_tool(const std::filesystem::path& case_dir, const std::vector<std::string>& command,
                const std::string& log_name);

// The time folders of a case (numeric names), in increasing time.
std::vector<std::string> time_folders(const std::filesystem::path& case_dir);

}  // namespace diefill::cfd
