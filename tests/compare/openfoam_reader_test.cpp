// Shows, on a real OpenFOAM case of the CI study, that the VTK reader and the
// mapping keep the integral of alpha over the grid equal to that over the mesh,
// that a linear field written into the case is sampled exactly onto a grid that
// coincides with the mesh, and that a decomposed case reads the same as the whole.
// The case folder comes from openfoam_reader_test.sh (argv[1], argv[2]).

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "compare/cell_mapping.hpp"
#include "compare/openfoam_case.hpp"

namespace diefill::compare {
namespace {

std::filesystem::path serial_case, decomposed_case;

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

TEST(OpenFoamReader, MissingCaseIsNamed) {
  EXPECT_THROW(read_openfoam_case("/nonexistent/case"), std::runtime_error);
}

}  // namespace
}  // namespace diefill::compare

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s SERIAL_CASE DECOMPOSED_CASE\n", argv[0]);
    return 2;
  }
  diefill::compare::serial_case = argv[1];
  diefill::compare::decomposed_case = argv[2];
  return RUN_ALL_TESTS();
}
