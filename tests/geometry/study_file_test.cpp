// Shows that study files load into the values they state, print back to TOML
// that loads to the same study, and that every kind of bad input gets one
// message naming the file, the line or key, and what is allowed.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "geometry/study_file.hpp"
#include "study_test_support.hpp"

namespace diefill {
namespace {

const std::string kSource = DIEFILL_SOURCE_DIR;

// A small valid study; each bad-input test breaks one thing in it.
const std::string kValid = R"(
[study]
name = "unit"

[die]
outline = [[0, 0], [0.2, 0], [0.2, 0.3], [0, 0.3], [0, 0]]
open_edges = [2]

[die.regions]
bottom = { min = [0, 0], max = [0.2, 0.1] }

[powder]
density = 7800.0
radius_min = 0.004
radius_max = 0.005

[powder.fill]
region = { min = [0, 0.15], max = [0.2, 0.3] }
count = 100

[dem]
end = { time = 1.0 }

[cfd]
cell_size = 0.01
)";

using test::expect_error;
using test::replace;

std::string file_text(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << "cannot read " << path;
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(StudyFile, LoadsTheValuesItStates) {
  const Study s = parse_study(kValid, "unit.toml");
  EXPECT_EQ(s.name, "unit");
  EXPECT_DOUBLE_EQ(s.die.outline.area(), 0.06);
  EXPECT_EQ(s.die.outline.edges()[2].kind, geometry::EdgeKind::atmosphere);
  ASSERT_EQ(s.die.regions.size(), 1u);
  EXPECT_DOUBLE_EQ(s.die.regions[0].box.area(), 0.02);
  EXPECT_EQ(s.powder.particle_count(), 100);
  EXPECT_DOUBLE_EQ(s.powder.friction, 0.1);  // default from the reference study
  EXPECT_DOUBLE_EQ(s.dem.end.time, 1.0);
}

// Every key a study leaves out takes the default its struct declares
// (geometry/study.hpp, the one place a default is written): the sections kValid
// does not touch equal default-constructed ones.
TEST(StudyFile, AnAbsentKeyTakesItsStructsDefault) {
  const Study s = parse_study(kValid, "unit.toml");
  EXPECT_EQ(s.powder.damping, Damping{});
  EXPECT_EQ(s.dem.time_step, DemTimeStep{});
  EXPECT_EQ(s.dem.output, DemOutput{});
  EXPECT_EQ(s.dem.history, DemHistory{});
  EXPECT_EQ(s.compare, CompareSettings{});
  EXPECT_EQ(s.metrics, FillMetrics{});
  DemEnd end;
  end.time = 1.0;
  EXPECT_EQ(s.dem.end, end);
  CfdSettings cfd;
  cfd.cell_size = 0.01;
  EXPECT_EQ(s.cfd, cfd);
  const Powder defaults;
  EXPECT_EQ(s.powder.contact_law, defaults.contact_law);
  const auto& springs = std::get<LinearSprings>(s.powder.contact_law);
  EXPECT_EQ(springs.kn, LinearSprings{}.kn);
  EXPECT_EQ(springs.kn_wall, springs.kn);  // the walls' default: the particles' value
  EXPECT_EQ(s.powder.damping, defaults.damping);
  EXPECT_EQ(s.powder.wall_friction, defaults.wall_friction);
  EXPECT_EQ(s.die.depth, Die{}.depth);
  EXPECT_EQ(s.dem.seed, DemSettings{}.seed);
}

TEST(StudyFile, ShippedStudiesLoad) {
  for (const char* name : {"thesis-model1", "thesis-model1-pfc", "thesis-model2", "ci-small"}) {
    const Study s = load_study(kSource + "/studies/" + name + ".toml");
    EXPECT_EQ(s.name, name);
  }
  // Model 1 as PFC2D runs it: balls and walls of 1e8 N/m, walls of 0.3 against balls of 0.1.
  const Study pfc = load_study(kSource + "/studies/thesis-model1-pfc.toml");
  const auto& springs = std::get<LinearSprings>(pfc.powder.contact_law);
  EXPECT_EQ(springs.stiffness_rule, StiffnessRule::pfc);
  EXPECT_EQ(springs.kn, 1e8);
  EXPECT_EQ(springs.kn_wall, 1e8);
  EXPECT_EQ(pfc.powder.wall_friction_rule, WallFrictionRule::pfc);
  EXPECT_EQ(pfc.powder.particle_wall_friction(), 0.1);
  EXPECT_TRUE(std::holds_alternative<LocalDamping>(pfc.powder.damping.model));
  const Study m1 = load_study(kSource + "/studies/thesis-model1.toml");
  EXPECT_EQ(m1.powder.particle_count(), 1100);
  // The die below the feed column holds 0.091 m^2 (stated in the study's header).
  EXPECT_NEAR(m1.die.outline.area_inside({{0, 0}, {0.40, 0.35}}), 0.091, 1e-12);
}

TEST(StudyFile, PrintedStudyLoadsBackToTheSameStudy) {
  for (const char* name : {"thesis-model1", "thesis-model1-pfc", "thesis-model2", "thesis-3d", "ci-small"}) {
    const Study s = load_study(kSource + "/studies/" + name + ".toml");
    const Study again = parse_study(to_toml(s), "printed.toml");
    EXPECT_EQ(s, again) << name << " printed as:\n" << to_toml(s);
  }
  // A die without a region "main" (the default profile region) prints and loads back too.
  const Study plain = parse_study(kValid, "unit.toml");
  ASSERT_EQ(plain.region("main"), nullptr);
  EXPECT_EQ(parse_study(to_toml(plain), "printed.toml"), plain) << to_toml(plain);
}

std::string ci_small_text() {
  std::ifstream in(kSource + "/studies/ci-small.toml");
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(StudyFile, StudyChangesNameEachDifferingKeyAndNothingElse) {
  // What --resume judges by: a comment or another file name changes no key; one
  // override changes exactly its key, both values in their shortest text.
  const std::string text = ci_small_text();
  const std::string base = to_toml(parse_study(text, "a.toml"));
  EXPECT_TRUE(study_changes(base, to_toml(parse_study(text + "\n# a comment\n", "b.toml"))).empty());
  const auto changes = study_changes(base, to_toml(parse_study(text, "a.toml", {{"powder.friction", "0.25"},
                                                                                {"dem.end.time", "3"}})));
  ASSERT_EQ(changes.size(), 2u);
  EXPECT_EQ(changes[0].key, "dem.end.time");
  EXPECT_EQ(changes[0].before, "2");
  EXPECT_EQ(changes[0].after, "3");
  EXPECT_EQ(changes[1].key, "powder.friction");
  EXPECT_EQ(changes[1].before, "0.1");
  EXPECT_EQ(changes[1].after, "0.25");
  // A key only one of them has.
  const auto added = study_changes("[a]\nx = 1\n", "[a]\nx = 1\ny = [1, 2]\n");
  ASSERT_EQ(added.size(), 1u);
  EXPECT_EQ(added[0].key, "a.y");
  EXPECT_EQ(added[0].before, "(none)");
  EXPECT_THROW(study_changes("x = ", base), StudyError);
}

TEST(StudyFile, ThreeDimensionalDieKeys) {
  const Study s = load_study(kSource + "/studies/ci-small.toml",
                             {Override::parse("die.depth=0.03"), Override::parse("die.front_back=periodic"),
                              Override::parse("dem.measure.pattern.radius=0.01")});
  EXPECT_TRUE(s.die.is_3d());
  EXPECT_TRUE(s.die.periodic_depth);
  EXPECT_EQ(s.particle_count(), 200);
  // The spheres' volume per metre of depth: what the 2D CFD holds.
  EXPECT_NEAR(s.solid_area(), 200 * s.powder.mean_sphere_volume() / 0.03, 1e-15);
  // A packing is a volume fraction in 3D: (area x depth) x packing / mean sphere volume.
  const Study packed = parse_study(replace(ci_small_text(), "count = 200", "packing = 0.3"), "ci-small.toml",
                                   {Override::parse("die.depth=0.03"), Override::parse("dem.measure.pattern.radius=0.01")});
  EXPECT_EQ(packed.particle_count(), static_cast<int>(0.3 * packed.powder.fill.region.area() * 0.03 /
                                                      packed.powder.mean_sphere_volume()));
  // E[r^3] for r uniform in [a, b] = (a + b)(a^2 + b^2) / 4: 4-5 mm gives 7.1750e-8... times 4/3 pi.
  EXPECT_NEAR(packed.powder.mean_sphere_volume(), 4.0 / 3.0 * M_PI * (0.004 + 0.005) * (1.6e-5 + 2.5e-5) / 4.0, 1e-18);
}

TEST(StudyFile, ThreeDimensionalDieErrors) {
  const std::string file = kSource + "/studies/ci-small.toml";
  auto message = [&](std::vector<Override> overrides) {
    try {
      load_study(file, overrides);
    } catch (const StudyError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  // Periodic without a depth.
  EXPECT_NE(message({Override::parse("die.front_back=periodic")}).find("needs a 3D die"), std::string::npos);
  EXPECT_NE(message({Override::parse("die.front_back=sideways")}).find("front_back"), std::string::npos);
  // A periodic depth under 2 (2 r_max + skin) = 2 (10 + 2) mm = 24 mm.
  EXPECT_NE(message({Override::parse("die.depth=0.023"), Override::parse("die.front_back=periodic"),
                     Override::parse("dem.measure.pattern.radius=0.01")})
                .find("too thin for a periodic die"),
            std::string::npos);
  // Measurement spheres larger than half the depth (ci-small's circles are 15 mm).
  EXPECT_NE(message({Override::parse("die.depth=0.02")}).find("does not fit in the die's depth"), std::string::npos);
  // Denser than face-centred cubic packing.
  try {
    parse_study(replace(ci_small_text(), "count = 200", "packing = 0.75"), "ci-small.toml",
                {Override::parse("die.depth=0.03"), Override::parse("dem.measure.pattern.radius=0.01")});
    FAIL() << "a packing of 0.75 in 3D was accepted";
  } catch (const StudyError& e) {
    EXPECT_NE(std::string(e.what()).find("face-centred cubic"), std::string::npos) << e.what();
  }
}

TEST(StudyFile, PackingGivesTheCountFromAreas) {
  const Study s = parse_study(replace(kValid, "count = 100", "packing = 0.5"), "unit.toml");
  // 0.5 * 0.2 * 0.15 m^2 over pi (16 + 20 + 25) / 3 mm^2.
  const double mean_area = M_PI * (16e-6 + 20e-6 + 25e-6) / 3.0;
  EXPECT_EQ(s.powder.particle_count(), static_cast<int>(0.5 * 0.03 / mean_area));
}

TEST(StudyFile, OverridesChangeOneKeyAndAreValidated) {
  const Study s = parse_study(kValid, "unit.toml", {Override::parse("powder.friction=0.25"),
                                                    Override::parse("cfd.models=[\"kinetic\", \"mixing\"]"),
                                                    Override::parse("dem.output.vtk=false")});
  EXPECT_DOUBLE_EQ(s.powder.friction, 0.25);
  EXPECT_EQ(s.cfd.models, (std::vector<std::string>{"kinetic", "mixing"}));
  EXPECT_FALSE(s.dem.output.vtk);
  expect_error(kValid, {"--set powder.friction", "-1", ">= 0"}, {Override::parse("powder.friction=-1")});
  expect_error(kValid, {"unknown key powder.frction", "Did you mean 'friction'"},
               {Override::parse("powder.frction=0.2")});
  EXPECT_THROW(Override::parse("powder.friction"), StudyError);
}

TEST(StudyFileErrors, MissingFile) {
  try {
    load_study("/nonexistent/study.toml");
    FAIL();
  } catch (const StudyError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/study.toml: no such study file"), std::string::npos);
  }
}

TEST(StudyFileErrors, TomlSyntaxErrorNamesTheLine) {
  expect_error(replace(kValid, "density = 7800.0", "density = = 7800.0"), {"bad.toml:13:", "not valid TOML"});
}

TEST(StudyFileErrors, UnknownKeyIsNotIgnored) {
  expect_error(replace(kValid, "density = 7800.0", "densty = 7800.0"),
               {"bad.toml:13:", "unknown key powder.densty", "Did you mean 'density'"});
  expect_error(kValid + "\n[dme]\nseed = 2\n", {"unknown key dme"});
}

TEST(StudyFileErrors, MissingRequiredKey) {
  expect_error(replace(kValid, "radius_max = 0.005", ""), {"powder.radius_max", "missing; it is required"});
  expect_error(replace(kValid, "[cfd]\ncell_size = 0.01", ""), {"cfd", "missing; it is required"});
}

TEST(StudyFileErrors, NegativeOrZeroSizes) {
  expect_error(replace(kValid, "radius_min = 0.004", "radius_min = -0.004"),
               {"bad.toml:14:", "powder.radius_min = -0.004", "> 0"});
  expect_error(replace(kValid, "cell_size = 0.01", "cell_size = 0"), {"cfd.cell_size = 0", "> 0"});
  expect_error(replace(kValid, "density = 7800.0", "density = 0.0"), {"powder.density", "> 0"});
}

TEST(StudyFileErrors, OutlineNotClosed) {
  expect_error(replace(kValid, "[0, 0.3], [0, 0]]", "[0, 0.3]]"), {"die.outline", "not closed"});
}

TEST(StudyFileErrors, OutlineSelfIntersects) {
  expect_error(replace(kValid, "[[0, 0], [0.2, 0], [0.2, 0.3], [0, 0.3], [0, 0]]",
                       "[[0, 0], [0.2, 0], [0.2, 0.3], [0.1, 0.3], [0.1, -0.1], [0, -0.1], [0, 0]]"),
               {"die.outline", "self-intersects"});
}

TEST(StudyFile, SlantedOutlineLoads) {
  // The top edge slanted from (0.2, 0.3) to (0, 0.35): 0.06 + a triangle of 0.2 x 0.05 / 2.
  const Study s = parse_study(replace(kValid, "[0.2, 0.3], [0, 0.3]", "[0.2, 0.3], [0, 0.35]"), "slanted.toml");
  EXPECT_FALSE(s.die.outline.is_rectilinear());
  EXPECT_NEAR(s.die.outline.area(), 0.065, 1e-15);  // round-off of the shoelace sum
  // A hopper die from a file: slanted walls, a region touching both, and a
  // measurement circle whose bounding square, not itself, reaches past a wall.
  const Study h = load_study(kSource + "/tests/geometry/slanted_hopper.toml");
  EXPECT_FALSE(h.die.outline.is_rectilinear());
  EXPECT_NEAR(h.die.outline.area(), 0.145, 1e-15);  // by hand, in the file's header
  ASSERT_EQ(h.die.regions.size(), 3u);
  EXPECT_NEAR(h.die.outline.area_inside(h.die.regions[1].box), h.die.regions[1].box.area(), 1e-15);
  EXPECT_EQ(h.dem.measure.circles.size(), 1u);
}

TEST(StudyFileErrors, SlantedRegionAndCircleOutsideTheDie) {
  const std::string hopper = file_text(kSource + "/tests/geometry/slanted_hopper.toml");
  // The throat widened by 1 mm at its foot reaches past a slanted wall.
  expect_error(replace(hopper, "throat = { min = [0.10, 0.10]", "throat = { min = [0.099, 0.10]"),
               {"die.regions.throat", "outside the die"});
  // The circle 0.0208 m from the wall with a radius of 0.021.
  expect_error(replace(hopper, "radius = 0.02 }", "radius = 0.021 }"),
               {"dem.measure.circles", "reaches outside the die"});
}

TEST(StudyFileErrors, FixedStepSeesASlantedFloor) {
  // The hopper's walls pass under the fill region's sides, x = 0.02 and 0.28, at
  // y = 0.25 - 1.5 x 0.02 = 0.22: the highest solid point below it, where the
  // particles land first.
  expect_error(file_text(kSource + "/tests/geometry/slanted_hopper.toml"),
               {"dem.time_step.fixed = 0.1", "land on the edge at y = 0.22 m"},
               {Override::parse("dem.time_step.fixed=0.1"), Override::parse("dem.time_step.fixed_cycles=500")});
}

TEST(StudyFileErrors, SideShorterThanAParticle) {
  // The corner (0, 0.3) cut off by a chamfer 5 mm each way: 7.07 mm long, below a diameter of 10 mm.
  expect_error(replace(kValid, "[0.2, 0.3], [0, 0.3], [0, 0]]", "[0.2, 0.3], [0.005, 0.3], [0, 0.295], [0, 0]]"),
               {"powder.radius_max = 0.005", "the die outline's edge 3 from (0.005, 0.3) to (0, 0.295) is 0.007071 m long",
                "shorter than the largest particle's diameter 0.01 m"});
  // A 4 mm vent split off a straight side is no corner: the side is what counts.
  const Study vent = parse_study(replace(kValid, "[0.2, 0], [0.2, 0.3]", "[0.2, 0], [0.2, 0.004], [0.2, 0.3]"),
                                 "vent.toml");
  EXPECT_EQ(vent.die.outline.edges().size(), 5u);
}

// A shelf from the right wall, between the bottom region and the fill, reaching
// to 5 mm from the left wall: a passage narrower than the 10 mm particles,
// refused naming both edges, the gap and the diameter.
TEST(StudyFileErrors, GapNarrowerThanAParticle) {
  const std::string shelf =
      replace(replace(kValid, "[0.2, 0], [0.2, 0.3]",
                      "[0.2, 0], [0.2, 0.11], [0.005, 0.11], [0.005, 0.14], [0.2, 0.14], [0.2, 0.3]"),
              "open_edges = [2]", "open_edges = [6]");
  expect_error(shelf, {"powder.radius_max = 0.005", "edge 2 from (0.2, 0.11) to (0.005, 0.11)",
                       "edge 7 from (0, 0.3) to (0, 0)", "come within 0.005 m of each other",
                       "narrower than the largest particle's diameter 0.01 m", "3 pairs of edges"});
  // The shelf 10 mm from the wall leaves a gap of one diameter, which a particle passes.
  EXPECT_NO_THROW(
      parse_study(replace(shelf, "[0.005, 0.11], [0.005, 0.14]", "[0.01, 0.11], [0.01, 0.14]"), "shelf.toml"));
}

TEST(StudyFileErrors, RegionOutsideTheDie) {
  expect_error(replace(kValid, "bottom = { min = [0, 0], max = [0.2, 0.1] }",
                       "bottom = { min = [0, 0], max = [0.25, 0.1] }"),
               {"die.regions.bottom", "outside the die"});
}

TEST(StudyFileErrors, FillRegionOutsideTheDie) {
  expect_error(replace(kValid, "region = { min = [0, 0.15], max = [0.2, 0.3] }",
                       "region = { min = [0, 0.15], max = [0.2, 0.4] }"),
               {"powder.fill.region", "outside the die"});
}

TEST(StudyFileErrors, RadiusMinAboveMax) {
  expect_error(replace(kValid, "radius_min = 0.004", "radius_min = 0.006"),
               {"powder.radius_min = 0.006", "radius_max"});
}

TEST(StudyFileErrors, NegativeFriction) {
  expect_error(replace(kValid, "density = 7800.0", "density = 7800.0\nfriction = -0.1"),
               {"powder.friction = -0.1", ">= 0"});
  expect_error(replace(kValid, "density = 7800.0", "density = 7800.0\nwall_friction = -0.3"),
               {"powder.wall_friction = -0.3", ">= 0"});
}

TEST(StudyFileErrors, OtherChecks) {
  expect_error(replace(kValid, "open_edges = [2]", "open_edges = [7]"), {"die.open_edges", "edges 0 to 3"});
  expect_error(replace(kValid, "open_edges = [2]", ""), {"no edge open"});
  expect_error(replace(kValid, "count = 100", "count = 100\npacking = 0.5"), {"exactly one of count"});
  expect_error(replace(kValid, "count = 100", "count = 100000"), {"powder.fill.count", "densest packing"});
  expect_error(replace(kValid, "end = { time = 1.0 }", "end = { equilibrium = true }"), {"dem.end", "cycles or time"});
  expect_error(replace(kValid, "cell_size = 0.01", "cell_size = 0.01\nmodels = [\"vof\"]"),
               {"cfd.models", "interfoam, kinetic, mixing"});
  expect_error(replace(kValid, "count = 100", "count = 100.5"), {"powder.fill.count", "whole number"});
  // A whole number written as a float is that number; a count past the cap says the cap.
  EXPECT_EQ(parse_study(replace(kValid, "count = 100", "count = 1e2"), "unit.toml").powder.fill.count, 100);
  expect_error(replace(kValid, "count = 100", "count = 150000000"), {"powder.fill.count", "at most 100000000"});
  // Not a finite number: said so, not "out of range" of a bound it does not break.
  expect_error(replace(kValid, "density = 7800.0", "density = inf"), {"powder.density = inf", "must be a finite number"});
  // A packing of tiny particles that would ask for billions of them is refused on load.
  expect_error(replace(replace(replace(kValid, "count = 100", "packing = 0.5"), "radius_min = 0.004", "radius_min = 1e-6"),
                       "radius_max = 0.005", "radius_max = 1e-6"),
               {"powder.fill.packing", "100 million"});
}

TEST(StudyFile, EquilibriumKeysLoadPrintBackAndAreChecked) {
  const Study plain = parse_study(kValid, "unit.toml");
  EXPECT_DOUBLE_EQ(plain.dem.end.max_force_ratio, 1e-2);
  EXPECT_DOUBLE_EQ(plain.dem.end.weight_ratio, 5e-3);
  EXPECT_DOUBLE_EQ(plain.dem.end.weight_window, 0.05);
  DemEnd defaults;  // the parser's defaults are DemEnd's
  defaults.time = 1.0;
  EXPECT_EQ(plain.dem.end, defaults);
  const std::string stated = replace(kValid, "end = { time = 1.0 }",
                                     "end = { time = 1.0, max_force_ratio = 0.05, weight_ratio = 0.01, "
                                     "weight_window = 0 }");
  const Study s = parse_study(stated, "unit.toml");
  EXPECT_DOUBLE_EQ(s.dem.end.max_force_ratio, 0.05);
  EXPECT_DOUBLE_EQ(s.dem.end.weight_ratio, 0.01);
  EXPECT_DOUBLE_EQ(s.dem.end.weight_window, 0.0);
  EXPECT_EQ(parse_study(to_toml(s), "printed.toml").dem.end, s.dem.end);
  expect_error(replace(kValid, "end = { time = 1.0 }", "end = { time = 1.0, max_force_ratio = 0 }"),
               {"dem.end.max_force_ratio = 0", "out of range", "> 0"});
  expect_error(replace(kValid, "end = { time = 1.0 }", "end = { time = 1.0, weight_ratio = -0.01 }"),
               {"dem.end.weight_ratio = -0.01", "out of range", "> 0"});
  expect_error(replace(kValid, "end = { time = 1.0 }", "end = { time = 1.0, weight_ratio = \"small\" }"),
               {"dem.end.weight_ratio", "must be a number"});
  expect_error(replace(kValid, "end = { time = 1.0 }", "end = { time = 1.0, weight_window = -0.1 }"),
               {"dem.end.weight_window = -0.1", "out of range", ">= 0"});
  expect_error(kValid, {"--set dem.end.max_force_ratio", "-1", "> 0"},
               {Override::parse("dem.end.max_force_ratio=-1")});
}

TEST(StudyFile, RestKeysLoadPrintBackAndAreChecked) {
  const Study plain = parse_study(kValid, "unit.toml");
  EXPECT_TRUE(plain.cfd.stop_at_rest);
  EXPECT_FALSE(plain.cfd.rest_speed);  // unset: the DEM's rest test as a speed
  // kValid: radii 4-5 mm, disks, kinetic_ratio 1e-4: r_m = E[r^3]/E[r^2] by hand.
  const double r_m = ((std::pow(5e-3, 4) - std::pow(4e-3, 4)) / 4) / ((std::pow(5e-3, 3) - std::pow(4e-3, 3)) / 3);
  EXPECT_NEAR(plain.cfd_rest_speed(), std::sqrt(2e-4 * 9.81 * r_m), 1e-15);
  EXPECT_FALSE(plain.cfd.rest_after);  // unset: the case writer derives it from the start column
  const Study s = parse_study(replace(kValid, "cell_size = 0.01", "cell_size = 0.01\nstop_at_rest = false\n"
                                                                  "rest_speed = 0.01\nrest_after = 0.4"),
                              "unit.toml");
  EXPECT_FALSE(s.cfd.stop_at_rest);
  EXPECT_DOUBLE_EQ(s.cfd_rest_speed(), 0.01);
  EXPECT_DOUBLE_EQ(s.cfd.rest_after.value_or(-1.0), 0.4);
  EXPECT_EQ(parse_study(to_toml(s), "printed.toml").cfd, s.cfd);
  expect_error(replace(kValid, "cell_size = 0.01", "cell_size = 0.01\nrest_speed = 0"),
               {"cfd.rest_speed = 0", "out of range", "> 0"});
  // rest_after must come before the cap (end_time, default 1 s).
  expect_error(replace(kValid, "cell_size = 0.01", "cell_size = 0.01\nrest_after = 1.0"),
               {"cfd.rest_after = 1", "out of range", "below end_time"});
  expect_error(replace(kValid, "cell_size = 0.01", "cell_size = 0.01\nstop_at_rest = 1"),
               {"cfd.stop_at_rest", "true or false"});
}

// kValid in 3D (Hertz-Mindlin is for spheres) with the Hertz-Mindlin law
// (steel) and `extra` lines in [powder] (its region named `main`, the default
// compare.profile_region, so that it prints back).
std::string hertz_study(const std::string& extra = "") {
  return replace(replace(replace(kValid, "bottom = {", "main = {"), "open_edges = [2]", "open_edges = [2]\ndepth = 0.03"),
                 "radius_max = 0.005",
                 "radius_max = 0.005\ncontact_model = \"hertz_mindlin\"\nyoungs_modulus = 2e11\npoisson_ratio = 0.3" +
                     extra);
}

TEST(StudyFile, HertzMindlinKeysLoadAndPrintBackWithoutTheLinearOnes) {
  const Study s = parse_study(hertz_study(), "hm.toml");
  // The walls default to the particles' material.
  EXPECT_EQ(s.powder.contact_law, ContactLawChoice(HertzMindlinMaterials{2e11, 0.3, 2e11, 0.3}));
  const Study walls = parse_study(hertz_study("\nwall_youngs_modulus = 7e10\nwall_poisson_ratio = 0.33"), "hm.toml");
  EXPECT_EQ(walls.powder.contact_law, ContactLawChoice(HertzMindlinMaterials{2e11, 0.3, 7e10, 0.33}));
  // Printed: the law and its four keys, none of the linear law's; loads back the same.
  for (const Study& study : {s, walls}) {
    const std::string printed = to_toml(study);
    EXPECT_NE(printed.find("contact_model = 'hertz_mindlin'"), std::string::npos) << printed;
    EXPECT_NE(printed.find("wall_youngs_modulus = "), std::string::npos) << printed;
    EXPECT_EQ(printed.find("kn = "), std::string::npos) << printed;
    EXPECT_EQ(printed.find("ks_wall = "), std::string::npos) << printed;
    EXPECT_EQ(parse_study(printed, "printed.toml"), study) << printed;
  }
  // The linear default prints its own keys and no elastic constants.
  const std::string linear = to_toml(parse_study(replace(kValid, "bottom = {", "main = {"), "unit.toml"));
  EXPECT_NE(linear.find("contact_model = 'linear'"), std::string::npos) << linear;
  EXPECT_NE(linear.find("kn = "), std::string::npos) << linear;
  EXPECT_EQ(linear.find("youngs_modulus"), std::string::npos) << linear;
  // Chosen by --set, like any key.
  const Study set = parse_study(kValid, "unit.toml",
                                {Override::parse("die.depth=0.03"), Override::parse("powder.contact_model=\"hertz_mindlin\""),
                                 Override::parse("powder.youngs_modulus=1e9"), Override::parse("powder.poisson_ratio=0.25")});
  EXPECT_EQ(set.powder.contact_law, ContactLawChoice(HertzMindlinMaterials{1e9, 0.25, 1e9, 0.25}));
}

TEST(StudyFileErrors, ContactModelKeysBelongToTheirLaw) {
  expect_error(replace(kValid, "radius_max = 0.005", "radius_max = 0.005\ncontact_model = \"hertz\""),
               {"bad.toml:16:", "powder.contact_model = 'hertz'", "allowed: linear, hertz_mindlin"});
  // A linear key with hertz_mindlin, and an elastic constant with the (default) linear law, are errors.
  expect_error(hertz_study("\nkn = 2e8"),
               {"bad.toml:20:", "powder.kn = ", "applies only to contact_model = \"linear\"",
                "contact_model = \"hertz_mindlin\"", "remove the key or change contact_model"});
  expect_error(hertz_study("\nks_wall = 2e8"), {"powder.ks_wall", "applies only to contact_model = \"linear\""});
  expect_error(replace(kValid, "radius_max = 0.005", "radius_max = 0.005\nyoungs_modulus = 2e11"),
               {"bad.toml:16:", "powder.youngs_modulus = ", "applies only to contact_model = \"hertz_mindlin\"",
                "contact_model = \"linear\" (the default)"});
  expect_error(replace(kValid, "radius_max = 0.005",
                       "radius_max = 0.005\ncontact_model = \"linear\"\nwall_poisson_ratio = 0.3"),
               {"powder.wall_poisson_ratio", "applies only to contact_model = \"hertz_mindlin\""});
  // hertz_mindlin needs the particles' elastic constants, in range.
  expect_error(replace(hertz_study(), "youngs_modulus = 2e11\n", ""),
               {"powder.youngs_modulus", "missing; it is required", "hertz_mindlin"});
  expect_error(replace(hertz_study(), "poisson_ratio = 0.3", ""), {"powder.poisson_ratio", "missing; it is required"});
  expect_error(replace(hertz_study(), "poisson_ratio = 0.3", "poisson_ratio = 0.5"),
               {"powder.poisson_ratio = 0.5", "(-1, 0.5)"});
  expect_error(replace(hertz_study(), "youngs_modulus = 2e11", "youngs_modulus = 0"),
               {"powder.youngs_modulus = 0", "> 0 in Pa"});
  expect_error(hertz_study("\nwall_youngs_modulus = -1.0"), {"powder.wall_youngs_modulus = -1", "> 0 in Pa"});
  // Hertz's law is for spheres: a 2D die is refused, saying why and what to do.
  expect_error(replace(hertz_study(), "depth = 0.03\n", ""),
               {"bad.toml:16:", "powder.contact_model = 'hertz_mindlin'", "is a law for spheres",
                "this die is 2D", "use contact_model = \"linear\" in 2D, or set die.depth > 0"});
}

TEST(StudyFile, StiffnessAndWallFrictionRulesReadTheirWords) {
  const Study s = parse_study(replace(kValid, "radius_max = 0.005",
                                      "radius_max = 0.005\nstiffness_rule = \"pfc\"\nwall_friction_rule = \"pfc\""),
                              "unit.toml");
  EXPECT_EQ(std::get<LinearSprings>(s.powder.contact_law).stiffness_rule, StiffnessRule::pfc);
  EXPECT_EQ(s.powder.wall_friction_rule, WallFrictionRule::pfc);
  // Absent: the contact's stiffness and the walls' friction (every earlier study's reading).
  const Study plain = parse_study(kValid, "unit.toml");
  EXPECT_EQ(std::get<LinearSprings>(plain.powder.contact_law).stiffness_rule, StiffnessRule::contact);
  EXPECT_EQ(plain.powder.wall_friction_rule, WallFrictionRule::wall);
  expect_error(replace(kValid, "radius_max = 0.005", "radius_max = 0.005\nstiffness_rule = \"series\""),
               {"powder.stiffness_rule = 'series'", "allowed: contact, pfc"});
  expect_error(replace(kValid, "radius_max = 0.005", "radius_max = 0.005\nwall_friction_rule = \"min\""),
               {"powder.wall_friction_rule = 'min'", "allowed: wall, pfc"});
  // A linear-law key: an error with hertz_mindlin; the friction rule belongs to either law.
  expect_error(hertz_study("\nstiffness_rule = \"pfc\""),
               {"powder.stiffness_rule", "applies only to contact_model = \"linear\""});
  EXPECT_EQ(parse_study(hertz_study("\nwall_friction_rule = \"pfc\""), "hm.toml").powder.wall_friction_rule,
            WallFrictionRule::pfc);
}

TEST(StudyFileErrors, RestitutionRangeFollowsTheContactLaw) {
  // Linear: below 0.14 the no-pull dashpot would be overdamped; Hertz-Mindlin's: below 0.1 its
  // tangential dashpot is unstable at the default step.
  const std::string damping = "\n[powder.damping]\nmodel = \"viscous\"\nrestitution = 0.1\n";
  const std::string linear = replace(kValid, "\n[powder.fill]", damping + "\n[powder.fill]");
  expect_error(linear, {"powder.damping.restitution = 0.1", "[0.14, 1]"});
  const Study hertz = parse_study(replace(hertz_study(), "\n[powder.fill]", damping + "\n[powder.fill]"), "hm.toml");
  EXPECT_DOUBLE_EQ(hertz.powder.damping.restitution, 0.1);
  expect_error(replace(replace(hertz_study(), "\n[powder.fill]", damping + "\n[powder.fill]"), "restitution = 0.1",
                       "restitution = 0.0"),
               {"powder.damping.restitution = 0", "[0.1, 1]", "hertz_mindlin"});
}

TEST(StudyFile, DampingModelsReadTheirOwnKeys) {
  const auto with_damping = [](const std::string& table) {
    return replace(kValid, "\n[powder.fill]", "\n[powder.damping]\n" + table + "\n[powder.fill]");
  };
  const Study local = parse_study(with_damping("coefficient = 0.4\nrestitution = 0.6"), "unit.toml");
  EXPECT_EQ(local.powder.damping, (Damping{LocalDamping{0.4}, 0.6}));
  const Study viscous = parse_study(with_damping("model = \"viscous\"\nrestitution = 0.6"), "unit.toml");
  EXPECT_EQ(viscous.powder.damping, (Damping{ViscousDamping{}, 0.6}));
  // Both print back as they load, the local coefficient only with local damping.
  for (const Study& study : {local, viscous}) EXPECT_EQ(parse_study(to_toml(study), "printed.toml"), study);
  EXPECT_EQ(to_toml(viscous).find("coefficient"), std::string::npos);
  // The local coefficient with viscous damping is an error, not ignored.
  expect_error(with_damping("model = \"viscous\"\ncoefficient = 0.4"),
               {"powder.damping.coefficient", "applies only to model = \"local\"", "model = \"viscous\"",
                "remove the key or change model"});
  expect_error(with_damping("coefficient = 1.0"), {"powder.damping.coefficient = 1", "[0, 1)"});
}


// powder.fill.from: a folder holding the study file and its bed, so that the
// path resolves relative to the study as it does in use.
// A folder of its own for each test process: ctest runs the tests side by side.
struct BedFolder {
  std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("diefill-fill-from-test-" + std::to_string(::getpid()));
  BedFolder() { std::filesystem::create_directories(dir); }
  ~BedFolder() {
    std::error_code ignored;
    std::filesystem::remove_all(dir, ignored);
  }
  BedFolder(const BedFolder&) = delete;
  BedFolder& operator=(const BedFolder&) = delete;
  std::filesystem::path study() const { return dir / "bad.toml"; }
  // A 2D data file of atom_style sphere with one line per atom, "id diameter x y z".
  void write_bed(const std::vector<std::string>& atoms, const std::string& name = "bed.data") const {
    std::ofstream out(dir / name);
    out << "bed\n\n" << atoms.size() << " atoms\n1 atom types\n\nAtoms # sphere\n\n";
    for (const std::string& a : atoms) {
      std::istringstream w(a);
      std::string id, diameter, x, y, z;
      w >> id >> diameter >> x >> y >> z;
      out << id << " 1 " << diameter << " 7800 " << x << " " << y << " " << z << "\n";
    }
  }
  // Expects the study to be refused with a message that starts with the study
  // file and contains every part.
  void expect_refused(const std::string& text, std::initializer_list<std::string> parts) const {
    try {
      parse_study(text, study());
      ADD_FAILURE() << "no error; expected one mentioning " << *parts.begin();
    } catch (const StudyError& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.rfind(study().string(), 0), 0u) << "message does not start with the study: " << message;
      for (const std::string& part : parts) {
        EXPECT_NE(message.find(part), std::string::npos) << "'" << part << "' missing from: " << message;
      }
    }
  }
};

// Three disks below the fill region, radii 4, 4.5 and 5 mm.
const std::vector<std::string> kBed = {"2 0.009 0.10 0.05 0", "1 0.008 0.05 0.05 0", "3 0.01 0.15 0.05 0"};

std::string with_from(const std::string& fill_keys) {
  return replace(kValid, "region = { min = [0, 0.15], max = [0.2, 0.3] }\ncount = 100", fill_keys);
}

TEST(StudyFile, FillFromAddsTheFilesParticlesToTheCountAndArea) {
  const BedFolder bed;
  bed.write_bed(kBed);
  const Study s = parse_study(
      with_from("region = { min = [0, 0.15], max = [0.2, 0.3] }\ncount = 100\nfrom = \"bed.data\""), bed.study());
  EXPECT_EQ(s.powder.fill.from, bed.dir / "bed.data");  // relative to the study file's folder
  EXPECT_EQ(s.powder.fill.file_count(), 3);
  EXPECT_EQ(s.particle_count(), 103);
  EXPECT_EQ(s.powder.generated_count(), 100);
  // The file's disks by their own radii: pi (4^2 + 4.5^2 + 5^2) mm^2; 1e-15 m^2
  // is a few roundings of sums of 1e-5 m^2.
  const double file_area = M_PI * (0.004 * 0.004 + 0.0045 * 0.0045 + 0.005 * 0.005);
  EXPECT_NEAR(s.solid_area(), 100 * s.powder.mean_disk_area() + file_area, 1e-15);
  // Printed with its absolute path and digest, it loads back, from elsewhere, to the same study.
  const std::string printed = to_toml(s);
  EXPECT_NE(printed.find("from_digest = 'fnv1a64:"), std::string::npos) << printed;
  EXPECT_EQ(parse_study(printed, "/elsewhere/resolved.toml"), s);
}

TEST(StudyFile, FillFromAloneNeedsNoRegionNorCount) {
  const BedFolder bed;
  bed.write_bed(kBed);
  const Study s = parse_study(with_from("from = \"bed.data\""), bed.study());
  EXPECT_EQ(s.particle_count(), 3);
  EXPECT_FALSE(s.powder.fill.region_given);
  // The box around the disks: x from 0.05 - 0.004 to 0.15 + 0.005, y 0.05 -+ 0.005.
  EXPECT_EQ(s.powder.fill.region.min, Vec2(0.05 - 0.004, 0.05 - 0.005));
  EXPECT_EQ(s.powder.fill.region.max, Vec2(0.15 + 0.005, 0.05 + 0.005));
  const std::string printed = to_toml(s);
  EXPECT_EQ(printed.find("fill.region"), std::string::npos) << "a derived region is not a key: " << printed;
  EXPECT_EQ(parse_study(printed, "/elsewhere/resolved.toml"), s);
}

// A periodic depth: an atom written a period out (LAMMPS's write_data adds the
// image flag) is put back into [0, depth), where the run would put it.
TEST(StudyFile, FillFromWrapsAPeriodicDepth) {
  const BedFolder bed;
  bed.write_bed({"1 0.008 0.05 0.05 0.04", "2 0.008 0.1 0.05 -0.015"});
  const Study s = parse_study(replace(with_from("from = \"bed.data\""), "open_edges = [2]",
                                      "open_edges = [2]\ndepth = 0.03\nfront_back = \"periodic\""),
                              bed.study());
  ASSERT_EQ(s.powder.fill.file_count(), 2);
  EXPECT_NEAR(s.powder.fill.initial->particles[0].position.z(), 0.01, 1e-15);
  EXPECT_NEAR(s.powder.fill.initial->particles[1].position.z(), 0.015, 1e-15);
}

TEST(StudyFileErrors, FillFromRefusesABedThatDoesNotFit) {
  const BedFolder bed;
  const std::string alone = with_from("from = \"bed.data\"");
  bed.expect_refused(with_from("from = \"absent.data\""), {"powder.fill.from = 'absent.data'", "no such file"});
  bed.write_bed({"1 0.008 0.05 0.05 0", "2 0.008 0.25 0.05 0"});
  bed.expect_refused(alone, {"powder.fill.from", "particle 2 at (0.25, 0.05, 0) lies outside the die outline"});
  // Centres 8.5 mm apart, radii 4.5 mm: 0.5 mm of overlap, 11 % of the radius.
  bed.write_bed({"1 0.009 0.05 0.05 0", "2 0.009 0.0585 0.05 0"});
  bed.expect_refused(alone, {"particles 1 at (0.05, 0.05, 0) and 2 at (0.0585, 0.05, 0) overlap by 0.0005 m", "11.1 %"});
  bed.write_bed({"1 0.008 0.05 0.05 0.001"});
  bed.expect_refused(alone, {"particle 1 at (0.05, 0.05, 0.001) lies off the plane z = 0"});
  bed.write_bed({"1 0.012 0.05 0.05 0"});
  bed.expect_refused(alone, {"particle 1", "radius 0.006 m, outside the powder's [radius_min, radius_max]"});
  // 3D: 0 <= z <= depth.
  bed.write_bed({"1 0.008 0.05 0.05 0.04"});
  bed.expect_refused(replace(alone, "open_edges = [2]", "open_edges = [2]\ndepth = 0.03"),
                     {"particle 1 at (0.05, 0.05, 0.04) lies outside the die's depth, 0 <= z <= 0.03 m"});
  // A disk reaching 2 mm into the left wall (edge 3), or a sphere 3 mm into the front wall:
  // a bed laid over the walls, refused at the pairs' 5 %.
  bed.write_bed({"1 0.008 0.002 0.05 0"});
  bed.expect_refused(alone, {"particle 1 at (0.002, 0.05, 0) overlaps the die's edge 3", "by 0.002 m, 50 %"});
  bed.write_bed({"1 0.008 0.05 0.05 0.001"});
  bed.expect_refused(replace(alone, "open_edges = [2]", "open_edges = [2]\ndepth = 0.03"),
                     {"particle 1 at (0.05, 0.05, 0.001) overlaps the front wall by 0.003 m"});
  // A file pinned by a resolved study refuses other bytes.
  bed.write_bed(kBed);
  bed.expect_refused(with_from("from = \"bed.data\"\nfrom_digest = \"fnv1a64:0:1\""),
                     {"powder.fill.from_digest", "has changed since this study was resolved"});
  bed.expect_refused(with_from("count = 100\nfrom = \"bed.data\""), {"powder.fill.region", "missing"});
}

}  // namespace
}  // namespace diefill
