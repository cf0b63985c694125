#include "io/machine.hpp"

#include <sys/statvfs.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

namespace diefill::io {

double available_memory() {
  std::ifstream meminfo("/proc/meminfo");
  std::string key, unit;
  double kib = 0.0;
  while (meminfo >> key >> kib >> unit) {
    if (key == "MemAvailable:") return kib * 1024.0;
  }
  return INFINITY;
}

double free_disk(std::filesystem::path dir) {
  while (!dir.empty() && !std::filesystem::exists(dir)) dir = dir.parent_path();
  struct statvfs s {};
  if (statvfs(dir.empty() ? "." : dir.c_str(), &s) != 0) return INFINITY;
  return double(s.f_bavail) * double(s.f_frsize);
}

std::string gib(double bytes) {
  char text[64];
  std::snprintf(text, sizeof text, "%.3g GiB", bytes / (1024.0 * 1024.0 * 1024.0));
  return text;
}

}  // namespace diefill::io
