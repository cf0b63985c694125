// A die outline from a DXF drawing, read with dxflib (QCAD's DXF parser): its
// one LWPOLYLINE or POLYLINE, outside block definitions.
#include <dl_creationadapter.h>
#include <dl_dxf.h>
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "geometry/drawing_outline.hpp"

namespace diefill::geometry {

namespace {

struct DxfPolyline {
  std::string kind;  // "LWPOLYLINE" or "POLYLINE"
  std::string layer;
  int flags = 0;
  bool tilted = false;  // drawn in a plane other than xy (its extrusion is not +z)
  std::vector<DL_VertexData> vertices;
};

bool same_layer(const std::string& a, const std::string& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(), [](char x, char y) {
    return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
  });
}

// $INSUNITS codes (AutoCAD's DXF reference), for the unit a drawing declares.
std::optional<std::string> insunits_name(int code) {
  static const std::map<int, std::string> names{{1, "in"}, {2, "ft (feet)"},     {4, "mm"}, {5, "cm"}, {6, "m"},
                                                {7, "km"}, {13, "um (microns)"}, {14, "dm"}};
  const auto it = names.find(code);
  if (it != names.end()) return it->second;
  if (code == 0) return std::nullopt;  // unitless
  return fmt::format("the unit of $INSUNITS code {}", code);
}

// dxflib calls back per entity; this keeps the polylines and counts the rest.
class PolylineCollector : public DL_CreationAdapter {
 public:
  std::vector<DxfPolyline> polylines;
  std::map<std::string, int> other_entities;  // LINE, ARC, ... by count, to say what the drawing holds
  int polylines_in_blocks = 0;
  std::optional<std::string> declared_unit;
  bool saw_entities = false;

  void addBlock(const DL_BlockData&) override { in_block_ = true; }
  void endBlock() override { in_block_ = false; }
  void addPolyline(const DL_PolylineData& data) override {
    saw_entities = true;
    current_.reset();
    if (in_block_) {
      ++polylines_in_blocks;
      return;
    }
    // 16 and 64: polygon and polyface meshes, surfaces rather than outlines.
    if (data.flags & (16 | 64)) return other("POLYLINE mesh");
    const double* z = getExtrusion()->getDirection();
    polylines.push_back(
        {"LWPOLYLINE", getAttributes().getLayer(), data.flags, !(z[0] == 0.0 && z[1] == 0.0 && z[2] > 0.0), {}});
    current_ = polylines.size() - 1;
  }
  void addVertex(const DL_VertexData& data) override {
    if (current_) polylines[*current_].vertices.push_back(data);
  }
  // Only a POLYLINE's vertices end with a SEQEND; an LWPOLYLINE's are its own.
  void endSequence() override {
    if (current_) polylines[*current_].kind = "POLYLINE";
    current_.reset();
  }
  void addLine(const DL_LineData&) override { other("LINE"); }
  void addArc(const DL_ArcData&) override { other("ARC"); }
  void addCircle(const DL_CircleData&) override { other("CIRCLE"); }
  void addEllipse(const DL_EllipseData&) override { other("ELLIPSE"); }
  void addSpline(const DL_SplineData&) override { other("SPLINE"); }
  void addInsert(const DL_InsertData&) override { other("INSERT (a placed block)"); }
  using DL_CreationAdapter::setVariableInt;
  void setVariableInt(const std::string& key, int value, int) override {
    if (key == "$INSUNITS") declared_unit = insunits_name(value);
  }

 private:
  void other(const std::string& kind) {
    saw_entities = true;
    current_.reset();
    if (!in_block_) ++other_entities[kind];
  }
  bool in_block_ = false;
  std::optional<std::size_t> current_;  // the polyline whose vertices come next
};

std::string describe(const DxfPolyline& p) {
  return fmt::format("the {} on layer '{}' ({} vertices{})", p.kind, p.layer, p.vertices.size(),
                     p.vertices.empty() ? "" : fmt::format(", from ({:g}, {:g})", p.vertices[0].x, p.vertices[0].y));
}

}  // namespace

DrawnPolygon read_dxf_outline(const std::filesystem::path& file, const std::string& layer) {
  if (!std::filesystem::is_regular_file(file)) throw DrawingError("there is no such file.");
  PolylineCollector collector;
  DL_Dxf dxf;
  if (!dxf.in(file.string(), &collector)) throw DrawingError("it cannot be opened.");
  if (!collector.saw_entities && collector.polylines_in_blocks == 0) {
    throw DrawingError(
        "no DXF entity could be read from it: it is not an ASCII DXF file, or it holds no lines, arcs or polylines. "
        "Save the drawing as ASCII DXF (binary DXF is not read).");
  }

  std::vector<const DxfPolyline*> chosen;
  for (const DxfPolyline& p : collector.polylines) {
    if (layer.empty() || same_layer(p.layer, layer)) chosen.push_back(&p);
  }
  if (chosen.empty()) {
    std::string held;
    for (const auto& [kind, n] : collector.other_entities)
      held += fmt::format("{}{} {}", held.empty() ? "" : ", ", n, kind);
    std::string layers;
    for (const DxfPolyline& p : collector.polylines) {
      if (layers.find("'" + p.layer + "'") == std::string::npos)
        layers += fmt::format("{}'{}'", layers.empty() ? "" : ", ", p.layer);
    }
    throw DrawingError(fmt::format(
        "it holds no LWPOLYLINE or POLYLINE{}{}{}{}. Draw the die's outline as one closed polyline (in most CAD "
        "programs: join its lines with JOIN or PEDIT){}.",
        layer.empty() ? "" : fmt::format(" on layer '{}'", layer),
        layers.empty() ? "" : fmt::format(" (its polylines are on layers {})", layers),
        held.empty() ? "" : fmt::format("; it holds {}", held),
        collector.polylines_in_blocks ? fmt::format("; {} polylines lie inside block definitions, which are not read",
                                                    collector.polylines_in_blocks)
                                      : "",
        collector.polylines_in_blocks ? ", outside any block (explode the block)" : ""));
  }
  if (chosen.size() > 1) {
    std::string list;
    for (std::size_t i = 0; i < chosen.size() && i < 10; ++i) list += "\n  " + describe(*chosen[i]);
    if (chosen.size() > 10) list += fmt::format("\n  and {} more", chosen.size() - 10);
    throw DrawingError(fmt::format("it holds {} polylines{} that could be the outline:{}\n{}", chosen.size(),
                                   layer.empty() ? "" : fmt::format(" on layer '{}'", layer), list,
                                   layer.empty() ? "Choose one with layer = \"...\", a layer that holds only the die's "
                                                   "outline."
                                                 : "Keep only the die's outline on that layer."));
  }

  const DxfPolyline& p = *chosen.front();
  if (p.flags & (2 | 4)) {
    throw DrawingError(
        fmt::format("{} is curve-fit or spline-fit; the outline needs straight edges: remove the fit "
                    "(PEDIT Decurve).",
                    describe(p)));
  }
  if (p.tilted) {
    throw DrawingError(
        fmt::format("{} is not drawn in the xy plane seen from +z (its extrusion direction is not "
                    "0,0,1): draw it in the world coordinate system.",
                    describe(p)));
  }
  if (p.vertices.size() < 3) {
    throw DrawingError(
        fmt::format("{} has too few vertices for an outline (an LWPOLYLINE lists them after its "
                    "vertex count, group 90).",
                    describe(p)));
  }
  DrawnPolygon result;
  result.name = describe(p);
  result.declared_unit = collector.declared_unit;
  for (std::size_t k = 0; k < p.vertices.size(); ++k) {
    const DL_VertexData& v = p.vertices[k];
    if (v.z != 0.0) {
      throw DrawingError(fmt::format("{} leaves the xy plane: vertex {} has z = {:g}. Draw the outline at z = 0.",
                                     describe(p), k, v.z));
    }
    // A bulge is the tangent of a quarter of the arc's angle to the next vertex.
    const bool closing = k + 1 == p.vertices.size();
    if (v.bulge != 0.0 && !(closing && !(p.flags & 1))) {
      throw DrawingError(
          fmt::format("{} has an arc from vertex {} (bulge {:g}); the outline needs straight edges: "
                      "replace the arc by lines.",
                      describe(p), k, v.bulge));
    }
    result.corners.emplace_back(v.x, v.y);
  }
  // A ring drawn back to its start is closed, and its start is listed once.
  const bool back_to_start = result.corners.size() > 1 && result.corners.front() == result.corners.back();
  if (back_to_start) result.corners.pop_back();
  if (!(p.flags & 1) && !back_to_start) {
    throw DrawingError(
        fmt::format("{} is open: it ends at ({:g}, {:g}), not where it starts. Close it (the polyline's "
                    "Closed property, or end it on its first vertex).",
                    describe(p), result.corners.empty() ? 0.0 : result.corners.back().x(),
                    result.corners.empty() ? 0.0 : result.corners.back().y()));
  }
  return result;
}

}  // namespace diefill::geometry
