// Shows that study files load into the values they state, print back to TOML
// that loads to the same study, and that every kind of bad input gets one
// message naming the file, the line or key, and what is allowed.

#include <gtest/gtest.h>

#include <string>

#include "geometry/study_file.hpp"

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

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "test text lacks: " << from;
  return text.replace(at, from.size(), to);
}

// Expects parsing to fail with a message containing every one of `parts`.
void expect_error(const std::string& text, std::initializer_list<std::string> parts,
                  const std::vector<Override>& overrides = {}) {
  try {
    parse_study(text, "bad.toml", overrides);
    ADD_FAILURE() << "no error; expected one mentioning " << *parts.begin();
  } catch (const StudyError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind("bad.toml", 0), 0u) << "message does not start with the file: " << message;
    for (const std::string& part : parts) {
      EXPECT_NE(message.find(part), std::string::npos) << "'" << part << "' missing from: " << message;
    }
  }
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

TEST(StudyFile, ShippedStudiesLoad) {
  for (const char* name : {"thesis-model1", "thesis-model2", "ci-small"}) {
    const Study s = load_study(kSource + "/studies/" + name + ".toml");
    EXPECT_EQ(s.name, name);
  }
  const Study m1 = load_study(kSource + "/studies/thesis-model1.toml");
  EXPECT_EQ(m1.powder.particle_count(), 1100);
  // The die below the feed column holds 0.091 m^2 (stated in the study's header).
  EXPECT_NEAR(m1.die.outline.area_inside({{0, 0}, {0.40, 0.35}}), 0.091, 1e-12);
}

TEST(StudyFile, PrintedStudyLoadsBackToTheSameStudy) {
  for (const char* name : {"thesis-model1", "thesis-model2", "ci-small"}) {
    const Study s = load_study(kSource + "/studies/" + name + ".toml");
    const Study again = parse_study(to_toml(s), "printed.toml");
    EXPECT_EQ(s, again) << name << " printed as:\n" << to_toml(s);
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

TEST(StudyFileErrors, OutlineEdgeNotAxisParallel) {
  expect_error(replace(kValid, "[0.2, 0.3], [0, 0.3]", "[0.2, 0.3], [0, 0.35]"),
               {"die.outline", "edge 2", "not axis-parallel"});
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
  // A packing of tiny particles that would ask for billions of them is refused on load.
  expect_error(replace(replace(replace(kValid, "count = 100", "packing = 0.5"), "radius_min = 0.004", "radius_min = 1e-6"),
                       "radius_max = 0.005", "radius_max = 1e-6"),
               {"powder.fill.packing", "100 million"});
}

}  // namespace
}  // namespace diefill
