// Shows that a die outline read from a DXF or SVG drawing is the outline its
// corners would give inline (in the drawing's vertex order, so edge numbers
// hold), and that every drawing that holds no usable outline, or whose own unit
// contradicts `units`, is refused with a message naming the study file, the
// key, the drawing and what to change.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "geometry/outline.hpp"
#include "geometry/study_file.hpp"
#include "geometry/svg_path_data.hpp"
#include "study_test_support.hpp"

namespace diefill {
namespace {

using geometry::Vec2;
using test::expect_error;
using test::replace;

const std::string kSource = DIEFILL_SOURCE_DIR;
const std::string kDrawings = kSource + "/tests/geometry/drawings";

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// studies/ci-small.toml with its outline replaced by `drawing`.
std::string ci_small_with(const std::string& drawing) {
  std::string text = read_text(kSource + "/studies/ci-small.toml");
  const auto begin = text.find("outline = [");
  const auto end = text.find("\n]\n", begin);
  EXPECT_NE(end, std::string::npos);
  return text.replace(begin, end + 2 - begin, "drawing = " + drawing);
}

// Loads a study as if its file lay beside the drawings, so that drawing paths
// are relative to that folder, as they are to a study file's.
Study load_beside_drawings(const std::string& text) { return parse_study(text, kDrawings + "/study.toml"); }

const Study& inline_ci_small() {
  static const Study study = load_study(kSource + "/studies/ci-small.toml");
  return study;
}

// Exact equality: whole millimetres divided by 1000 round to the same double
// as the decimal metres written in ci-small.toml.
TEST(DrawingOutline, DxfLwpolylineGivesTheInlineOutline) {
  const Study s = load_beside_drawings(ci_small_with(R"({ file = "ci-small.dxf", units = "mm", layer = "die" })"));
  EXPECT_EQ(s.die.outline, inline_ci_small().die.outline);
  // Edges keep their numbers: open_edges = [9] and vent_edges = [4] are the same edges.
  EXPECT_EQ(s.die.outline.edges()[9].kind, geometry::EdgeKind::atmosphere);
  EXPECT_EQ(s.die.outline.edges()[4].kind, geometry::EdgeKind::vent);
}

TEST(DrawingOutline, DxfOldStylePolylineDrawnBackToItsStartGivesTheInlineOutline) {
  const Study s = load_beside_drawings(ci_small_with(R"({ file = "ci-small-polyline.dxf", units = "mm" })"));
  EXPECT_EQ(s.die.outline, inline_ci_small().die.outline);
}

TEST(DrawingOutline, SvgPathWithRelativeCommandsIsFlippedToYUp) {
  const Study s = load_beside_drawings(ci_small_with(R"({ file = "ci-small.svg", units = "mm" })"));
  EXPECT_EQ(s.die.outline, inline_ci_small().die.outline);
}

TEST(DrawingOutline, SvgPolygonChosenByIdHasItsLayersTransformApplied) {
  const Study s = load_beside_drawings(ci_small_with(R"({ file = "ci-small-polygon.svg", units = "mm", id = "die" })"));
  EXPECT_EQ(s.die.outline, inline_ci_small().die.outline);
}

// A study of the die `drawing` alone, without regions, that fit one size of die only.
std::string die_only_study(const std::string& drawing, const std::string& open_edges, const std::string& fill) {
  return "[die]\ndrawing = " + drawing + "\nopen_edges = " + open_edges +
         "\n[powder]\ndensity = 7800.0\nradius_min = 0.004\nradius_max = 0.005\n"
         "[powder.fill]\nregion = " +
         fill + "\ncount = 10\n[dem]\nend = { time = 1.0 }\n[cfd]\ncell_size = 0.01\n";
}

// The unit divides every coordinate: the same drawing read as cm is ten times
// the size (to 1e-12 m: cm / 100 and m * 10 round differently in the last bit).
TEST(DrawingOutline, UnitsScaleTheDrawingToMetres) {
  const Study s = load_beside_drawings(die_only_study(R"({ file = "ci-small-polyline.dxf", units = "cm" })", "[9]",
                                                      "{ min = [0.1, 1.0], max = [1.0, 2.0] }"));
  const auto& inline_corners = inline_ci_small().die.outline.vertices();
  ASSERT_EQ(s.die.outline.vertices().size(), inline_corners.size());
  for (std::size_t i = 0; i < inline_corners.size(); ++i) {
    EXPECT_NEAR((s.die.outline.vertices()[i] - 10.0 * inline_corners[i]).norm(), 0.0, 1e-12) << "corner " << i;
  }
}

// rotate(-90 5 5) on the element, scale(100) on its group: a 2 mm by 4 mm drawing of a
// 400 mm by 200 mm box, turned and scaled. Exact:
// a quarter turn is taken exactly, and whole millimetres / 1000 round as the literals.
TEST(DrawingOutline, SvgTransformsOfTheElementAndItsGroupsCompose) {
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("diefill-drawing-transform-" + std::to_string(::getpid()) + ".svg");
  std::ofstream(file)
      << R"svg(<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 1000 1000"><g transform="scale(100)">)svg"
         R"svg(<polygon transform="rotate(-90 5 5)" points="4,6 6,6 6,2 4,2"/></g></svg>)svg";
  const Study s = load_beside_drawings(die_only_study("{ file = \"" + file.string() + "\", units = \"mm\" }", "[0]",
                                                      "{ min = [0.21, 0.41], max = [0.59, 0.59] }"));
  std::filesystem::remove(file);
  // rotate(-90 5 5) maps (4, 6) to (6, 6), scale(100) to (600, 600), the y flip about 1000 to (600, 400) mm.
  const std::vector<Vec2> expected{{0.6, 0.4}, {0.6, 0.6}, {0.2, 0.6}, {0.2, 0.4}};
  ASSERT_EQ(s.die.outline.vertices().size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(s.die.outline.vertices()[i], expected[i]) << "corner " << i;
  }
}

// A <rect> in a translated layer, on a page in points that makes a user unit 1 mm
// (595.3 pt is 210.009 mm: within rounding): its corners (x, y), (x + w, y),
// (x + w, y + h), (x, y + h) flipped, so edge 0 is the top. Exact: whole
// millimetres / 1000 round as the literals.
TEST(DrawingOutline, SvgRectGivesItsCornersTopEdgeFirst) {
  const Study s = load_beside_drawings(die_only_study(R"({ file = "rect-pt-page.svg", units = "mm", id = "die" })",
                                                      "[0]", "{ min = [0.02, 0.1], max = [0.1, 0.26] }"));
  // translate(10, 20) puts (0, 0) at (10, 20), the flip about y = 297 at (10, 277) mm.
  const std::vector<Vec2> expected{{0.01, 0.277}, {0.11, 0.277}, {0.11, 0.077}, {0.01, 0.077}};
  EXPECT_EQ(s.die.outline.vertices(), expected);
  EXPECT_EQ(s.die.outline.edges()[0].kind, geometry::EdgeKind::atmosphere);
}

// A study read from a drawing prints its corners as outline, which loads back
// to the same study without the drawing.
TEST(DrawingOutline, PrintedStudyListsTheCornersRead) {
  const Study s = load_beside_drawings(ci_small_with(R"({ file = "ci-small.svg", units = "mm" })"));
  const std::string printed = to_toml(s);
  EXPECT_EQ(printed.find("drawing ="), std::string::npos) << printed;
  EXPECT_EQ(parse_study(printed, "printed.toml"), s) << printed;
}

// For the change that lets Outline take edges at any angle: skipped until then.
TEST(DrawingOutline, SlantedEdgeLoadsOnceOutlinesTakeAnyAngle) {
  try {
    geometry::Outline({{0, 0}, {1, 0}, {0, 1}}, std::vector<geometry::EdgeKind>(3, geometry::EdgeKind::wall));
  } catch (const geometry::OutlineError&) {
    GTEST_SKIP() << "Outline takes axis-parallel edges only in this build.";
  }
  const std::string text =
      die_only_study(R"({ file = "slanted.dxf", units = "mm" })", "[4]", "{ min = [0.0, 0.06], max = [0.04, 0.1] }");
  const Study s = load_beside_drawings(text);
  ASSERT_EQ(s.die.outline.vertices().size(), 6u);
  EXPECT_EQ(s.die.outline.vertices()[3], Vec2(0.08, 0.06));
}

// --- path data, alone ---

// Exact: the coordinates are whole numbers, added without rounding.
TEST(SvgPathData, RelativeCommandsAndImplicitLinetosFollowTheCurrentPoint) {
  const auto subpaths = geometry::parse_svg_path_data("m 10 10 20 0 0,20 h-5 v+5 l-15-25z M1e1 1 L 2 .5.5 3");
  ASSERT_EQ(subpaths.size(), 2u);
  const std::vector<Vec2> first{{10, 10}, {30, 10}, {30, 30}, {25, 30}, {25, 35}, {10, 10}};
  EXPECT_EQ(subpaths[0].points, first);
  EXPECT_TRUE(subpaths[0].closed);
  const std::vector<Vec2> second{{10, 1}, {2, 0.5}, {0.5, 3}};
  EXPECT_EQ(subpaths[1].points, second);
  EXPECT_FALSE(subpaths[1].closed);
}

TEST(SvgPathData, CurvesAndMalformedDataAreRefused) {
  auto message = [](const char* d) {
    try {
      geometry::parse_svg_path_data(d);
    } catch (const geometry::SvgPathError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("M 0 0 C 1 1 2 2 3 3").find("cubic Bezier"), std::string::npos);
  EXPECT_NE(message("M 0 0 a 1 1 0 0 1 2 2").find("elliptical arc"), std::string::npos);
  EXPECT_NE(message("M 0 0 Q 1 1 2 2").find("quadratic Bezier"), std::string::npos);
  EXPECT_NE(message("L 1 1").find("must start with a moveto"), std::string::npos);
  EXPECT_NE(message("M 0 0 L 1").find("a number is missing"), std::string::npos);
  EXPECT_NE(message("M 0 0 L nan 1").find("no path command"), std::string::npos);
  EXPECT_NE(message("M 0 0 L 1e999 1").find("out of range"), std::string::npos);
}

// --- refusals, each from a drawing written to a temporary folder ---

class DrawingRefusal : public ::testing::Test {
 protected:
  std::filesystem::path folder_ =
      std::filesystem::temp_directory_path() / ("diefill-drawing-" + std::to_string(::getpid()) + "-" +
                                                ::testing::UnitTest::GetInstance()->current_test_info()->name());
  void SetUp() override { std::filesystem::create_directories(folder_); }
  void TearDown() override { std::filesystem::remove_all(folder_); }

  // Writes `content` as `name` and returns the study text that reads it with `keys`.
  std::string study_reading(const std::string& name, const std::string& content,
                            const std::string& keys = "units = \"mm\"") {
    std::ofstream(folder_ / name) << content;
    return ci_small_with(fmt_drawing((folder_ / name).string(), keys));
  }
  static std::string fmt_drawing(const std::string& file, const std::string& keys) {
    return "{ file = \"" + file + "\", " + keys + " }";
  }
  // A minimal DXF: entities only, each group code and value on its own line.
  static std::string dxf(const std::string& entities) {
    return "0\nSECTION\n2\nENTITIES\n" + entities + "0\nENDSEC\n0\nEOF\n";
  }
  // With its vertex count (group 90; dxflib reads no more vertices than it says)
  // counted from the x groups (code 10) among the code-value pairs.
  static std::string lwpolyline(const std::string& layer, int flags, const std::string& vertices) {
    std::istringstream lines(vertices);
    std::string code, value;
    int count = 0;
    while (std::getline(lines, code) && std::getline(lines, value)) count += code == "10";
    return "0\nLWPOLYLINE\n8\n" + layer + "\n90\n" + std::to_string(count) + "\n70\n" + std::to_string(flags) + "\n" +
           vertices;
  }
  static std::string svg(const std::string& body) {
    return "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 200 400\">" + body + "</svg>";
  }
};

// A square of 100 mm as LWPOLYLINE vertices.
const std::string kSquare = "10\n0\n20\n0\n10\n100\n20\n0\n10\n100\n20\n100\n10\n0\n20\n100\n";

TEST_F(DrawingRefusal, MissingFile) {
  expect_error(ci_small_with(fmt_drawing((folder_ / "none.dxf").string(), "units = \"mm\"")),
               {"die.drawing.file", "none.dxf", "there is no such file"});
}

TEST_F(DrawingRefusal, FileOfAnotherType) {
  expect_error(study_reading("die.pdf", "%PDF"), {"die.drawing.file", "must name a DXF (.dxf) or SVG (.svg)"});
}

TEST_F(DrawingRefusal, UnitsAreRequiredAndChecked) {
  expect_error(study_reading("die.dxf", dxf(lwpolyline("0", 1, kSquare)), "layer = \"0\""), {"die.drawing", "units"});
  expect_error(study_reading("die.dxf", dxf(lwpolyline("0", 1, kSquare)), "units = \"inch\""),
               {"die.drawing.units", "allowed: m, cm, mm, in"});
  // ci-small.dxf declares mm in its header ($INSUNITS = 4).
  expect_error(ci_small_with(fmt_drawing(kDrawings + "/ci-small.dxf", "units = \"cm\"")),
               {"die.drawing.units", "ci-small.dxf", "declares its unit as mm"});
}

TEST_F(DrawingRefusal, ExactlyOneOfOutlineAndDrawing) {
  const std::string both = replace(study_reading("die.dxf", dxf(lwpolyline("0", 1, kSquare))),
                                   "drawing = ", "outline = [[0, 0], [1, 0], [1, 1], [0, 1], [0, 0]]\ndrawing = ");
  expect_error(both, {"[die]", "exactly one of outline", "and drawing"});
}

TEST_F(DrawingRefusal, ChoosersOfTheOtherFileType) {
  expect_error(study_reading("die.dxf", dxf(lwpolyline("0", 1, kSquare)), "units = \"mm\", id = \"die\""),
               {"die.drawing.id", "chosen by layer"});
  expect_error(study_reading("die.svg", svg(""), "units = \"mm\", layer = \"die\""),
               {"die.drawing.layer", "chosen by id"});
}

TEST_F(DrawingRefusal, NotParseable) {
  expect_error(study_reading("die.dxf", "this is no drawing\n"), {"die.drawing.file", "die.dxf", "ASCII DXF"});
  expect_error(study_reading("die.svg", "<svg><path d=\"M 0 0\"></svg>"),
               {"die.drawing.file", "die.svg", "not an XML file that can be read"});
  expect_error(study_reading("die.svg", "<html/>"), {"die.drawing.file", "root element is <html>"});
}

TEST_F(DrawingRefusal, NoPolylineSaysWhatTheDrawingHolds) {
  const std::string line = "0\nLINE\n8\n0\n10\n0\n20\n0\n11\n1\n21\n0\n";
  expect_error(study_reading("die.dxf", dxf(line + line)),
               {"die.drawing.file", "die.dxf", "no LWPOLYLINE or POLYLINE", "2 LINE", "closed polyline"});
  expect_error(study_reading("die.dxf", dxf(lwpolyline("0", 1, kSquare)), "units = \"mm\", layer = \"die\""),
               {"no LWPOLYLINE or POLYLINE on layer 'die'", "on layers '0'"});
  expect_error(study_reading("die.svg", svg("<circle r=\"1\"/>")),
               {"die.drawing.file", "no <path>, <polygon>, <polyline> or <rect>"});
  expect_error(
      study_reading("die.svg", svg("<path id=\"a\" d=\"M 0 0 H 1 V 1 H 0 Z\"/>"), "units = \"mm\", id = \"b\""),
      {"no <path>, <polygon>, <polyline> or <rect> with id \"b\"", "the ids it has: \"a\""});
}

TEST_F(DrawingRefusal, SeveralCandidatesNeedALayerOrAnId) {
  const std::string two = dxf(lwpolyline("die", 1, kSquare) + lwpolyline("frame", 1, kSquare));
  expect_error(study_reading("die.dxf", two), {"die.drawing.file", "2 polylines", "layer 'frame'", "layer = \""});
  const std::string shapes = svg("<polygon id=\"a\" points=\"0,0 1,0 1,1\"/><path d=\"M 0 0 H 1 V 1 Z\"/>");
  expect_error(study_reading("die.svg", shapes),
               {"die.drawing.file", "2 shapes", "<polygon id=\"a\"> (line 1)", "id = \""});
}

TEST_F(DrawingRefusal, OpenPolylinesAndPaths) {
  expect_error(study_reading("die.dxf", dxf(lwpolyline("0", 0, kSquare))),
               {"die.drawing.file", "the LWPOLYLINE on layer '0'", "is open"});
  expect_error(study_reading("die.svg", svg("<path id=\"die\" d=\"M 0 0 H 100 V 100 H 0\"/>")),
               {"die.drawing.file", "<path id=\"die\">", "is open"});
  expect_error(study_reading("die.svg", svg("<polyline points=\"0,0 100,0 100,100\"/>")), {"<polyline>", "is open"});
}

TEST_F(DrawingRefusal, CurvesNameTheirElement) {
  expect_error(study_reading("die.dxf", dxf(lwpolyline("die", 1, kSquare + "42\n0.5\n"))),
               {"die.drawing.file", "the LWPOLYLINE on layer 'die'", "arc from vertex 3", "straight edges"});
  expect_error(study_reading("die.svg", svg("<path id=\"die\" d=\"M 0 0 H 100 C 100 50 50 100 0 100 Z\"/>")),
               {"die.drawing.file", "<path id=\"die\">", "cubic Bezier", "straight segments"});
  expect_error(study_reading("die.svg", svg("<path d=\"M 0 0 H 1 V 1 Z M 2 2 H 3 V 3 Z\"/>")), {"2 subpaths"});
}

TEST_F(DrawingRefusal, PolylineOutsideTheXyPlane) {
  const std::string below = lwpolyline("die", 1, kSquare) + "210\n0\n220\n0\n230\n-1\n";
  expect_error(study_reading("die.dxf", dxf(below)), {"die.drawing.file", "not drawn in the xy plane"});
}

// Outline's own refusal, said to come from the drawing.
TEST_F(DrawingRefusal, SelfCrossingOutlineSaysItCameFromTheDrawing) {
  const std::string crossing =
      "10\n0\n20\n0\n10\n30\n20\n0\n10\n30\n20\n20\n10\n10\n20\n20\n"
      "10\n10\n20\n-10\n10\n0\n20\n-10\n";
  // ci-small's open edge 9 is not among these 6: a die of its own.
  std::ofstream(folder_ / "die.dxf") << dxf(lwpolyline("die", 1, crossing));
  expect_error(
      die_only_study(fmt_drawing((folder_ / "die.dxf").string(), "units = \"mm\""), "[0]",
                     "{ min = [0.0, 0.0], max = [0.01, 0.01] }"),
      {"die.drawing = ", "the LWPOLYLINE on layer 'die'", "die.dxf", "is not a valid outline", "Change the drawing"});
}

// ci-small.svg with its root's width and height replaced.
std::string ci_small_svg_with_page(const std::string& width, const std::string& height) {
  return replace(replace(read_text(kDrawings + "/ci-small.svg"), "width=\"160mm\"", "width=\"" + width + "\""),
                 "height=\"380mm\"", "height=\"" + height + "\"");
}

// A page size that makes a user unit 1 mm, however it is written, agrees with
// units = "mm": 453.5 pt is 159.99 mm (rounding, within 1 %), a plain number is
// px (604.7 px is 159.99 mm), and a page in % gives no size, so units is taken.
TEST_F(DrawingRefusal, SvgPageSizeThatAgreesWithUnitsLoads) {
  for (const auto& [width, height] : std::vector<std::pair<std::string, std::string>>{
           {"16cm", "38cm"}, {"453.5pt", "1077.2pt"}, {"604.7", "1436.2"}, {"100%", "100%"}}) {
    const Study s = parse_study(study_reading("die.svg", ci_small_svg_with_page(width, height)), "ok.toml");
    EXPECT_EQ(s.die.outline, inline_ci_small().die.outline) << "width=" << width;
  }
}

// An old Inkscape page: 210 mm over 793.7 user units, so a user unit is a px, and
// units = "mm" would make the die 3.78 times too large.
TEST_F(DrawingRefusal, SvgPageSizeThatContradictsUnits) {
  expect_error(ci_small_with(fmt_drawing(kDrawings + "/a4-px-user-units.svg", "units = \"mm\"")),
               {"die.drawing.units", "a4-px-user-units.svg", "width=\"210mm\" over its viewBox's width 793.7",
                "one user unit 0.2646 mm", "not 1 mm", "No unit that units takes (m, cm, mm, in)"});
  // A page in cm with user units in cm: the unit that fits is named.
  expect_error(study_reading("die.svg", ci_small_svg_with_page("160cm", "380cm")),
               {"die.drawing.units", "one user unit 10 mm", "Set units = \"cm\""});
  // preserveAspectRatio="none" on a page of another shape stretches x and y apart.
  expect_error(study_reading("die.svg", replace(ci_small_svg_with_page("160mm", "190mm"),
                                                "viewBox=", "preserveAspectRatio=\"none\" viewBox=")),
               {"die.drawing.file", "stretch its viewBox by different amounts"});
}

TEST_F(DrawingRefusal, SvgRectsThatAreNoOutline) {
  expect_error(study_reading("die.svg", svg("<rect id=\"die\" width=\"100\" height=\"50\" rx=\"5\"/>")),
               {"die.drawing.file", "<rect id=\"die\"> (line 1)", "rounded corners", "square corners"});
  expect_error(study_reading("die.svg", svg("<rect width=\"100\"/>")), {"<rect>", "needs both > 0"});
  expect_error(study_reading("die.svg", svg("<rect width=\"100mm\" height=\"50\"/>")),
               {"<rect>", "width=\"100mm\"", "not a number in user units"});
}

// A copy of the outline drawn by <use> (an Inkscape clone) is refused, naming
// both; a <use> of something else is left alone, as a transform on the root is not.
TEST_F(DrawingRefusal, SvgUseOfTheOutlineAndRootTransform) {
  const std::string square = "<path id=\"die\" d=\"M 0 0 H 100 V 100 H 0 Z\"/>";
  expect_error(study_reading("die.svg", svg("<defs>" + square + "</defs><use href=\"#die\" x=\"10\"/>")),
               {"die.drawing.file", "<use> (line 1) draws a copy of <path id=\"die\"> (line 1)", "Unlink Clone"});
  expect_error(study_reading("die.svg", svg("<g id=\"layer\">" + square +
                                            "</g><use id=\"copy\" xlink:href=\"#layer\" x=\"10\"/>")),
               {"<use id=\"copy\">", "draws a copy of <path id=\"die\">"});
  const std::string ci_small = read_text(kDrawings + "/ci-small.svg");
  const std::string with_logo =
      replace(ci_small, "</svg>", "<symbol id=\"logo\"><circle r=\"5\"/></symbol><use href=\"#logo\"/></svg>");
  EXPECT_EQ(parse_study(study_reading("die.svg", with_logo), "ok.toml").die.outline, inline_ci_small().die.outline);
  expect_error(study_reading("die.svg", replace(ci_small, "<svg ", "<svg transform=\"scale(2)\" ")),
               {"die.drawing.file", "root <svg> has transform=\"scale(2)\"", "onto a <g>"});
}

}  // namespace
}  // namespace diefill
