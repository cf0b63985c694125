#pragma once
// A picture of a study's die for a user to look at: walls, open edges and
// vents with their edge numbers, named regions and the fill region.

#include <string>

#include "geometry/study.hpp"

namespace diefill::geometry {

std::string die_svg(const Study& study);

}  // namespace diefill::geometry
