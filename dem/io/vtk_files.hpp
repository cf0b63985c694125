#pragma once
// ParaView files of a DEM run: one VTK XML PolyData file written whole under a
// temporary name and renamed, and the .pvd series that lists a file per frame.

#include <filesystem>
#include <string>
#include <vector>

class vtkPolyData;

namespace diefill::dem {

// Throws std::runtime_error naming the file where it cannot be written.
void write_polydata(vtkPolyData* data, const std::filesystem::path& path);
// Rewrites PATH listing STEM_NNNNNN.vtp for each frame time, in order.
void write_series(const std::filesystem::path& path, const std::string& stem, const std::vector<double>& times);

}  // namespace diefill::dem
