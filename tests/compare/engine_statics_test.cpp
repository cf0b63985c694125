// The dump lines (engines/dump_commands) run in LAMMPS and LIGGGHTS and read back
// by compare's reader, against statics: three disks of radius 5 mm at rest in a
// 20 mm wide box (two on the floor touching the side walls, one on top;
// tests/compare/engine_box.toml), on 1 and 2 MPI ranks. Skipped where lmp,
// liggghts or mpirun is not installed.
//
// Tolerances: the bed is at rest after 0.2 s (its speeds fall below 1e-8 m/s), so
// what does not balance is its residual acceleration: 1e-6 of the weight is far
// above that and far below any force the reader could misplace (a lost contact
// or a flipped pair is a whole share of the weight). Positions round-trip at the
// dumps' 17 digits, so the start equals the data file's exactly; 2 ranks add the
// same forces in another order, to 1e-12 of the weight.

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <tuple>

#include "compare/engine_dump.hpp"
#include "engines/dump_commands.hpp"
#include "engines/manifest.hpp"
#include "geometry/study_file.hpp"

namespace fs = std::filesystem;
using namespace diefill;
using engines::Engine;

namespace {

constexpr double kGravity = 9.81;
constexpr long kSteps = 200000, kEvery = 100000;
constexpr double kTimeStep = 1e-6;
// The data file's centres: the pyramid of three touching disks of diameter 10 mm.
const double kCentres[3][2] = {{0.005, 0.005}, {0.015, 0.005}, {0.010, 0.01366025403784439}};

bool installed(const std::string& command) {
  return std::system(("command -v " + command + " >/dev/null").c_str()) == 0;
}

std::string data_file(int atom_types) {
  std::string s = "diefill engine statics test\n\n3 atoms\n" + std::to_string(atom_types) +
                  " atom types\n\n-0.001 0.021 xlo xhi\n-0.001 0.031 ylo yhi\n-0.5 0.5 zlo zhi\n\nAtoms # sphere\n\n";
  for (int k = 0; k < 3; ++k) s += fmt::format("{} 1 0.01 2500 {} {} 0\n", k + 1, kCentres[k][0], kCentres[k][1]);
  return s;
}

std::string lammps_deck() {
  const std::string law = "granular hooke 1e5 0.5 tangential linear_history 1e5 0 0.5 damping tsuji limit_damping";
  std::string s =
      "units si\ndimension 2\natom_style sphere\nboundary f f p\ncomm_modify vel yes\nnewton off\n"
      "processors * 1 1\nread_data data.diefill\npair_style granular\npair_coeff * * hooke 1e5 0.5 "
      "tangential linear_history 1e5 0 0.5 damping tsuji limit_damping\n";
  // The floor (edge 0), the left wall (edge 3), the right wall (edge 1): one solid block each.
  const char* blocks[3] = {"INF INF INF 0", "INF 0 INF INF", "0.02 INF INF INF"};
  for (int k = 0; k < 3; ++k) {
    s += fmt::format(
        "region dfblock{0} block {1} INF INF side out\nfix dfwall{0} all wall/gran/region {2} region "
        "dfblock{0} contacts\n",
        k, blocks[k], law);
  }
  s += "fix move all nve/sphere disc\nfix flat all enforce2d\nfix down all gravity 9.81 vector 0 -1 0\n";
  s += fmt::format("timestep {}\n", kTimeStep);
  s += engines::lammps_dump_commands({2, kEvery, "dump", {"dfwall0", "dfwall1", "dfwall2"}});
  return s + fmt::format("run {}\n", kSteps);
}

std::string liggghts_deck() {
  std::string s =
      "atom_style granular\natom_modify map array\ndimension 2\nboundary f f p\nnewton off\n"
      "communicate single vel yes\nunits si\nprocessors * 1 1\nread_data data.diefill\n"
      "set type 1 density 25\nneighbor 0.001 bin\nneigh_modify delay 0\n";
  for (const char* p : {"kn 1e5", "kt 1e5", "gamman 5000", "gammat 5000", "coefficientFriction 0.5"}) {
    const std::string name = std::string(p).substr(0, std::string(p).find(' '));
    const std::string value = std::string(p).substr(name.size() + 1);
    s += fmt::format("fix m_{0} all property/global {0} peratomtypepair 2 {1} {1} {1} {1}\n", name, value);
  }
  s += "pair_style gran model hooke/stiffness tangential history limitForce on tangential_damping off\npair_coeff * *\n"
       "fix dfmesh all mesh/surface file die.stl type 2\n"
       "fix dfwalls all wall/gran model hooke/stiffness tangential history mesh n_meshes 1 meshes dfmesh\n"
       "fix move all nve/sphere\nfix flat all enforce2d\nfix down all gravity 9.81 vector 0 -1 0\n";
  s += fmt::format("timestep {}\n", kTimeStep);
  s += engines::liggghts_dump_commands({2, kEvery, "dump", {}});
  return s + fmt::format("run {}\n", kSteps);
}

// The box's floor and side walls as an STL, each edge extruded over z in [-0.5, 0.5].
std::string box_stl() {
  const double edges[3][4] = {{-0.001, 0, 0.021, 0}, {0, 0.031, 0, 0}, {0.02, 0, 0.02, 0.031}};
  std::string s = "solid die\n";
  for (const auto& e : edges) {
    const double p[4][3] = {{e[0], e[1], -0.5}, {e[2], e[3], -0.5}, {e[2], e[3], 0.5}, {e[0], e[1], 0.5}};
    for (const auto& t : {std::array<int, 3>{0, 1, 2}, std::array<int, 3>{0, 2, 3}}) {
      s += " facet normal 0 0 0\n  outer loop\n";
      for (int v : t) s += fmt::format("   vertex {} {} {}\n", p[v][0], p[v][1], p[v][2]);
      s += "  endloop\n endfacet\n";
    }
  }
  return s + "endsolid die\n";
}

// Writes the deck, its data file and manifest into a fresh folder and runs it on `ranks` ranks.
fs::path run_deck(Engine engine, int ranks, const Study& study) {
  const fs::path dir = fs::temp_directory_path() / ("diefill-engine-statics-" + std::to_string(::getpid())) /
                       fmt::format("{}-{}", engines::engine_name(engine), ranks);
  fs::remove_all(dir);
  fs::create_directories(dir / "dump");
  const bool lammps = engine == Engine::lammps;
  std::ofstream(dir / "in.deck") << (lammps ? lammps_deck() : liggghts_deck());
  std::ofstream(dir / "data.diefill") << data_file(lammps ? 1 : 2);  // LIGGGHTS: the mesh is type 2
  if (!lammps) std::ofstream(dir / "die.stl") << box_stl();
  engines::ExportManifest m;
  m.engine = engine;
  m.study_name = study.name;
  m.study_resolved = to_toml(study);
  m.time_step = kTimeStep;
  m.dump_every = kEvery;
  m.steps = kSteps;
  m.particles = 3;
  if (lammps) {
    m.walls = {{"dfwall0", {0}}, {"dfwall1", {3}}, {"dfwall2", {1}}};
  } else {
    m.walls = {{"dfwalls", {0, 1, 3}}};  // the mesh wall's fix: every edge
  }
  engines::write_manifest(dir / "diefill-export.json", m);
  const std::string command = fmt::format(
      "cd '{}' && mpirun -np {} --allow-run-as-root --oversubscribe {} -in in.deck "
      "> log.txt 2>&1",
      dir.string(), ranks, lammps ? "lmp" : "liggghts");
  EXPECT_EQ(std::system(command.c_str()), 0) << "see " << (dir / "log.txt").string();
  return dir;
}

// Each particle's contact forces and its weight add to nothing; the walls carry the whole weight.
void expect_statics(const compare::DemFrame& f) {
  const auto& p = f.particles;
  ASSERT_EQ(p.size(), 3u);
  std::vector<Eigen::Vector2d> net(3, Eigen::Vector2d::Zero());
  auto index = [&](int64_t id) {
    return static_cast<std::size_t>(std::find(p.id.begin(), p.id.end(), id) - p.id.begin());
  };
  double weight = 0.0, walls_up = 0.0;
  for (std::size_t k = 0; k < 3; ++k) {
    weight += p.mass[k] * kGravity;
    net[k].y() -= p.mass[k] * kGravity;
  }
  for (const auto& c : f.contacts) {
    const Eigen::Vector2d on_i = -c.normal_force * c.normal + c.shear_force;
    net[index(c.id_i)] += on_i;
    if (c.wall) {
      walls_up += on_i.y();
    } else {
      net[index(c.id_j_or_wall)] -= on_i;  // equal and opposite on the other particle
    }
  }
  EXPECT_NEAR(walls_up, weight, 1e-6 * weight);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_LT(net[k].norm(), 1e-6 * weight) << "particle " << p.id[k];
  // Two on the floor (the side walls may or may not touch: the bottom disks sit at 5 mm from
  // them, less what their pair contact pushes them apart), two pairs carrying the top disk.
  EXPECT_EQ(
      std::count_if(f.contacts.begin(), f.contacts.end(), [](const auto& c) { return c.wall && c.id_j_or_wall == 0; }),
      2);
  EXPECT_EQ(
      std::count_if(f.contacts.begin(), f.contacts.end(), [](const auto& c) { return !c.wall && c.id_j_or_wall == 3; }),
      2);
}

void engine_at_rest(Engine engine, const std::string& executable) {
  if (!installed(executable) || !installed("mpirun")) GTEST_SKIP() << executable << " or mpirun is not installed";
  const Study study = load_study(fs::path(DIEFILL_SOURCE_DIR) / "tests/compare/engine_box.toml");
  compare::DemFrame last[2];
  for (int ranks : {1, 2}) {
    const compare::EngineDump dump = compare::open_engine_dump(run_deck(engine, ranks, study), engine, study);
    ASSERT_EQ(dump.steps, (std::vector<long>{0, kEvery, kSteps}));
    // The start is the data file's, to the last digit.
    const compare::DemFrame start = compare::read_engine_frame(dump, study, 0);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(start.particles.position[k].x(), kCentres[k][0]);
      EXPECT_EQ(start.particles.position[k].y(), kCentres[k][1]);
    }
    last[ranks - 1] = compare::read_engine_frame(dump, study, 2);
    EXPECT_DOUBLE_EQ(last[ranks - 1].time, kSteps * kTimeStep);
    expect_statics(last[ranks - 1]);
  }
  // 2 ranks read as 1 does: the same particles and contacts, in the same order.
  ASSERT_EQ(last[0].contacts.size(), last[1].contacts.size());
  auto key = [](const auto& c) { return std::tuple(c.wall, c.id_i, c.id_j_or_wall); };
  for (auto& f : last)
    std::sort(f.contacts.begin(), f.contacts.end(), [&](const auto& a, const auto& b) { return key(a) < key(b); });
  const double weight = 3 * last[0].particles.mass[0] * kGravity;
  for (std::size_t k = 0; k < 3; ++k)
    EXPECT_NEAR((last[0].particles.position[k] - last[1].particles.position[k]).norm(), 0.0, 1e-15);
  for (std::size_t c = 0; c < last[0].contacts.size(); ++c) {
    EXPECT_EQ(key(last[0].contacts[c]), key(last[1].contacts[c]));
    EXPECT_NEAR(last[0].contacts[c].normal_force, last[1].contacts[c].normal_force, 1e-12 * weight);
    EXPECT_NEAR((last[0].contacts[c].shear_force - last[1].contacts[c].shear_force).norm(), 0.0, 1e-12 * weight);
  }
  if (!::testing::Test::HasFailure()) {
    fs::remove_all(fs::temp_directory_path() / ("diefill-engine-statics-" + std::to_string(::getpid())));
  }
}

}  // namespace

TEST(EngineStatics, LammpsDumpsOfABedAtRestBalanceItsWeight) { engine_at_rest(Engine::lammps, "lmp"); }

TEST(EngineStatics, LiggghtsDumpsOfABedAtRestBalanceItsWeight) { engine_at_rest(Engine::liggghts, "liggghts"); }
