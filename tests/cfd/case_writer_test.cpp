// Unit tests of the case writer that need no OpenFOAM: the blockMeshDict read
// back as text (blocks, conforming cell counts, area, patches), the written
// case folder, templates, the log parser and the field reader.

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include <unistd.h>

#include "cfd_cases/block_mesh.hpp"
#include "cfd_cases/case_writer.hpp"
#include "cfd_cases/field_file.hpp"
#include "cfd_cases/mesh_check.hpp"
#include "cfd_cases/models.hpp"
#include "cfd_cases/powder_motion.hpp"
#include "cfd_cases/runner.hpp"
#include "cfd_cases/snappy_mesh.hpp"
#include "cfd_cases/start_refit.hpp"
#include "cfd_cases/templates.hpp"
#include "cfd_test_support.hpp"
#include "dem/generation.hpp"
#include "geometry/segment.hpp"

namespace diefill::cfd {
namespace {

namespace fs = std::filesystem;
using test::study;

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The blockMeshDict as blockMesh would read it: vertices, hexes with their
// cell counts, patches with their faces.
struct ParsedDict {
  std::vector<std::array<double, 3>> vertices;
  struct Hex {
    std::array<int, 8> v;
    std::array<int, 3> n;
    // Per axis, the cell faces as fractions of the block's length (0 to 1):
    // uniform, or blockMesh's multi-section grading (sections of expansion 1).
    std::array<std::vector<double>, 3> faces;
  };
  std::vector<Hex> hexes;
  std::map<std::string, std::vector<std::array<int, 4>>> patches;
  std::map<std::string, std::string> patch_types;
};

ParsedDict parse_dict(const std::string& text) {
  ParsedDict d;
  const std::string vertices = text.substr(text.find("vertices"), text.find("blocks") - text.find("vertices"));
  const std::regex vertex(R"(\(([-0-9.e]+) ([-0-9.e]+) ([-0-9.e]+)\))");
  for (std::sregex_iterator it(vertices.begin(), vertices.end(), vertex), end; it != end; ++it) {
    d.vertices.push_back({std::stod((*it)[1]), std::stod((*it)[2]), std::stod((*it)[3])});
  }
  const std::regex hex(R"(hex \(([0-9 ]+)\) \((\d+) (\d+) (\d+)\) simpleGrading \((.*)\)\n)");
  for (std::sregex_iterator it(text.begin(), text.end(), hex), end; it != end; ++it) {
    ParsedDict::Hex h;
    std::istringstream corners((*it)[1].str());
    for (int& c : h.v) corners >> c;
    h.n = {std::stoi((*it)[2]), std::stoi((*it)[3]), std::stoi((*it)[4])};
    // Each axis's grading: "1", or "( (length cells 1) ... )" with fractions
    // OpenFOAM normalises; a section takes round(cells fraction x n) cells.
    const std::string grading = (*it)[5];
    std::size_t at = 0;
    for (int axis = 0; axis < 3; ++axis) {
      while (grading[at] == ' ') ++at;
      std::vector<std::array<double, 2>> parts;  // (length fraction, cell fraction)
      if (grading[at] == '(') {
        const std::size_t close = grading.find(" )", at);
        const std::string list = grading.substr(at + 1, close - at - 1);
        const std::regex section(R"(\(([-0-9.e]+) ([-0-9.e]+) 1\))");
        for (std::sregex_iterator p(list.begin(), list.end(), section), e; p != e; ++p) {
          parts.push_back({std::stod((*p)[1]), std::stod((*p)[2])});
        }
        at = close + 2;
      } else {
        EXPECT_EQ(grading[at], '1') << grading;
        parts.push_back({1.0, 1.0});
        ++at;
      }
      double length = 0.0, cells = 0.0;
      for (const auto& part : parts) length += part[0], cells += part[1];
      std::vector<double>& faces = h.faces[static_cast<std::size_t>(axis)];
      faces.push_back(0.0);
      double start = 0.0;
      for (const auto& part : parts) {
        const long n = std::lround(part[1] / cells * h.n[static_cast<std::size_t>(axis)]);
        for (long c = 1; c <= n; ++c) faces.push_back(start + part[0] / length * static_cast<double>(c) / n);
        start += part[0] / length;
      }
      EXPECT_EQ(static_cast<int>(faces.size()) - 1, h.n[static_cast<std::size_t>(axis)]) << grading;
    }
    d.hexes.push_back(h);
  }
  const std::string boundary = text.substr(text.find("boundary"));
  const std::regex patch(R"((\w+)\s*\{\s*type (\w+);\s*faces\s*\(([^;]*?)\);)");
  const std::regex face(R"(\((\d+) (\d+) (\d+) (\d+)\))");
  for (std::sregex_iterator it(boundary.begin(), boundary.end(), patch), end; it != end; ++it) {
    const std::string name = (*it)[1], faces = (*it)[3];
    d.patch_types[name] = (*it)[2];
    for (std::sregex_iterator f(faces.begin(), faces.end(), face); f != end; ++f) {
      d.patches[name].push_back({std::stoi((*f)[1]), std::stoi((*f)[2]), std::stoi((*f)[3]), std::stoi((*f)[4])});
    }
  }
  return d;
}

TEST(BlockMeshDict, OneBlockPerRectangleWithConformingCellsAndTheDiesArea) {
  // Every shipped study: as many hexes as rectangles, cell counts
  // max(1, round(length / cell_size)), equal counts across shared faces, and
  // the blocks' areas summing to the outline's.
  for (const char* name : {"ci-small", "thesis-model1", "thesis-model2"}) {
    const Study s = study(name);
    const double h = s.cfd.cell_size;
    const ParsedDict d = parse_dict(block_mesh_dict(plan_block_mesh(s.die.outline, h, 0.0)));
    ASSERT_EQ(d.hexes.size(), s.die.outline.rectangles().size()) << name;
    double area = 0.0;
    std::map<std::pair<int, int>, int> cells_on_edge;  // vertex pair -> cells along it
    for (const auto& hex : d.hexes) {
      const auto& p0 = d.vertices[hex.v[0]];
      const auto& p2 = d.vertices[hex.v[2]];
      const double w = p2[0] - p0[0], t = p2[1] - p0[1];
      area += w * t;
      EXPECT_EQ(hex.n[0], std::max(1L, std::lround(w / h))) << name;
      EXPECT_EQ(hex.n[1], std::max(1L, std::lround(t / h))) << name;
      EXPECT_EQ(hex.n[2], 1) << name;
      // Edges 0-1 and 3-2 run along x, 0-3 and 1-2 along y; a shared edge must get one count.
      const std::pair<int, int> edges[] = {{hex.v[0], hex.v[1]}, {hex.v[3], hex.v[2]}, {hex.v[0], hex.v[3]}, {hex.v[1], hex.v[2]}};
      const int counts[] = {hex.n[0], hex.n[0], hex.n[1], hex.n[1]};
      for (int e = 0; e < 4; ++e) {
        auto [it, added] = cells_on_edge.emplace(edges[e], counts[e]);
        EXPECT_EQ(it->second, counts[e]) << name << ": blocks disagree on the cells along an edge";
      }
    }
    EXPECT_NEAR(area, s.die.outline.area(), 1e-12 * s.die.outline.area()) << name;
  }
}

TEST(BlockMeshDict, PatchesCoverTheOutlineEdgesByKind) {
  // The faces of walls, atmosphere and vent add up to the lengths of the
  // outline's edges of that kind; front and back are empty, two per block.
  for (const char* name : {"ci-small", "thesis-model1", "thesis-model2"}) {
    const Study s = study(name);
    const ParsedDict d = parse_dict(block_mesh_dict(plan_block_mesh(s.die.outline, s.cfd.cell_size, 0.0)));
    std::map<std::string, double> expected;
    for (const auto& e : s.die.outline.edges()) expected[patch_name(e.kind)] += e.length();
    for (const auto& [patch, length] : expected) {
      double total = 0.0;
      for (const auto& f : d.patches.at(patch)) {
        const auto &a = d.vertices[f[0]], &b = d.vertices[f[2]];  // opposite corners
        total += std::hypot(b[0] - a[0], b[1] - a[1]);
      }
      EXPECT_NEAR(total, length, 1e-12) << name << " patch " << patch;
    }
    EXPECT_EQ(d.patch_types.at("walls"), "wall");
    EXPECT_EQ(d.patch_types.at("atmosphere"), "patch");
    EXPECT_EQ(d.patch_types.at("frontAndBack"), "empty");
    EXPECT_EQ(d.patches.at("frontAndBack").size(), 2 * d.hexes.size()) << name;
  }
}

TEST(BlockMeshDict, ThreeDimensionalDieIsExtrudedWithWallsFrontAndBack) {
  // depth > 0: whole cells through the depth and no empty patch.
  Study s = study("ci-small");
  const BlockMesh mesh = plan_block_mesh(s.die.outline, 0.01, 0.05);
  EXPECT_EQ(mesh.z_cells, 5);
  EXPECT_EQ(mesh.patches.count("frontAndBack"), 0u);
  EXPECT_EQ(mesh.cell_count(), 432L * 5);
}

// The models' table has one row per study model (geometry/cfd_models.hpp), in its order.
TEST(CfdModels, EachStudyModelHasItsRowInTheStudysOrder) {
  const std::vector<std::string> keywords = model_keywords<CfdModelSettings>();
  std::vector<std::string> rows;
  for (const Model& m : models()) rows.push_back(m.name);
  EXPECT_EQ(rows, keywords);
  EXPECT_EQ(find_model("kinetic").solver, "twoPhaseEulerFoam");
  EXPECT_THROW(find_model("dpm"), std::invalid_argument);
}

TEST(CaseWriter, APeriodic3dStudyGetsThe2dCaseAndAWalledOneThe3dCase) {
  // thesis-3d's slice is periodic: no front or back walls, so the 2D case (one
  // cell thick, front and back empty). The same die with front_back = walls:
  // the outline extruded by its depth (40 mm: 4 layers of 10 mm), the front and
  // back faces walls like the outline's, no empty patch. Both hold the DEM's
  // mass over the die's depth (kg), so the two cases' start masses are equal.
  Study periodic = study("thesis-3d");
  ASSERT_TRUE(periodic.die.periodic_depth);
  Study walled = periodic;
  walled.die.periodic_depth = false;
  const fs::path dir = fs::temp_directory_path() / "diefill-case-depth-test";
  fs::remove_all(dir);
  const double solid = dem::generated_solid_area(periodic);
  const CaseInfo slice = write_case(periodic, "interfoam", dir / "periodic", {1, solid});
  const CaseInfo extruded = write_case(walled, "interfoam", dir / "walls", {1, solid});
  const ParsedDict d2 = parse_dict(read(dir / "periodic/system/blockMeshDict"));
  const ParsedDict d3 = parse_dict(read(dir / "walls/system/blockMeshDict"));

  EXPECT_EQ(d2.patch_types.at("frontAndBack"), "empty");
  EXPECT_EQ(d2.patches.at("frontAndBack").size(), 2 * d2.hexes.size());
  EXPECT_NEAR(slice.thickness, periodic.cfd.cell_size, 1e-12);
  for (const auto& h : d2.hexes) EXPECT_EQ(h.n[2], 1);
  EXPECT_EQ(d3.patch_types.count("frontAndBack"), 0u);
  EXPECT_NEAR(extruded.thickness, 0.04, 1e-12);
  for (const auto& h : d3.hexes) EXPECT_EQ(h.n[2], 4);
  EXPECT_EQ(extruded.cells, 4 * slice.cells);
  // The 3D walls: the 2D case's walls (their sides) and two faces per block.
  EXPECT_EQ(d3.patches.at("walls").size(), d2.patches.at("walls").size() + 2 * d3.hexes.size());

  const nlohmann::json j2 = nlohmann::json::parse(read(dir / "periodic/diefill-case.json"));
  const nlohmann::json j3 = nlohmann::json::parse(read(dir / "walls/diefill-case.json"));
  EXPECT_TRUE(j2.at("two_d").get<bool>());
  EXPECT_FALSE(j3.at("two_d").get<bool>());
  EXPECT_EQ(j2.at("geometry"), "2D, a slice of the DEM's periodic depth");
  EXPECT_EQ(j3.at("geometry"), "3D, front and back walls");
  double dem_mass = 0.0;
  for (double m : dem::generate_particles_3d(periodic).mass) dem_mass += m;
  EXPECT_NEAR(slice.start_mass / dem_mass, 1.0, 0.01);
  EXPECT_NEAR(extruded.start_mass / dem_mass, 1.0, 0.01);
  fs::remove_all(dir);
}

TEST(CaseWriter, WritesAnOrdinaryCaseThatRecordsItsStudy) {
  // Every file of a tutorial-style case, no placeholder left, the resolved
  // study inside that loads back to the same study, and the study's times.
  const Study s = study("ci-small");
  const fs::path dir = fs::temp_directory_path() / "diefill-case-writer-test";
  fs::remove_all(dir);
  for (const Model& m : models()) {
    const CaseInfo info = write_case(s, m.name, dir / m.name, {2});
    for (const char* f : {"Allrun", "Allclean", "case.foam", "diefill-study.toml", "diefill-case.json", "constant/g",
                          "system/blockMeshDict", "system/controlDict", "system/fvSchemes", "system/fvSolution",
                          "system/setFieldsDict", "system/decomposeParDict"}) {
      EXPECT_TRUE(fs::exists(info.dir / f)) << m.name << ": " << f;
    }
    EXPECT_TRUE(fs::exists(info.dir / "0.orig" / m.powder_field)) << m.name;
    EXPECT_NE(fs::status(info.dir / "Allrun").permissions() & fs::perms::owner_exec, fs::perms::none);
    for (const auto& entry : fs::recursive_directory_iterator(info.dir)) {
      if (entry.is_regular_file()) {
        EXPECT_FALSE(std::regex_search(read(entry.path()), std::regex("@[a-z_]+@"))) << entry.path();
      }
    }
    EXPECT_EQ(parse_study(read(info.dir / "diefill-study.toml"), "case.toml"), s) << m.name;
    const std::string control = read(info.dir / "system/controlDict");
    EXPECT_NE(control.find("application     " + m.solver + ";"), std::string::npos);
    const double end = m.name == "mixing" ? s.cfd.model<MixingModel>().end_time : s.cfd.end_time;
    EXPECT_NE(control.find(fmt::format("endTime         {};", end)), std::string::npos) << control;
    // The start column's boxes span the fill region's width, 0 to 0.12 m; the
    // heavy gas fills the whole region (0 0.16)-(0.12 0.37).
    const std::string fields = read(info.dir / "system/setFieldsDict");
    std::smatch box;
    ASSERT_TRUE(std::regex_search(fields, box, std::regex(R"(box \(0 ([0-9.e-]+) -1e3\) \(0.12 ([0-9.e-]+) 1e3\);)"))) << fields;
    if (m.name == "mixing") {
      EXPECT_EQ(std::stod(box[1]), 0.16);
      EXPECT_EQ(std::stod(box[2]), 0.37);
    }
    EXPECT_NE(read(info.dir / "Allrun").find("runParallel"), std::string::npos);
    EXPECT_EQ(read_case_info(info.dir).powder_field, m.powder_field);
  }
  // The interfoam powder: bulk density, kinematic viscosity.
  const std::string transport = read(dir / "interfoam/constant/transportProperties");
  EXPECT_NE(transport.find(fmt::format("rho             {};", 7800.0 * 0.83)), std::string::npos) << transport;
  // The kinetic particles: diameter 2 * mean radius (4.5 mm), alphaMax.
  EXPECT_NE(read(dir / "kinetic/constant/phaseProperties").find("d               0.009;"), std::string::npos);
  EXPECT_NE(read(dir / "kinetic/constant/turbulenceProperties.particles").find("JohnsonJacksonSchaeffer"), std::string::npos);
  fs::remove_all(dir);
}

TEST(CaseWriter, HerschelBulkleyCoefficientsAreKinematic) {
  // tau0 and k are divided by the powder's bulk density.
  const Study s = parse_study(to_toml(study("ci-small")), "hb.toml",
                              {Override::parse("cfd.rheology=herschel_bulkley"), Override::parse("cfd.yield_stress=64.74")});
  const fs::path dir = fs::temp_directory_path() / "diefill-hb-test";
  write_case(s, "interfoam", dir);
  const std::string transport = read(dir / "constant/transportProperties");
  EXPECT_NE(transport.find("transportModel  HerschelBulkley;"), std::string::npos);
  EXPECT_NE(transport.find(fmt::format("tau0            {:.12g};", 64.74 / 6474.0)), std::string::npos) << transport;
  fs::remove_all(dir);
}

TEST(CaseWriter, RefusesToOverwriteAFolderItDidNotWrite) {
  const fs::path dir = fs::temp_directory_path() / "diefill-not-a-case";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "precious.txt") << "keep me";
  EXPECT_THROW(write_case(study("ci-small"), "interfoam", dir), std::runtime_error);
  EXPECT_TRUE(fs::exists(dir / "precious.txt"));
  EXPECT_THROW(write_case(study("ci-small"), "vof", dir / "x"), std::invalid_argument);
  fs::remove_all(dir);
}

// The powder mass setFields will give a case: each boxToCell's powder
// fraction times the area of the mesh cells whose centre lies in its box,
// cells read from the blockMeshDict's hexes (uniform cells per hex), times the
// phase density. Independent of the planner: it reads only the written files.
// A snappyHexMesh case's blockMeshDict is the background box: only its cells whose
// centre lies inside the die are meshed (snappy_mesh.hpp), so only those count.
double case_start_mass(const fs::path& dir, const std::string& powder_field, double phase_density, double depth,
                       const geometry::Outline& outline) {
  const ParsedDict mesh = parse_dict(read(dir / "system/blockMeshDict"));
  const std::string fields = read(dir / "system/setFieldsDict");
  const std::regex region(R"(box \(([-0-9.e]+) ([-0-9.e]+) -1e3\) \(([-0-9.e]+) ([-0-9.e]+) 1e3\);\s*fieldValues\s*\(([^)]*)\))");
  const std::regex value("volScalarFieldValue " + std::regex_replace(powder_field, std::regex("\\."), "\\.") +
                         R"( ([-0-9.e]+))");
  double mass = 0.0;
  for (std::sregex_iterator it(fields.begin(), fields.end(), region), end; it != end; ++it) {
    const double x0 = std::stod((*it)[1]), y0 = std::stod((*it)[2]), x1 = std::stod((*it)[3]), y1 = std::stod((*it)[4]);
    const std::string values = (*it)[5];
    std::smatch alpha;
    if (!std::regex_search(values, alpha, value)) continue;
    for (const ParsedDict::Hex& h : mesh.hexes) {
      const auto& lo = mesh.vertices[static_cast<size_t>(h.v[0])];
      const auto& hi = mesh.vertices[static_cast<size_t>(h.v[2])];
      const auto x = [&](std::size_t i) { return lo[0] + h.faces[0][i] * (hi[0] - lo[0]); };
      const auto y = [&](std::size_t j) { return lo[1] + h.faces[1][j] * (hi[1] - lo[1]); };
      for (std::size_t i = 0; i + 1 < h.faces[0].size(); ++i) {
        for (std::size_t j = 0; j + 1 < h.faces[1].size(); ++j) {
          const double cx = 0.5 * (x(i) + x(i + 1)), cy = 0.5 * (y(j) + y(j + 1));
          if (cx >= x0 && cx <= x1 && cy >= y0 && cy <= y1 && outline.contains({cx, cy})) {
            mass += std::stod(alpha[1]) * (x(i + 1) - x(i)) * (y(j + 1) - y(j));
          }
        }
      }
    }
  }
  return mass * phase_density * depth;
}

TEST(StartMass, EveryPowderModelOfEveryShippedStudyStartsWithTheDemsMass) {
  // The DEM's mass: the particles it generates. 1 %: the issue's bound; the
  // planner fills to round-off, so any slip of a row or a box shows.
  const fs::path dir = fs::temp_directory_path() / "diefill-start-mass-test";
  for (const auto& entry : fs::directory_iterator(test::kSource / "studies")) {
    const Study s = load_study(entry.path());
    double dem_mass = 0.0;
    if (s.die.is_3d()) {
      for (double m : dem::generate_particles_3d(s).mass) dem_mass += m;
    } else {
      for (double m : dem::generate_particles(s).mass) dem_mass += m;
    }
    for (const Model& m : models()) {
      if (m.name == "mixing") continue;  // a heavy gas, not the powder
      // A study that names its models (hopper-discharge: the heavy fluid only) starts those.
      if (std::find(s.cfd.models.begin(), s.cfd.models.end(), m.name) == s.cfd.models.end()) continue;
      fs::remove_all(dir);
      const CaseInfo info = write_case(s, m.name, dir, {1, dem::generated_solid_area(s)});
      const double depth = s.die.is_3d() ? s.die.depth : 1.0;
      const double mass = case_start_mass(dir, m.powder_field, info.powder_density, depth, s.die.outline);
      EXPECT_NEAR(mass / dem_mass, 1.0, 0.01) << s.name << " " << m.name;
      EXPECT_NEAR(info.start_mass / dem_mass, 1.0, 0.01) << s.name << " " << m.name;
    }
  }
  fs::remove_all(dir);
}

TEST(SnappyCase, ASlantedDieGetsTheSnappyRouteWithBlockMeshsPatchNames) {
  // tapered-die's slanted walls: the background box, the die's STL with one
  // solid per patch (named as blockMesh names them), the snappyHexMesh,
  // extrudeMesh and createPatch dictionaries, and Allrun running them; a
  // rectilinear study (ci-small) gets none of them.
  const fs::path dir = fs::temp_directory_path() / "diefill-snappy-case-test";
  fs::remove_all(dir);
  const Study s = study("tapered-die");
  ASSERT_FALSE(s.die.outline.is_rectilinear());
  const CaseInfo info = write_case(s, "interfoam", dir / "tapered");
  for (const char* f : {"system/blockMeshDict", "constant/triSurface/die.stl", "system/snappyHexMeshDict",
                        "system/extrudeMeshDict", "system/createPatchDict", "system/renumberMeshDict"}) {
    EXPECT_TRUE(fs::exists(info.dir / f)) << f;
  }
  EXPECT_TRUE(info.snapped);
  EXPECT_TRUE(read_case_info(info.dir).snapped);
  EXPECT_EQ(parse_study(read(info.dir / "diefill-study.toml"), "case.toml"), s);  // the slanted outline prints and loads back
  const std::string stl = read(info.dir / "constant/triSurface/die.stl");
  // Two triangles per edge: 6 walls, 1 vent, 1 open edge.
  for (const auto& [name, edges] : std::map<std::string, int>{{"walls", 6}, {"vent", 1}, {"atmosphere", 1}}) {
    const size_t begin = stl.find("solid " + name + "\n"), end = stl.find("endsolid " + name + "\n");
    ASSERT_NE(begin, std::string::npos) << name;
    const std::string solid = stl.substr(begin, end - begin);
    size_t facets = 0;
    for (size_t at = solid.find("facet normal"); at != std::string::npos; at = solid.find("facet normal", at + 1)) ++facets;
    EXPECT_EQ(facets, 2u * edges) << name;
  }
  // The open top's normal points out of the die (+y).
  EXPECT_NE(stl.find("solid atmosphere\n  facet normal 0 1 0"), std::string::npos) << stl.substr(stl.find("solid atmosphere"), 200);
  const std::string snappy = read(info.dir / "system/snappyHexMeshDict");
  for (const char* patch : {"walls { level (0 0); patchInfo { type wall; } }", "vent { level (0 0); patchInfo { type patch; } }",
                            "atmosphere { level (0 0); patchInfo { type patch; } }", "snap            true;", "addLayers       false;",
                            "nSmoothPatch 0;", "nSolveIter 0;"}) {
    EXPECT_NE(snappy.find(patch), std::string::npos) << patch;
  }
  EXPECT_NE(read(info.dir / "system/createPatchDict").find("name frontAndBack;"), std::string::npos);
  EXPECT_NE(read(info.dir / "system/createPatchDict").find("type empty;"), std::string::npos);
  const std::string allrun = read(info.dir / "Allrun");
  EXPECT_NE(allrun.find("runApplication blockMesh\nrunApplication snappyHexMesh -overwrite\nrunApplication extrudeMesh\n"
                        "# snappyHexMesh's refinement records, sized for the slab, not the extruded mesh.\n"
                        "rm -f constant/polyMesh/cellLevel constant/polyMesh/pointLevel "
                        "constant/polyMesh/level0Edge constant/polyMesh/surfaceIndex\n"
                        "runApplication createPatch -overwrite\n"),
            std::string::npos)
      << allrun;
  EXPECT_NE(allrun.find("    runApplication renumberMesh -overwrite -dict system/renumberMeshDict\nelse\n"), std::string::npos)
      << allrun;
  EXPECT_NE(read(info.dir / "system/renumberMeshDict").find("method          manual;"), std::string::npos);
  EXPECT_NE(allrun.find("fi\nrunApplication checkMesh"),
            std::string::npos)
      << allrun;
  // 3D: the same one-cell slab snapped, then extruded to the depth's cells,
  // its front and back moved into the walls patch.
  Study deep = s;
  deep.die.depth = 0.03;
  const CaseInfo info_3d = write_case(deep, "interfoam", dir / "tapered-3d");
  EXPECT_EQ(info_3d.cells, 3 * info.cells);
  const std::string background_3d = read(info_3d.dir / "system/blockMeshDict");
  EXPECT_NE(background_3d.find(" 0.01)\n"), std::string::npos) << "the background is not one cell (0.01 m) thick";
  EXPECT_EQ(background_3d.find(" 0.03)\n"), std::string::npos) << background_3d;
  const std::string extrude = read(info_3d.dir / "system/extrudeMeshDict");
  EXPECT_NE(extrude.find("nLayers         3;"), std::string::npos) << extrude;
  EXPECT_NE(extrude.find("thickness   0.03;"), std::string::npos) << extrude;
  const std::string patches_3d = read(info_3d.dir / "system/createPatchDict");
  EXPECT_NE(patches_3d.find("name walls;"), std::string::npos) << patches_3d;
  EXPECT_NE(patches_3d.find("patches (front back);"), std::string::npos) << patches_3d;
  EXPECT_EQ(patches_3d.find("type empty;"), std::string::npos) << patches_3d;
  EXPECT_NE(read(info_3d.dir / "Allrun").find("runApplication extrudeMesh\n"), std::string::npos);
  // The surface spans the extruded mesh's thickness and a cell more each side (z -0.01 to 0.04).
  const std::string stl_3d = read(info_3d.dir / "constant/triSurface/die.stl");
  EXPECT_NE(stl_3d.find(" 0.04\n"), std::string::npos) << stl_3d.substr(0, 400);
  EXPECT_NE(stl_3d.find(" -0.01\n"), std::string::npos) << stl_3d.substr(0, 400);
  const CaseInfo box = write_case(study("ci-small"), "interfoam", dir / "rectilinear");
  EXPECT_FALSE(box.snapped);
  for (const char* f : {"constant/triSurface", "system/snappyHexMeshDict", "system/extrudeMeshDict", "system/createPatchDict",
                        "system/renumberMeshDict"}) {
    EXPECT_FALSE(fs::exists(box.dir / f)) << f;
  }
  EXPECT_NE(read(box.dir / "Allrun").find("\nrunApplication blockMesh\nrunApplication checkMesh\n"), std::string::npos);
  fs::remove_all(dir);
}

TEST(SnappyCase, BackgroundCoversTheDieByACellAndLocationInMeshIsInside) {
  // The background box is the bounding box and one cell more on every side,
  // its cell faces through every axis-parallel edge's coordinates; locationInMesh
  // lies inside the die, a cell or more from its edges.
  const Study s = study("tapered-die");
  const SnappyMesh m = plan_snappy_mesh(s.die.outline, s.cfd.cell_size, 0.0);
  EXPECT_EQ(m.nz, 1);
  const geometry::Box bounds = s.die.outline.bounding_box();
  EXPECT_LT(m.background.min.x(), bounds.min.x());
  EXPECT_GT(m.background.max.y(), bounds.max.y());
  const auto on_a_face = [](const std::vector<double>& faces, double v) {
    return std::any_of(faces.begin(), faces.end(), [&](double f) { return std::abs(f - v) < 1e-12; });
  };
  for (const geometry::Edge& e : s.die.outline.edges()) {
    // A vertical edge's x, a horizontal one's y, and both ends of either, lie on cell faces.
    if (e.a.x() == e.b.x()) {
      EXPECT_TRUE(on_a_face(m.x_faces, e.a.x()) && on_a_face(m.y_faces, e.a.y()) && on_a_face(m.y_faces, e.b.y()))
          << "edge " << e.index;
    }
    if (e.a.y() == e.b.y()) {
      EXPECT_TRUE(on_a_face(m.y_faces, e.a.y()) && on_a_face(m.x_faces, e.a.x()) && on_a_face(m.x_faces, e.b.x()))
          << "edge " << e.index;
    }
  }
  // Cells of at most the size asked (each interval cut into whole cells of about it).
  for (const auto* faces : {&m.x_faces, &m.y_faces}) {
    for (std::size_t k = 0; k + 1 < faces->size(); ++k) {
      EXPECT_LT((*faces)[k + 1] - (*faces)[k], 1.5 * s.cfd.cell_size) << k;
      EXPECT_GT((*faces)[k + 1] - (*faces)[k], 0.0) << k;
    }
  }
  const geometry::Vec2 p(m.location_in_mesh.x(), m.location_in_mesh.y());
  EXPECT_TRUE(s.die.outline.contains(p));
  for (const geometry::Edge& e : s.die.outline.edges()) {
    EXPECT_GT(geometry::distance_to_segment(p, e.a, e.b), s.cfd.cell_size) << "edge " << e.index;
  }
  EXPECT_DOUBLE_EQ(m.location_in_mesh.z(), 0.5 * s.cfd.cell_size);
  // Every cell the start fill sees lies inside the die.
  for (const BlockMesh::Block& b : m.cells_inside.blocks) {
    const geometry::Vec2 c(0.5 * (m.cells_inside.x_breaks[b.i] + m.cells_inside.x_breaks[b.i + 1]),
                           0.5 * (m.cells_inside.y_breaks[b.j] + m.cells_inside.y_breaks[b.j + 1]));
    EXPECT_TRUE(s.die.outline.contains(c));
  }
}

// 0/C and 0/V of a mesh of the snappy plan's background cells (each cell its
// box, one cell thick), the cells whose centre lies in `grow` given `factor`
// times their volume: a snapped mesh whose cut cells differ from their boxes.
void write_plan_mesh_fields(const fs::path& dir, const SnappyMesh& m, const geometry::Box& grow, double factor) {
  fs::create_directories(dir / "0");
  std::string c = "internalField nonuniform List<vector> ", v = "internalField nonuniform List<scalar> ";
  std::string cs, vs;
  const double dz = m.z_max - m.z_min;
  for (const BlockMesh::Block& b : m.cells_inside.blocks) {
    const double x0 = m.x_faces[b.i], x1 = m.x_faces[b.i + 1], y0 = m.y_faces[b.j], y1 = m.y_faces[b.j + 1];
    const double x = 0.5 * (x0 + x1), y = 0.5 * (y0 + y1);
    const bool grown = x >= grow.min.x() && x <= grow.max.x() && y >= grow.min.y() && y <= grow.max.y();
    cs += fmt::format("({} {} {})\n", x, y, 0.5 * dz);
    vs += fmt::format("{}\n", (x1 - x0) * (y1 - y0) * dz * (grown ? factor : 1.0));
  }
  const size_t n = m.cells_inside.blocks.size();
  std::ofstream(dir / "0" / "C") << c << n << "\n(\n" << cs << ")\n;\n";
  std::ofstream(dir / "0" / "V") << v << n << "\n(\n" << vs << ")\n;\n";
}

TEST(StartRefit, ThePartialRowsShareFillsThePlannedSolidOnTheMeshsCells) {
  // tapered-die's kinetic start column on a mesh whose partial-row cells are
  // 10 % larger than their boxes: the full rows hold what they did, so the
  // partial row's share becomes the planned one / 1.1 and setFieldsDict's
  // values for that row (alpha.particles and alpha.air) follow; the solid on
  // the mesh is then the planned solid area (to round-off). A mesh whose
  // partial row is a tenth of its boxes would need a share over 1: kept.
  const fs::path dir = fs::temp_directory_path() / ("diefill-start-refit-test-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const Study s = study("tapered-die");
  const CaseInfo info = write_case(s, "kinetic", dir / "case");
  const nlohmann::json j = nlohmann::json::parse(read(info.dir / "diefill-case.json"));
  ASSERT_TRUE(j.contains("start_fill"));
  const nlohmann::json& record = j["start_fill"];
  const nlohmann::json* partial = nullptr;
  for (const auto& row : record["rows"]) {
    if (row["share"].get<double>() < 1.0) partial = &row;
  }
  ASSERT_NE(partial, nullptr);
  const std::vector<double> b = (*partial)["box"].get<std::vector<double>>();
  const double planned = (*partial)["share"].get<double>();
  const SnappyMesh m = plan_snappy_mesh(s.die.outline, s.cfd.cell_size, 0.0);
  const std::string before = read(info.dir / "system/setFieldsDict");

  write_plan_mesh_fields(info.dir, m, {{b[0], b[1]}, {b[2], b[3]}}, 1.1);
  const StartRefit refit = refit_start_fill(info.dir, info.thickness, record);
  EXPECT_TRUE(refit.changed) << refit.message;
  EXPECT_NEAR(refit.share, planned / 1.1, 1e-12);
  EXPECT_NEAR(refit.solid_area_after, record["solid_area"].get<double>(), 1e-12 * refit.solid_area_after);
  EXPECT_GT(refit.solid_area_before, refit.solid_area_after);
  const std::string after = read(info.dir / "system/setFieldsDict");
  for (const auto& v : record["values"]) {
    const double full = v["full"].get<double>(), empty = v["empty"].get<double>();
    const std::string line = fmt::format("volScalarFieldValue {} {}", v["field"].get<std::string>(),
                                         empty + refit.share * (full - empty));
    EXPECT_NE(after.find(line), std::string::npos) << line << "\n" << after;
  }
  EXPECT_EQ(record["values"].size(), 2u);  // alpha.particles and alpha.air
  EXPECT_NE(after.find("(refitted on the mesh's cells"), std::string::npos) << after;
  // Run again (a case run twice): refitted from the dictionary as written, to the same text.
  const StartRefit twice = refit_start_fill(info.dir, info.thickness, record);
  EXPECT_TRUE(twice.changed) << twice.message;
  EXPECT_EQ(read(info.dir / "system/setFieldsDict"), after);
  EXPECT_EQ(read(info.dir / "system/setFieldsDict.planned"), before);

  // Cells that hold the planned areas exactly: nothing to change.
  fs::remove_all(dir);
  const CaseInfo again = write_case(s, "kinetic", dir / "case");
  write_plan_mesh_fields(again.dir, m, {{b[0], b[1]}, {b[2], b[3]}}, 1.0);
  EXPECT_FALSE(refit_start_fill(again.dir, again.thickness, record).changed);
  EXPECT_EQ(read(again.dir / "system/setFieldsDict"), before);
  // A partial row a tenth of its boxes: the share it would need is over 1, kept, and said why.
  write_plan_mesh_fields(again.dir, m, {{b[0], b[1]}, {b[2], b[3]}}, 0.1);
  const StartRefit kept = refit_start_fill(again.dir, again.thickness, record);
  EXPECT_FALSE(kept.changed);
  EXPECT_NE(kept.message.find("outside (0, 1]"), std::string::npos) << kept.message;
  EXPECT_EQ(read(again.dir / "system/setFieldsDict"), before);
  // A rectilinear die's case has no record: blockMesh's cells are the plan's.
  EXPECT_FALSE(nlohmann::json::parse(read(write_case(study("ci-small"), "kinetic", dir / "box").dir / "diefill-case.json"))
                   .contains("start_fill"));
  fs::remove_all(dir);
}

TEST(MeshCheck, FailedChecksAreQuotedFromTheLog) {
  // checkMesh's own lines (v1912's output for a mesh graded 1:100000): the
  // "***" lines and the summary, and a passing log has none.
  const std::string failing =
      "Checking geometry...\n"
      "    Boundary openness (3.3e-17 -4.7e-18 1.1e-16) OK.\n"
      " ***High aspect ratio cells found, Max aspect ratio: 11002.47993, number of cells 40\n"
      "  <<Writing 40 cells with high aspect ratio to set highAspectRatioCells\n"
      "    Mesh non-orthogonality Max: 0 average: 0\n"
      "\nFailed 1 mesh checks.\n\nEnd\n";
  EXPECT_FALSE(mesh_ok(failing));
  EXPECT_EQ(failed_mesh_checks(failing),
            (std::vector<std::string>{"***High aspect ratio cells found, Max aspect ratio: 11002.47993, number of cells 40",
                                      "Failed 1 mesh checks."}));
  const std::string passing = "    Max skewness = 0.51 OK.\n    Coupled point location match (average 0) OK.\n\nMesh OK.\n";
  EXPECT_TRUE(mesh_ok(passing));
  EXPECT_TRUE(failed_mesh_checks(passing).empty());
}

// A die 0.1 m wide and 1 m tall, 0.01 m cells: rows of 0.001 m^2.
BlockMesh column_mesh() {
  const geometry::Outline outline({{0, 0}, {0.1, 0}, {0.1, 1.0}, {0, 1.0}},
                                  {geometry::EdgeKind::wall, geometry::EdgeKind::wall, geometry::EdgeKind::atmosphere,
                                   geometry::EdgeKind::wall});
  return plan_block_mesh(outline, 0.01, 0.0);
}

TEST(StartFill, FillsFromTheTopOfTheRegionWithOneRowHoldingAShare) {
  // 0.00125 m^2 of solid at fraction 0.5: 2.5 rows of 0.0005 m^2 each, below y = 0.8.
  const StartFill fill = plan_start_fill(column_mesh(), {{0, 0.5}, {0.1, 0.8}}, 0.00125, 0.5);
  ASSERT_EQ(fill.rows.size(), 3u);
  EXPECT_NEAR(fill.rows[0].box.max.y(), 0.8, 1e-12);
  EXPECT_NEAR(fill.rows[2].box.min.y(), 0.77, 1e-12);
  EXPECT_EQ(fill.rows[0].share, 1.0);
  EXPECT_NEAR(fill.rows[2].share, 0.5, 1e-12);
  EXPECT_NEAR(fill.rows[0].area, 0.001, 1e-15);
  EXPECT_NEAR(fill.solid_area, 0.00125, 1e-15);
}

TEST(StartFill, AColumnTallerThanTheRegionStandsOnItsFloorAndReachesAbove) {
  // 0.02 m^2 at 0.5 is 40 rows; the region [0.5, 0.8] holds 30, so the column stands on
  // y = 0.5 and reaches 0.9.
  const StartFill fill = plan_start_fill(column_mesh(), {{0, 0.5}, {0.1, 0.8}}, 0.02, 0.5);
  ASSERT_EQ(fill.rows.size(), 40u);
  EXPECT_NEAR(fill.rows.front().box.max.y(), 0.9, 1e-12);
  EXPECT_NEAR(fill.rows.back().box.min.y(), 0.5, 1e-12);
  // 0.03 m^2 is 60 rows; the die above 0.5 has 50: the column reaches the top, 1.0, and down to 0.4.
  const StartFill tall = plan_start_fill(column_mesh(), {{0, 0.5}, {0.1, 0.8}}, 0.03, 0.5);
  ASSERT_EQ(tall.rows.size(), 60u);
  EXPECT_NEAR(tall.rows.front().box.max.y(), 1.0, 1e-12);
  EXPECT_NEAR(tall.rows.back().box.min.y(), 0.4, 1e-12);
  // 0.06 m^2 would need 120 rows; the die has 100: refused.
  EXPECT_THROW(plan_start_fill(column_mesh(), {{0, 0.5}, {0.1, 0.8}}, 0.06, 0.5), std::runtime_error);
}

TEST(StartFill, OnlyCellsWhoseCentreLiesInTheRegionCount) {
  // x in [0.016, 0.05]: the centres 0.025, 0.035, 0.045 (0.015 and 0.055 are out), faces 0.02 to 0.05.
  const StartFill fill = plan_start_fill(column_mesh(), {{0.016, 0.5}, {0.05, 0.8}}, 0.0003, 1.0);
  ASSERT_EQ(fill.rows.size(), 1u);
  EXPECT_NEAR(fill.rows[0].box.min.x(), 0.02, 1e-12);
  EXPECT_NEAR(fill.rows[0].box.max.x(), 0.05, 1e-12);
  EXPECT_NEAR(fill.rows[0].area, 0.0003, 1e-15);
  EXPECT_NEAR(fill.rows[0].share, 1.0, 1e-12);
}

TEST(PowderMotion, ReadsTheRecordAcrossRestartsAndJudgesRest) {
  // Two start-time folders (a restart at 0.5 overlapping the first run's last
  // step, its record with the windowed column) and the stop's step written
  // twice: one increasing series, the latest value of each step kept; speeds
  // are square roots of what was written; without a windowed column the
  // instantaneous value stands in.
  const fs::path dir = fs::temp_directory_path() / "diefill-powder-motion-test";
  fs::remove_all(dir);
  fs::create_directories(dir / "postProcessing/powderMotion/0");
  fs::create_directories(dir / "postProcessing/powderMotion/0.5");
  std::ofstream(dir / "postProcessing/powderMotion/0/volFieldValue.dat")
      << "# Volume field value\n# Time weightedVolAverage(powderSpeed2)\n0.25 4\n0.5 1\n0.6 0.25\n";
  std::ofstream(dir / "postProcessing/powderMotion/0.5/volFieldValue.dat")
      << "0.6 0.16 0.2\n0.7 1e-6 4e-6\n0.7 1e-6 4e-6\n";
  const PowderMotion motion = read_powder_motion(dir);
  ASSERT_EQ(motion.time, (std::vector<double>{0.25, 0.5, 0.6, 0.7}));
  EXPECT_DOUBLE_EQ(motion.rms_speed[0], 2.0);
  EXPECT_DOUBLE_EQ(motion.windowed_rms_speed[0], 2.0);
  EXPECT_DOUBLE_EQ(motion.rms_speed[2], 0.4);
  EXPECT_DOUBLE_EQ(motion.rms_speed[3], 1e-3);
  EXPECT_DOUBLE_EQ(motion.windowed_rms_speed[3], 2e-3);

  CaseInfo info;
  info.end_time = 1.0;
  info.stop_at_rest = true;
  info.rest_speed = 0.005;
  info.rest_after = 0.3;
  RestState r = rest_state(info, motion);
  EXPECT_TRUE(r.known && r.at_rest && r.stopped_at_rest);
  EXPECT_DOUBLE_EQ(r.time, 0.7);
  info.rest_speed = 1.5e-3;  // the speed is below, its windowed value 2e-3 is not: still moving
  r = rest_state(info, motion);
  EXPECT_FALSE(r.at_rest || r.stopped_at_rest);
  info.rest_speed = 0.005;
  info.end_time = 0.7;  // the record ends at the cap: at rest there, but it did not stop early
  r = rest_state(info, motion);
  EXPECT_TRUE(r.at_rest);
  EXPECT_FALSE(r.stopped_at_rest);
  info.rest_after = 0.8;  // before the rest test starts nothing is at rest
  EXPECT_FALSE(rest_state(info, motion).at_rest);
  EXPECT_FALSE(rest_state(info, PowderMotion{}).known);

  std::ofstream(dir / "postProcessing/powderMotion/0.5/volFieldValue.dat") << "0.6 nan\n";
  EXPECT_THROW(read_powder_motion(dir), std::runtime_error);
  fs::remove_all(dir);
}

TEST(Templates, AnUnknownPlaceholderIsAnError) {
  EXPECT_EQ(render("endTime @end@; a@b", {{"end", "1"}}, "t"), "endTime 1; a@b");
  EXPECT_THROW(render("x @missing@", {}, "t"), std::logic_error);
}

TEST(SolverLog, ParsesTimeStepCourantAndNan) {
  SolverLogParser p;
  p.feed("Courant Number mean: 0.01 max: 0.25\nInterface Courant Number mean: 0 max: 0\ndeltaT = 0.00125\nTi");
  p.feed("me = 0.0125\n\nsmoothSolver:  Solving for Ux, Initial residual = 1, Final residual = 2e-09, No Iterations 1\n");
  EXPECT_DOUBLE_EQ(p.progress().time, 0.0125);
  EXPECT_DOUBLE_EQ(p.progress().delta_t, 0.00125);
  EXPECT_DOUBLE_EQ(p.progress().courant_max, 0.25);
  EXPECT_EQ(p.progress().steps, 1);
  EXPECT_FALSE(p.progress().not_a_number);
  p.feed("DICPCG:  Solving for p_rgh, Initial residual = nan, Final residual = nan, No Iterations 1000\nEnd\n");
  EXPECT_TRUE(p.progress().not_a_number);
  EXPECT_TRUE(p.progress().ended);
}

TEST(FieldFile, ReadsUniformAndNonuniformFields) {
  const fs::path dir = fs::temp_directory_path() / "diefill-field-test";
  fs::create_directories(dir);
  std::ofstream(dir / "a") << "FoamFile\n{\n    object a;\n}\ndimensions [0 0 0 0 0 0 0];\n\n"
                              "internalField   nonuniform List<scalar> \n3\n(\n0.5\n1e-3\n-2\n)\n;\n"
                              "boundaryField { w { type zeroGradient; } }\n";
  std::ofstream(dir / "u") << "internalField   uniform (1 2 3);\n";
  EXPECT_EQ(read_scalar_field(dir / "a"), (std::vector<double>{0.5, 1e-3, -2}));
  EXPECT_THROW(read_scalar_field(dir / "a", 4), std::runtime_error);
  const auto u = read_vector_field(dir / "u", 2);
  ASSERT_EQ(u.size(), 2u);
  EXPECT_EQ(u[1], (std::array<double, 3>{1, 2, 3}));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace diefill::cfd
