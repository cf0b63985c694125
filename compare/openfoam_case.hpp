#pragma once
// Reading an OpenFOAM case's cell data through VTK's vtkOpenFOAMReader:
// serial (reconstructed) or decomposed cases, a chosen time or the latest.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "geometry/box.hpp"

namespace diefill::compare {

struct CfdResult {
  std::filesystem::path case_dir;
  double time = 0.0;
  bool decomposed = false;
  std::vector<geometry::Box> cells;  // each cell's x-y extent
  // Where a cell's x-y cross-section is not that box (a face cut it at a
  // slant), the polygon of its lowest face normal to z; empty for a box cell.
  // A 3D cell with no such face (a snapped polyhedron) is taken as its box.
  std::vector<std::vector<geometry::Vec2>> sections;
  // Each cell's z extent over the mesh's (1 in a 2D case, one cell thick): a 3D
  // case is compared through its averages over the depth, each cell weighted by it.
  std::vector<double> depth_share;
  std::map<std::string, std::vector<double>> scalars;      // per cell
  std::map<std::string, std::vector<Eigen::Vector2d>> vectors;  // per cell, x-y components
  std::vector<double> times;  // every time the case holds
};

// `time` < 0: the latest time. Throws std::runtime_error naming what is
// missing: no case, no mesh, no written time, an unreadable field.
CfdResult read_openfoam_case(const std::filesystem::path& case_dir, double time = -1.0);

}  // namespace diefill::compare
