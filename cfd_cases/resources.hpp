#pragma once
// Refusing a CFD run the machine cannot hold, before blockMesh starts: the
// memory a case of so many cells needs against what is available, as the DEM
// refuses a run too big for the machine (dem/io/resources.hpp).

#include <string>

namespace diefill::cfd {

// Peak bytes of the largest OpenFOAM tool (the solver) for a case of `cells`
// cells decomposed over `processors` processes, with a margin.
double case_memory(long cells, int processors);

// Throws std::runtime_error with the estimate and what to change when the
// memory available would not do. `what`: the case, for the message.
void check_case_memory(long cells, int processors, const std::string& what);

}  // namespace diefill::cfd
