#pragma once
// Where each output of a study lies under the study's folder (out/NAME, or the
// folder `diefill study --out` names). The one place the layout is spelled:
// commands, stages and libraries ask it, the docs' "Output layout" lists it.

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

 private:
  std::filesystem::path root_;
};

}  // namespace diefill::io
