#include "geometry/svg.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace diefill::geometry {

namespace {

// Maps metres to SVG pixels (y down) with a margin for labels.
struct Canvas {
  Box bounds;
  double scale = 1.0;
  double margin = 60.0;
  double px(double x) const { return margin + (x - bounds.min.x()) * scale; }
  double py(double y) const { return margin + (bounds.max.y() - y) * scale; }
  // Wide enough for the title and the legend even for a tall, narrow die.
  double width() const { return std::max(2 * margin + bounds.width() * scale, 820.0); }
  double height() const { return 2 * margin + bounds.height() * scale + 40.0; }
};

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace

std::string die_svg(const Study& study) {
  const Outline& outline = study.die.outline;
  Canvas c;
  c.bounds = outline.bounding_box();
  // The longer side gets 700 px, so tall feed columns and wide dies both fit.
  c.scale = 700.0 / std::max(c.bounds.width(), c.bounds.height());

  std::string svg = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0:.0f}\" height=\"{1:.0f}\" viewBox=\"0 0 {0:.0f} {1:.0f}\" "
      "font-family=\"sans-serif\" font-size=\"13\">\n"
      "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      "<defs><pattern id=\"hatch\" width=\"8\" height=\"8\" patternUnits=\"userSpaceOnUse\" "
      "patternTransform=\"rotate(45)\"><line x1=\"0\" y1=\"0\" x2=\"0\" y2=\"8\" stroke=\"#d9822b\" "
      "stroke-width=\"2\"/></pattern></defs>\n",
      c.width(), c.height());
  svg += fmt::format("<text x=\"{:.1f}\" y=\"24\" font-size=\"16\" font-weight=\"bold\">{}: die {:.4g} m^2, "
                     "fill {} particles of {:.3g}-{:.3g} mm</text>\n",
                     c.margin, escape(study.name), outline.area(), study.particle_count(),
                     study.powder.radius_min * 1e3, study.powder.radius_max * 1e3);

  // The die's inside, drawn as the polygon itself (any angle); its edges are
  // drawn over it below, each in its kind's style.
  std::string path;
  for (const Vec2& v : outline.vertices()) {
    path += fmt::format("{}{:.2f} {:.2f} ", path.empty() ? "M" : "L", c.px(v.x()), c.py(v.y()));
  }
  svg += fmt::format("<path d=\"{}Z\" fill=\"#eef2f7\" stroke=\"none\"/>\n", path);

  const Box& f = study.powder.fill.region;
  svg += fmt::format("<rect x=\"{:.2f}\" y=\"{:.2f}\" width=\"{:.2f}\" height=\"{:.2f}\" fill=\"url(#hatch)\" "
                     "fill-opacity=\"0.6\" stroke=\"#d9822b\" stroke-width=\"1.5\"/>\n"
                     "<text x=\"{:.2f}\" y=\"{:.2f}\" fill=\"#a3560f\" font-weight=\"bold\">fill region</text>\n",
                     c.px(f.min.x()), c.py(f.max.y()), f.width() * c.scale, f.height() * c.scale,
                     c.px(f.min.x()) + 4, c.py(f.max.y()) + 16);

  const std::array<const char*, 6> palette{"#1f77b4", "#2ca02c", "#9467bd", "#8c564b", "#e377c2", "#17becf"};
  for (size_t i = 0; i < study.die.regions.size(); ++i) {
    const Region& r = study.die.regions[i];
    const char* colour = palette[i % palette.size()];
    svg += fmt::format("<rect x=\"{:.2f}\" y=\"{:.2f}\" width=\"{:.2f}\" height=\"{:.2f}\" fill=\"{}\" "
                       "fill-opacity=\"0.12\" stroke=\"{}\" stroke-width=\"1.5\"/>\n"
                       "<text x=\"{:.2f}\" y=\"{:.2f}\" fill=\"{}\">{}</text>\n",
                       c.px(r.box.min.x()), c.py(r.box.max.y()), r.box.width() * c.scale, r.box.height() * c.scale,
                       colour, colour, c.px(r.box.min.x()) + 4, c.py(r.box.min.y()) - 5, colour, escape(r.name));
  }

  for (const Edge& e : outline.edges()) {
    const char* style = e.kind == EdgeKind::wall        ? "stroke=\"black\" stroke-width=\"3\""
                        : e.kind == EdgeKind::atmosphere ? "stroke=\"#1f77b4\" stroke-width=\"3\" stroke-dasharray=\"8 5\""
                                                         : "stroke=\"#2ca02c\" stroke-width=\"5\" stroke-dasharray=\"2 2\"";
    svg += fmt::format("<line x1=\"{:.2f}\" y1=\"{:.2f}\" x2=\"{:.2f}\" y2=\"{:.2f}\" {}/>\n", c.px(e.a.x()),
                       c.py(e.a.y()), c.px(e.b.x()), c.py(e.b.y()), style);
    // The edge number sits just outside the die, opposite the inward normal.
    const Vec2 mid = 0.5 * (e.a + e.b);
    const double lx = c.px(mid.x()) - 14.0 * e.inward_normal.x();
    const double ly = c.py(mid.y()) + 14.0 * e.inward_normal.y() + 4.0;
    svg += fmt::format("<text x=\"{:.2f}\" y=\"{:.2f}\" text-anchor=\"middle\" fill=\"#555\" font-size=\"11\">{}</text>\n",
                       lx, ly, e.index);
  }

  // Legend and a scale bar.
  const double ly = c.height() - 30.0;
  svg += fmt::format(
      "<line x1=\"{0:.0f}\" y1=\"{1:.0f}\" x2=\"{2:.0f}\" y2=\"{1:.0f}\" stroke=\"black\" stroke-width=\"3\"/>"
      "<text x=\"{3:.0f}\" y=\"{4:.0f}\">wall</text>\n"
      "<line x1=\"{5:.0f}\" y1=\"{1:.0f}\" x2=\"{6:.0f}\" y2=\"{1:.0f}\" stroke=\"#1f77b4\" stroke-width=\"3\" "
      "stroke-dasharray=\"8 5\"/><text x=\"{7:.0f}\" y=\"{4:.0f}\">open (atmosphere)</text>\n"
      "<line x1=\"{8:.0f}\" y1=\"{1:.0f}\" x2=\"{9:.0f}\" y2=\"{1:.0f}\" stroke=\"#2ca02c\" stroke-width=\"5\" "
      "stroke-dasharray=\"2 2\"/><text x=\"{10:.0f}\" y=\"{4:.0f}\">vent</text>\n",
      c.margin, ly, c.margin + 30, c.margin + 36, ly + 4, c.margin + 90, c.margin + 120, c.margin + 126,
      c.margin + 270, c.margin + 300, c.margin + 306);
  const double bar = std::pow(10.0, std::floor(std::log10(std::max(c.bounds.width(), c.bounds.height()) / 2.0)));
  svg += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{2:.1f}\" y2=\"{1:.1f}\" stroke=\"black\" "
                     "stroke-width=\"2\"/><text x=\"{3:.1f}\" y=\"{4:.1f}\">{5:g} mm</text>\n",
                     c.margin + 380, ly, c.margin + 380 + bar * c.scale, c.margin + 386 + bar * c.scale, ly + 4,
                     bar * 1e3);
  svg += "</svg>\n";
  return svg;
}

}  // namespace diefill::geometry
