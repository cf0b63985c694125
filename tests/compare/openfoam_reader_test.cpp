// Shows, on a real OpenFOAM case of the CI study, that the VTK reader and the
// mapping keep the integral of alpha over the grid equal to that over the mesh,
// that a linear field written into the case is sampled exactly onto a grid that
// coincides with the mesh, that a decomposed case reads the same as the whole,
// and that a 3D case (front and back walls) maps to its averages over the depth.
// The case folders come from openfoam_reader_test.sh (argv[1] to argv[3]).

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "cfd_cases/field_file.hpp"
#include "compare/cell_mapping.hpp"
#include "compare/openfoam_case.hpp"

namespace diefill::compare {
namespace {

std::filesystem::path serial_case, decomposed_case, extruded_case;

// OpenFOAM's name of a time folder: the shortest form of the time.
std::string fmt_time(double t) {
  char text[64];
  std::snprintf(text, sizeof text, "%g", t);
  return text;
}

TEST(OpenFoamReader, AlphaIntegralOverTheGridMatchesTheMesh) {
  const CfdResult cfd = read_openfoam_case(serial_case);
  ASSERT_TRUE(cfd.scalars.count("alpha.powder"));
  const auto& alpha = cfd.scalars.at("alpha.powder");
  double mesh = 0.0;
  for (size_t c = 0; c < cfd.cells.size(); ++c) mesh += alpha[c] * cfd.cells[c].area();
  for (double spacing : {0.01, 0.0137, 0.025}) {
    const auto grid = geometry::UniformGrid::covering({{0.0, 0.0}, {0.16, 0.38}}, spacing);
    const CellMapping mapping(cfd.cells, grid);
    const auto mapped = mapping.apply(alpha);
    double on_grid = 0.0;
    for (size_t k = 0; k < mapped.size(); ++k) {
      if (std::isfinite(mapped[k])) on_grid += mapped[k] * mapping.covered_area()[k];
    }
    // The bound is 0.5 %. The mapping is conservative; what differs is VTK's
    // single precision (vtkOpenFOAMReader hands back float32 points), ~1e-7.
    EXPECT_NEAR(on_grid, mesh, 1e-6 * mesh) << "spacing " << spacing;
  }
}

TEST(OpenFoamReader, LinearFieldIsSampledExactlyOnACoincidingGrid) {
  CfdResult cfd = read_openfoam_case(serial_case);
  // Write linearTest = 3 + 20 x - 7 y at the cell centres into the latest time folder.
  const auto folder = serial_case / fmt_time(cfd.time);
  std::ofstream out(folder / "linearTest");
  out << "FoamFile { version 2.0; format ascii; class volScalarField; object linearTest; }\n"
      << "dimensions [0 0 0 0 0 0 0];\ninternalField nonuniform List<scalar> " << cfd.cells.size() << "\n(\n";
  out.precision(17);
  for (const auto& c : cfd.cells) out << 3.0 + 20.0 * c.centre().x() - 7.0 * c.centre().y() << "\n";
  out << ");\nboundaryField { \".*\" { type zeroGradient; } frontAndBack { type empty; } }\n";
  out.close();
  cfd = read_openfoam_case(serial_case);
  ASSERT_TRUE(cfd.scalars.count("linearTest")) << folder;
  geometry::UniformGrid grid;
  grid.spacing = 0.01;  // the CI study's cell size: the grid coincides with the mesh
  grid.nx = 16;
  grid.ny = 38;
  const auto mapped = CellMapping(cfd.cells, grid).apply(cfd.scalars.at("linearTest"));
  int checked = 0;
  for (int j = 0; j < grid.ny; ++j) {
    for (int i = 0; i < grid.nx; ++i) {
      const double v = mapped[static_cast<size_t>(grid.index(i, j))];
      if (!std::isfinite(v)) continue;
      const auto centre = grid.cell(i, j).centre();
      // Exact but for VTK's float32 values: a few units in the 7th digit.
      EXPECT_NEAR(v, 3.0 + 20.0 * centre.x() - 7.0 * centre.y(), 5e-7 * std::abs(v));
      ++checked;
    }
  }
  EXPECT_EQ(checked, static_cast<int>(cfd.cells.size()));
}

TEST(OpenFoamReader, DecomposedCaseReadsLikeTheWhole) {
  const CfdResult whole = read_openfoam_case(serial_case, 0.0);
  const CfdResult parts = read_openfoam_case(decomposed_case, 0.0);
  EXPECT_TRUE(parts.decomposed);
  ASSERT_EQ(parts.cells.size(), whole.cells.size());
  double a = 0.0, b = 0.0;
  for (size_t c = 0; c < whole.cells.size(); ++c) {
    a += whole.scalars.at("alpha.powder")[c] * whole.cells[c].area();
    b += parts.scalars.at("alpha.powder")[c] * parts.cells[c].area();
  }
  EXPECT_NEAR(a, b, 1e-12 * a);
}

TEST(OpenFoamReader, A3dCaseMapsToItsDepthAveragesAndStaysHydrostatic) {
  // tests/cfd/hydrostatic.toml extruded 30 mm, walls front and back: 10 x 20
  // columns of 3 layers, the lower half full of the heavy fluid, at rest.
  CfdResult cfd = read_openfoam_case(extruded_case);
  ASSERT_EQ(cfd.cells.size(), 600u);
  double shares = 0.0;
  for (double s : cfd.depth_share) shares += s;
  EXPECT_NEAR(shares, 200.0, 1e-6);  // each column's layers span the depth once (float32 points)
  // Cell centres as OpenFOAM wrote them (0/C), in the reader's cell order.
  const auto centres = cfd::read_vector_field(extruded_case / "0" / "C", cfd.cells.size());
  for (size_t c = 0; c < cfd.cells.size(); ++c) {
    ASSERT_NEAR(centres[c][0], cfd.cells[c].centre().x(), 1e-7);
    ASSERT_NEAR(centres[c][1], cfd.cells[c].centre().y(), 1e-7);
  }
  // A field linear in x, y and z: its depth average is its value at half the
  // depth (z = 0.015 m), exactly but for VTK's float32 values.
  const auto folder = extruded_case / fmt_time(cfd.time);
  std::ofstream out(folder / "linearTest");
  out << "FoamFile { version 2.0; format ascii; class volScalarField; object linearTest; }\n"
      << "dimensions [0 0 0 0 0 0 0];\ninternalField nonuniform List<scalar> " << cfd.cells.size() << "\n(\n";
  out.precision(17);
  for (const auto& c : centres) out << 3.0 + 20.0 * c[0] - 7.0 * c[1] + 50.0 * c[2] << "\n";
  out << ");\nboundaryField { \".*\" { type zeroGradient; } }\n";
  out.close();
  cfd = read_openfoam_case(extruded_case);
  geometry::UniformGrid grid;
  grid.spacing = 0.01;  // the mesh's cell size: the grid coincides with its columns
  grid.nx = 10;
  grid.ny = 20;
  const CellMapping mapping(cfd.cells, grid, cfd.depth_share);
  const auto linear = mapping.apply(cfd.scalars.at("linearTest"));
  const auto alpha = mapping.apply(cfd.scalars.at("alpha.powder"));
  const auto p = mapping.apply(cfd.scalars.at("p"));
  double p_bottom = 0.0, p_top = 0.0;
  for (int j = 0; j < grid.ny; ++j) {
    for (int i = 0; i < grid.nx; ++i) {
      const size_t k = static_cast<size_t>(grid.index(i, j));
      const auto centre = grid.cell(i, j).centre();
      EXPECT_NEAR(linear[k], 3.0 + 20.0 * centre.x() - 7.0 * centre.y() + 50.0 * 0.015, 5e-7 * std::abs(linear[k]));
      // float32 points: about 1.2e-8 m on each edge of a 0.01 m cell, a few 1e-6 of its area.
      EXPECT_NEAR(mapping.covered_area()[k], grid.cell_area(), 5e-6 * grid.cell_area());
      // Full below y = 0.10, empty above, as it started: at rest with walls on all sides.
      EXPECT_NEAR(alpha[k], centre.y() < 0.10 ? 1.0 : 0.0, 1e-3) << i << " " << j;
      if (j == 0) p_bottom += p[k] / grid.nx;
      if (j == grid.ny - 1) p_top += p[k] / grid.nx;
    }
  }
  // The weight of the columns between (tests/cfd's hydrostatic check, 1 %):
  // rho_powder g (0.10 - 0.005) + rho_air g (0.195 - 0.10), rho_powder 0.83 x 7800.
  const double expected = 0.83 * 7800.0 * 9.81 * 0.095 + 1.0 * 9.81 * 0.095;
  EXPECT_NEAR(p_bottom - p_top, expected, 0.01 * expected);
}

TEST(OpenFoamReader, MissingCaseIsNamed) {
  EXPECT_THROW(read_openfoam_case("/nonexistent/case"), std::runtime_error);
}

}  // namespace
}  // namespace diefill::compare

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (argc < 4) {
    std::fprintf(stderr, "usage: %s SERIAL_CASE DECOMPOSED_CASE EXTRUDED_CASE\n", argv[0]);
    return 2;
  }
  diefill::compare::serial_case = argv[1];
  diefill::compare::decomposed_case = argv[2];
  diefill::compare::extruded_case = argv[3];
  return RUN_ALL_TESTS();
}
