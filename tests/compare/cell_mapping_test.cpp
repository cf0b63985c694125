// Shows that the conservative mapping of CFD cells onto the compare grid maps
// coinciding cells exactly, keeps a uniform field uniform, and preserves the
// integral of any field on a grid that does not coincide with the mesh.

#include <gtest/gtest.h>

#include <cmath>

#include "compare/cell_mapping.hpp"

namespace diefill::compare {
namespace {

using geometry::Box;
using geometry::UniformGrid;

// A rectilinear mesh of nx x ny cells over [0, w] x [0, h].
std::vector<Box> mesh(int nx, int ny, double w, double h) {
  std::vector<Box> cells;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      cells.push_back({{i * w / nx, j * h / ny}, {(i + 1) * w / nx, (j + 1) * h / ny}});
    }
  }
  return cells;
}

TEST(CellMapping, CoincidingCellsMapExactly) {
  const auto cells = mesh(8, 5, 0.08, 0.05);
  UniformGrid g;
  g.spacing = 0.01;
  g.nx = 8;
  g.ny = 5;
  std::vector<double> linear;
  for (const Box& c : cells) linear.push_back(3.0 + 2.0 * c.centre().x() - 7.0 * c.centre().y());
  const auto mapped = CellMapping(cells, g).apply(linear);
  for (size_t k = 0; k < linear.size(); ++k) EXPECT_NEAR(mapped[k], linear[k], 1e-13) << k;
}

TEST(CellMapping, UniformFieldStaysUniformAndIntegralsArePreserved) {
  const auto cells = mesh(13, 7, 0.13, 0.07);
  const UniformGrid g = UniformGrid::covering({{0, 0}, {0.13, 0.07}}, 0.0173);  // unrelated spacing
  const CellMapping mapping(cells, g);
  const auto uniform = mapping.apply(std::vector<double>(cells.size(), 2.5));
  for (double v : uniform) EXPECT_NEAR(v, 2.5, 1e-12);
  std::vector<double> field;
  double mesh_integral = 0.0;
  for (const Box& c : cells) {
    field.push_back(std::sin(40 * c.centre().x()) + c.centre().y() * 10);
    mesh_integral += field.back() * c.area();
  }
  const auto mapped = mapping.apply(field);
  double grid_integral = 0.0;
  for (size_t k = 0; k < mapped.size(); ++k) {
    if (std::isfinite(mapped[k])) grid_integral += mapped[k] * mapping.covered_area()[k];
  }
  EXPECT_NEAR(grid_integral, mesh_integral, 1e-12 * std::abs(mesh_integral));  // conservative: exact up to round-off
}

TEST(CellMapping, CellsWithoutMeshAreNaN) {
  const auto cells = mesh(2, 2, 0.02, 0.02);
  UniformGrid g;
  g.spacing = 0.01;
  g.nx = 3;  // a column past the mesh
  g.ny = 2;
  const auto mapped = CellMapping(cells, g).apply({1, 2, 3, 4});
  EXPECT_TRUE(std::isnan(mapped[static_cast<size_t>(g.index(2, 0))]));
  EXPECT_EQ(mapped[static_cast<size_t>(g.index(1, 1))], 4.0);
}

TEST(CellMapping, A3dMeshMapsToVolumeWeightedDepthAverages) {
  // One 0.01 m column in two layers, a quarter and three quarters of the
  // depth, holding 4 and 8: the depth average is 0.25 x 4 + 0.75 x 8 = 7 (an
  // area average would give 6), and the column covers the cell's area once.
  const std::vector<geometry::Box> cells = {{{0, 0}, {0.01, 0.01}}, {{0, 0}, {0.01, 0.01}}};
  UniformGrid g;
  g.spacing = 0.01;
  g.nx = g.ny = 1;
  const CellMapping mapping(cells, g, {0.25, 0.75});
  EXPECT_NEAR(mapping.apply({4, 8})[0], 7.0, 1e-12);
  EXPECT_NEAR(mapping.covered_area()[0], 1e-4, 1e-16);
  EXPECT_THROW(CellMapping(cells, g, {1.0}), std::invalid_argument);
}

}  // namespace
}  // namespace diefill::compare

namespace diefill::compare {
namespace {

TEST(CellMapping, ClippedAreaOfAPolygonIsExact) {
  // A right triangle with legs 0.02 over a 0.01 m grid cell at its corner:
  // the cell holds 0.01 x 0.01 less nothing (the hypotenuse x + y = 0.02
  // passes through the cell's far corner), the next cell right of it half
  // of its 1e-4 m^2; clockwise or not, the same.
  const std::vector<geometry::Vec2> triangle{{0, 0}, {0.02, 0}, {0, 0.02}};
  const geometry::Box corner{{0, 0}, {0.01, 0.01}}, right{{0.01, 0}, {0.02, 0.01}};
  EXPECT_NEAR(clipped_area(triangle, corner), 1e-4, 1e-18);
  EXPECT_NEAR(clipped_area(triangle, right), 0.5e-4, 1e-18);
  EXPECT_NEAR(clipped_area({{0, 0}, {0, 0.02}, {0.02, 0}}, right), 0.5e-4, 1e-18);
  EXPECT_EQ(clipped_area(triangle, {{0.03, 0}, {0.04, 0.01}}), 0.0);
}

TEST(CellMapping, CellsCutBySlantedFacesMapByTheirCrossSection) {
  // Two triangles that tile the square [0, 0.02]^2 along its diagonal (a cell
  // cut by a slanted wall and its neighbour), values 1 and 3, on a grid of
  // 0.01 m: the cells on the diagonal get the average 2, the others the
  // value of the triangle holding them; the square's integral is kept.
  UniformGrid g;
  g.spacing = 0.01;
  g.nx = 2;
  g.ny = 2;
  const Box square{{0, 0}, {0.02, 0.02}};
  const std::vector<std::vector<geometry::Vec2>> sections{{{0, 0}, {0.02, 0}, {0.02, 0.02}}, {{0, 0}, {0.02, 0.02}, {0, 0.02}}};
  const CellMapping mapping({square, square}, g, {}, sections);
  const auto mapped = mapping.apply({1.0, 3.0});
  EXPECT_NEAR(mapped[static_cast<size_t>(g.index(0, 0))], 2.0, 1e-12);
  EXPECT_NEAR(mapped[static_cast<size_t>(g.index(1, 1))], 2.0, 1e-12);
  EXPECT_NEAR(mapped[static_cast<size_t>(g.index(1, 0))], 1.0, 1e-12);
  EXPECT_NEAR(mapped[static_cast<size_t>(g.index(0, 1))], 3.0, 1e-12);
  double integral = 0.0;
  for (size_t k = 0; k < mapped.size(); ++k) integral += mapped[k] * mapping.covered_area()[k];
  EXPECT_NEAR(integral, (1.0 + 3.0) * 2e-4, 1e-16);
}

}  // namespace
}  // namespace diefill::compare
