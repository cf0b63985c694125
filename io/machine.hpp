#pragma once
// What this machine has for a run: the memory available and the free disk under
// a folder, for refusing a run it cannot hold before it starts.

#include <filesystem>
#include <string>

namespace diefill::io {

// Bytes the kernel reckons can be had without swapping (MemAvailable of
// /proc/meminfo); infinite where unknown, so that nothing is refused on a guess.
double available_memory();

// Bytes free to this user under `dir` (or the nearest folder above it that
// exists); infinite where unknown.
double free_disk(std::filesystem::path dir);

// `bytes` in GiB, three digits: "1.25 GiB".
std::string gib(double bytes);

}  // namespace diefill::io
