#pragma once
// Each subcommand registers its options on the CLI11 app and returns itself
// with the function that runs it once the command line is parsed.

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

#include "geometry/study_file.hpp"

namespace diefill::cli {

struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;  // returns the exit status
};

// Options every subcommand that takes a study shares: the study file and --set.
struct StudyOptions {
  std::string file;
  std::vector<std::string> assignments;
  void add_to(CLI::App& command);
  Study load() const;
};

Command add_check_command(CLI::App& app);
Command add_calibrate_command(CLI::App& app);
Command add_dem_command(CLI::App& app);
Command add_cfd_command(CLI::App& app);
Command add_compare_command(CLI::App& app);
Command add_study_command(CLI::App& app);
Command add_sweep_command(CLI::App& app);

// The study with the constants it leaves unset taken from its calibration
// (out/STUDY/calibrate/calibration.json, measured first when missing or stale),
// if `models` (empty: the study's cfd.models) take a constant the study leaves unset.
Study calibrated(const Study& study, bool quiet, const std::vector<std::string>& models = {});

}  // namespace diefill::cli
