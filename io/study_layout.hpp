#pragma once
// Where each output of a study lies under the study's folder (out/NAME, or the
// folder `diefill study --out` names), and each output of a sweep under its
// folder (out/sweeps/NAME, or `diefill sweep --out`). The one place the layout
// is spelled: commands, stages and libraries ask it, the docs' "Output layout"
// lists it.

#include <filesystem>
#include <string>

namespace diefill::io {

class StudyLayout {
 public:
  explicit StudyLayout(std::filesystem::path root) : root_(std::move(root)) {}

  const std::filesystem::path& root() const { return root_; }
  std::filesystem::path resolved_study() const { return root_ / "study.toml"; }  // the study as run
  std::filesystem::path run_record() const { return root_ / "study.json"; }      // each stage's wall time
  std::filesystem::path stage_marks() const { return root_ / ".stages"; }
  std::filesystem::path calibration() const { return root_ / "calibrate"; }
  std::filesystem::path calibration_file() const { return calibration() / "calibration.json"; }
  std::filesystem::path dem() const { return root_ / "dem"; }
  std::filesystem::path dem_replicates() const { return root_ / "dem-replicates"; }
  std::filesystem::path dem_replicate(unsigned seed) const { return dem_replicates() / ("seed-" + std::to_string(seed)); }
  std::filesystem::path cfd() const { return root_ / "cfd"; }
  std::filesystem::path cfd_case(const std::string& model) const { return cfd() / model; }
  std::filesystem::path comparison(const std::string& model) const { return root_ / "compare" / model; }
  // One model run again at a finer cell or step (diefill study --sensitivity): case/ and compare/ inside.
  std::filesystem::path sensitivity(const std::string& model, const std::string& variant) const {
    return root_ / "sensitivity" / model / variant;
  }
  std::filesystem::path plots() const { return root_ / "plots"; }
  std::filesystem::path report() const { return root_ / "report"; }
  // `diefill export --to ENGINE`: the deck for LAMMPS or LIGGGHTS, and its run's dumps.
  std::filesystem::path engine_export(const std::string& engine) const { return root_ / ("export-" + engine); }

 private:
  std::filesystem::path root_;
};

// A sweep's folder: its tables and plot, and one folder per point, where the
// point's study runs (a study's layout under out/NAME inside it, or the DEM's
// output in dem/ with --dem-only).
class SweepLayout {
 public:
  explicit SweepLayout(std::filesystem::path root) : root_(std::move(root)) {}

  const std::filesystem::path& root() const { return root_; }
  std::filesystem::path points_table() const { return root_ / "points.csv"; }  // each point's values
  std::filesystem::path metrics_table() const { return root_ / "sweep.csv"; }  // each point's metrics
  std::filesystem::path record() const { return root_ / "sweep.json"; }
  std::filesystem::path fit() const { return root_ / "fit.json"; }
  std::filesystem::path plots() const { return root_ / "plots"; }
  std::filesystem::path point(const std::string& id) const { return root_ / id; }
  // In a point's folder: the study as run, its attempt (started, exit), its done
  // marker (written last), and the log of its runs.
  static std::filesystem::path point_study(const std::filesystem::path& point) { return point / "study.toml"; }
  static std::filesystem::path point_attempt(const std::filesystem::path& point) { return point / "point.json"; }
  static std::filesystem::path point_done(const std::filesystem::path& point) { return point / "done.json"; }
  static std::filesystem::path point_log(const std::filesystem::path& point) { return point / "log.txt"; }

 private:
  std::filesystem::path root_;
};

// out/sweeps/NAME under the working folder: where a sweep of study NAME goes
// unless --out names another folder.
inline std::filesystem::path default_sweep_dir(const std::string& study_name) {
  return std::filesystem::path("out") / "sweeps" / study_name;
}

}  // namespace diefill::io
