#pragma once
// Writing a file so that nothing half-written is ever left under its name:
// write to a temporary name beside it, flush it to disk, then rename.

#include <filesystem>
#include <string_view>

namespace diefill::io {

// Throws std::runtime_error naming the path when the file cannot be written.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

}  // namespace diefill::io
