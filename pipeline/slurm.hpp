#pragma once
// A sweep as a Slurm job array: one array task a point (`diefill sweep ...
// --point INDEX`), and a collect step submitted by task 0 to run once every
// task has ended.

#include <filesystem>
#include <string>
#include <vector>

#include "pipeline/sweep_plan.hpp"

namespace diefill::pipeline {

struct SlurmSweep {
  std::filesystem::path script;          // where the script goes, absolute
  std::vector<std::string> assignments;  // the sweep's --set, as given
  int threads = 1;                       // each task's DEM threads (SweepMode::dem), and its CPUs
  std::string metric;                    // the collect step's --metric; empty: its default
  std::filesystem::path diefill;         // the executable the tasks run
  std::filesystem::path cwd;             // where the tasks run (relative paths resolve from it)
};

// The script's text: bash, #SBATCH lines, every path and value quoted for the shell.
std::string slurm_script(const SweepPlan& plan, const SlurmSweep& slurm);

}  // namespace diefill::pipeline
