#pragma once
// What the CFD mesh holds, measured on the mesh itself rather than on the
// plan the case was written from: each cell's x-y area (its cross-section, a
// polygon where a snapped face cuts it), the area the cells cover against the
// die outline's, and the powder mass in the cells at a time. The plan counts
// the background cells whose centre lies in the die; castellation can pinch
// off one of those at a corner (tapered-die: 224 meshed of 226 planned), so a
// snapped case's start mass and area are the mesh's, not the plan's.

#include <vector>

#include "compare/grid_fields.hpp"
#include "compare/openfoam_case.hpp"

namespace diefill::compare {

// Each cell's x-y area times its share of the mesh's depth (1 in 2D): summed,
// the die area the mesh holds.
std::vector<double> cfd_cell_areas(const CfdResult& cfd);

// The powder in the mesh: sum of alpha x the powder phase's density x cell
// area x depth share, times `depth` (2D: 1, kg per metre of thickness; 3D:
// the case's depth, kg).
double cfd_powder_mass(const CfdResult& cfd, const CfdPhases& phases, double depth);

}  // namespace diefill::compare
