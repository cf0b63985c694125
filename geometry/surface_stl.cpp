#include "geometry/surface_stl.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>

namespace diefill::geometry {

std::string extruded_edges_stl(const Outline& outline, const std::vector<EdgeKind>& kinds, const std::string& name,
                               double z0, double z1) {
  std::string out = fmt::format("solid {}\n", name);
  for (const Edge& e : outline.edges()) {
    if (std::find(kinds.begin(), kinds.end(), e.kind) == kinds.end()) continue;
    const Vec2 n = -e.inward_normal;
    const Eigen::Vector3d a0(e.a.x(), e.a.y(), z0), b0(e.b.x(), e.b.y(), z0), b1(e.b.x(), e.b.y(), z1),
        a1(e.a.x(), e.a.y(), z1);
    // Two triangles per edge, counter-clockwise seen from outside the die:
    // (a0, b0, b1) has the normal (t.y, -t.x, 0) for t = b - a, outward or not.
    const Vec2 t = e.b - e.a;
    const bool outward = t.y() * n.x() - t.x() * n.y() > 0.0;
    for (const auto& tri : {std::array<Eigen::Vector3d, 3>{a0, b0, b1}, std::array<Eigen::Vector3d, 3>{a0, b1, a1}}) {
      const Eigen::Vector3d& p = tri[0];
      const Eigen::Vector3d& q = outward ? tri[1] : tri[2];
      const Eigen::Vector3d& r = outward ? tri[2] : tri[1];
      out += fmt::format(
          "  facet normal {} {} 0\n    outer loop\n      vertex {} {} {}\n      vertex {} {} {}\n"
          "      vertex {} {} {}\n    endloop\n  endfacet\n",
          n.x(), n.y(), p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), r.x(), r.y(), r.z());
    }
  }
  out += fmt::format("endsolid {}\n", name);
  return out;
}

}  // namespace diefill::geometry
