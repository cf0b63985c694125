// compare's reader of LAMMPS and LIGGGHTS dumps (compare/engine_dump.hpp) on
// small hand-written dump files whose contacts were worked out by hand: a 3-4-5
// triangle between two disks of radius 3 mm (5 mm apart: overlap 1 mm, contact
// point 2.5 mm from the first centre along the normal), a disk on the floor and
// one against the right wall of a 20 x 30 mm box (tests/compare/engine_box.toml:
// edge 0 the floor, 1 the right wall, 3 the left). The numbers are exact in the
// files and the formulas add and multiply a few of them, so the tolerance is
// 1e-12 (round-off of such a sum), relative to the numbers' size of 1.

#include "compare/engine_dump.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "compare/dem_source.hpp"
#include "engines/manifest.hpp"
#include "geometry/study_file.hpp"

namespace fs = std::filesystem;
using namespace diefill;
using compare::DemFrame;
using engines::Engine;

namespace {

constexpr double kTol = 1e-12;

Study box_study(std::vector<Override> overrides = {}) {
  return load_study(fs::path(DIEFILL_SOURCE_DIR) / "tests/compare/engine_box.toml", overrides);
}

// A fresh export folder with a manifest of `study` for `engine`.
fs::path export_folder(const std::string& name, const Study& study, Engine engine,
                       std::vector<engines::WallFix> walls) {
  const fs::path dir = fs::temp_directory_path() / ("diefill-engine-dump-" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir / "dump");
  engines::ExportManifest m;
  m.engine = engine;
  m.study_name = study.name;
  m.study_text = study.text;
  m.study_resolved = to_toml(study);
  m.dimension = study.die.is_3d() ? 3 : 2;
  m.depth = study.die.depth;
  m.periodic_z = study.die.periodic_depth;
  m.time_step = 1e-6;
  m.dump_every = 10;
  m.steps = 10;
  m.particles = study.particle_count();
  m.walls = std::move(walls);
  engines::write_manifest(dir / "diefill-export.json", m);
  return dir;
}

void write(const fs::path& file, const std::string& text) { std::ofstream(file) << text; }

// A dump's header: step, row count, the box, the item's name and columns.
std::string header(long step, int rows, const std::string& item, const std::string& columns) {
  return "ITEM: TIMESTEP\n" + std::to_string(step) + "\nITEM: NUMBER OF " + (item == "ATOMS" ? "ATOMS" : "ENTRIES") +
         "\n" + std::to_string(rows) +
         "\nITEM: BOX BOUNDS ff ff pp\n-0.001 0.021\n-0.001 0.031\n0 0.01\nITEM: " + item + " " + columns + "\n";
}

const std::string kParticleColumns = "id type radius mass x y z vx vy vz fx fy fz omegax omegay omegaz";

// Particles 2, 1, 3 (out of id order, as two ranks may write them); z as given.
void write_particles(const fs::path& dir, long step, double z1 = 0.0, double z3 = 0.0) {
  write(dir / "dump" / ("particles." + std::to_string(step) + ".dump"),
        header(step, 3, "ATOMS", kParticleColumns) +
            "2 1 0.003 0.002 0.018 0.003 0 0 0 0 0 0 0 0 0 0\n"
            "1 1 0.003 0.002 0.004 0.003 " +
            std::to_string(z1) +
            " 0.1 0.2 0 0 0 0 0 0 3\n"
            "3 1 0.003 0.002 0.007 0.007 " +
            std::to_string(z3) + " 0 0 0 0 0 0 0 0 0\n");
}

std::string lammps_pair_columns() {
  std::string c = "c_dfpairids[1] c_dfpairids[2]";
  for (int k = 1; k <= 9; ++k) c += " c_dfpair[" + std::to_string(k) + "]";
  return c;
}
std::string liggghts_columns(const std::string& compute) {
  std::string c;
  for (int k = 1; k <= 12; ++k) c += (k > 1 ? " c_" : "c_") + compute + "[" + std::to_string(k) + "]";
  return c;
}
std::string lammps_wall_columns(const std::string& fix) {
  std::string c = "id";
  for (int k = 1; k <= 8; ++k) c += " f_" + fix + "[" + std::to_string(k) + "]";
  return c;
}

// The folder as a finished run leaves it: at every particle dump the deck also
// writes the pairs and each wall's contacts, empty where there are none.
fs::path completed(const fs::path& dir) {
  const engines::ExportManifest m = engines::read_manifest(dir / "diefill-export.json");
  for (const auto& entry : fs::directory_iterator(dir / "dump")) {
    const std::string name = entry.path().filename().string();
    if (!name.starts_with("particles.")) continue;
    const long step = std::strtol(name.c_str() + std::string("particles.").size(), nullptr, 10);
    std::string at = ".";  // built by appends: GCC 12 warns falsely (-Wrestrict) on "." + std::string
    at += std::to_string(step);
    at += ".dump";
    auto ensure = [&](const std::string& file, const std::string& item, const std::string& columns) {
      if (!fs::exists(dir / "dump" / file)) write(dir / "dump" / file, header(step, 0, item, columns));
    };
    if (m.engine == Engine::lammps) {
      ensure("pairs" + at, "ENTRIES", lammps_pair_columns());
      for (const auto& fix : m.walls) ensure("walls-" + fix.id + at, "ATOMS", lammps_wall_columns(fix.id));
    } else {
      ensure("pairs" + at, "ENTRIES", liggghts_columns("dfpair"));
      ensure("walls" + at, "ENTRIES", liggghts_columns("dfwallc"));
    }
  }
  return dir;
}

fs::path lammps_2d(const std::string& name, const Study& study) {
  const fs::path dir = export_folder(name, study, Engine::lammps, {{"dfwall0", {0}}, {"dfwall1", {1, 3}}});
  write_particles(dir, 0);
  write_particles(dir, 10);
  // Pair 3-1 as I = 3: normal force on 3 (1.2, 1.6), tangential (0.4, -0.3), x_3 - x_1 = (0.003, 0.004);
  // pair 1-2, 14 mm apart, is a neighbour only.
  write(dir / "dump/pairs.10.dump", header(10, 2, "ENTRIES", lammps_pair_columns()) +
                                        "3 1 1.2 1.6 0 0.4 -0.3 0 0.003 0.004 0\n1 2 0 0 0 0 0 0 -0.014 0 0\n");
  // Particle 1 on the floor: force (0.1, 3) at (0.004, 0); particle 2 against the right wall.
  write(dir / "dump/walls-dfwall0.10.dump",
        header(10, 1, "ATOMS", lammps_wall_columns("dfwall0")) + "1 1 0.1 3 0 0.004 0 0 0.003\n");
  write(dir / "dump/walls-dfwall1.10.dump", header(10, 2, "ATOMS", lammps_wall_columns("dfwall1")) +
                                                "2 1 -0.5 0 0 0.02 0.003 0 0.003\n3 0 0 0 0 0 0 0 0\n");
  return completed(dir);
}

fs::path liggghts_2d(const std::string& name, const Study& study) {
  const fs::path dir = export_folder(name, study, Engine::liggghts, {{"dfwalls", {0, 1, 3}}});
  write_particles(dir, 0);
  write_particles(dir, 10);
  // x_3, x_1, ids 3 1, not periodic, the whole force on 3: (1.2, 1.6) + (0.4, -0.3).
  write(dir / "dump/pairs.10.dump",
        header(10, 1, "ENTRIES", liggghts_columns("dfpair")) + "0.007 0.007 0 0.004 0.003 0 3 1 0 1.6 1.3 0\n");
  // Contact point, centre, mesh, triangle, atom, force on the atom.
  write(dir / "dump/walls.10.dump", header(10, 2, "ENTRIES", liggghts_columns("dfwallc")) +
                                        "0.004 0 0 0.004 0.003 0 0 1 1 0.1 3 0\n"
                                        "0.02 0.003 0 0.018 0.003 0 0 3 2 -0.5 0 0\n");
  return completed(dir);
}

const dem::ContactRecord<2>* find(const DemFrame& f, bool wall, int64_t i) {
  for (const auto& c : f.contacts) {
    if (c.wall == wall && c.id_i == i) return &c;
  }
  return nullptr;
}

// What both engines' 2D dumps above stand for.
void expect_hand_contacts(const DemFrame& f) {
  ASSERT_EQ(f.contacts.size(), 3u);
  const auto* pair = find(f, false, 1);
  ASSERT_NE(pair, nullptr);
  EXPECT_EQ(pair->id_j_or_wall, 3);  // ordered i < j
  EXPECT_NEAR(pair->normal.x(), 0.6, kTol);
  EXPECT_NEAR(pair->normal.y(), 0.8, kTol);
  EXPECT_NEAR(pair->normal_force, 2.0, kTol);
  EXPECT_NEAR(pair->shear_force.x(), -0.4, kTol);  // on particle 1: opposite to that on 3
  EXPECT_NEAR(pair->shear_force.y(), 0.3, kTol);
  EXPECT_NEAR(pair->contact_point.x(), 0.0055, kTol);
  EXPECT_NEAR(pair->contact_point.y(), 0.005, kTol);
  const auto* floor = find(f, true, 1);
  ASSERT_NE(floor, nullptr);
  EXPECT_EQ(floor->id_j_or_wall, 0);
  EXPECT_NEAR(floor->normal.y(), -1.0, kTol);
  EXPECT_NEAR(floor->normal_force, 3.0, kTol);
  EXPECT_NEAR(floor->shear_force.x(), 0.1, kTol);
  EXPECT_NEAR(floor->shear_force.y(), 0.0, kTol);
  EXPECT_NEAR(floor->contact_point.y(), 0.0, kTol);
  const auto* side = find(f, true, 2);
  ASSERT_NE(side, nullptr);
  EXPECT_EQ(side->id_j_or_wall, 1);  // the right wall, not the left one its fix also carries
  EXPECT_NEAR(side->normal.x(), 1.0, kTol);
  EXPECT_NEAR(side->normal_force, 0.5, kTol);
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "no error";
}

// The message reading the last dumped step of a LAMMPS export gives.
std::string lammps_read_error(const fs::path& dir, const Study& study) {
  return message_of([&] {
    const compare::EngineDump dump = compare::open_engine_dump(completed(dir), Engine::lammps, study);
    compare::read_engine_frame(dump, study, dump.steps.size() - 1);
  });
}

}  // namespace

TEST(EngineDump, LammpsTwoDimensionalDumpsReadAsWorkedOutByHand) {
  const Study study = box_study();
  const fs::path dir = lammps_2d("lammps-2d", study);
  const compare::EngineDump dump = compare::open_engine_dump(completed(dir), Engine::lammps, study);
  ASSERT_EQ(dump.steps, (std::vector<long>{0, 10}));
  const DemFrame f = compare::read_engine_frame(dump, study, 1);
  EXPECT_EQ(f.dimension, 2);
  EXPECT_EQ(f.cycle, 10);
  EXPECT_DOUBLE_EQ(f.time, 1e-5);  // step x time step
  ASSERT_EQ(f.particles.size(), 3u);
  EXPECT_EQ(f.particles.id, (std::vector<int64_t>{1, 2, 3}));  // in id order
  EXPECT_DOUBLE_EQ(f.particles.position[0].x(), 0.004);
  EXPECT_DOUBLE_EQ(f.particles.velocity[0].y(), 0.2);
  EXPECT_DOUBLE_EQ(f.particles.spin[0], 3.0);
  EXPECT_DOUBLE_EQ(f.particles.mass[2], 0.002);
  EXPECT_EQ(f.particles_departed, 0);
  expect_hand_contacts(f);
}

TEST(EngineDump, LiggghtsTwoDimensionalDumpsReadAsWorkedOutByHand) {
  const Study study = box_study();
  const compare::EngineDump dump =
      compare::open_engine_dump(liggghts_2d("liggghts-2d", study), Engine::liggghts, study);
  expect_hand_contacts(compare::read_engine_frame(dump, study, 1));
}

TEST(EngineDump, TheFrameNearestATimeAndTheLastWithoutOne) {
  const Study study = box_study();
  const compare::DemSource source{compare::DemSource::Kind::lammps, lammps_2d("near", study)};
  EXPECT_EQ(compare::read_source_frame(source, study, 4e-6).cycle, 0);
  EXPECT_EQ(compare::read_source_frame(source, study, 6e-6).cycle, 10);
  EXPECT_EQ(compare::read_source_frame(source, study).cycle, 10);
  // Each region's fill per dumped step, as diefill dem measures its own frames.
  const compare::RegionFillSeries series = compare::region_fill_series(source, study);
  ASSERT_EQ(series.times.size(), 2u);
  EXPECT_EQ(series.solid_fraction.size(), 2u);  // 2 steps x 1 region
  EXPECT_GT(series.solid_fraction[1], 0.0);
}

TEST(EngineDump, ThreeDimensionalFrontWallAndPeriodicPairs) {
  // Front wall: a contact at z = 0 is the front wall (edge count + 0 = 4), not the floor below it.
  const Study walled = box_study({{"die.depth", "0.01"}});
  fs::path dir = export_folder("liggghts-3d", walled, Engine::liggghts, {{"dfwalls", {0, 1, 3, -1, -2}}});
  write_particles(dir, 0, 0.003, 0.005);
  write(dir / "dump/walls.0.dump",
        header(0, 1, "ENTRIES", liggghts_columns("dfwallc")) + "0.004 0.003 0 0.004 0.003 0.003 0 7 1 0 0 2\n");
  DemFrame f =
      compare::read_engine_frame(compare::open_engine_dump(completed(dir), Engine::liggghts, walled), walled, 0);
  ASSERT_EQ(f.dimension, 3);
  ASSERT_EQ(f.contacts_3d.size(), 1u);
  EXPECT_EQ(f.contacts_3d[0].id_j_or_wall, 4);
  EXPECT_NEAR(f.contacts_3d[0].normal.z(), -1.0, kTol);
  EXPECT_NEAR(f.contacts_3d[0].normal_force, 2.0, kTol);
  // Periodic depth 30 mm: centres at z 1 mm and 29 mm touch across it, 2 mm apart; the
  // normal from 1 toward 3 points to -z, the contact point 1 mm from 1's centre (z = 0).
  const Study periodic = box_study({{"die.depth", "0.03"}, {"die.front_back", "\"periodic\""}});
  dir = export_folder("liggghts-periodic", periodic, Engine::liggghts, {{"dfwalls", {0, 1, 3}}});
  // Particle 3 put over particle 1 in x-y for this pair.
  write(dir / "dump/particles.0.dump", header(0, 3, "ATOMS", kParticleColumns) +
                                           "1 1 0.003 0.002 0.004 0.003 0.001 0 0 0 0 0 0 0 0 0\n"
                                           "2 1 0.003 0.002 0.018 0.003 0.005 0 0 0 0 0 0 0 0 0\n"
                                           "3 1 0.003 0.002 0.004 0.003 0.029 0 0 0 0 0 0 0 0 0\n");
  write(dir / "dump/pairs.0.dump",
        header(0, 1, "ENTRIES", liggghts_columns("dfpair")) + "0.004 0.003 0.001 0.004 0.003 0.029 1 3 1 0 0 2\n");
  f = compare::read_engine_frame(compare::open_engine_dump(completed(dir), Engine::liggghts, periodic), periodic, 0);
  EXPECT_DOUBLE_EQ(f.period_z, 0.03);
  ASSERT_EQ(f.contacts_3d.size(), 1u);
  EXPECT_NEAR(f.contacts_3d[0].normal.z(), -1.0, kTol);
  EXPECT_NEAR(f.contacts_3d[0].normal_force, 2.0, kTol);
  EXPECT_NEAR(f.contacts_3d[0].contact_point.z(), 0.0, kTol);
}

TEST(EngineDump, BadInputIsRefusedNamingWhatAndWhere) {
  const Study study = box_study();
  auto contains = [](const std::string& message, std::initializer_list<const char*> parts) {
    for (const char* p : parts) {
      if (message.find(p) == std::string::npos) return ::testing::AssertionFailure() << message << "\nlacks: " << p;
    }
    return ::testing::AssertionSuccess();
  };
  // An unknown engine prefix.
  EXPECT_TRUE(
      contains(message_of([] { compare::parse_dem_from("pfc:out/run"); }), {"pfc:out/run", "lammps or liggghts"}));
  // A folder without a manifest, and one without dumps.
  const fs::path empty = fs::temp_directory_path() / ("diefill-engine-dump-" + std::to_string(::getpid())) / "empty";
  fs::create_directories(empty);
  EXPECT_TRUE(contains(message_of([&] { compare::open_engine_dump(empty, Engine::lammps, study); }),
                       {empty.c_str(), "diefill-export.json"}));
  const fs::path no_dumps = export_folder("no-dumps", study, Engine::lammps, {});
  EXPECT_TRUE(contains(message_of([&] { compare::open_engine_dump(no_dumps, Engine::lammps, study); }),
                       {"no particle dumps", "particles.STEP.dump"}));
  // The other engine's export, and the other engine's dump in a LAMMPS folder.
  const fs::path liggghts = liggghts_2d("other-engine", study);
  EXPECT_TRUE(contains(message_of([&] { compare::open_engine_dump(liggghts, Engine::lammps, study); }),
                       {"written for LIGGGHTS, not LAMMPS", "--dem-from liggghts:"}));
  const fs::path mixed = lammps_2d("mixed", study);
  fs::copy_file(liggghts / "dump/pairs.10.dump", mixed / "dump/pairs.10.dump", fs::copy_options::overwrite_existing);
  EXPECT_TRUE(contains(lammps_read_error(mixed, study), {"pairs.10.dump", "a LIGGGHTS dump"}));
  // Another study's dumps: the key is named.
  const Study denser = box_study({{"powder.density", "3000"}});
  EXPECT_TRUE(
      contains(message_of([&] { compare::open_engine_dump(lammps_2d("other-study", denser), Engine::lammps, study); }),
               {"another study", "powder.density", "3000"}));
  // A missing column: named, with the file and the columns needed.
  const fs::path no_mass = lammps_2d("no-mass", study);
  write(no_mass / "dump/particles.10.dump",
        header(10, 1, "ATOMS", "id type radius x y z vx vy vz") + "1 1 0.003 0.004 0.003 0 0 0 0\n");
  EXPECT_TRUE(contains(lammps_read_error(no_mass, study),
                       {"particles.10.dump", "no column 'mass'", "needed: id radius mass x y vx vy"}));
  // A truncated file: fewer rows than announced, and a row cut short.
  const fs::path truncated = lammps_2d("truncated", study);
  write(truncated / "dump/particles.10.dump",
        header(10, 3, "ATOMS", kParticleColumns) + "1 1 0.003 0.002 0.004 0.003 0 0 0 0 0 0 0 0 0 0\n2 1 0.003 0.002");
  EXPECT_TRUE(contains(lammps_read_error(truncated, study),
                       {"particles.10.dump", "truncated", "row 2 has 4 of its 16 numbers"}));
  write(truncated / "dump/particles.10.dump", header(10, 3, "ATOMS", kParticleColumns));
  EXPECT_TRUE(contains(lammps_read_error(truncated, study), {"particles.10.dump", "truncated: 0 of the 3 rows"}));
  // A contact of a particle the particle dump lacks.
  const fs::path lacking = lammps_2d("lacking", study);
  write(lacking / "dump/particles.10.dump",
        header(10, 1, "ATOMS", kParticleColumns) + "1 1 0.003 0.002 0.004 0.003 0 0 0 0 0 0 0 0 0 0\n");
  EXPECT_TRUE(contains(lammps_read_error(lacking, study), {"pairs.10.dump", "particle 3", "lacks"}));
  // A wall's contacts missing at a dumped step (a run cut short): refused, not read as no contacts.
  const fs::path no_wall = lammps_2d("no-wall", study);
  fs::remove(no_wall / "dump/walls-dfwall0.10.dump");
  EXPECT_TRUE(contains(message_of([&] {
                         const compare::EngineDump dump = compare::open_engine_dump(no_wall, Engine::lammps, study);
                         compare::read_engine_frame(dump, study, dump.steps.size() - 1);
                       }),
                       {"walls-dfwall0.10.dump", "missing", "cut short"}));
  // The dumps of another seed's bed, or of a run to another end time: another study.
  const Study seeded = box_study({{"dem.seed", "7"}});
  EXPECT_TRUE(
      contains(message_of([&] { compare::open_engine_dump(lammps_2d("other-seed", seeded), Engine::lammps, study); }),
               {"another study", "dem.seed"}));
}
