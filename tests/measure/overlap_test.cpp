// Shows that the exact disk-disk and disk-box overlap areas agree with closed
// forms where one exists (fully inside, half-plane cut, quarter, symmetric
// lens) and with a fine (quasi) Monte Carlo estimate within 1e-4 of the disk's area elsewhere.

#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "dem/overlap.hpp"

namespace diefill::dem {
namespace {

using geometry::Box;
using Vec2 = Eigen::Vector2d;
constexpr double pi = std::numbers::pi;

TEST(Overlap, DiskBoxClosedForms) {
  const double R = 0.5;
  const double disk = pi * R * R;
  // Round-off of a few asin and sqrt evaluations.
  const double tol = 1e-14;
  EXPECT_NEAR(disk_box_overlap({0, 0}, R, {{-1, -1}, {1, 1}}), disk, tol);          // fully inside
  EXPECT_NEAR(disk_box_overlap({0, 0}, R, {{0, -1}, {1, 1}}), disk / 2, tol);       // half-plane cut
  EXPECT_NEAR(disk_box_overlap({0, 0}, R, {{0, 0}, {1, 1}}), disk / 4, tol);        // quarter
  EXPECT_NEAR(disk_box_overlap({0, 0}, R, {{2, 2}, {3, 3}}), 0.0, tol);             // apart
  // A chord at distance h from the centre cuts a segment of R^2 acos(h/R) - h sqrt(R^2 - h^2).
  const double h = 0.2;
  EXPECT_NEAR(disk_box_overlap({0, 0}, R, {{h, -1}, {1, 1}}), R * R * std::acos(h / R) - h * std::sqrt(R * R - h * h), tol);
  // A box inside the disk: the box's own area.
  EXPECT_NEAR(disk_box_overlap({0, 0}, R, {{-0.1, -0.2}, {0.2, 0.1}}), 0.09, tol);
}

TEST(Overlap, DiskBoxAgreesWithMonteCarlo) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double R = 0.6;
  for (int trial = 0; trial < 6; ++trial) {
    const Vec2 c(u(rng) * 0.4, u(rng) * 0.4);
    const Box box{{u(rng) * 0.5 - 0.3, u(rng) * 0.5 - 0.3}, {0.1 + 0.5 * std::abs(u(rng)), 0.1 + 0.5 * std::abs(u(rng))}};
    // Quasi Monte Carlo over the disk's bounding square: the R2 low-discrepancy
    // sequence (additive recurrence on the plastic number), whose error falls
    // like 1/n, so 4 million points resolve the area to ~1e-6.
    const long n = 4'000'000;
    const double g = 1.32471795724474602596, a1 = 1.0 / g, a2 = 1.0 / (g * g);
    long inside = 0;
    double s1 = 0.5, s2 = 0.5;
    for (long k = 0; k < n; ++k) {
      s1 += a1;
      s2 += a2;
      s1 -= std::floor(s1);
      s2 -= std::floor(s2);
      const Vec2 p = c + Vec2((2 * s1 - 1) * R, (2 * s2 - 1) * R);
      inside += (p - c).squaredNorm() <= R * R && box.contains(p);
    }
    const double estimate = double(inside) / double(n) * 4 * R * R;
    EXPECT_NEAR(disk_box_overlap(c, R, box), estimate, 1e-4 * pi * R * R) << "trial " << trial;
  }
}

TEST(Overlap, DiskDiskClosedForms) {
  EXPECT_DOUBLE_EQ(disk_disk_overlap(1.0, 2.0, 3.5), 0.0);
  EXPECT_DOUBLE_EQ(disk_disk_overlap(1.0, 3.0, 1.5), pi);  // small disk inside the large one
  // Equal disks a radius apart: the lens is 2 (pi/3 - sqrt(3)/4) R^2... per segment
  // R^2 (2pi/3 - sqrt(3)/2) / 2 each, total R^2 (2pi/3 - sqrt(3)/2).
  EXPECT_NEAR(disk_disk_overlap(1.0, 1.0, 1.0), 2 * pi / 3 - std::sqrt(3.0) / 2, 1e-14);
}

}  // namespace
}  // namespace diefill::dem
