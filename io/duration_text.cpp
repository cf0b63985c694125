#include "io/duration_text.hpp"

#include <fmt/format.h>

#include <cmath>

namespace diefill::io {

std::string duration_text(double seconds) {
  if (std::isnan(seconds) || std::isinf(seconds)) return "?";
  if (seconds < 1.0) return "<1 s";
  if (seconds < 120.0) return fmt::format("{:.0f} s", seconds);
  const long minutes = std::lround(seconds / 60.0);
  if (minutes < 120) return fmt::format("{} min", minutes);
  return fmt::format("{} h {:02d} min", minutes / 60, minutes % 60);
}

}  // namespace diefill::io
