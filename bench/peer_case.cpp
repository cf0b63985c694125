// Whole-run benchmark on the peers' own initial states (/work/shared/peers):
// reads a LAMMPS/LIGGGHTS data file written by the peers' gen_data.py, builds
// the same open-top box, contact parameters, time step, skin and step count as
// the peers' in.model1_2d / in.model2_2d, times the stepping loop only (like
// LAMMPS's "Loop time") and prints the throughput. For Model 1 it also prints
// the settled packing fraction computed as the peers' analyze.py does.
//
//   bench_peer_case CASE DATAFILE [--steps N] [--threads T] [--dump FILE] [--sort] [--zeta Z]
//     CASE       model1_2d | model2_2d
//     DATAFILE   data/<CASE>.data from the peers' gen_data.py (2D: id type diameter density x y z)
//     --steps N  steps to run (default: the peer's, 150000 / 30000)
//     --threads T  solver threads (OpenMP, default 1; the result is bit-identical for any T,
//                see the "state hash" line)
//     --dump F   write the final particles as a LAMMPS-style dump (ITEM: ATOMS id radius x y),
//                readable by the peers' analyze.py
//     --sort     reorder the particles spatially before the run (diagnostic; LAMMPS sorts
//                atoms by bin every 1000 steps, DieFill keeps the input order)
//     --zeta Z   normal damping ratio instead of DieFill's own for e = 0.5
//                (damping_ratio_from_restitution); the peers' gamma_n is the
//                textbook zeta = -ln e / sqrt(pi^2 + ln^2 e) = 0.2154 at the mean radius
//
// Output: a "Loop time of T on 1 procs for S steps with N atoms" line in
// LAMMPS's words (so one parser reads all three codes), then key: value lines.
// Exit status: 0 ok, 1 bad input, 2 the solver refused or failed during the run.

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <numeric>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "dem/contact_models.hpp"
#include "dem/simulation.hpp"

using namespace diefill;

namespace {

constexpr double rho = 7800.0;  // PFC2D disc of unit thickness: m = rho pi R^2 (1 m)

// The peers' per-case parameters (lammps/in.<case>, liggghts/in.<case>).
struct PeerCase {
  std::string_view name;
  double width;  // walls at x = 0 and x = width, floor y = 0, open top
  double dt;     // s, fixed
  double skin;   // m, "neighbor <skin> bin"
  long steps;    // "variable nsteps index ..."
  bool packing;  // analyze.py applies (Model 1)
};

constexpr PeerCase peer_cases[] = {
    {"model1_2d", 0.35, 1e-5, 0.001, 150000, true},
    {"model2_2d", 0.018, 1e-7, 1.5e-5, 30000, false},
};

struct DataFile {
  std::vector<std::int64_t> id;
  std::vector<double> radius, x, y;
  std::map<std::int64_t, std::pair<double, double>> velocity;  // from a Velocities section, if any
  double ylo = 0.0, yhi = 0.0;
};

bool starts_with_word(const std::string& line, std::string_view word) {
  const auto first = line.find_first_not_of(" \t");
  return first != std::string::npos && std::string_view(line).substr(first).starts_with(word);
}

bool blank(const std::string& line) { return line.find_first_not_of(" \t\r") == std::string::npos; }

// LAMMPS read_data format, atom_style sphere/granular: "id type diameter density x y z".
DataFile read_data(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(fmt::format("cannot open {}", file));
  DataFile data;
  std::string line;
  long atom_count = -1;
  std::getline(in, line);  // title
  enum class Section { header, atoms, velocities, other } section = Section::header;
  bool seen_row = false;  // inside a section: a data row has been read
  while (std::getline(in, line)) {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    if (blank(line)) {
      if (section != Section::header && seen_row) section = Section::other;  // a section ends at a blank line
      continue;
    }
    std::istringstream s(line);
    if (section == Section::header || section == Section::other) {
      if (starts_with_word(line, "Atoms")) {
        section = Section::atoms, seen_row = false;
        continue;
      }
      if (starts_with_word(line, "Velocities")) {
        section = Section::velocities, seen_row = false;
        continue;
      }
      if (section == Section::header) {
        double a = 0.0, b = 0.0;
        std::string w1, w2;
        if (line.find("atoms") != std::string::npos && (s >> atom_count)) continue;
        std::istringstream t(line);
        if ((t >> a >> b >> w1 >> w2) && w1 == "ylo") data.ylo = a, data.yhi = b;
      }
      continue;
    }
    seen_row = true;
    if (section == Section::atoms) {
      std::int64_t id = 0;
      int type = 0;
      double diameter = 0.0, density = 0.0, x = 0.0, y = 0.0, z = 0.0;
      if (!(s >> id >> type >> diameter >> density >> x >> y >> z)) {
        throw std::runtime_error(
            fmt::format("{}: bad Atoms line '{}' (want id type diameter density x y z)", file, line));
      }
      // The density column is the peers' sphere-formula equivalent of the
      // disc mass (7800*3/(4R)); the mass is set from rho below instead.
      data.id.push_back(id);
      data.radius.push_back(0.5 * diameter);
      data.x.push_back(x);
      data.y.push_back(y);
    } else {
      std::int64_t id = 0;
      double vx = 0.0, vy = 0.0;
      if (!(s >> id >> vx >> vy)) throw std::runtime_error(fmt::format("{}: bad Velocities line '{}'", file, line));
      data.velocity[id] = {vx, vy};
    }
  }
  if (data.id.empty()) throw std::runtime_error(fmt::format("{}: no Atoms section", file));
  if (atom_count >= 0 && static_cast<std::size_t>(atom_count) != data.id.size()) {
    throw std::runtime_error(fmt::format("{}: header says {} atoms, read {}", file, atom_count, data.id.size()));
  }
  return data;
}

// The peers' analyze.py packing(), line for line (W = 0.35).
struct Packing {
  double height, phi_bulk, phi_core;
};

Packing packing(const std::vector<double>& radius, const std::vector<double>& px, const std::vector<double>& py,
                double W) {
  const std::size_t n = radius.size();
  const double rmax = *std::max_element(radius.begin(), radius.end());
  const double cw = 2 * rmax;
  const long nc = static_cast<long>(W / cw);
  std::vector<double> tops(static_cast<std::size_t>(nc), 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    const long c = std::min(static_cast<long>(px[k] / cw), nc - 1);
    if (c < 0) continue;  // Python would index from the end; cannot happen inside the box
    tops[static_cast<std::size_t>(c)] = std::max(tops[static_cast<std::size_t>(c)], py[k] + radius[k]);
  }
  double h = 0.0;
  for (const double t : tops) h += t;
  h /= static_cast<double>(nc);
  double area = 0.0;
  for (const double r : radius) area += std::numbers::pi * r * r;
  const double phi_bulk = area / (W * h);

  const double cell = 2 * rmax;
  std::map<std::pair<long, long>, std::vector<std::size_t>> grid;
  for (std::size_t k = 0; k < n; ++k) {
    grid[{static_cast<long>(px[k] / cell), static_cast<long>(py[k] / cell)}].push_back(k);
  }
  const double dx = 0.0005;
  const double x0 = 0.03, x1 = W - 0.03, y0 = 0.03, y1 = h - 0.03;
  long tot = 0, hit = 0;
  for (double y = y0; y < y1; y += dx) {
    for (double x = x0; x < x1; x += dx) {
      ++tot;
      const long cx = static_cast<long>(x / cell), cy = static_cast<long>(y / cell);
      bool found = false;
      for (long i = cx - 1; i <= cx + 1 && !found; ++i) {
        for (long j = cy - 1; j <= cy + 1 && !found; ++j) {
          const auto at = grid.find({i, j});
          if (at == grid.end()) continue;
          for (const std::size_t k : at->second) {
            if ((x - px[k]) * (x - px[k]) + (y - py[k]) * (y - py[k]) < radius[k] * radius[k]) {
              found = true;
              break;
            }
          }
        }
      }
      hit += found;
    }
  }
  return {h, phi_bulk, tot > 0 ? static_cast<double>(hit) / static_cast<double>(tot) : 0.0};
}

// FNV-1a over the bytes of the final positions, velocities and spins: equal
// hashes for runs that are bit-identical (any thread count).
std::uint64_t state_hash(const dem::Particles<2>& p) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&](const void* data, std::size_t bytes) {
    const auto* c = static_cast<const unsigned char*>(data);
    for (std::size_t k = 0; k < bytes; ++k) h = (h ^ c[k]) * 1099511628211ull;
  };
  mix(p.position.data(), p.position.size() * sizeof(p.position[0]));
  mix(p.velocity.data(), p.velocity.size() * sizeof(p.velocity[0]));
  mix(p.spin.data(), p.spin.size() * sizeof(p.spin[0]));
  return h;
}

// Spatial order (rows of cells 2 r_max high, x within a row), for --sort.
std::vector<std::size_t> spatial_order(const DataFile& data) {
  const double cell = 2.0 * *std::max_element(data.radius.begin(), data.radius.end());
  std::vector<std::size_t> order(data.id.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  auto key = [&](std::size_t k) {
    return std::pair{static_cast<long>(std::floor(data.y[k] / cell)), static_cast<long>(std::floor(data.x[k] / cell))};
  };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return key(a) < key(b); });
  return order;
}

void write_dump(const std::string& file, const dem::Simulation<2>& simulation, double width, double height) {
  const auto& p = simulation.particles();
  std::vector<std::size_t> order(p.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p.id[a] < p.id[b]; });
  std::ofstream out(file);
  if (!out) throw std::runtime_error(fmt::format("cannot write {}", file));
  out << fmt::format("ITEM: TIMESTEP\n{}\nITEM: NUMBER OF ATOMS\n{}\nITEM: BOX BOUNDS ff ff pp\n", simulation.cycle(),
                     p.size());
  out << fmt::format("0 {:.9g}\n0 {:.9g}\n-0.5 0.5\nITEM: ATOMS id radius x y\n", width, height);
  for (const std::size_t k : order) {
    out << fmt::format("{} {:.12g} {:.12g} {:.12g}\n", p.id[k], p.radius[k], p.position[k].x(), p.position[k].y());
  }
  if (!out) throw std::runtime_error(fmt::format("error writing {}", file));
}

int usage(const char* program) {
  fmt::print(stderr, "usage: {} model1_2d|model2_2d DATAFILE [--steps N] [--threads T] [--dump FILE] [--sort] [--zeta Z]\n", program);
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) return usage(argv[0]);
  const std::string_view case_name = argv[1];
  const PeerCase* pc = nullptr;
  for (const auto& c : peer_cases) {
    if (c.name == case_name) pc = &c;
  }
  if (!pc) {
    fmt::print(stderr, "unknown case '{}'\n", case_name);
    return usage(argv[0]);
  }
  const std::string data_file = argv[2];
  long steps = pc->steps;
  std::string dump_file;
  bool sort = false;
  int threads = 1;
  double zeta = dem::damping_ratio_from_restitution(0.5);
  for (int a = 3; a < argc; ++a) {
    const std::string_view arg = argv[a];
    if (arg == "--steps" && a + 1 < argc) {
      char* end = nullptr;
      steps = std::strtol(argv[++a], &end, 10);
      if (*end != '\0' || steps <= 0) {
        fmt::print(stderr, "--steps wants a positive integer\n");
        return 1;
      }
    } else if (arg == "--threads" && a + 1 < argc) {
      char* end = nullptr;
      threads = static_cast<int>(std::strtol(argv[++a], &end, 10));
      if (*end != '\0' || threads <= 0) {
        fmt::print(stderr, "--threads wants a positive integer\n");
        return 1;
      }
    } else if (arg == "--dump" && a + 1 < argc) {
      dump_file = argv[++a];
    } else if (arg == "--zeta" && a + 1 < argc) {
      char* end = nullptr;
      zeta = std::strtod(argv[++a], &end);
      if (*end != '\0' || !(zeta >= 0.0 && zeta < 1.0)) {
        fmt::print(stderr, "--zeta wants a number in [0, 1)\n");
        return 1;
      }
    } else if (arg == "--sort") {
      sort = true;
    } else {
      return usage(argv[0]);
    }
  }

  DataFile data;
  try {
    data = read_data(data_file);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  }

  std::vector<std::size_t> order(data.id.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  if (sort) order = spatial_order(data);
  dem::Particles<2> particles;
  for (const std::size_t k : order) {
    Eigen::Vector2d v = Eigen::Vector2d::Zero();
    if (const auto at = data.velocity.find(data.id[k]); at != data.velocity.end()) {
      v = {at->second.first, at->second.second};
    }
    particles.add(data.id[k], {data.x[k], data.y[k]}, data.radius[k], rho, v);
  }

  // The box: floor y = 0, side walls x = 0 and x = W; open top. The peers'
  // walls are infinite planes; ours are segments, made twice the box height.
  const double top = 2.0 * std::max(data.yhi, *std::max_element(data.y.begin(), data.y.end()));
  const double W = pc->width;
  std::vector<dem::Wall<2>> walls(3);
  walls[0].index = 0, walls[0].a = {0.0, 0.0}, walls[0].b = {W, 0.0};    // floor
  walls[1].index = 1, walls[1].a = {W, 0.0}, walls[1].b = {W, top};      // right
  walls[2].index = 2, walls[2].a = {0.0, top}, walls[2].b = {0.0, 0.0};  // left
  dem::connect_walls(walls);

  dem::SimulationSettings<2> settings;
  settings.gravity = Eigen::Vector2d(0.0, -9.81);
  settings.particle_law.normal.kn = 1e8;
  settings.particle_law.shear = {1e8, 0.1};
  settings.particle_law.dashpot.damping_ratio = zeta;
  settings.wall_law.normal.kn = 1e8;
  settings.wall_law.shear = {1e8, 0.3};
  settings.wall_law.dashpot.damping_ratio = zeta;
  settings.local_damping = 0.0;
  settings.skin = pc->skin;
  // Fixed step for the whole run: never adaptive (the solver checks the fixed
  // step against the critical step of the current contacts every cycle).
  settings.time_step = {pc->dt, std::numeric_limits<long>::max(), 0.8};
  settings.end.cycles = steps;
  settings.end.time = 0.0;
  settings.end.equilibrium = false;
  settings.threads = threads;

  const std::size_t n = particles.size();
  fmt::print("DieFill peer case {}: {} discs from {}{}, box x 0..{} m, floor y = 0, open top\n", pc->name, n, data_file,
             sort ? " (spatially sorted)" : "", W);
  fmt::print(
      "kn = ks = 1e8 N/m, mu 0.1 / wall 0.3, viscous normal damping zeta {:.4f} (e = 0.5: {:.4f}), no local damping, "
      "dt {:g} s fixed, skin {:g} m, {} steps\n",
      zeta, dem::damping_ratio_from_restitution(0.5), pc->dt, pc->skin, steps);

  double seconds = 0.0;
  std::optional<dem::Simulation<2>> simulation;
  try {
    simulation.emplace(std::move(walls), std::move(particles), settings);
    const auto start = std::chrono::steady_clock::now();
    simulation->run();
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: the DieFill run failed{}: {}\n",
               simulation ? fmt::format(" at cycle {}", simulation->cycle()) : std::string(), e.what());
    return 2;
  }

  std::size_t pair_contacts = 0, wall_contacts = 0;
  for (const auto& c : simulation->contacts()) (c.wall ? wall_contacts : pair_contacts) += 1;
  const double rate = static_cast<double>(n) * static_cast<double>(simulation->cycle()) / seconds;
  fmt::print("Loop time of {:.6g} on {} procs for {} steps with {} atoms\n", seconds, threads, simulation->cycle(), n);
  fmt::print("N: {}\nsteps: {}\nsimulated time: {:.6g} s\nloop seconds: {:.4f}\nparticle-steps/s: {:.4g}\n", n,
             simulation->cycle(), simulation->time(), seconds, rate);
  fmt::print("contacts at the end: {} ({} particle-particle, {} particle-wall)\n", pair_contacts + wall_contacts,
             pair_contacts, wall_contacts);
  fmt::print("kinetic energy at the end: {:.6g} J (translational + rotational)\n", simulation->kinetic_energy());
  fmt::print("state hash: {:016x}\n", state_hash(simulation->particles()));

  const auto& p = simulation->particles();
  if (pc->packing) {
    std::vector<double> px(p.size()), py(p.size());
    for (std::size_t k = 0; k < p.size(); ++k) px[k] = p.position[k].x(), py[k] = p.position[k].y();
    const Packing pk = packing(p.radius, px, py, W);
    fmt::print("bed height: {:.4f} m\nphi_bulk: {:.4f}\nphi_core: {:.4f}\n", pk.height, pk.phi_bulk, pk.phi_core);
  }
  if (!dump_file.empty()) {
    try {
      write_dump(dump_file, *simulation, W, top);
    } catch (const std::exception& e) {
      fmt::print(stderr, "error: {}\n", e.what());
      return 1;
    }
    fmt::print("final particles: {}\n", dump_file);
  }
  return 0;
}
