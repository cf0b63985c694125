#include "compare/openfoam_case.hpp"

#include <fmt/format.h>
#include <vtkCell.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkDummyController.h>
#include <vtkMultiBlockDataSet.h>
#include <vtkNew.h>
#include <vtkOpenFOAMReader.h>
#include <vtkPoints.h>
#include <vtkPOpenFOAMReader.h>
#include <vtkUnstructuredGrid.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

namespace diefill::compare {

namespace fs = std::filesystem;

namespace {

// The first unstructured grid in the reader's output: the internal mesh.
vtkUnstructuredGrid* internal_mesh(vtkDataObject* data) {
  if (auto* grid = vtkUnstructuredGrid::SafeDownCast(data)) return grid;
  auto* blocks = vtkMultiBlockDataSet::SafeDownCast(data);
  if (!blocks) return nullptr;
  for (unsigned b = 0; b < blocks->GetNumberOfBlocks(); ++b) {
    if (auto* grid = internal_mesh(blocks->GetBlock(b))) return grid;
  }
  return nullptr;
}

// The latest time folder of a case or processor folder (-1: none).
double latest_time(const fs::path& dir) {
  double latest = -1.0;
  if (!fs::is_directory(dir)) return latest;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    char* end = nullptr;
    const double t = std::strtod(name.c_str(), &end);
    if (entry.is_directory() && !name.empty() && *end == '\0') latest = std::max(latest, t);
  }
  return latest;
}

// A cell's cross-section in x-y where it is not the cell's box: the polygon of
// its face that lies in the plane z = z_low (a 2D case's back face, a 3D
// prism's bottom). Empty for a box (its area is the box's) or where no face lies there.
std::vector<geometry::Vec2> slanted_section(vtkCell* cell, const geometry::Box& box, double z_low) {
  if (!cell || cell->GetCellDimension() != 3) return {};
  const double tolerance = 1e-9 * std::max(box.width(), box.height());
  for (int f = 0; f < cell->GetNumberOfFaces(); ++f) {
    vtkCell* face = cell->GetFace(f);
    vtkPoints* points = face ? face->GetPoints() : nullptr;
    if (!points || points->GetNumberOfPoints() < 3) continue;
    std::vector<geometry::Vec2> ring;
    bool flat = true;
    for (vtkIdType k = 0; k < points->GetNumberOfPoints() && flat; ++k) {
      double p[3];
      points->GetPoint(k, p);
      flat = std::abs(p[2] - z_low) <= tolerance;
      ring.emplace_back(p[0], p[1]);
    }
    if (!flat) continue;
    double twice = 0.0;
    for (size_t k = 0; k < ring.size(); ++k) {
      twice += ring[k].x() * ring[(k + 1) % ring.size()].y() - ring[(k + 1) % ring.size()].x() * ring[k].y();
    }
    // Within round-off of its box: a box cell, mapped as one.
    return std::abs(0.5 * std::abs(twice) - box.area()) <= 1e-9 * box.area() ? std::vector<geometry::Vec2>{} : ring;
  }
  return {};
}

}  // namespace

namespace {

// Runs a VTK reader call. VTK's OpenFOAM parser throws what it likes on a
// damaged file (a `const char*`, found by the fuzzer); whatever escapes it
// becomes the reader's own error, naming the case.
template <class Call>
void vtk_read(const fs::path& case_dir, Call call) {
  try {
    call();
  } catch (const char* what) {
    throw std::runtime_error(fmt::format("{}: VTK's OpenFOAM reader failed: {}.", case_dir.string(), what ? what : "?"));
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("{}: VTK's OpenFOAM reader failed: {}.", case_dir.string(), e.what()));
  } catch (...) {
    throw std::runtime_error(fmt::format("{}: VTK's OpenFOAM reader failed on a damaged file.", case_dir.string()));
  }
}

}  // namespace

CfdResult read_openfoam_case(const fs::path& case_dir, double time) {
  if (!fs::is_directory(case_dir)) {
    throw std::runtime_error(fmt::format("no CFD case at {}. Run `diefill cfd STUDY --model M` first.", case_dir.string()));
  }
  const bool decomposed = fs::is_directory(case_dir / "processor0");
  const bool reconstructed = fs::exists(case_dir / "constant" / "polyMesh" / "points") ||
                             fs::exists(case_dir / "constant" / "polyMesh" / "points.gz");
  if (!reconstructed && !decomposed) {
    throw std::runtime_error(fmt::format("{}: the case has no mesh (constant/polyMesh/points); its run did not get "
                                         "past blockMesh.", case_dir.string()));
  }
  // A decomposed case that was reconstructed is read as the whole; one whose
  // processor folders hold later times than the case itself, from them.
  const bool read_decomposed = decomposed && latest_time(case_dir / "processor0") > latest_time(case_dir);
  const fs::path foam_file = case_dir / "case.foam";
  if (!fs::exists(foam_file)) std::ofstream(foam_file).flush();  // the reader needs a file to open

  vtkSmartPointer<vtkOpenFOAMReader> reader;
  vtkNew<vtkDummyController> controller;
  if (read_decomposed) {
    // vtkPOpenFOAMReader reads processor* folders; without a controller it crashes.
    auto parallel = vtkSmartPointer<vtkPOpenFOAMReader>::New();
    parallel->SetController(controller);
    parallel->SetCaseType(0);  // decomposed
    reader = parallel;
  } else {
    reader = vtkSmartPointer<vtkOpenFOAMReader>::New();
  }
  reader->SetFileName(foam_file.c_str());
  reader->SkipZeroTimeOff();
  // Asked for doubles, but VTK 9.1's reader returns its points and fields as
  // floats regardless (measured): coordinates and values carry ~1e-7 relative
  // round-off, which is why the cell mapping drops slivers under 1e-6 of a cell.
  reader->Use64BitFloatsOn();
  reader->CreateCellToPointOff();
  vtk_read(case_dir, [&] { reader->UpdateInformation(); });
  reader->EnableAllCellArrays();

  CfdResult result;
  result.case_dir = case_dir;
  result.decomposed = read_decomposed;
  vtkDoubleArray* times = reader->GetTimeValues();
  if (!times || times->GetNumberOfTuples() == 0) {
    throw std::runtime_error(fmt::format("{}: the case has no written time folder to read.", case_dir.string()));
  }
  for (vtkIdType k = 0; k < times->GetNumberOfTuples(); ++k) result.times.push_back(times->GetValue(k));
  double chosen = result.times.back();
  if (time >= 0.0) {
    double best = INFINITY;
    for (double t : result.times) {
      if (std::abs(t - time) < best) {
        best = std::abs(t - time);
        chosen = t;
      }
    }
  }
  reader->SetTimeValue(chosen);
  vtk_read(case_dir, [&] { reader->Update(); });
  result.time = chosen;

  vtkUnstructuredGrid* mesh = internal_mesh(reader->GetOutput());
  if (!mesh || mesh->GetNumberOfCells() == 0) {
    throw std::runtime_error(fmt::format("{}: VTK found no internal mesh at time {}.", case_dir.string(), chosen));
  }
  const vtkIdType n = mesh->GetNumberOfCells();
  result.cells.resize(static_cast<size_t>(n));
  result.depth_share.resize(static_cast<size_t>(n));
  result.sections.resize(static_cast<size_t>(n));
  double z_min = INFINITY, z_max = -INFINITY;
  for (vtkIdType c = 0; c < n; ++c) {
    double b[6];
    mesh->GetCellBounds(c, b);
    // A damaged points file can give VTK non-finite coordinates; the mapping must never see them.
    if (!std::all_of(b, b + 6, [](double v) { return std::isfinite(v); }) || b[0] > b[1] || b[2] > b[3] || b[4] >= b[5]) {
      throw std::runtime_error(fmt::format("{}: cell {} of the mesh has no finite extent (a damaged "
                                           "constant/polyMesh/points?).", case_dir.string(), c));
    }
    result.cells[static_cast<size_t>(c)] = {{b[0], b[2]}, {b[1], b[3]}};
    result.sections[static_cast<size_t>(c)] = slanted_section(mesh->GetCell(c), result.cells[static_cast<size_t>(c)], b[4]);
    result.depth_share[static_cast<size_t>(c)] = b[5] - b[4];
    z_min = std::min(z_min, b[4]);
    z_max = std::max(z_max, b[5]);
  }
  for (double& share : result.depth_share) share /= z_max - z_min;
  vtkCellData* data = mesh->GetCellData();
  for (int a = 0; a < data->GetNumberOfArrays(); ++a) {
    vtkDataArray* array = data->GetArray(a);
    if (!array || !array->GetName()) continue;
    const std::string name = array->GetName();
    // VTK sizes a field by its file; a damaged one must not be read past its end.
    if (array->GetNumberOfTuples() != n) {
      throw std::runtime_error(fmt::format("{}: field {} at time {} has {} values for the mesh's {} cells (a damaged "
                                           "field file).", case_dir.string(), name, chosen, array->GetNumberOfTuples(), n));
    }
    if (array->GetNumberOfComponents() == 1) {
      auto& values = result.scalars[name];
      values.resize(static_cast<size_t>(n));
      for (vtkIdType c = 0; c < n; ++c) values[static_cast<size_t>(c)] = array->GetComponent(c, 0);
    } else if (array->GetNumberOfComponents() == 3) {
      auto& values = result.vectors[name];
      values.resize(static_cast<size_t>(n));
      for (vtkIdType c = 0; c < n; ++c) values[static_cast<size_t>(c)] = {array->GetComponent(c, 0), array->GetComponent(c, 1)};
    }
  }
  return result;
}

}  // namespace diefill::compare
