// A hexagonal packing of equal disks under gravity keeps its lattice and its
// solid fraction pi / (2 sqrt 3) = 0.9069 in the interior.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dem_test_support.hpp"

namespace diefill::dem {
namespace {

using test::Vec2;

TEST(Packing, HexagonalPackingKeepsItsSolidFraction) {
  const double r = 0.005;
  const int columns = 10, rows = 10;
  const double width = 2.0 * r * columns;
  const double row_pitch = std::sqrt(3.0) * r;
  Particles<2> p;
  for (int row = 0; row < rows; ++row) {
    const bool odd = row % 2 == 1;
    for (int c = 0; c < columns - (odd ? 1 : 0); ++c) {
      p.add(static_cast<std::int64_t>(p.size()), {r * (odd ? 2.0 : 1.0) + 2.0 * r * c, r + row * row_pitch}, r,
            7800.0);
    }
  }
  const auto outline = test::box_outline(width, 0.3, false);
  SimulationSettings<2> s = test::plain_settings(1e8, 0.1, 5e-6);
  s.gravity = Vec2(0.0, -9.81);
  s.local_damping = 0.7;
  Simulation<2> sim(walls_from_outline(outline), p, s, outline);
  for (int n = 0; n < 4000; ++n) sim.step();

  // Interior disks (away from walls, floor and the free surface) keep six
  // neighbours at 2R (compressed by at most the weight of 10 rows, m g 10 / kn ~ 6e-7 m).
  const auto& q = sim.particles();
  double distance_sum = 0.0;
  int distances = 0, interior = 0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    const Vec2 x = q.position[i];
    if (x.x() < 3 * r || x.x() > width - 3 * r || x.y() < 3 * r || x.y() > (rows - 2) * row_pitch) continue;
    ++interior;
    int neighbours = 0;
    for (std::size_t j = 0; j < q.size(); ++j) {
      const double d = (q.position[j] - x).norm();
      if (j != i && d < 2.0 * r * 1.001) {
        ++neighbours;
        distance_sum += d;
        ++distances;
        EXPECT_NEAR(d, 2.0 * r, 1e-4 * r);  // elastic compression well below 1e-4 R
      }
    }
    EXPECT_EQ(neighbours, 6) << "disk " << q.id[i];
  }
  ASSERT_GT(interior, 20);
  // Solid fraction of the hexagonal cell with the measured spacing d: pi R^2 / (sqrt3/2 d^2).
  const double d = distance_sum / distances;
  const double fraction = std::numbers::pi * r * r / (std::sqrt(3.0) / 2.0 * d * d);
  EXPECT_NEAR(fraction, std::numbers::pi / (2.0 * std::sqrt(3.0)), 1e-4);  // compression ~1e-5 relative
  EXPECT_LT(sim.kinetic_energy(), 1e-6);  // at rest: 1 uJ is ~0.2 mm/s per disk
}

}  // namespace
}  // namespace diefill::dem
