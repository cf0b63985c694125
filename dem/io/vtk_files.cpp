#include "dem/io/vtk_files.hpp"

#include <fmt/format.h>
#include <unistd.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataWriter.h>

#include <stdexcept>

#include "io/atomic_write.hpp"

namespace diefill::dem {

void write_polydata(vtkPolyData* data, const std::filesystem::path& path) {
  const std::filesystem::path temporary = path.string() + ".tmp." + std::to_string(::getpid());
  vtkNew<vtkXMLPolyDataWriter> writer;
  writer->SetFileName(temporary.c_str());
  writer->SetInputData(data);
  writer->SetDataModeToAppended();
  writer->EncodeAppendedDataOff();
  if (writer->Write() != 1) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw std::runtime_error("cannot write " + path.string() + " (disk full or folder not writable?).");
  }
  std::filesystem::rename(temporary, path);
}

void write_series(const std::filesystem::path& path, const std::string& stem, const std::vector<double>& times) {
  std::string xml = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  for (size_t k = 0; k < times.size(); ++k) {
    xml += fmt::format("  <DataSet timestep=\"{}\" file=\"{}_{:06d}.vtp\"/>\n", times[k], stem, k);
  }
  xml += "</Collection>\n</VTKFile>\n";
  io::write_file_atomically(path, xml);
}

}  // namespace diefill::dem
