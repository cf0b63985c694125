#include "cfd_cases/resources.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "io/machine.hpp"

namespace diefill::cfd {

namespace {

// Measured with /usr/bin/time (peak resident set of the run's tools) on OpenFOAM
// v1912, 2026-12-20, a few time steps each:
// - per process: about 120 MB at any size (libraries, the run-time tables);
// - per cell, from 2 700 to 43 200 cells of ci-small (2D): interFoam 1.5 kB,
//   twoPhaseEulerFoam 2.5 kB; from 12 040 to 59 038 cells of thesis-3d with
//   walls (3D): 1.9 kB and 3.1 kB.
// With a margin: 200 MB a process and 4 kB a cell, whatever the model.
constexpr double kMemoryPerProcess = 200.0e6;
constexpr double kMemoryPerCell = 4000.0;

}  // namespace

double case_memory(long cells, int processors) {
  return kMemoryPerProcess * processors + kMemoryPerCell * static_cast<double>(cells);
}

void check_case_memory(long cells, int processors, const std::string& what) {
  const double needed = case_memory(cells, processors), memory = io::available_memory();
  if (needed > memory) {
    throw std::runtime_error(fmt::format(
        "{} needs about {} of memory for {} cells on {} process{}, but {} is available: raise cfd.cell_size "
        "(each doubling takes a quarter of the cells in 2D, an eighth in 3D). The case is written: ./Allrun runs it "
        "on a machine that has the memory.",
        what, io::gib(needed), cells, processors, processors == 1 ? "" : "es", io::gib(memory)));
  }
}

}  // namespace diefill::cfd
