// Speed of the comparison's sampling (issue 6's benchmark): a 100 000-cell
// rectilinear CFD mesh mapped onto a 500 x 500 grid (the mapping built once,
// applied to five fields) and 1 million particles with 2 million contacts
// coarse-grained onto the same grid. Prints seconds for each part; the goal
// is under 5 s in all on one core.
//   bench_compare_sampling [particles]

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdlib>

#include "compare/cell_mapping.hpp"
#include "dem/coarse_grain.hpp"

using namespace diefill;
using Clock = std::chrono::steady_clock;

static double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

int main(int argc, char** argv) {
  const long wanted = argc > 1 ? std::atol(argv[1]) : 1'000'000;
  const double width = 0.5, height = 0.5;  // 500 x 500 cells of 1 mm
  const geometry::UniformGrid grid = geometry::UniformGrid::covering({{0, 0}, {width, height}}, width / 500);

  // The mesh: 200 x 500 cells, not aligned with the grid.
  std::vector<geometry::Box> cells;
  for (int j = 0; j < 500; ++j) {
    for (int i = 0; i < 200; ++i) cells.push_back({{i * width / 200, j * height / 500}, {(i + 1) * width / 200, (j + 1) * height / 500}});
  }
  std::vector<double> field(cells.size());
  for (size_t c = 0; c < cells.size(); ++c) field[c] = std::sin(10 * cells[c].centre().x()) + cells[c].centre().y();

  auto t0 = Clock::now();
  const compare::CellMapping mapping(cells, grid);
  const double build = since(t0);
  t0 = Clock::now();
  double checksum = 0.0;
  for (int k = 0; k < 5; ++k) checksum += mapping.apply(field)[1234];
  const double apply = since(t0);

  // Particles on a square lattice of touching disks, each touching its right and upper neighbour.
  const int nx = static_cast<int>(std::sqrt(wanted * width / height));
  const int ny = static_cast<int>(wanted / nx);
  const double r = 0.5 * width / nx;
  dem::Particles<2> p;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) p.add(static_cast<int64_t>(j) * nx + i, {(2 * i + 1) * r, (2 * j + 1) * r}, r, 7800.0);
  }
  std::vector<dem::ContactRecord<2>> contacts;
  contacts.reserve(2 * p.size());
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const int64_t id = static_cast<int64_t>(j) * nx + i;
      for (const auto& [other, normal] : {std::pair{i + 1 < nx ? id + 1 : -1, Eigen::Vector2d(1, 0)},
                                          std::pair{j + 1 < ny ? id + nx : -1, Eigen::Vector2d(0, 1)}}) {
        if (other < 0) continue;
        dem::ContactRecord<2> c;
        c.id_i = id;
        c.id_j_or_wall = other;
        c.normal = normal;
        c.contact_point = p.position[static_cast<size_t>(id)] + r * normal;
        c.normal_force = 1.0;
        contacts.push_back(c);
      }
    }
  }
  t0 = Clock::now();
  const dem::CoarseGrainedFields f = dem::coarse_grain(grid, p, contacts);
  const double coarse = since(t0);
  checksum += f.solid_fraction[777];

  fmt::print("grid {} x {}; mesh {} cells; {} particles, {} contacts\n", grid.nx, grid.ny, cells.size(), p.size(),
             contacts.size());
  fmt::print("mapping built in {:.3f} s, applied to 5 fields in {:.3f} s; coarse-graining {:.3f} s; total {:.3f} s "
             "(checksum {:.6g})\n", build, apply, coarse, build + apply + coarse, checksum);
  return 0;
}
