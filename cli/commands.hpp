#pragma once
// Each subcommand registers its options on the CLI11 app and returns itself
// with the function that runs it once the command line is parsed.

#include <CLI/CLI.hpp>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "geometry/study_file.hpp"
#include "pipeline/shell.hpp"
#include "pipeline/stages.hpp"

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
  // The study file and its --set overrides as shell words, for a command to repeat.
  std::string command_words() const;
};

// Option checks whose messages say what is allowed (CLI11's PositiveNumber
// prints the whole range of a double): a whole count from 1 to `most`, and a
// finite number > 0.
CLI::Validator whole_count(int most);
CLI::Validator positive_number();

// A run stopped by SIGINT or SIGTERM: main prints it and exits 130.
using pipeline::Interrupted;

using pipeline::shell_word;  // pipeline/shell.hpp

Command add_check_command(CLI::App& app);
Command add_calibrate_command(CLI::App& app);
Command add_dem_command(CLI::App& app);
Command add_cfd_command(CLI::App& app);
Command add_compare_command(CLI::App& app);
Command add_study_command(CLI::App& app);
Command add_sweep_command(CLI::App& app);
Command add_export_command(CLI::App& app);

// The study with the constants it leaves unset taken from its calibration
// (out/STUDY/calibrate/calibration.json, measured first when missing or stale),
// if `models` (empty: the study's cfd.models) take a constant the study leaves unset
// (or, `needs_bulk_packing`, the bulk packing is unset: the comparison's threshold of
// where the DEM has powder is half of it, whatever the model).
Study calibrated(const Study& study, bool quiet, const std::vector<std::string>& models = {},
                 bool needs_bulk_packing = false);

}  // namespace diefill::cli
