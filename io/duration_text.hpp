#pragma once
// A run time as progress lines print it.

#include <string>

namespace diefill::io {

// "<1 s", "42 s", "12 min", "3 h 05 min"; "?" when not finite.
std::string duration_text(double seconds);

}  // namespace diefill::io
