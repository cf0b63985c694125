#pragma once
// The outline's edges extruded along z as an ASCII STL solid: two triangles per
// edge, facing out of the die. snappyHexMesh snaps the CFD mesh onto it
// (cfd_cases/snappy_mesh.cpp); LIGGGHTS takes the die's walls from it
// (engines/liggghts_deck.cpp).

#include <string>
#include <vector>

#include "geometry/outline.hpp"

namespace diefill::geometry {

// One `solid NAME ... endsolid NAME` of the edges whose kind is in `kinds`,
// each extruded over z in [z0, z1].
std::string extruded_edges_stl(const Outline& outline, const std::vector<EdgeKind>& kinds, const std::string& name,
                               double z0, double z1);

}  // namespace diefill::geometry
