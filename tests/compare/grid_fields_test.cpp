// Shows that the DEM side of the comparison gives known answers from a frame
// file: a hexagonal packing's solid fraction in the die's cells, a cell half
// outside the die counted by half (its fraction is per area of die), and the
// solid fraction field integrating to the particles' total area. And that the
// CFD stress set against the DEM's vertical stress is the gauge pressure, or
// for kinetic theory the particles' pressure (by hand from the published
// closures, kinetic_closures_test.cpp states them) plus the gauge pressure.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>

#include "compare/dem_frame.hpp"
#include "compare/grid_fields.hpp"
#include "compare/cfd_mass.hpp"
#include "compare/metrics.hpp"
#include "compare/writers.hpp"
#include "geometry/study_file.hpp"
#include "io/hdf5.hpp"

namespace diefill::compare {
namespace {

namespace fs = std::filesystem;
constexpr double pi = std::numbers::pi;
const double hex_fraction = pi / (2.0 * std::sqrt(3.0));

// A 0.2 x 0.1 box die with a 0.05 m grid offset by half a cell (see the test).
const char* kStudy = R"(
[die]
outline = [[0, 0], [0.2, 0], [0.2, 0.1], [0, 0.1], [0, 0]]
open_edges = [2]
[powder]
density = 7800.0
radius_min = 0.001
radius_max = 0.001
[powder.fill]
region = { min = [0, 0], max = [0.2, 0.1] }
count = 10
[dem]
end = { time = 1.0 }
[cfd]
cell_size = 0.02
[compare]
spacing = 0.02
)";

const struct RemoveAtExit {  // the tests' folder goes when the test program ends
  ~RemoveAtExit() { fs::remove_all(fs::temp_directory_path() / ("diefill_compare_" + std::to_string(::getpid()))); }
} remove_at_exit;

// Writes a frame of equal touching disks of radius R on a triangular lattice filling the box.
fs::path write_hexagonal_frame(double R, double* total_area) {
  const fs::path dir = fs::temp_directory_path() / ("diefill_compare_" + std::to_string(::getpid())) / "dem";
  fs::remove_all(dir);
  fs::create_directories(dir / "frames");
  std::vector<double> position, zeros, radius, mass;
  std::vector<int64_t> ids;
  *total_area = 0.0;
  const double dy = std::sqrt(3.0) * R;
  for (int row = 0; R + row * dy <= 0.1 - R; ++row) {
    for (double x = R + (row % 2) * R; x <= 0.2 - R; x += 2 * R) {
      ids.push_back(static_cast<int64_t>(ids.size()));
      position.insert(position.end(), {x, R + row * dy});
      zeros.insert(zeros.end(), {0.0, 0.0});
      radius.push_back(R);
      mass.push_back(7800 * pi * R * R);
      *total_area += pi * R * R;
    }
  }
  const size_t n = ids.size();
  io::write_hdf5_atomically(dir / "frames" / "frame_000000.h5", [&](io::Hdf5File& f) {
    f.set_attribute("/", "dimension", int64_t{2});
    f.set_attribute("/", "frame", int64_t{0});
    f.set_attribute("/", "time", 0.5);
    f.set_attribute("/", "cycle", int64_t{100});
    f.write("particles/id", ids);
    f.write("particles/position", position, {n, 2});
    f.write("particles/velocity", zeros, {n, 2});
    f.write("particles/spin", std::vector<double>(n, 0.0));
    f.write("particles/radius", radius);
    f.write("particles/mass", mass);
    f.write("contacts/kind", std::vector<int64_t>{});
    f.write("contacts/id_i", std::vector<int64_t>{});
    f.write("contacts/id_j", std::vector<int64_t>{});
    f.write("contacts/point", std::vector<double>{}, {0, 2});
    f.write("contacts/normal", std::vector<double>{}, {0, 2});
    f.write("contacts/normal_force", std::vector<double>{});
    f.write("contacts/shear_force", std::vector<double>{}, {0, 2});
  });
  return dir;
}

// A CFD result of one cell per grid cell over the die, powder everywhere.
CfdResult uniform_cfd(const geometry::UniformGrid& g, const Study& s) {
  CfdResult cfd;
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) {
      const geometry::Box b = g.cell(i, j);
      if (s.die.outline.area_inside(b) > 0) cfd.cells.push_back(b);
    }
  }
  cfd.scalars["alpha.powder"] = std::vector<double>(cfd.cells.size(), 1.0);
  cfd.scalars["p"] = std::vector<double>(cfd.cells.size(), 0.0);
  return cfd;
}

TEST(CompareGridFields, HexagonalFrameGivesTheLatticeFractionAndItsArea) {
  const Study study = parse_study(kStudy, "hex.toml");
  double total_area = 0.0;
  const DemFrame frame = read_dem_frame(write_hexagonal_frame(0.001, &total_area));
  EXPECT_EQ(frame.time, 0.5);
  const auto grid = geometry::UniformGrid::covering(study.die.outline.bounding_box(), study.compare_spacing());
  const CfdPhases phases{"alpha.powder", 6474.0, 1.2, 1.0, std::nullopt};
  const GridFields f = build_grid_fields(study, frame, uniform_cfd(grid, study), phases);

  double integral = 0.0;
  for (size_t c = 0; c < f.inside.size(); ++c) {
    if (f.inside[c] > 0) integral += f.dem_solid_fraction[c] * f.inside[c] * f.grid.cell_area();
  }
  EXPECT_NEAR(integral, total_area, 1e-10 * total_area);
  // Interior cells (away from the walls' half-row gaps): the lattice fraction,
  // up to the partial lattice period a 20 mm cell holds (R = 1 mm).
  for (int j = 1; j < f.grid.ny - 1; ++j) {
    for (int i = 1; i < f.grid.nx - 1; ++i) {
      EXPECT_NEAR(f.dem_solid_fraction[static_cast<size_t>(f.grid.index(i, j))], hex_fraction, 0.03) << i << "," << j;
    }
  }
  EXPECT_NEAR(f.dem_bulk_density[static_cast<size_t>(f.grid.index(3, 2))], hex_fraction * 7800, 0.03 * 7800);
}

TEST(CompareGridFields, CellHalfOutsideTheDieCountsByHalf) {
  // The same die on a grid whose cells straddle x = 0.2 by half (spacing 0.02, width 0.21 -> 11 columns).
  const Study study = parse_study(std::string(kStudy) + "", "hex.toml",
                                  {Override::parse("compare.spacing=0.04")});
  double total_area = 0.0;
  const DemFrame frame = read_dem_frame(write_hexagonal_frame(0.001, &total_area));
  geometry::UniformGrid grid = geometry::UniformGrid::covering(study.die.outline.bounding_box(), 0.04);
  // 0.2 / 0.04 = 5 columns: the grid's last column lies inside; cover 0.22 instead to cut one by half.
  const GridFields f =
      build_grid_fields(study, frame, uniform_cfd(grid, study), {"alpha.powder", 6474.0, 1.2, 1.0, std::nullopt});
  // The mask of a half-outside cell is 0.5 (geometry's test shows it); here the die's 0.1 m height
  // on 0.04 m cells leaves the top row half outside (0.08 to 0.12).
  const size_t top = static_cast<size_t>(f.grid.index(2, f.grid.ny - 1));
  EXPECT_DOUBLE_EQ(f.inside[top], 0.5);
  // Its solid fraction is per area of die: that of the packing in its inside
  // half, not half of it. Count it independently by sampling the inside half.
  const geometry::Box cell = f.grid.cell(2, f.grid.ny - 1);
  const geometry::Box inside_half{cell.min, {cell.max.x(), 0.1}};
  std::vector<Eigen::Vector2d> near;
  for (const auto& x : frame.particles.position) {
    if (x.x() > cell.min.x() - 0.001 && x.x() < cell.max.x() + 0.001 && x.y() > cell.min.y() - 0.001) near.push_back(x);
  }
  long hits = 0, samples = 0;
  for (int a = 0; a < 800; ++a) {
    for (int b = 0; b < 400; ++b, ++samples) {
      const Eigen::Vector2d x = inside_half.min + Eigen::Vector2d((a + 0.5) / 800 * inside_half.width(),
                                                                  (b + 0.5) / 400 * inside_half.height());
      for (const auto& centre : near) {
        if ((centre - x).squaredNorm() <= 1e-6) {
          ++hits;
          break;
        }
      }
    }
  }
  EXPECT_NEAR(f.dem_solid_fraction[top], double(hits) / samples, 5e-3);
  EXPECT_GT(f.dem_solid_fraction[top], 0.8);  // counted over the whole cell it would be under 0.46
  EXPECT_NEAR(f.cfd_alpha[top], 1.0, 1e-12);
}

TEST(CompareGridFields, MissingDemResultIsNamed) {
  try {
    read_dem_frame("/nonexistent/dem");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no DEM result in /nonexistent/dem"), std::string::npos) << e.what();
  }
}

// The study's die, a hexagonal frame of 1 mm disks filling it, and the comparison grid.
struct HexDie {
  Study study = parse_study(kStudy, "hex.toml");
  double total_area = 0.0;
  DemFrame frame = read_dem_frame(write_hexagonal_frame(0.001, &total_area));
  geometry::UniformGrid grid = geometry::UniformGrid::covering(study.die.outline.bounding_box(), study.compare_spacing());
};

// A kinetic-theory result by hand on the die's 10 x 5 grid cells: alpha,
// Theta and p per row, bottom row first; the top row holds no powder (the atmosphere).
CfdResult kinetic_cfd(const geometry::UniformGrid& g) {
  const double alpha[] = {0.60, 0.58, 0.55, 0.30, 0.0}, theta[] = {0.0, 1e-3, 2e-3, 0.02, 0.0};
  CfdResult cfd;
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) {
      cfd.cells.push_back(g.cell(i, j));
      cfd.scalars["alpha.particles"].push_back(alpha[j]);
      cfd.scalars["Theta.particles"].push_back(theta[j]);
      cfd.scalars["p"].push_back(1e5 + 50.0 * (g.ny - 1 - j));  // gauge 50 Pa per row down
    }
  }
  return cfd;
}

TEST(CompareGridFields, KineticStressIsTheParticlesPressurePlusTheGaugePressure) {
  const Study study = parse_study(kStudy, "hex.toml");
  double total_area = 0.0;
  const DemFrame frame = read_dem_frame(write_hexagonal_frame(0.001, &total_area));
  const auto grid = geometry::UniformGrid::covering(study.die.outline.bounding_box(), study.compare_spacing());
  ASSERT_EQ(grid.nx, 10);
  ASSERT_EQ(grid.ny, 5);
  const CfdPhases phases{"alpha.particles", 7800.0, 1.2, 0.62, cfd::KineticClosures{}};
  const GridFields f = build_grid_fields(study, frame, kinetic_cfd(grid), phases);
  // By hand, e = 0.5, alphaMax 0.62, alphaMinFriction 0.5, Fr 0.05, eta 2, p 5, alphaDeltaMin 0.05:
  // Lun rho alpha Theta (1 + 2 (1 + e) alpha g0), g0 = 1 / (1 - cbrt(min(alpha, 0.5) / 0.62)) (14.45223839
  // at alpha >= 0.5); friction as the momentum equation applies it: 4844.8 Pa at 0.60, 1900.8 at 0.58,
  // 74.37377283 at 0.55 (pf itself below 0.57), none below 0.5.
  auto lun = [](double a, double theta, double g0) { return 7800.0 * a * theta * (1.0 + 3.0 * a * g0); };
  const double g0_03 = 1.0 / (1.0 - std::cbrt(0.3 / 0.62));
  const double expected[] = {4844.8, 1900.8 + lun(0.58, 1e-3, 14.45223839), 74.37377283 + lun(0.55, 2e-3, 14.45223839),
                             lun(0.3, 0.02, g0_03), 0.0};
  for (int j = 0; j < grid.ny; ++j) {
    for (int i = 0; i < grid.nx; ++i) {
      const size_t c = static_cast<size_t>(grid.index(i, j));
      const double gauge = 50.0 * (grid.ny - 1 - j);
      // The grid coincides with the cells: exact but for round-off (1e-9 relative, 1e-9 Pa).
      EXPECT_NEAR(f.cfd_solids_pressure[c], expected[j], 1e-9 * expected[j] + 1e-9) << j;
      EXPECT_NEAR(f.cfd_granular_pressure[c] + f.cfd_frictional_pressure[c], f.cfd_solids_pressure[c], 1e-9);
      EXPECT_NEAR(f.cfd_pressure[c], gauge, 1e-9);
      EXPECT_NEAR(f.cfd_stress[c], expected[j] + gauge, 1e-9 * expected[j] + 1e-9);
      // The frame has no contacts: no DEM stress, so the difference is minus the CFD's.
      EXPECT_EQ(f.dem_vertical_stress[c], 0.0);
      EXPECT_NEAR(f.stress_difference[c], -(expected[j] + gauge), 1e-9 * expected[j] + 1e-9);
    }
  }
  EXPECT_NEAR(f.cfd_frictional_pressure[static_cast<size_t>(grid.index(0, 1))], 1900.8, 1e-9);
  EXPECT_EQ(f.cfd_stress_measure, "solids pressure + gauge gas pressure");

  // The profile (the whole die: the study has no regions) compares that stress.
  const Metrics m = compute_metrics(study, f, frame, phases);
  ASSERT_EQ(m.profile.size(), 5u);
  EXPECT_EQ(m.cfd_stress_measure, "solids pressure + gauge gas pressure");
  EXPECT_NEAR(m.profile.front().cfd_solids_pressure, 4844.8, 1e-6);
  EXPECT_NEAR(m.profile.front().cfd_stress, 4844.8 + 200.0, 1e-6);
  EXPECT_NEAR(m.profile.front().cfd_pressure, 200.0, 1e-9);
  EXPECT_NEAR(m.cfd_weight_ratio, m.profile.front().cfd_stress / m.profile.front().cfd_weight_above, 1e-12);
  // The weight above the bottom row's centre, by hand: rows 1-3 whole and half of row 0, 0.02 m each.
  auto rho = [](double a) { return a * 7800.0 + (1.0 - a) * 1.2; };
  const double weight = 9.81 * 0.02 * (0.5 * rho(0.60) + rho(0.58) + rho(0.55) + rho(0.30) + rho(0.0));
  EXPECT_NEAR(m.profile.front().cfd_weight_above, weight, 1e-9 * weight);
  // The CFD's bulk density: its rows holding powder (alpha >= 0.31, half of alphaMax).
  EXPECT_NEAR(m.cfd_bulk_density, (rho(0.60) + rho(0.58) + rho(0.55)) / 3.0, 1e-9);

  // The writers carry it: profiles.csv's columns, metrics.json's measure.
  const fs::path out = fs::temp_directory_path() / ("diefill_compare_" + std::to_string(::getpid())) / "out";
  Provenance provenance;
  provenance.study_name = "hex";
  provenance.study_text = kStudy;
  provenance.model = "kinetic";
  write_compare_outputs(out, f, m, provenance);
  std::ifstream csv(out / "profiles.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_NE(header.find(",cfd_pressure,cfd_solids_pressure,cfd_stress,"), std::string::npos) << header;
  const auto json = nlohmann::json::parse(std::ifstream(out / "metrics.json"));
  EXPECT_EQ(json["profile"]["cfd_stress"], "solids pressure + gauge gas pressure");
  EXPECT_EQ(json["profile"]["dem_stress"], "vertical stress sigma_yy");
}

TEST(CompareGridFields, WithoutKineticTheoryTheStressIsTheGaugePressure) {
  // A fluid model (no case on disk, no closures given): no particles' pressure,
  // the gauge pressure is the CFD stress.
  const HexDie die;
  const Study& study = die.study;
  const DemFrame& frame = die.frame;
  CfdResult cfd = uniform_cfd(die.grid, study);
  for (size_t c = 0; c < cfd.cells.size(); ++c) cfd.scalars["p"][c] = 30.0 * c;
  const CfdPhases phases{"alpha.powder", 6474.0, 1.2, 1.0, std::nullopt};
  const GridFields f = build_grid_fields(study, frame, cfd, phases);
  EXPECT_EQ(f.cfd_stress_measure, "gauge pressure");
  for (size_t c = 0; c < f.cfd_stress.size(); ++c) {
    EXPECT_TRUE(std::isnan(f.cfd_solids_pressure[c])) << c;
    EXPECT_EQ(f.cfd_stress[c], f.cfd_pressure[c]) << c;
    EXPECT_EQ(f.stress_difference[c], f.dem_vertical_stress[c] - f.cfd_pressure[c]) << c;
  }
  const Metrics m = compute_metrics(study, f, frame, phases);
  ASSERT_FALSE(m.profile.empty());
  EXPECT_TRUE(std::isnan(m.profile.front().cfd_solids_pressure));
  EXPECT_EQ(m.profile.front().cfd_stress, m.profile.front().cfd_pressure);
  // Janssen's walls: a slot's two sides; with front and back walls D apart as well,
  // perimeter 2 (W + D) over area W D, so W D / (W + D); a periodic depth has none.
  EXPECT_EQ(m.janssen_width, m.profile_width);
  Study walled = study;
  walled.die.depth = 0.05;
  const double w = m.profile_width;
  EXPECT_NEAR(compute_metrics(walled, f, frame, phases).janssen_width, w * 0.05 / (w + 0.05), 1e-12);
  walled.die.periodic_depth = true;
  EXPECT_EQ(compute_metrics(walled, f, frame, phases).janssen_width, w);
}

TEST(CompareGridFields, FillShapeApartFromThePackedDensity) {
  // The particles fill the die; the CFD has powder in its bottom two rows of
  // five (its cells are the grid's) and one cell above: the shapes overlap by
  // 21/50 and the CFD leaves 29/50 empty. The density is compared over those cells only.
  const HexDie die;
  const Study& study = die.study;
  const DemFrame& frame = die.frame;
  CfdResult cfd = uniform_cfd(die.grid, study);
  ASSERT_EQ(cfd.cells.size(), 50u);
  for (size_t c = 0; c < cfd.cells.size(); ++c) cfd.scalars["alpha.powder"][c] = c < 20 ? 1.0 : 0.0;
  // And one cell of powder in row 3 of column 0, over an empty row 2: a cavity under it.
  cfd.scalars["alpha.powder"][static_cast<size_t>(die.grid.index(0, 3))] = 1.0;
  const CfdPhases phases{"alpha.powder", 6474.0, 1.2, 1.0, std::nullopt};
  const GridFields f = build_grid_fields(study, frame, cfd, phases);
  const Metrics m = compute_metrics(study, f, frame, phases);
  EXPECT_NEAR(m.fill_shape.dem_empty_share, 0.0, 1e-12);
  EXPECT_NEAR(m.fill_shape.cfd_empty_share, 29.0 / 50, 1e-12);
  EXPECT_NEAR(m.fill_shape.overlap, 21.0 / 50, 1e-12);
  EXPECT_NEAR(m.fill_shape.cell_share, 1.0 / 50, 1e-12);
  EXPECT_NEAR(m.fill_shape.cfd_cavity_share, 1.0 / 50, 1e-12);  // the empty top rows are no cavity
  EXPECT_NEAR(m.fill_shape.dem_cavity_share, 0.0, 1e-12);
  EXPECT_EQ(m.packed_density.cells, 21);
  EXPECT_NEAR(m.packed_density.cfd_mean, 6474.0, 1e-9);
  // The lattice's density in those rows, up to the half-row gap at the floor (under 3 %).
  EXPECT_NEAR(m.packed_density.dem_mean, hex_fraction * 7800, 0.03 * 7800);
  EXPECT_NEAR(m.packed_density.bias, m.packed_density.cfd_mean - m.packed_density.dem_mean, 1e-9);
  // The DEM's cell-to-cell scatter over 21 cells bounds the bias's error; the CFD is uniform.
  double sum2 = 0.0;
  for (size_t c = 0; c < 20; ++c) sum2 += std::pow(f.dem_bulk_density[c] - m.packed_density.dem_mean, 2);
  sum2 += std::pow(f.dem_bulk_density[static_cast<size_t>(die.grid.index(0, 3))] - m.packed_density.dem_mean, 2);
  EXPECT_NEAR(m.packed_density.bias_error, std::sqrt(sum2 / 21) / std::sqrt(20.0), 1e-9);
  // The CFD's one packed layer has no interior (every cell touches the floor or the empty rows).
  EXPECT_FALSE(m.density_variation.not_available.empty());
}


TEST(CompareGridFields, DieAreaNoCfdCellCoversIsLeftOutNotCountedEmpty) {
  // The particles and the CFD's powder fill the die, but the mesh lacks two of
  // its 50 cells (as castellation pinches off a snapped die's corner cells):
  // those are uncovered, not empty. The mesh holds 48/50 of the die's area, a
  // region over the bottom-left 2 x 2 cells (the die region the fill's shape
  // is measured on) has 3 of its 4 covered, and the fill's shape is compared
  // on those 3: nothing empty, full overlap.
  const HexDie die;
  Study study = die.study;
  study.die.regions.push_back({"corner", {{0.0, 0.0}, {0.04, 0.04}}});
  CfdResult cfd = uniform_cfd(die.grid, study);
  ASSERT_EQ(cfd.cells.size(), 50u);
  const geometry::Box missing_a = die.grid.cell(0, 0), missing_b = die.grid.cell(9, 4);
  std::vector<geometry::Box> kept;
  for (const geometry::Box& b : cfd.cells) {
    if (!(b == missing_a) && !(b == missing_b)) kept.push_back(b);
  }
  cfd.cells = kept;
  cfd.scalars["alpha.powder"].assign(kept.size(), 1.0);
  cfd.scalars["p"].assign(kept.size(), 0.0);
  const CfdPhases phases{"alpha.powder", 6474.0, 1.2, 1.0, std::nullopt};
  const GridFields f = build_grid_fields(study, die.frame, cfd, phases);
  EXPECT_EQ(f.cfd_covered[static_cast<size_t>(die.grid.index(0, 0))], 0.0);
  EXPECT_TRUE(std::isnan(f.cfd_alpha[static_cast<size_t>(die.grid.index(0, 0))]));
  EXPECT_EQ(f.cfd_covered[static_cast<size_t>(die.grid.index(1, 0))], 1.0);
  const Metrics m = compute_metrics(study, f, die.frame, phases);
  EXPECT_NEAR(m.mesh.die_area, 0.02, 1e-15);
  EXPECT_NEAR(m.mesh.meshed_area, 48 * 4e-4, 1e-15);
  EXPECT_NEAR(m.mesh.area_error(), -2.0 / 50, 1e-12);
  EXPECT_NEAR(m.mesh.covered_share, 48.0 / 50, 1e-12);
  EXPECT_NEAR(m.fill_shape.uncovered_share, 0.25, 1e-12);
  EXPECT_NEAR(m.fill_shape.dem_filled_uncovered_share, 0.25, 1e-12);  // the DEM's lattice fills the left-out cell
  EXPECT_NEAR(m.fill_shape.cfd_empty_share, 0.0, 1e-12);  // was 1/4 when uncovered counted as empty
  EXPECT_NEAR(m.fill_shape.overlap, 1.0, 1e-12);
  ASSERT_EQ(m.regions.size(), 1u);
  EXPECT_NEAR(m.regions[0].covered_share, 0.75, 1e-12);
  EXPECT_NEAR(m.regions[0].cfd.fill_fraction, 1.0, 1e-12);
  // The powder the mesh holds: 48 cells of 4e-4 m^2 at 6474 kg/m^3, per metre of thickness.
  EXPECT_NEAR(cfd_powder_mass(cfd, phases, 1.0), 48 * 4e-4 * 6474.0, 1e-9);
}

TEST(CompareGridFields, CellAreasAreTheirCrossSectionsTimesTheirDepthShare) {
  // A box cell and a cell cut at a slant (a right triangle of legs 0.02 m)
  // from a 3D case, each half the depth: areas 2e-4 and 1e-4.
  CfdResult cfd;
  cfd.cells = {{{0.0, 0.0}, {0.02, 0.02}}, {{0.02, 0.0}, {0.04, 0.02}}};
  cfd.sections = {{}, {{0.02, 0.0}, {0.04, 0.0}, {0.02, 0.02}}};
  cfd.depth_share = {0.5, 0.5};
  const std::vector<double> areas = cfd_cell_areas(cfd);
  ASSERT_EQ(areas.size(), 2u);
  EXPECT_NEAR(areas[0], 2e-4, 1e-18);
  EXPECT_NEAR(areas[1], 1e-4, 1e-18);
  cfd.scalars["alpha.particles"] = {0.5, 0.6};
  const CfdPhases phases{"alpha.particles", 7800.0, 1.2, 0.6, std::nullopt};
  // x a depth of 0.05 m: kg.
  EXPECT_NEAR(cfd_powder_mass(cfd, phases, 0.05), (0.5 * 2e-4 + 0.6 * 1e-4) * 7800.0 * 0.05, 1e-12);
}

}  // namespace
}  // namespace diefill::compare
