#include "cfd_cases/snappy_mesh.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "geometry/segment.hpp"
#include "geometry/surface_stl.hpp"

namespace diefill::cfd {

namespace {

int cells_on(double length, double cell_size) { return std::max(1, static_cast<int>(std::lround(length / cell_size))); }

// Cell faces along one axis: through every coordinate of `at` (sorted), each
// interval cut into cells of about cell_size, and one more cell of its
// neighbour's width beyond the first and the last.
std::vector<double> faces_through(std::vector<double> at, double cell_size) {
  std::sort(at.begin(), at.end());
  at.erase(std::unique(at.begin(), at.end()), at.end());
  std::vector<double> faces;
  for (std::size_t k = 0; k + 1 < at.size(); ++k) {
    const int n = cells_on(at[k + 1] - at[k], cell_size);
    for (int c = 0; c < n; ++c) faces.push_back(at[k] + (at[k + 1] - at[k]) * c / n);
  }
  faces.push_back(at.back());
  const double first = faces[1] - faces[0], last = faces[faces.size() - 1] - faces[faces.size() - 2];
  faces.insert(faces.begin(), faces.front() - first);
  faces.push_back(faces.back() + last);
  return faces;
}

// blockMesh's multi-section grading along one axis: a section (its share of
// the length, of the cells, expansion 1) per run of equal cells.
std::string sections(const std::vector<double>& faces) {
  const double length = faces.back() - faces.front();
  const auto cells = static_cast<double>(faces.size() - 1);
  std::string out = "(";
  std::size_t start = 0;
  for (std::size_t k = 1; k < faces.size(); ++k) {
    const bool run_ends = k + 1 == faces.size() ||
                          std::abs((faces[k + 1] - faces[k]) - (faces[k] - faces[k - 1])) > 1e-9 * length;
    if (!run_ends) continue;
    out += fmt::format(" ({} {} 1)", (faces[k] - faces[start]) / length, static_cast<double>(k - start) / cells);
    start = k;
  }
  return out + " )";
}

// The OpenFOAM type of an edge kind's patch, as block_mesh_dict gives it.
const char* patch_type(geometry::EdgeKind kind) { return kind == geometry::EdgeKind::wall ? "wall" : "patch"; }

}  // namespace

SnappyMesh plan_snappy_mesh(const geometry::Outline& outline, double cell_size, double depth) {
  if (!(cell_size > 0.0)) throw std::invalid_argument("plan_snappy_mesh: the cell size must be > 0.");
  SnappyMesh mesh;
  const geometry::Box bounds = outline.bounding_box();
  // Cell faces through every axis-parallel edge (a floor, a wall, the ends of
  // a vent on one) and the bounding box, so that those edges lie on cell faces
  // and are meshed exactly; one cell beyond the bounding box on every side, so
  // that the surface never lies on the background's boundary.
  std::vector<double> xs{bounds.min.x(), bounds.max.x()}, ys{bounds.min.y(), bounds.max.y()};
  for (const geometry::Edge& e : outline.edges()) {
    if (e.a.x() == e.b.x()) xs.insert(xs.end(), {e.a.x()});
    if (e.a.y() == e.b.y()) ys.insert(ys.end(), {e.a.y()});
    if (e.a.x() == e.b.x()) ys.insert(ys.end(), {e.a.y(), e.b.y()});
    if (e.a.y() == e.b.y()) xs.insert(xs.end(), {e.a.x(), e.b.x()});
  }
  mesh.x_faces = faces_through(xs, cell_size);
  mesh.y_faces = faces_through(ys, cell_size);
  mesh.nx = static_cast<int>(mesh.x_faces.size()) - 1;
  mesh.ny = static_cast<int>(mesh.y_faces.size()) - 1;
  mesh.background.min = {mesh.x_faces.front(), mesh.y_faces.front()};
  mesh.background.max = {mesh.x_faces.back(), mesh.y_faces.back()};
  mesh.two_d = depth <= 0.0;
  mesh.z_max = mesh.two_d ? cell_size : depth;
  mesh.nz = mesh.two_d ? 1 : cells_on(depth, cell_size);
  for (geometry::EdgeKind kind : {geometry::EdgeKind::wall, geometry::EdgeKind::atmosphere, geometry::EdgeKind::vent}) {
    const auto& edges = outline.edges();
    if (std::any_of(edges.begin(), edges.end(), [&](const geometry::Edge& e) { return e.kind == kind; })) {
      mesh.surface_kinds.push_back(kind);
    }
  }

  BlockMesh& inside = mesh.cells_inside;
  inside.x_breaks = mesh.x_faces;
  inside.y_breaks = mesh.y_faces;
  inside.x_cells.assign(static_cast<size_t>(mesh.nx), 1);
  inside.y_cells.assign(static_cast<size_t>(mesh.ny), 1);
  inside.z_min = mesh.z_min;
  inside.z_max = mesh.z_max;
  inside.z_cells = mesh.nz;
  inside.two_d = mesh.two_d;
  double deepest = -1.0;
  for (int j = 0; j < mesh.ny; ++j) {
    for (int i = 0; i < mesh.nx; ++i) {
      const geometry::Vec2 centre(0.5 * (mesh.x_faces[static_cast<size_t>(i)] + mesh.x_faces[static_cast<size_t>(i) + 1]),
                                  0.5 * (mesh.y_faces[static_cast<size_t>(j)] + mesh.y_faces[static_cast<size_t>(j) + 1]));
      if (!outline.contains(centre)) continue;
      BlockMesh::Block b;
      b.i = i;
      b.j = j;
      b.corners.fill(0);  // no blockMesh vertices: these blocks only count cells
      inside.blocks.push_back(b);
      // locationInMesh: the cell centre farthest from every edge, so that no
      // snapping moves the cell holding it out of the die.
      double nearest = INFINITY;
      for (const geometry::Edge& e : outline.edges())
        nearest = std::min(nearest, geometry::distance_to_segment(centre, e.a, e.b));
      if (nearest > deepest) {
        deepest = nearest;
        mesh.location_in_mesh = {centre.x(), centre.y(), mesh.z_min + 0.5 * mesh.slab_thickness()};
      }
    }
  }
  if (inside.blocks.empty()) {
    throw std::runtime_error(
        fmt::format("the die outline holds no cell centre of a {:g} m mesh; make cfd.cell_size "
                    "smaller than the die's narrowest part.",
                    cell_size));
  }
  return mesh;
}

std::string background_block_mesh_dict(const SnappyMesh& mesh) {
  const geometry::Vec2 lo = mesh.background.min, hi = mesh.background.max;
  // One cell thick in 2D and 3D: front and back are plain patches until
  // extrudeMesh has made the cells through the thickness and createPatch
  // makes them frontAndBack (empty, 2D) or part of the walls (3D).
  return fmt::format(
      "// Written by diefill: the background box of snappyHexMesh, the die's bounding box\n"
      "// and one cell around it, cells of about cfd.cell_size with faces through every\n"
      "// axis-parallel edge of the die (one section of the grading per run of equal cells).\n\n"
      "scale 1;\n\nvertices\n(\n"
      "    ({0} {1} {4})\n    ({2} {1} {4})\n    ({2} {3} {4})\n    ({0} {3} {4})\n"
      "    ({0} {1} {5})\n    ({2} {1} {5})\n    ({2} {3} {5})\n    ({0} {3} {5})\n"
      ");\n\nblocks\n(\n    hex (0 1 2 3 4 5 6 7) ({6} {7} 1) simpleGrading ({8} {9} 1)\n);\n\nedges\n(\n);\n\n"
      "boundary\n(\n"
      "    // Outside the die: snappyHexMesh removes these cells, createPatch the empty patch.\n"
      "    background\n    {{\n        type patch;\n        faces ((0 4 7 3) (1 2 6 5) (0 1 5 4) (3 7 6 2));\n    }}\n"
      "    front\n    {{\n        type patch;\n        faces ((4 5 6 7));\n    }}\n"
      "    back\n    {{\n        type patch;\n        faces ((0 3 2 1));\n    }}\n"
      ");\n\nmergePatchPairs\n(\n);\n",
      lo.x(), lo.y(), hi.x(), hi.y(), mesh.z_min, mesh.z_min + mesh.slab_thickness(), mesh.nx, mesh.ny,
      sections(mesh.x_faces), sections(mesh.y_faces));
}

std::string die_surface_stl(const geometry::Outline& outline, const SnappyMesh& mesh) {
  // One cell beyond the mesh's thickness on both sides (so it also covers the
  // extruded 3D mesh in ParaView): the surface cuts the snapped slab in x-y
  // only, and the front and back come from the background box.
  const double dz = mesh.slab_thickness();
  std::string out;
  for (geometry::EdgeKind kind : mesh.surface_kinds) {
    out += geometry::extruded_edges_stl(outline, {kind}, patch_name(kind), mesh.z_min - dz, mesh.z_max + dz);
  }
  return out;
}

std::string snappy_hex_mesh_dict(const SnappyMesh& mesh) {
  std::string names, levels;
  for (geometry::EdgeKind kind : mesh.surface_kinds) {
    const char* name = patch_name(kind);
    names += fmt::format("            {0} {{ name {0}; }}\n", name);
    levels += fmt::format("                {} {{ level (0 0); patchInfo {{ type {}; }} }}\n", name, patch_type(kind));
  }
  const Eigen::Vector3d& p = mesh.location_in_mesh;
  return fmt::format(
      "// Written by diefill: castellate the background box on the die's surface and snap\n"
      "// onto it, no refinement (cells stay cfd.cell_size), no layers.\n\n"
      "castellatedMesh true;\n"
      "// Snapped: the points of the cells the surface cuts move onto it, so a slanted wall\n"
      "// is a plane, not a staircase; diefill then numbers those cells even (renumberMesh,\n"
      "// constant/cellMap), as Debian's v1912 reconstructs the velocity wrongly in odd-numbered\n"
      "// skewed cells (docs/cfd-models.md, \"The mesh\").\n"
      "snap            true;\naddLayers       false;\n\n"
      "geometry\n{{\n    die.stl\n    {{\n        type triSurfaceMesh;\n        name die;\n"
      "        // Each solid its own patch, named as blockMesh names the outline's edges.\n"
      "        regions\n        {{\n{0}        }}\n    }}\n}}\n\n"
      "castellatedMeshControls\n{{\n    maxLocalCells 10000000;\n    maxGlobalCells 20000000;\n"
      "    minRefinementCells 0;\n    maxLoadUnbalance 0.1;\n    nCellsBetweenLevels 1;\n    features ();\n"
      "    refinementSurfaces\n    {{\n        die\n        {{\n            level (0 0);\n"
      "            regions\n            {{\n{1}            }}\n        }}\n    }}\n"
      "    resolveFeatureAngle 30;\n    refinementRegions {{}}\n"
      "    // The background cell centre farthest from the outline's edges.\n"
      "    locationInMesh ({2} {3} {4});\n    allowFreeStandingZoneFaces true;\n}}\n\n"
      "// The tutorials' settings but for the smoothing: nSmoothPatch 0 and nSolveIter 0 move only\n"
      "// the points the surface attracts, so the cells away from it stay orthogonal (at most half\n"
      "// the cells may be skewed, for the even numbers); implicit feature snapping keeps the corners.\n"
      "snapControls\n{{\n    nSmoothPatch 0;\n    tolerance 2.0;\n    nSolveIter 0;\n    nRelaxIter 5;\n"
      "    nFeatureSnapIter 10;\n    implicitFeatureSnap true;\n    explicitFeatureSnap false;\n"
      "    multiRegionFeatureSnap false;\n}}\n\n"
      "addLayersControls\n{{\n    relativeSizes true;\n    layers {{}}\n    expansionRatio 1.0;\n"
      "    finalLayerThickness 0.3;\n    minThickness 0.1;\n    nGrow 0;\n    featureAngle 60;\n    nRelaxIter 3;\n"
      "    nSmoothSurfaceNormals 1;\n    nSmoothNormals 3;\n    nSmoothThickness 10;\n    maxFaceThicknessRatio 0.5;\n"
      "    maxThicknessToMedialRatio 0.3;\n    minMedialAxisAngle 90;\n    nBufferCellsNoExtrude 0;\n    nLayerIter "
      "50;\n}}\n\n"
      "// etc/caseDicts/mesh/generation/meshQualityDict's values, written out: Debian's\n"
      "// v1912 lacks foamEtcFile, so #includeEtc fails.\n"
      "meshQualityControls\n{{\n    maxNonOrtho 65;\n    maxBoundarySkewness 20;\n    maxInternalSkewness 4;\n"
      "    maxConcave 80;\n    minVol 1e-13;\n    minTetQuality 1e-15;\n    minArea -1;\n    minTwist 0.02;\n"
      "    minDeterminant 0.001;\n    minFaceWeight 0.05;\n    minVolRatio 0.01;\n    minTriangleTwist -1;\n"
      "    nSmoothScale 4;\n    errorReduction 0.75;\n    relaxed\n    {{\n        maxNonOrtho 75;\n    }}\n}}\n\n"
      "mergeTolerance 1e-6;\n",
      names, levels, p.x(), p.y(), p.z());
}

std::string extrude_mesh_dict(const SnappyMesh& mesh) {
  return fmt::format(
      "// Written by diefill: the snapped slab's back patch extruded through the thickness,\n"
      "// so every cell is a prism with planar front and back faces and the slanted walls\n"
      "// are planes through it ({} cell{}).\n\n"
      "constructFrom   patch;\nsourceCase      \"$FOAM_CASE\";\nsourcePatches   (back);\nexposedPatchName front;\n"
      "// back's normal points to -z; flipped, the cells grow towards +z, from z = {} to {}.\n"
      "flipNormals     true;\nextrudeModel    linearNormal;\nnLayers         {};\nexpansionRatio  1.0;\n"
      "linearNormalCoeffs\n{{\n    thickness   {};\n}}\nmergeFaces      false;\nmergeTol        0;\n",
      mesh.nz, mesh.nz == 1 ? "" : "s", mesh.z_min, mesh.z_max, mesh.nz, mesh.z_max - mesh.z_min);
}

std::string create_patch_dict(const SnappyMesh& mesh) {
  // 2D: front and back become frontAndBack (empty); 3D: they are the die's
  // front and back walls, moved into the walls patch (createPatch adds the
  // faces of the patches named to an existing patch of the same name). Also
  // drops the patches left without faces (the background's).
  const std::string patches = mesh.two_d ? "    {\n        name frontAndBack;\n        patchInfo\n        {\n"
                                           "            type empty;\n        }\n        constructFrom patches;\n"
                                           "        patches (front back);\n    }\n"
                                         : "    {\n        name walls;\n        patchInfo\n        {\n"
                                           "            type wall;\n        }\n        constructFrom patches;\n"
                                           "        patches (front back);\n    }\n";
  return "// Written by diefill: the patches blockMesh's route gives, and no empty ones.\n\n"
         "pointSync false;\n\npatches\n(\n" +
         patches + ");\n";
}

std::string renumber_mesh_dict() {
  return "// Written by diefill: the cell order of constant/cellMap, which diefill writes after\n"
         "// createPatch: the cells snapping skewed on even numbers (snappy_mesh.hpp).\n\n"
         "writeMaps       false;\nsortCoupledFaceCells false;\nmethod          manual;\n"
         "manualCoeffs\n{\n    dataFile    \"cellMap\";\n}\n";
}

namespace {

// The tokens of an ASCII OpenFOAM list file after its FoamFile header, with
// comments dropped and parentheses as tokens of their own.
std::vector<std::string> list_tokens(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(fmt::format("cannot read {}.", file.string()));
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str(), clean;
  clean.reserve(text.size());
  for (size_t i = 0; i < text.size(); ++i) {
    if (text.compare(i, 2, "//") == 0) {
      while (i < text.size() && text[i] != '\n') ++i;
    } else if (text.compare(i, 2, "/*") == 0) {
      const size_t end = text.find("*/", i + 2);
      i = end == std::string::npos ? text.size() : end + 1;
    } else if (text[i] == '(' || text[i] == ')') {
      clean += ' ';
      clean += text[i];
      clean += ' ';
    } else {
      clean += text[i];
    }
  }
  const size_t header = clean.find("FoamFile");
  if (header == std::string::npos || clean.find('}', header) == std::string::npos) {
    throw std::runtime_error(fmt::format("{} has no FoamFile header.", file.string()));
  }
  if (clean.find("binary", header) < clean.find('}', header)) {
    throw std::runtime_error(fmt::format("{} is binary; the mesh must be written ascii.", file.string()));
  }
  std::istringstream rest(clean.substr(clean.find('}', header) + 1));
  std::vector<std::string> tokens;
  for (std::string t; rest >> t;) tokens.push_back(t);
  return tokens;
}

struct TokenReader {
  const std::vector<std::string>& tokens;
  const std::filesystem::path& file;
  size_t at = 0;
  const std::string& next() {
    if (at >= tokens.size()) throw std::runtime_error(fmt::format("{} ends early.", file.string()));
    return tokens[at++];
  }
  void expect(const char* token) {
    if (next() != token) throw std::runtime_error(fmt::format("{}: expected '{}'.", file.string(), token));
  }
  long count() { return std::stol(next()); }
};

}  // namespace

CellOrder skewed_cells_on_even_numbers(const std::filesystem::path& poly_mesh) {
  const auto points_tokens = list_tokens(poly_mesh / "points"), faces_tokens = list_tokens(poly_mesh / "faces"),
             owner_tokens = list_tokens(poly_mesh / "owner"), neighbour_tokens = list_tokens(poly_mesh / "neighbour");
  TokenReader pr{points_tokens, poly_mesh / "points"}, fr{faces_tokens, poly_mesh / "faces"},
      orr{owner_tokens, poly_mesh / "owner"}, nr{neighbour_tokens, poly_mesh / "neighbour"};
  std::vector<Eigen::Vector3d> points(static_cast<size_t>(pr.count()));
  pr.expect("(");
  for (auto& p : points) {
    pr.expect("(");
    for (int k = 0; k < 3; ++k) p[k] = std::stod(pr.next());
    pr.expect(")");
  }
  std::vector<std::vector<long>> faces(static_cast<size_t>(fr.count()));
  fr.expect("(");
  for (auto& f : faces) {
    f.resize(static_cast<size_t>(fr.count()));
    fr.expect("(");
    for (long& v : f) v = std::stol(fr.next());
    fr.expect(")");
  }
  std::vector<long> owner(static_cast<size_t>(orr.count())), neighbour(static_cast<size_t>(nr.count()));
  orr.expect("(");
  for (long& c : owner) c = std::stol(orr.next());
  nr.expect("(");
  for (long& c : neighbour) c = std::stol(nr.next());
  if (owner.size() != faces.size() || neighbour.size() > faces.size()) {
    throw std::runtime_error(fmt::format("{}: owner, neighbour and faces do not match.", poly_mesh.string()));
  }
  long n_cells = 0;
  for (long c : owner) n_cells = std::max(n_cells, c + 1);
  // Each cell's sum over its faces of n n^T |Sf| (fvc::reconstruct's tensor),
  // the face area vector as OpenFOAM sums it: triangles about the points' mean.
  std::vector<Eigen::Matrix3d> tensor(static_cast<size_t>(n_cells), Eigen::Matrix3d::Zero());
  for (size_t f = 0; f < faces.size(); ++f) {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero(), area = Eigen::Vector3d::Zero();
    for (long v : faces[f]) centre += points.at(static_cast<size_t>(v));
    centre /= static_cast<double>(faces[f].size());
    for (size_t k = 0; k < faces[f].size(); ++k) {
      const Eigen::Vector3d& a = points.at(static_cast<size_t>(faces[f][k]));
      const Eigen::Vector3d& b = points.at(static_cast<size_t>(faces[f][(k + 1) % faces[f].size()]));
      const Eigen::Vector3d u = a - centre, w = b - centre;
      area += 0.5 * Eigen::Vector3d(u.y() * w.z() - u.z() * w.y(), u.z() * w.x() - u.x() * w.z(), u.x() * w.y() - u.y() * w.x());
    }
    const double mag = area.norm();
    if (!(mag > 0.0)) continue;
    const Eigen::Matrix3d t = area * area.transpose() / mag;
    tensor[static_cast<size_t>(owner[f])] += t;
    if (f < neighbour.size()) tensor.at(static_cast<size_t>(neighbour[f])) += t;
  }
  std::vector<long> skewed, orthogonal;
  for (long c = 0; c < n_cells; ++c) {
    const Eigen::Matrix3d& t = tensor[static_cast<size_t>(c)];
    const Eigen::Matrix3d off = t - Eigen::Matrix3d(t.diagonal().asDiagonal());
    // Round-off aside (1e-9 of the tensor): a castellated cell's is exactly diagonal.
    (off.norm() > 1e-9 * t.norm() ? skewed : orthogonal).push_back(c);
  }
  CellOrder order;
  order.skewed = static_cast<long>(skewed.size());
  if (order.skewed > (n_cells + 1) / 2) {
    throw std::runtime_error(fmt::format(
        "{} of the mesh's {} cells are skewed (snapped), more than the {} even numbers: make cfd.cell_size smaller, "
        "so that fewer of the cells lie on the slanted walls.",
        order.skewed, n_cells, (n_cells + 1) / 2));
  }
  size_t s = 0, o = 0;
  for (long k = 0; k < n_cells; ++k) {
    const bool even = k % 2 == 0;
    if ((even && s < skewed.size()) || o == orthogonal.size()) {
      order.new_to_old.push_back(skewed[s++]);
    } else {
      order.new_to_old.push_back(orthogonal[o++]);
    }
  }
  return order;
}

std::string cell_map_file(const CellOrder& order) {
  std::string out =
      "FoamFile\n{\n    version     2.0;\n    format      ascii;\n    class       labelList;\n"
      "    location    \"constant\";\n    object      cellMap;\n}\n"
      "// Written by diefill: the old cell at each new number, the skewed cells on even numbers.\n\n";
  out += fmt::format("{}\n(\n", order.new_to_old.size());
  for (long c : order.new_to_old) out += fmt::format("{}\n", c);
  return out + ")\n";
}

}  // namespace diefill::cfd
