#include "cfd_cases/block_mesh.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace diefill::cfd {

namespace {

int cells_on(double length, double cell_size) {
  return std::max(1, static_cast<int>(std::lround(length / cell_size)));
}

// The outline edge that holds the segment p-q (both on one grid line), or null.
const geometry::Edge* edge_holding(const geometry::Outline& outline, const geometry::Vec2& p,
                                   const geometry::Vec2& q) {
  for (const geometry::Edge& e : outline.edges()) {
    const bool vertical = e.a.x() == e.b.x();
    if (vertical && p.x() == e.a.x() && q.x() == e.a.x()) {
      const double lo = std::min(e.a.y(), e.b.y()), hi = std::max(e.a.y(), e.b.y());
      if (std::min(p.y(), q.y()) >= lo && std::max(p.y(), q.y()) <= hi) return &e;
    } else if (!vertical && p.y() == e.a.y() && q.y() == e.a.y()) {
      const double lo = std::min(e.a.x(), e.b.x()), hi = std::max(e.a.x(), e.b.x());
      if (std::min(p.x(), q.x()) >= lo && std::max(p.x(), q.x()) <= hi) return &e;
    }
  }
  return nullptr;
}

}  // namespace

const char* patch_name(geometry::EdgeKind kind) {
  switch (kind) {
    case geometry::EdgeKind::wall: return "walls";
    case geometry::EdgeKind::atmosphere: return "atmosphere";
    case geometry::EdgeKind::vent: return "vent";
  }
  return "walls";
}

long BlockMesh::cell_count() const {
  long n = 0;
  for (const Block& b : blocks) n += static_cast<long>(x_cells[b.i]) * y_cells[b.j] * z_cells;
  return n;
}

double BlockMesh::area() const {
  double a = 0.0;
  for (const Block& b : blocks) a += (x_breaks[b.i + 1] - x_breaks[b.i]) * (y_breaks[b.j + 1] - y_breaks[b.j]);
  return a;
}

BlockMesh plan_block_mesh(const geometry::Outline& outline, double cell_size, double depth) {
  if (!(cell_size > 0.0)) throw std::invalid_argument("plan_block_mesh: the cell size must be > 0.");
  BlockMesh mesh;
  mesh.x_breaks = outline.x_breaks();
  mesh.y_breaks = outline.y_breaks();
  for (size_t i = 0; i + 1 < mesh.x_breaks.size(); ++i) mesh.x_cells.push_back(cells_on(mesh.x_breaks[i + 1] - mesh.x_breaks[i], cell_size));
  for (size_t j = 0; j + 1 < mesh.y_breaks.size(); ++j) mesh.y_cells.push_back(cells_on(mesh.y_breaks[j + 1] - mesh.y_breaks[j], cell_size));
  mesh.two_d = depth <= 0.0;
  mesh.z_max = mesh.two_d ? cell_size : depth;
  mesh.z_cells = mesh.two_d ? 1 : cells_on(depth, cell_size);

  // Which tensor-grid cells are blocks: the outline's rectangles are exactly those cells.
  const int nx = static_cast<int>(mesh.x_cells.size()), ny = static_cast<int>(mesh.y_cells.size());
  auto index_of = [](const std::vector<double>& breaks, double v) {
    return static_cast<int>(std::lower_bound(breaks.begin(), breaks.end(), v) - breaks.begin());
  };
  std::vector<char> inside(static_cast<size_t>(nx) * ny, 0);
  std::vector<std::pair<int, int>> cells;
  for (const geometry::Box& r : outline.rectangles()) {
    const int i = index_of(mesh.x_breaks, r.min.x()), j = index_of(mesh.y_breaks, r.min.y());
    inside[static_cast<size_t>(j) * nx + i] = 1;
    cells.emplace_back(i, j);
  }
  auto is_block = [&](int i, int j) { return i >= 0 && j >= 0 && i < nx && j < ny && inside[static_cast<size_t>(j) * nx + i]; };

  // Vertices: every grid point that is a corner of a block, front and back.
  std::map<std::array<int, 3>, int> vertex_number;
  auto vertex = [&](int i, int j, int k) {
    const std::array<int, 3> key{i, j, k};
    auto [it, added] = vertex_number.emplace(key, static_cast<int>(mesh.vertices.size()));
    if (added) mesh.vertices.push_back(key);
    return it->second;
  };
  for (auto [i, j] : cells) {
    BlockMesh::Block b;
    b.i = i;
    b.j = j;
    // blockMesh's hex order: the back face counter-clockwise seen from +z, then the front.
    b.corners = {vertex(i, j, 0), vertex(i + 1, j, 0), vertex(i + 1, j + 1, 0), vertex(i, j + 1, 0),
                 vertex(i, j, 1), vertex(i + 1, j, 1), vertex(i + 1, j + 1, 1), vertex(i, j + 1, 1)};
    mesh.blocks.push_back(b);
  }

  // Boundary faces: a block side with no block across it lies on an outline edge.
  for (const BlockMesh::Block& b : mesh.blocks) {
    const auto& c = b.corners;
    struct Side {
      int di, dj;
      BlockFace face;  // outward-facing vertex order
      int p, q;        // grid corners of the side, as indices into `c`
    };
    const Side sides[] = {
        {-1, 0, {c[0], c[4], c[7], c[3]}, 0, 3},  // x-min
        {+1, 0, {c[1], c[2], c[6], c[5]}, 1, 2},  // x-max
        {0, -1, {c[0], c[1], c[5], c[4]}, 0, 1},  // y-min
        {0, +1, {c[3], c[7], c[6], c[2]}, 3, 2},  // y-max
    };
    for (const Side& s : sides) {
      if (is_block(b.i + s.di, b.j + s.dj)) continue;
      auto point = [&](int corner) {
        const auto& v = mesh.vertices[static_cast<size_t>(c[corner])];
        return geometry::Vec2(mesh.x_breaks[v[0]], mesh.y_breaks[v[1]]);
      };
      const geometry::Edge* e = edge_holding(outline, point(s.p), point(s.q));
      if (!e) {
        throw std::logic_error(fmt::format("plan_block_mesh: the block side from ({}, {}) to ({}, {}) lies on no outline edge.",
                                           point(s.p).x(), point(s.p).y(), point(s.q).x(), point(s.q).y()));
      }
      mesh.patches[patch_name(e->kind)].push_back(s.face);
    }
    const BlockFace back{c[0], c[3], c[2], c[1]}, front{c[4], c[5], c[6], c[7]};
    const std::string sides_name = mesh.two_d ? "frontAndBack" : "walls";
    mesh.patches[sides_name].push_back(back);
    mesh.patches[sides_name].push_back(front);
  }
  return mesh;
}

std::string block_mesh_dict(const BlockMesh& mesh) {
  std::string out;
  out += "// Written by diefill from the die outline: one block per rectangle of the\n"
         "// tensor grid of its corner coordinates, uniform cells, conforming blocks.\n\n";
  out += "scale 1;\n\nvertices\n(\n";
  for (size_t n = 0; n < mesh.vertices.size(); ++n) {
    const auto& v = mesh.vertices[n];
    out += fmt::format("    ({} {} {})  // {}\n", mesh.x_breaks[v[0]], mesh.y_breaks[v[1]], v[2] ? mesh.z_max : mesh.z_min, n);
  }
  out += ");\n\nblocks\n(\n";
  for (const BlockMesh::Block& b : mesh.blocks) {
    out += fmt::format("    hex ({}) ({} {} {}) simpleGrading (1 1 1)\n", fmt::join(b.corners, " "), mesh.x_cells[b.i],
                       mesh.y_cells[b.j], mesh.z_cells);
  }
  out += ");\n\nedges\n(\n);\n\nboundary\n(\n";
  auto type_of = [&](const std::string& name) {
    if (name == "walls") return "wall";
    if (name == "frontAndBack") return "empty";
    return "patch";
  };
  for (const auto& [name, faces] : mesh.patches) {
    out += fmt::format("    {}\n    {{\n        type {};\n        faces\n        (\n", name, type_of(name));
    for (const BlockFace& f : faces) out += fmt::format("            ({})\n", fmt::join(f, " "));
    out += "        );\n    }\n";
  }
  out += ");\n\nmergePatchPairs\n(\n);\n";
  return out;
}

}  // namespace diefill::cfd
