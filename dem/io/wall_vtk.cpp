#include "dem/io/wall_vtk.hpp"

#include <fmt/format.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkFieldData.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>

#include <algorithm>
#include <cmath>

#include "dem/io/vtk_files.hpp"
#include "dem/wall_motion.hpp"

namespace diefill::dem {

namespace {

// Points, cells and their data as they are collected.
struct WallCells {
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> lines, polygons;
  vtkNew<vtkIntArray> line_kind, line_set, line_index, polygon_kind, polygon_set, polygon_index;

  void add_line(const Eigen::Vector3d& a, const Eigen::Vector3d& b, WallCellKind kind, int set, int index) {
    const vtkIdType ids[2] = {point(a), point(b)};
    lines->InsertNextCell(2, ids);
    line_kind->InsertNextValue(static_cast<int>(kind));
    line_set->InsertNextValue(set);
    line_index->InsertNextValue(index);
  }
  void add_polygon(const std::vector<Eigen::Vector3d>& corners, WallCellKind kind, int set, int index) {
    std::vector<vtkIdType> ids;
    for (const Eigen::Vector3d& c : corners) ids.push_back(point(c));
    polygons->InsertNextCell(static_cast<vtkIdType>(ids.size()), ids.data());
    polygon_kind->InsertNextValue(static_cast<int>(kind));
    polygon_set->InsertNextValue(set);
    polygon_index->InsertNextValue(index);
  }
  vtkIdType point(const Eigen::Vector3d& x) { return points->InsertNextPoint(x.x(), x.y(), x.z()); }
};

// The die's displacement (die.motion) now: where an outline wall is, less where its edge is.
template <int dim>
Eigen::Vector2d die_displacement(const geometry::Outline& outline, const std::vector<Wall<dim>>& walls) {
  const auto& edges = outline.edges();
  for (const Wall<dim>& w : walls) {
    if (w.set != 0 || w.index < 0 || w.index >= static_cast<int>(edges.size())) continue;
    if constexpr (dim == 2) {
      return w.a - edges[static_cast<std::size_t>(w.index)].a;
    } else if (w.kind == Wall<3>::Kind::face) {
      return w.a - edges[static_cast<std::size_t>(w.index)].a;
    }
  }
  return Eigen::Vector2d::Zero();
}

WallCellKind kind_of(const Study& study, int set, int index) {
  if (set != 0) return WallCellKind::wall_set;
  const auto& edges = study.die.outline.edges();
  const bool vent = index >= 0 && index < static_cast<int>(edges.size()) &&
                    edges[static_cast<std::size_t>(index)].kind == geometry::EdgeKind::vent;
  return vent ? WallCellKind::vent : WallCellKind::wall;
}

void add_walls(WallCells& cells, const Study& study, const std::vector<Wall<2>>& walls) {
  for (const Wall<2>& w : walls) {
    if (!w.active) continue;
    cells.add_line({w.a.x(), w.a.y(), 0.0}, {w.b.x(), w.b.y(), 0.0}, kind_of(study, w.set, w.index), w.set, w.index);
  }
  const Eigen::Vector2d d = die_displacement(study.die.outline, walls);
  for (const geometry::Edge& e : study.die.outline.edges()) {
    if (e.kind != geometry::EdgeKind::atmosphere) continue;
    const Eigen::Vector2d a = e.a + d, b = e.b + d;
    cells.add_line({a.x(), a.y(), 0.0}, {b.x(), b.y(), 0.0}, WallCellKind::open, -1, e.index);
  }
}

void add_walls(WallCells& cells, const Study& study, const std::vector<Wall<3>>& walls) {
  const double depth = study.die.depth;
  const Eigen::Vector2d d = die_displacement(study.die.outline, walls);
  const auto extruded = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b, double z0, double z1) {
    // A periodic die's faces have no z ends: drawn over one period.
    z0 = std::isfinite(z0) ? z0 : 0.0;
    z1 = std::isfinite(z1) ? z1 : depth;
    return std::vector<Eigen::Vector3d>{{a.x(), a.y(), z0}, {b.x(), b.y(), z0}, {b.x(), b.y(), z1}, {a.x(), a.y(), z1}};
  };
  for (const Wall<3>& w : walls) {
    if (!w.active) continue;
    const WallCellKind kind = kind_of(study, w.set, w.index);
    switch (w.kind) {
      case Wall<3>::Kind::face:
        cells.add_polygon(extruded(w.a, w.b, w.z_min, w.z_max), kind, w.set, w.index);
        break;
      case Wall<3>::Kind::triangle:
        cells.add_polygon({w.corner[0], w.corner[1], w.corner[2]}, kind, w.set, w.index);
        break;
      case Wall<3>::Kind::plane: {
        // The front or back wall: the outline's polygon in its plane.
        std::vector<Eigen::Vector3d> corners;
        for (const Eigen::Vector2d& v : study.die.outline.vertices())
          corners.emplace_back(v.x() + d.x(), v.y() + d.y(), w.point.z());
        cells.add_polygon(corners, kind, w.set, w.index);
        break;
      }
    }
  }
  for (const geometry::Edge& e : study.die.outline.edges()) {
    if (e.kind == geometry::EdgeKind::atmosphere) {
      cells.add_polygon(extruded(e.a + d, e.b + d, 0.0, depth), WallCellKind::open, -1, e.index);
    }
  }
}

}  // namespace

template <int dim>
void write_walls_vtk(const std::filesystem::path& dem_dir, int index, const Study& study,
                     const std::vector<Wall<dim>>& walls, const std::vector<double>& frame_times) {
  const std::filesystem::path dir = dem_dir / "vtk";
  std::filesystem::create_directories(dir);
  WallCells cells;
  add_walls(cells, study, walls);
  vtkNew<vtkPolyData> data;
  data->SetPoints(cells.points);
  data->SetLines(cells.lines);
  data->SetPolys(cells.polygons);
  // VTK orders cell data as verts, lines, polys, strips: the lines' values first.
  const auto joined = [](vtkIntArray* lines, vtkIntArray* polygons, const char* name) {
    vtkNew<vtkIntArray> all;
    all->SetName(name);
    for (vtkIdType k = 0; k < lines->GetNumberOfTuples(); ++k) all->InsertNextValue(lines->GetValue(k));
    for (vtkIdType k = 0; k < polygons->GetNumberOfTuples(); ++k) all->InsertNextValue(polygons->GetValue(k));
    return all;
  };
  data->GetCellData()->AddArray(joined(cells.line_kind, cells.polygon_kind, "kind"));
  data->GetCellData()->AddArray(joined(cells.line_set, cells.polygon_set, "set"));
  data->GetCellData()->AddArray(joined(cells.line_index, cells.polygon_index, "index"));
  vtkNew<vtkStringArray> names;
  names->SetName("set_names");
  for (const WallSetMotion& s : study_wall_sets(study)) names->InsertNextValue(s.name);
  data->GetFieldData()->AddArray(names);
  write_polydata(data, dir / fmt::format("walls_{:06d}.vtp", index));
  write_series(dir / "walls.pvd", "walls", frame_times);
}

template void write_walls_vtk<2>(const std::filesystem::path&, int, const Study&, const std::vector<Wall<2>>&,
                                 const std::vector<double>&);
template void write_walls_vtk<3>(const std::filesystem::path&, int, const Study&, const std::vector<Wall<3>>&,
                                 const std::vector<double>&);

}  // namespace diefill::dem
