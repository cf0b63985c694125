// Physics and pipeline checks that need OpenFOAM (ctest label openfoam). Most
// read the ci-small cases that the fixture cfd.run_ci_small ran; each test is
// skipped, saying why, when OpenFOAM or those runs are missing.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "cfd_cases/case_writer.hpp"
#include "cfd_cases/field_file.hpp"
#include "cfd_cases/powder_motion.hpp"
#include "cfd_cases/runner.hpp"
#include "cfd_cases/snappy_mesh.hpp"
#include "cfd_test_support.hpp"
#include "geometry/segment.hpp"

namespace diefill::cfd {
namespace {

namespace fs = std::filesystem;
using test::kRuns;
using test::kSource;

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

#define REQUIRE_OPENFOAM()                                                                         \
  if (!openfoam_available()) GTEST_SKIP() << "OpenFOAM is not installed (" << openfoam_bashrc() \
                                          << " is missing); install Debian's openfoam package."

// A case the fixture ran, or skip.
#define REQUIRE_RUN(dir)                                                                            \
  REQUIRE_OPENFOAM();                                                                               \
  if (!fs::exists((dir) / "log.blockMesh"))                                                         \
  GTEST_SKIP() << (dir) << " was not run; run the fixture first: ctest -R cfd (it runs cfd.run_ci_small)"

// The powder's mass per unit depth (kg/m): sum of alpha * rho * V over the cells, over the thickness.
double powder_mass(const CaseInfo& info, const std::string& time) {
  return volume_integral(info.dir, time, info.powder_field) * info.powder_density / info.thickness;
}

// Writes the study's interfoam case into `dir` and runs it without progress output.
std::pair<CaseInfo, RunSummary> run_interfoam(const Study& s, const fs::path& dir) {
  const CaseInfo info = write_case(s, "interfoam", dir);
  RunOptions quiet;
  quiet.quiet = true;
  return {info, run_case(info, quiet)};
}

TEST(OpenFoamMesh, GeneratedMeshesPassCheckMeshAndHoldTheDiesArea) {
  // checkMesh says "Mesh OK." for every ci-small case, and the cell volumes
  // OpenFOAM computed (0/V), over the thickness, add up to the outline's area
  // (exact up to the 10 digits the fields are written with).
  const Study s = test::study("ci-small");
  for (const char* model : {"interfoam", "kinetic", "mixing"}) {
    const fs::path dir = kRuns / "serial" / model;
    REQUIRE_RUN(dir);
    EXPECT_NE(read(dir / "log.checkMesh").find("Mesh OK."), std::string::npos) << model;
    const CaseInfo info = read_case_info(dir);
    const std::vector<double> v = read_scalar_field(dir / "0" / "V");
    double area = 0.0;
    for (double x : v) area += x / info.thickness;
    EXPECT_EQ(static_cast<long>(v.size()), info.cells);
    EXPECT_NEAR(area, s.die.outline.area(), 1e-9 * s.die.outline.area()) << model;
  }
}

TEST(OpenFoamMesh, ThesisDiesMeshAndPassCheckMesh) {
  // The thesis dies at their own cell sizes: blockMesh, checkMesh, Mesh OK.
  REQUIRE_OPENFOAM();
  for (const char* name : {"thesis-model1", "thesis-model2"}) {
    const fs::path dir = fs::temp_directory_path() / "diefill-mesh-test" / name;
    const CaseInfo info = write_case(test::study(name), "interfoam", dir);
    run_tool(dir, {"blockMesh"}, "blockMesh");
    run_tool(dir, {"checkMesh"}, "checkMesh");
    EXPECT_NE(read(dir / "log.checkMesh").find("Mesh OK."), std::string::npos) << name;
    EXPECT_NE(read(dir / "log.checkMesh").find(fmt::format("cells:            {}", info.cells)), std::string::npos) << name;
  }
  fs::remove_all(fs::temp_directory_path() / "diefill-mesh-test");
}

// Patch name -> type, from a mesh's constant/polyMesh/boundary.
std::map<std::string, std::string> mesh_patches(const fs::path& dir) {
  const std::string boundary = read(dir / "constant/polyMesh/boundary");
  std::map<std::string, std::string> patches;
  const std::regex patch(R"((\w+)\s*\{\s*type\s+(\w+);)");
  for (std::sregex_iterator it(boundary.begin(), boundary.end(), patch), end; it != end; ++it) patches[(*it)[1]] = (*it)[2];
  return patches;
}

TEST(OpenFoamMesh, ASlantedDieMeshesWithBlockMeshsPatchesAndPassesCheckMesh) {
  // tapered-die through snappyHexMesh, extrudeMesh and createPatch: Mesh OK,
  // one cell thick, exactly the patches and types a blockMesh die has (walls,
  // atmosphere, vent, frontAndBack empty), and the cells castellation keeps:
  // the background's whose centre is inside, but for any its surface pinches
  // off (2 of 226 at the hopper's acute top corners).
  REQUIRE_OPENFOAM();
  const fs::path dir = fs::temp_directory_path() / "diefill-snappy-mesh-test";
  const CaseInfo info = write_case(test::study("tapered-die"), "interfoam", dir);
  run_tool(dir, {"blockMesh"}, "blockMesh");
  run_tool(dir, {"snappyHexMesh", "-overwrite"}, "snappyHexMesh");
  run_tool(dir, {"extrudeMesh"}, "extrudeMesh");
  run_tool(dir, {"createPatch", "-overwrite"}, "createPatch");
  run_tool(dir, {"checkMesh"}, "checkMesh");
  const std::string check = read(dir / "log.checkMesh");
  EXPECT_NE(check.find("Mesh OK."), std::string::npos) << check;
  EXPECT_EQ(mesh_patches(dir), (std::map<std::string, std::string>{
                                   {"walls", "wall"}, {"atmosphere", "patch"}, {"vent", "patch"}, {"frontAndBack", "empty"}}));
  std::smatch cells;
  ASSERT_TRUE(std::regex_search(check, cells, std::regex(R"(cells:\s+(\d+))")));
  EXPECT_LE(std::stol(cells[1]), info.cells);
  EXPECT_GE(std::stol(cells[1]), info.cells - 4);
  EXPECT_TRUE(std::regex_search(check, std::regex(R"(Overall domain bounding box \(\S+ \S+ 0\) \(\S+ \S+ 0.01\))")))
      << "not one cell (0 to 0.01 m) thick";
  // Snapped: the cells on the slanted walls are skewed, fewer than half of them,
  // and the order renumberMesh gets is a permutation that puts them on even
  // numbers; after it, every skewed cell is even, so the order is the identity
  // on the skewed cells' slots.
  const CellOrder order = skewed_cells_on_even_numbers(dir / "constant" / "polyMesh");
  const long n = std::stol(cells[1]);
  EXPECT_GT(order.skewed, 10);
  EXPECT_LE(order.skewed, n / 2);
  ASSERT_EQ(static_cast<long>(order.new_to_old.size()), n);
  std::vector<long> sorted = order.new_to_old;
  std::sort(sorted.begin(), sorted.end());
  for (long i = 0; i < n; ++i) ASSERT_EQ(sorted[static_cast<size_t>(i)], i);
  std::ofstream(dir / "constant" / "cellMap") << cell_map_file(order);
  run_tool(dir, {"renumberMesh", "-overwrite", "-dict", "system/renumberMeshDict"}, "renumberMesh");
  const CellOrder again = skewed_cells_on_even_numbers(dir / "constant" / "polyMesh");
  EXPECT_EQ(again.skewed, order.skewed);
  for (long k = 0; k < order.skewed; ++k) EXPECT_EQ(again.new_to_old[static_cast<size_t>(2 * k)], 2 * k);
  fs::remove_all(dir);
}

TEST(OpenFoamFailure, AMeshThatFailsCheckMeshIsReportedWithTheFailedChecks) {
  // hydrostatic's blockMeshDict graded 1:100000 in y: checkMesh exits 0 but
  // finds cells of aspect ratio ~1e4, and run_case's message quotes its "***"
  // line and its summary, and stops before setFields.
  REQUIRE_OPENFOAM();
  const fs::path dir = fs::temp_directory_path() / "diefill-failed-check";
  const CaseInfo info = write_case(load_study(kSource / "tests/cfd/hydrostatic.toml"), "interfoam", dir);
  std::string mesh = read(dir / "system/blockMeshDict");
  mesh = std::regex_replace(mesh, std::regex(R"(simpleGrading \(1 1 1\))"), "simpleGrading (1 100000 1)");
  std::ofstream(dir / "system/blockMeshDict") << mesh;
  RunOptions quiet;
  quiet.quiet = true;
  try {
    run_case(info, quiet);
    FAIL() << "a mesh that fails checkMesh ran";
  } catch (const CfdRunError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("checkMesh failed"), std::string::npos) << m;
    EXPECT_NE(m.find("***High aspect ratio cells found"), std::string::npos) << m;
    EXPECT_NE(m.find("Failed 1 mesh checks."), std::string::npos) << m;
  }
  EXPECT_FALSE(fs::exists(dir / "log.setFields"));
  fs::remove_all(dir);
}

TEST(OpenFoamPhysics, HeavyFluidAtRestHasHydrostaticPressure) {
  // A rectangular die half filled with the heavy fluid at rest: interFoam's p
  // (p_rgh + rho g h) at the bottom cells exceeds p at the top cells by the
  // weight of the columns between, rho_powder g (H - y_b) + rho_air g (y_t - H),
  // within 1% (the issue's tolerance; the interface lies on a cell face, so
  // the only error is the solver's: measured ~1e-4).
  REQUIRE_OPENFOAM();
  const Study s = load_study(kSource / "tests/cfd/hydrostatic.toml");
  const fs::path dir = fs::temp_directory_path() / "diefill-hydrostatic";
  const auto [info, run] = run_interfoam(s, dir);
  const auto centres = read_vector_field(dir / "0" / "C");
  const std::vector<double> p = read_scalar_field(dir / run.last_time / "p", centres.size());
  const std::vector<double> alpha = read_scalar_field(dir / run.last_time / "alpha.powder", centres.size());
  const double g = 9.81, H = 0.10, rho_powder = info.powder_density, rho_air = 1.0;
  double y_bottom = 1e9, y_top = -1e9;
  for (const auto& c : centres) {
    y_bottom = std::min(y_bottom, c[1]);
    y_top = std::max(y_top, c[1]);
  }
  double p_bottom = 0.0, p_top = 0.0;
  int n_bottom = 0, n_top = 0;
  for (size_t i = 0; i < centres.size(); ++i) {
    if (std::abs(centres[i][1] - y_bottom) < 1e-9) p_bottom += p[i], ++n_bottom;
    if (std::abs(centres[i][1] - y_top) < 1e-9) p_top += p[i], ++n_top;
  }
  p_bottom /= n_bottom;
  p_top /= n_top;
  const double expected = rho_powder * g * (H - y_bottom) + rho_air * g * (y_top - H);
  const double error = std::abs((p_bottom - p_top) - expected) / expected;
  RecordProperty("hydrostatic_relative_error", std::to_string(error));
  std::printf("hydrostatic: p_bottom - p_top = %.6g Pa, rho g h = %.6g Pa, relative error %.3g\n", p_bottom - p_top,
              expected, error);
  EXPECT_LT(error, 0.01);
  // And the fluid stayed at rest: the interface has not moved.
  double filled = 0.0;
  for (double a : alpha) filled += a;
  EXPECT_NEAR(filled, 100.0, 0.01);  // 10 x 10 cells below H
  fs::remove_all(dir);
}

// The hydrostatic check of a tapered die (hydrostatic-tapered.toml, meshed by
// snappyHexMesh): in each heavy-fluid cell more than a cell from the slanted
// walls, p less the top row's p is the weight of the columns above it,
// rho_powder g (H - y) + rho_air g (y_top - H), within 2 % (the issue's
// tolerance for a slanted die). The interface lies on a background cell face
// (y = 0.10); the snapped cells' reconstruction gives about 1.5e-3 (measured,
// 2D and 3D), where the blockMesh box gives 1e-4. Returns the cells checked.
int expect_tapered_hydrostatic(const Study& s, const fs::path& dir, const char* label) {
  const auto [info, run] = run_interfoam(s, dir);
  EXPECT_NE(read(dir / "log.checkMesh").find("Mesh OK."), std::string::npos);
  const auto centres = read_vector_field(dir / "0" / "C");
  const std::vector<double> p = read_scalar_field(dir / run.last_time / "p", centres.size());
  const double g = 9.81, H = 0.10, rho_powder = info.powder_density, rho_air = 1.0, cell = s.cfd.cell_size;
  double y_top = -1e9;
  for (const auto& c : centres) y_top = std::max(y_top, c[1]);
  double p_top = 0.0;
  int n_top = 0;
  for (size_t i = 0; i < centres.size(); ++i) {
    if (std::abs(centres[i][1] - y_top) < 1e-9) p_top += p[i], ++n_top;
  }
  p_top /= n_top;
  // Distance from a point to the die's slanted edges.
  auto from_slanted_walls = [&](const geometry::Vec2& q) {
    double d = INFINITY;
    for (const geometry::Edge& e : s.die.outline.edges()) {
      if (e.a.x() == e.b.x() || e.a.y() == e.b.y()) continue;
      d = std::min(d, geometry::distance_to_segment(q, e.a, e.b));
    }
    return d;
  };
  double worst = 0.0;
  geometry::Vec2 worst_at(0, 0);
  int checked = 0;
  for (size_t i = 0; i < centres.size(); ++i) {
    const geometry::Vec2 c(centres[i][0], centres[i][1]);
    if (c.y() > H || from_slanted_walls(c) < cell) continue;
    const double expected = rho_powder * g * (H - c.y()) + rho_air * g * (y_top - H);
    const double error = std::abs((p[i] - p_top) - expected) / expected;
    if (error > worst) worst = error, worst_at = c;
    ++checked;
  }
  std::printf("hydrostatic, %s: %d heavy-fluid cells a cell or more from the slanted walls, max relative error "
              "%.3g at (%.4g, %.4g) m\n",
              label, checked, worst, worst_at.x(), worst_at.y());
  EXPECT_LT(worst, 0.02) << label;
  ::testing::Test::RecordProperty(std::string("hydrostatic_max_relative_error_") + label, std::to_string(worst));
  return checked;
}

TEST(OpenFoamPhysics, HeavyFluidAtRestInATaperedDieHasHydrostaticPressure) {
  REQUIRE_OPENFOAM();
  const Study s = load_study(kSource / "tests/cfd/hydrostatic-tapered.toml");
  ASSERT_FALSE(s.die.outline.is_rectilinear());
  const fs::path dir = fs::temp_directory_path() / "diefill-hydrostatic-tapered";
  EXPECT_GT(expect_tapered_hydrostatic(s, dir, "tapered"), 20);  // 10 rows of 4 or more such cells
  fs::remove_all(dir);
}

TEST(OpenFoamPhysics, HeavyFluidAtRestInA3DTaperedDieHasHydrostaticPressure) {
  // The same die extruded to 0.02 m between front and back walls: the 2D
  // mesh's back patch extruded to two cells (extrudeMesh), front and back in
  // the walls patch. The mesh is the 2D one twice over: a slanted wall is one
  // plane through the depth, z spans exactly [0, depth], and the hydrostatic
  // pressure holds to the same 2 % in twice the cells.
  REQUIRE_OPENFOAM();
  Study s = load_study(kSource / "tests/cfd/hydrostatic-tapered.toml");
  s.die.depth = 0.02;
  const fs::path dir = fs::temp_directory_path() / "diefill-hydrostatic-tapered-3d";
  EXPECT_GT(expect_tapered_hydrostatic(s, dir, "tapered_3d"), 40);  // the 2D case's cells, two deep
  const std::string check = read(dir / "log.checkMesh");
  EXPECT_TRUE(std::regex_search(check, std::regex(R"(Overall domain bounding box \(\S+ \S+ 0\) \(\S+ \S+ 0.02\))")))
      << "not exactly z in [0, 0.02]: " << check;
  EXPECT_TRUE(std::regex_search(check, std::regex(R"(Mesh has 3 geometric \(non-empty/wedge\) directions)")));
  EXPECT_EQ(mesh_patches(dir), (std::map<std::string, std::string>{{"walls", "wall"}, {"atmosphere", "patch"}}));
  // Every cell's front and back faces lie on z = 0, 0.01 or 0.02: no point
  // moved through the thickness.
  const std::string points = read(dir / "constant" / "polyMesh" / "points");
  const std::regex point(R"(\((\S+) (\S+) (\S+)\))");
  int off_plane = 0, n_points = 0;
  for (std::sregex_iterator it(points.begin(), points.end(), point), end; it != end; ++it, ++n_points) {
    const double z = std::stod((*it)[3]);
    if (std::min({std::abs(z), std::abs(z - 0.01), std::abs(z - 0.02)}) > 1e-9) ++off_plane;
  }
  EXPECT_GT(n_points, 100);
  EXPECT_EQ(off_plane, 0);
  const CaseInfo info = read_case_info(dir);
  const std::vector<double> v = read_scalar_field(dir / "0" / "V");
  double volume = 0.0;
  for (double x : v) volume += x;
  // The snapped slanted walls are planes on the outline: the cells fill the
  // die's volume (castellation drops no cell here; checked in 2D to 1e-3).
  EXPECT_NEAR(volume, s.die.outline.area() * 0.02, 1e-3 * s.die.outline.area() * 0.02);
  EXPECT_EQ(static_cast<long>(v.size()), info.cells);
  // snappyHexMesh's refinement records (sized for the one-cell slab) are gone.
  for (const char* stale : kSnappyRefinementFiles) EXPECT_FALSE(fs::exists(dir / "constant" / "polyMesh" / stale)) << stale;
  fs::remove_all(dir);
}

// The powder's rms speed at a written time from its fields alone:
// sqrt(sum alpha |U|^2 V / sum alpha V), independent of the powderMotion record.
double rms_speed_from_fields(const CaseInfo& info, const std::string& time, const std::string& velocity) {
  const std::vector<double> v = read_scalar_field(info.dir / "0" / "V");
  const std::vector<double> alpha = read_scalar_field(info.dir / time / info.powder_field, v.size());
  const auto u = read_vector_field(info.dir / time / velocity, v.size());
  double sum = 0.0, weight = 0.0;
  for (size_t i = 0; i < v.size(); ++i) {
    sum += alpha[i] * (u[i][0] * u[i][0] + u[i][1] * u[i][1] + u[i][2] * u[i][2]) * v[i];
    weight += alpha[i] * v[i];
  }
  return std::sqrt(sum / weight);
}

TEST(OpenFoamRest, ABlockThatFallsAndSpreadsStopsAtRestBeforeTheCap) {
  // A viscous block falls 5 cm and spreads over the floor: the run ends at rest
  // (runTimeControl on the windowed speed) before end_time 4 s, after it has
  // fallen (rest_after) and writes that time; the record's windowed rms speed
  // is then below the rest speed (the DEM's, 3.0 mm/s for these radii), and the
  // rms speed computed from the written fields agrees with the record's (1 %:
  // the 10 digits written, and the same average). A stop at t = 0 or at the
  // first impact fails: the block moves at over 0.4 m/s there (measured).
  REQUIRE_OPENFOAM();
  const Study s = load_study(kSource / "tests/cfd/settle.toml");
  const fs::path dir = fs::temp_directory_path() / "diefill-settle";
  const auto [info, run] = run_interfoam(s, dir);
  const double stop = std::stod(run.last_time);
  EXPECT_LT(stop, s.cfd.end_time);
  EXPECT_GE(stop, info.rest_after);
  const PowderMotion motion = read_powder_motion(dir);
  const RestState state = rest_state(info, motion);
  EXPECT_TRUE(state.stopped_at_rest);
  EXPECT_NEAR(state.time, stop, 1e-9);
  EXPECT_LT(state.windowed_rms_speed, s.cfd_rest_speed());
  const double peak = *std::max_element(motion.rms_speed.begin(), motion.rms_speed.end());
  EXPECT_GT(peak, 100.0 * s.cfd_rest_speed());  // it did fall
  const double speed = rms_speed_from_fields(info, run.last_time, "U");
  std::printf("settle: stopped at %s s, rms speed %.3g m/s (record %.3g, windowed %.3g), rest below %.3g, peak %.3g\n",
              run.last_time.c_str(), speed, state.rms_speed, state.windowed_rms_speed, s.cfd_rest_speed(), peak);
  EXPECT_NEAR(speed, state.rms_speed, 0.01 * state.rms_speed + 1e-12);
  fs::remove_all(dir);
}

TEST(OpenFoamRest, TheRecordOfTheCiSmallRunsAgreesWithTheirFields) {
  // For each ci-small powder run (both were still moving at the 1 s cap when
  // measured: kinetic 0.015 m/s, interfoam 0.23 m/s, against 0.003): the
  // record's last time is the last written time, its rms speed agrees with the
  // one from the written fields (1 %), "at rest" means its windowed value is
  // below the rest speed, and "stopped at rest" means the run ended before end_time.
  for (const auto& [model, velocity] : {std::pair{"interfoam", "U"}, std::pair{"kinetic", "U.particles"}}) {
    const fs::path dir = kRuns / "serial" / model;
    REQUIRE_RUN(dir);
    const CaseInfo info = read_case_info(dir);
    const RestState state = rest_state(info, read_powder_motion(dir));
    ASSERT_TRUE(state.known) << model;
    const std::string last = time_folders(dir).back();
    const double speed = rms_speed_from_fields(info, last, velocity);
    std::printf("%s: record ends at %g s, rms speed %.3g m/s (fields %.3g), at rest %d, stopped at rest %d\n", model,
                state.time, state.rms_speed, speed, state.at_rest, state.stopped_at_rest);
    EXPECT_NEAR(state.time, std::stod(last), 1e-9) << model;
    EXPECT_NEAR(speed, state.rms_speed, 0.01 * speed) << model;
    EXPECT_EQ(state.at_rest, state.windowed_rms_speed < info.rest_speed && state.time >= info.rest_after) << model;
    EXPECT_EQ(state.stopped_at_rest, state.at_rest && std::stod(last) < info.end_time * (1.0 - 1e-9)) << model;
  }
}

void expect_mass_conserved(const std::string& model) {
  const fs::path dir = kRuns / "serial" / model;
  REQUIRE_RUN(dir);
  const CaseInfo info = read_case_info(dir);
  const std::vector<std::string> times = time_folders(dir);
  ASSERT_GE(times.size(), 2u);
  const double start = powder_mass(info, times.front());
  for (const std::string& t : times) {
    const double m = powder_mass(info, t);
    const double error = std::abs(m - start) / start;
    std::printf("%s: t = %s s, powder mass %.6g kg/m, relative change %.3g\n", model.c_str(), t.c_str(), m, error);
    EXPECT_LT(error, 0.005) << model << " at t = " << t;
  }
}

TEST(OpenFoamPhysics, InterfoamConservesThePowdersMass) {
  // Integral of alpha * rho over the cells, from the field files at every
  // written time, within 0.5% of the start (MULES keeps alpha bounded and
  // conservative; measured ~1e-6 while no powder reaches an outlet).
  expect_mass_conserved("interfoam");
}

TEST(OpenFoamPhysics, KineticConservesThePowdersMass) {
  // The same for the particle phase of twoPhaseEulerFoam: within 0.5%.
  expect_mass_conserved("kinetic");
}

TEST(OpenFoamPhysics, HeavyGasMixesWithTheAir) {
  // The thesis's example 1 "mixes" and so fails as a powder model: a powder
  // would pack at the bottom, the heavy gas spreads. Its peak concentration
  // falls by at least a quarter (measured: a third in 40 s), and the cells
  // below the release region, which started without any, end within a factor
  // 2 of the mean concentration of the die up to the top of that region
  // (measured 1.45: the mixture is heavier than air and settles somewhat).
  // Mass is not checked: the top is open and some gas leaves (measured 31%).
  const fs::path dir = kRuns / "serial" / "mixing";
  REQUIRE_RUN(dir);
  const Study s = load_study(dir / "diefill-study.toml");
  const Box& start = s.cfd.start_region(s.powder.fill);
  const std::vector<std::string> times = time_folders(dir);
  const auto centres = read_vector_field(dir / "0" / "C");
  const std::vector<double> v = read_scalar_field(dir / "0" / "V");
  const std::vector<double> a0 = read_scalar_field(dir / times.front() / "alpha.heavygas", v.size());
  const std::vector<double> a1 = read_scalar_field(dir / times.back() / "alpha.heavygas", v.size());
  double mass0 = 0.0, mass1 = 0.0, below = 0.0, below_volume = 0.0, up_to_top = 0.0, up_to_top_volume = 0.0;
  for (size_t i = 0; i < v.size(); ++i) {
    mass0 += a0[i] * v[i];
    mass1 += a1[i] * v[i];
    if (centres[i][1] < start.min.y()) below += a1[i] * v[i], below_volume += v[i];
    if (centres[i][1] < start.max.y()) up_to_top += a1[i] * v[i], up_to_top_volume += v[i];
  }
  const double peak0 = *std::max_element(a0.begin(), a0.end()), peak1 = *std::max_element(a1.begin(), a1.end());
  const double ratio = (below / below_volume) / (up_to_top / up_to_top_volume);
  std::printf("mixing at t = %s s: mass change %.3g, peak %.4f -> %.4f, below the release / mean %.3f\n",
              times.back().c_str(), mass1 / mass0 - 1.0, peak0, peak1, ratio);
  EXPECT_LT(peak1, 0.75 * peak0);
  EXPECT_GT(ratio, 0.5);
  EXPECT_LT(ratio, 2.0);
}

// The powder's volume and centre of mass (x, y) at one time.
struct Moments {
  double volume = 0.0, x = 0.0, y = 0.0;
};
Moments moments(const fs::path& dir, const std::string& time, const std::string& field) {
  const auto centres = read_vector_field(dir / "0" / "C");
  const std::vector<double> v = read_scalar_field(dir / "0" / "V");
  const std::vector<double> a = read_scalar_field(dir / time / field, v.size());
  Moments m;
  for (size_t i = 0; i < v.size(); ++i) {
    m.volume += a[i] * v[i];
    m.x += a[i] * v[i] * centres[i][0];
    m.y += a[i] * v[i] * centres[i][1];
  }
  m.x /= m.volume;
  m.y /= m.volume;
  return m;
}

// Largest difference between a field of two cases at one time, and the largest magnitude in the first.
std::pair<double, double> field_difference(const fs::path& a, const fs::path& b, const std::string& time,
                                           const std::string& field, size_t cells) {
  const std::vector<double> x = read_scalar_field(a / time / field, cells), y = read_scalar_field(b / time / field, cells);
  double diff = 0.0, scale = 0.0;
  for (size_t i = 0; i < cells; ++i) diff = std::max(diff, std::abs(x[i] - y[i])), scale = std::max(scale, std::abs(x[i]));
  return {diff, scale};
}

TEST(OpenFoamParallel, SerialAndTwoProcessRunsAgree) {
  // interfoam on ci-small, serial and decomposed on 2 processes (the same
  // written times). They differ only through the linear solvers' tolerance
  // (1e-8; DIC preconditioning is per subdomain), which the flow carries
  // along: measured max |d alpha| 1.3e-5 at 0.1 s and 3e-3 at the end (1 s),
  // p_rgh 0.16% of its largest value. Allowed at the end time: 1e-2 in alpha,
  // 0.5% in p_rgh, 1e-5 in the powder's volume and one cell in its centre of mass.
  const fs::path serial = kRuns / "serial" / "interfoam", parallel = kRuns / "np2" / "interfoam";
  REQUIRE_RUN(serial);
  REQUIRE_RUN(parallel);
  const std::vector<std::string> ts = time_folders(serial), tp = time_folders(parallel);
  ASSERT_EQ(ts, tp);
  const size_t cells = read_scalar_field(serial / "0" / "V").size();
  const std::string end = ts.back();
  const auto [d_alpha, alpha_scale] = field_difference(serial, parallel, end, "alpha.powder", cells);
  const auto [d_p, p_scale] = field_difference(serial, parallel, end, "p_rgh", cells);
  const Moments ms = moments(serial, end, "alpha.powder"), mp = moments(parallel, end, "alpha.powder");
  const double cell = read_case_info(serial).thickness;  // one cell thick in 2D
  std::printf("serial vs np 2 at t = %s s: max |d alpha| %.3g, max |d p_rgh| %.3g of %.4g Pa, volume %.3g, centre of "
              "mass (%.3g, %.3g) m apart\n",
              end.c_str(), d_alpha, d_p, p_scale, std::abs(ms.volume / mp.volume - 1.0), std::abs(ms.x - mp.x),
              std::abs(ms.y - mp.y));
  EXPECT_LT(d_alpha, 1e-2 * alpha_scale);
  EXPECT_LT(d_p, 5e-3 * p_scale);
  EXPECT_NEAR(ms.volume / mp.volume, 1.0, 1e-5);
  EXPECT_LT(std::abs(ms.x - mp.x), cell);
  EXPECT_LT(std::abs(ms.y - mp.y), cell);
}

TEST(OpenFoamFailure, AFatalErrorIsReportedWithItsLines) {
  // A case whose dictionary lacks an entry: setFields or the solver stops with
  // FOAM FATAL IO ERROR, and run_case's message carries that error's lines.
  REQUIRE_OPENFOAM();
  const fs::path dir = fs::temp_directory_path() / "diefill-fatal";
  const CaseInfo info = write_case(load_study(kSource / "tests/cfd/hydrostatic.toml"), "interfoam", dir);
  std::string transport = read(dir / "constant/transportProperties");
  transport.erase(transport.find("sigma"));
  std::ofstream(dir / "constant/transportProperties") << transport;
  RunOptions quiet;
  quiet.quiet = true;
  try {
    run_case(info, quiet);
    FAIL() << "a case without sigma ran";
  } catch (const CfdRunError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("interFoam failed"), std::string::npos) << m;
    EXPECT_NE(m.find("FOAM FATAL"), std::string::npos) << m;
    EXPECT_NE(m.find("sigma"), std::string::npos) << m;
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace diefill::cfd
