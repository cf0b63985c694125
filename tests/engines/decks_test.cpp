// The exported decks (engines/decks.hpp, export.hpp) against hand
// computations: the data file reads back bit for bit, each engine's damping
// gives DieFill's damping ratio, and what an engine cannot run is refused.
#include "engines/decks.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include "dem/generation.hpp"
#include "dem/laws/linear_law.hpp"
#include "engines/engine_study.hpp"
#include "engines/export.hpp"
#include "geometry/study_file.hpp"

namespace diefill::engines {
namespace {

namespace fs = std::filesystem;
const std::string studies = DIEFILL_SOURCE_DIR "/studies/";

Study study(const std::string& name, const std::vector<std::string>& sets = {}) {
  std::vector<Override> overrides;
  for (const auto& a : sets) overrides.push_back(Override::parse(a));
  return load_study(studies + name + ".toml", overrides);
}

const std::string& file_text(const Deck& deck, const std::string& name) {
  for (const auto& f : deck.files) {
    if (f.name == name) return f.text;
  }
  throw std::runtime_error("no " + name);
}

// The words of the first line that starts with `start`.
std::vector<std::string> line_words(const std::string& text, const std::string& start) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(start, 0) == 0) {
      std::istringstream words(line);
      std::vector<std::string> out;
      for (std::string w; words >> w;) out.push_back(w);
      return out;
    }
  }
  return {};
}

void expect_refused(const Study& s, Engine engine, const std::string& says) {
  try {
    const EngineStudy es = engine_study(s, engine);
    if (engine == Engine::lammps) lammps_deck(es, s.die.outline);
    if (engine == Engine::liggghts) liggghts_deck(es, s.die.outline);
    ADD_FAILURE() << s.name << " was exported to " << engine_name(engine);
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
  }
}

// LAMMPS's tsuji damping takes a restitution and evaluates Tsuji's polynomial;
// its inverse must give back the coefficient to round-off, and refuse one
// outside the polynomial's range on [0, 1].
TEST(EngineDecks, TsujisPolynomialIsInvertedToRoundOff) {
  for (double alpha : {0.01, 0.2, 0.5105512752973036, 0.9, 1.2}) {
    EXPECT_NEAR(tsuji_alpha(tsuji_restitution_for_alpha(alpha)), alpha, 1e-13) << alpha;
  }
  EXPECT_NEAR(tsuji_alpha(0.0), 1.2728, 1e-15);
  EXPECT_THROW(tsuji_restitution_for_alpha(1.5), std::runtime_error);
}

// The data file holds the generated particles: every position and radius
// reads back as the same double (17 significant digits), ids from 1.
TEST(EngineDecks, DataFileReadsBackTheGeneratedParticlesBitForBit) {
  const Study s = study("ci-small");
  const auto generated = dem::generate_particles(s);
  const Deck deck = lammps_deck(engine_study(s, Engine::lammps), s.die.outline);
  std::istringstream in(file_text(deck, "data.diefill"));
  std::string line;
  while (std::getline(in, line) && line.rfind("Atoms", 0) != 0) {
  }
  std::getline(in, line);  // blank
  for (std::size_t k = 0; k < generated.size(); ++k) {
    ASSERT_TRUE(std::getline(in, line));
    std::istringstream words(line);
    long id = 0;
    int type = 0;
    double diameter = 0, density = 0, x = 0, y = 0, z = 1;
    words >> id >> type >> diameter >> density >> x >> y >> z;
    EXPECT_EQ(id, generated.id[k] + 1);
    EXPECT_EQ(0.5 * diameter, generated.radius[k]);
    EXPECT_EQ(x, generated.position[k].x());
    EXPECT_EQ(y, generated.position[k].y());
    EXPECT_EQ(z, 0.0);
    EXPECT_EQ(density, 7800.0);
  }
}

// LAMMPS: eta_n = alpha sqrt(m_eff kn) with alpha from the restitution given,
// and DieFill's c = 2 zeta sqrt(kn m_eff): the deck's restitution must give
// alpha = 2 zeta, zeta the damping ratio of an e = 0.5 impact that ends at zero
// force (checked here through the impact's closed form).
TEST(EngineDecks, LammpsDampingIsDieFillsDampingRatio) {
  const Study s = study("ci-small");
  const Deck deck = lammps_deck(engine_study(s, Engine::lammps), s.die.outline);
  const auto words = line_words(file_text(deck, "in.diefill"), "pair_coeff");
  ASSERT_GE(words.size(), 13u);
  EXPECT_EQ(words[3], "hooke");
  EXPECT_DOUBLE_EQ(std::stod(words[4]), 1e8);
  const double zeta = 0.5 * tsuji_alpha(std::stod(words[5]));
  EXPECT_NEAR(dem::restitution_of_damping_ratio(zeta), 0.5, 1e-12);
  EXPECT_EQ(words[6], "tangential");
  EXPECT_EQ(words[7], "linear_history");
  EXPECT_EQ(words[9], "0");  // no tangential dashpot, as DieFill's linear law
  EXPECT_DOUBLE_EQ(std::stod(words[10]), 0.1);
  EXPECT_NE(file_text(deck, "in.diefill").find("damping tsuji limit_damping"), std::string::npos);
  EXPECT_NE(file_text(deck, "in.diefill").find("set type 1 density/disc 7800"), std::string::npos);
  // One wall fix per block, the edges each carries in the manifest's list.
  EXPECT_EQ(deck.walls.size(), 6u);
}

// LIGGGHTS: gamman is gamma per unit m_eff per type pair; for two particles of
// the first class's middle radius r1 (2D: disks, m = rho pi r^2), DieFill's
// dashpot gives gamma = 2 zeta sqrt(kn / (m1 / 2)); at a wall m_eff = m1. The
// classes are equal in radius ratio, as many as keep every particle's wall
// damping ratio, zeta sqrt(m / m_class), within 1 % of DieFill's zeta.
TEST(EngineDecks, LiggghtsDampingIsDieFillsAtTheClassesMiddleRadii) {
  const Study s = study("ci-small");
  const EngineStudy es = engine_study(s, Engine::liggghts);
  const Deck deck = liggghts_deck(es, s.die.outline);
  const int k = es.radius_classes, types = k + 1;
  // 2D: zeta ~ m^(-1/2) ~ 1/r, so the classes' ratio q must have q^(1/2) <= 1.01.
  EXPECT_EQ(k, static_cast<int>(std::ceil(0.5 * std::log(es.radius_max / es.radius_min) / std::log(1.01))));
  const auto words = line_words(file_text(deck, "in.diefill"), "fix dfm3 all property/global gamman");
  ASSERT_EQ(words.size(), 7u + static_cast<std::size_t>(types * types));
  EXPECT_EQ(words[6], std::to_string(types));
  const double zeta = dem::damping_ratio_from_restitution(0.5);
  const double r1 = es.radius_min * std::pow(es.radius_max / es.radius_min, 0.5 / k);
  const double m1 = 7800.0 * std::numbers::pi * r1 * r1;
  const double gamma_pair = std::stod(words[7]), gamma_wall = std::stod(words[7 + static_cast<std::size_t>(k)]);
  EXPECT_NEAR(gamma_pair, 2.0 * zeta * std::sqrt(1e8 / (0.5 * m1)), 1e-9 * gamma_pair);
  EXPECT_NEAR(gamma_wall, 2.0 * zeta * std::sqrt(1e8 / m1), 1e-9 * gamma_wall);
  // Every particle's damping ratio at a wall, gamma_class m / (2 sqrt(kn m)), within 1 % of zeta.
  std::istringstream atoms_in(file_text(deck, "data.diefill"));
  std::string row;
  while (std::getline(atoms_in, row) && row.rfind("Atoms", 0) != 0) {
  }
  std::getline(atoms_in, row);
  const auto gamma_words = line_words(file_text(deck, "in.diefill"), "fix dfm3 all property/global gamman");
  double worst = 0.0;
  for (std::size_t n = 0; n < es.particles.size(); ++n) {
    ASSERT_TRUE(std::getline(atoms_in, row));
    std::istringstream w(row);
    double id = 0, type = 0, diameter = 0;
    w >> id >> type >> diameter;
    const double r = 0.5 * diameter, m = 7800.0 * std::numbers::pi * r * r;
    const auto t = static_cast<std::size_t>(type);
    const double gamma =
        std::stod(gamma_words[7 + (t - 1) * static_cast<std::size_t>(types) + static_cast<std::size_t>(k)]);
    worst = std::max(worst, std::abs(gamma * m / (2.0 * std::sqrt(1e8 * m)) / zeta - 1.0));
  }
  EXPECT_LE(worst, 0.01);
  EXPECT_LE(worst, es.class_damping_error * (1.0 + 1e-9));
  // 2D runs in 3D with the spheres held in z = 0, masses the disks': density 3 rho / (4 r).
  EXPECT_NE(file_text(deck, "in.diefill").find("fix dfplane all setforce NULL NULL 0.0"), std::string::npos);
  std::istringstream data(file_text(deck, "data.diefill"));
  std::string line;  // the first particle's line
  while (std::getline(data, line) && line.rfind("Atoms", 0) != 0) {
  }
  std::getline(data, line);
  std::getline(data, line);
  std::istringstream first(line);
  double id, type, diameter, density;
  first >> id >> type >> diameter >> density;
  const double r = 0.5 * diameter;
  EXPECT_NEAR(4.0 / 3.0 * std::numbers::pi * r * r * r * density, 7800.0 * std::numbers::pi * r * r, 1e-15);
  // The STL holds the wall and vent edges only (ci-small: 11 edges, edge 9 open): 10 x 2 triangles.
  const std::string& stl = file_text(deck, "die.stl");
  std::size_t facets = 0;
  for (std::size_t at = stl.find("facet normal"); at != std::string::npos; at = stl.find("facet normal", at + 1))
    ++facets;
  EXPECT_EQ(facets, 20u);
}

TEST(EngineDecks, WhatAnEngineCannotRunIsRefusedNamingTheKey) {
  expect_refused(study("thesis-model1-pfc"), Engine::lammps, "powder.damping.model = \"local\"");
  expect_refused(study("tapered-die"), Engine::lammps, "is slanted");
  expect_refused(study("thesis-3d"), Engine::liggghts, "front_back");
  expect_refused(study("feed-shoe"), Engine::liggghts, "moving walls");
  expect_refused(study("die-vibration"), Engine::lammps, "moving walls");
  expect_refused(study("ci-small", {"dem.end.time=0", "dem.end.cycles=1000"}), Engine::lammps, "dem.end.time");
}

// The export writes the whole folder or nothing, and never over a folder that
// is not a previous export.
TEST(EngineExport, WritesTheFolderWholeAndRefusesAForeignOne) {
  const fs::path root = fs::temp_directory_path() / ("diefill-export-test-" + std::to_string(::getpid()));
  fs::remove_all(root);
  const Study s = study("ci-small");
  ExportOptions o;
  o.engine = Engine::lammps;
  o.out_dir = root / "deck";
  const ExportManifest m = export_study(s, o);
  for (const char* f : {"in.diefill", "data.diefill", "run.sh", "job.slurm", "diefill-export.json"}) {
    EXPECT_TRUE(fs::exists(o.out_dir / f)) << f;
  }
  EXPECT_TRUE(fs::is_directory(o.out_dir / "dump"));
  EXPECT_EQ(read_manifest(o.out_dir / "diefill-export.json").steps, m.steps);
  EXPECT_THROW(export_study(s, o), std::runtime_error);  // a previous export, no --force
  o.force = true;
  EXPECT_NO_THROW(export_study(s, o));
  // A folder of something else is never touched.
  fs::create_directories(root / "other");
  std::ofstream(root / "other" / "mine.txt") << "keep";
  o.out_dir = root / "other";
  EXPECT_THROW(export_study(s, o), std::runtime_error);
  EXPECT_TRUE(fs::exists(root / "other" / "mine.txt"));
  // A study the engine refuses leaves no folder behind.
  o.out_dir = root / "refused";
  EXPECT_THROW(export_study(study("tapered-die"), o), std::runtime_error);
  EXPECT_FALSE(fs::exists(o.out_dir));
  for (const auto& entry : fs::directory_iterator(root)) {
    EXPECT_EQ(entry.path().filename().string().find(".export-"), std::string::npos) << entry.path();
  }
  fs::remove_all(root);
}

}  // namespace
}  // namespace diefill::engines
