#pragma once
// The particles as a LAMMPS data file: `Atoms # sphere` lines (atom-ID
// atom-type diameter density x y z), which LIGGGHTS's atom_style granular
// reads too, and `Velocities` where a particle moves or spins. Numbers are printed to
// 17 significant digits, so positions and radii read back bit for bit.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "engines/engine_study.hpp"

namespace diefill::engines {

struct DataFileLayout {
  std::string title;
  int atom_types = 1;
  std::vector<int> type;        // per particle, from 1
  std::vector<double> density;  // per particle, as the engine's read_data takes it
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();  // the simulation box
};

std::string lammps_data_file(const EngineStudy& study, const DataFileLayout& layout);

}  // namespace diefill::engines
