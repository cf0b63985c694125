#include "engines/lammps_blocks.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <stdexcept>

#include "dem/walls.hpp"

namespace diefill::engines {
namespace {

using Vec2 = Eigen::Vector2d;

bool is_solid(const geometry::Edge& e) { return e.kind != geometry::EdgeKind::atmosphere; }

// A straight run of consecutive wall and vent edges.
struct WallLine {
  Vec2 a, b;    // in the outline's order
  Vec2 inward;  // unit normal into the die
  std::vector<int> edges;
};

Vec2 direction(const geometry::Edge& e) { return (e.b - e.a).normalized(); }

std::vector<WallLine> wall_lines(const geometry::Outline& outline) {
  const auto& edges = outline.edges();
  const int n = static_cast<int>(edges.size());
  // Start after a break (an open edge or a turn), so that no line wraps round.
  auto continues = [&](int i) {  // edge i goes on the line of edge i - 1
    const auto& prev = edges[static_cast<std::size_t>((i + n - 1) % n)];
    const auto& cur = edges[static_cast<std::size_t>(i)];
    return is_solid(prev) && is_solid(cur) && direction(prev).dot(direction(cur)) > 1.0 - 1e-12;
  };
  int start = 0;
  while (start < n && continues(start)) ++start;
  if (start == n) start = 0;  // cannot happen for a polygon (it turns)
  std::vector<WallLine> lines;
  for (int k = 0; k < n; ++k) {
    const int i = (start + k) % n;
    const auto& e = edges[static_cast<std::size_t>(i)];
    if (!is_solid(e)) continue;
    if (!lines.empty() && continues(i) && k > 0) {
      lines.back().b = e.b;
      lines.back().edges.push_back(i);
    } else {
      lines.push_back({e.a, e.b, e.inward_normal, {i}});
    }
  }
  return lines;
}

bool inside_box(const Vec2& p, const SolidBlock& b) {
  return p.x() > b.lo.x() && p.x() < b.hi.x() && p.y() > b.lo.y() && p.y() < b.hi.y();
}

bool on_boundary(const WallLine& line, const SolidBlock& b, double tol) {
  auto on = [&](const Vec2& p) {
    const bool in_x = p.x() >= b.lo.x() - tol && p.x() <= b.hi.x() + tol;
    const bool in_y = p.y() >= b.lo.y() - tol && p.y() <= b.hi.y() + tol;
    const bool on_x_face = std::abs(p.x() - b.lo.x()) <= tol || std::abs(p.x() - b.hi.x()) <= tol;
    const bool on_y_face = std::abs(p.y() - b.lo.y()) <= tol || std::abs(p.y() - b.hi.y()) <= tol;
    return in_x && in_y && (on_x_face || on_y_face);
  };
  // Both ends on one face of the block, and the block on the line's solid side.
  const bool same_face = (std::abs(line.a.x() - line.b.x()) <= tol &&
                          (std::abs(line.a.x() - b.lo.x()) <= tol || std::abs(line.a.x() - b.hi.x()) <= tol)) ||
                         (std::abs(line.a.y() - line.b.y()) <= tol &&
                          (std::abs(line.a.y() - b.lo.y()) <= tol || std::abs(line.a.y() - b.hi.y()) <= tol));
  const Vec2 mid = 0.5 * (line.a + line.b) - tol * line.inward;
  const bool solid_side = mid.x() >= b.lo.x() - 2 * tol && mid.x() <= b.hi.x() + 2 * tol &&
                          mid.y() >= b.lo.y() - 2 * tol && mid.y() <= b.hi.y() + 2 * tol;
  return on(line.a) && on(line.b) && same_face && solid_side;
}

double die_area_in(const geometry::Outline& outline, const SolidBlock& b) {
  return outline.area_inside(geometry::Box{b.lo, b.hi});
}

int find_root(std::vector<int>& parent, int i) {
  while (parent[static_cast<std::size_t>(i)] != i)
    i = parent[static_cast<std::size_t>(i)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(i)])];
  return i;
}

}  // namespace

std::vector<SolidBlock> solid_blocks(const geometry::Outline& outline, double thickness) {
  for (const auto& e : outline.edges()) {
    if (is_solid(e) && e.a.x() != e.b.x() && e.a.y() != e.b.y()) {
      throw std::runtime_error(fmt::format(
          "edge {} ({:g}, {:g})-({:g}, {:g}) is slanted: LAMMPS's region walls are exported as axis-aligned "
          "blocks only; export this die to liggghts (its walls a surface mesh).",
          e.index, e.a.x(), e.a.y(), e.b.x(), e.b.y()));
    }
  }
  const std::vector<WallLine> lines = wall_lines(outline);
  const int n = static_cast<int>(lines.size());
  const double size = std::max(outline.bounding_box().width(), outline.bounding_box().height());
  const double tol = 1e-12 * size;
  // Lines meeting at a reflex corner of the die belong to one block.
  std::vector<int> parent(static_cast<std::size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    const WallLine &l1 = lines[static_cast<std::size_t>(i)], &l2 = lines[static_cast<std::size_t>(j)];
    if ((l1.b - l2.a).norm() > tol) continue;  // an open edge between them
    const Vec2 d2 = (l2.b - l2.a).normalized();
    const bool reflex = l1.inward.dot(d2) < 0.0;  // the die turns away from the first wall's inside
    if (reflex) parent[static_cast<std::size_t>(find_root(parent, i))] = find_root(parent, j);
  }
  std::vector<SolidBlock> blocks;
  for (int root = 0; root < n; ++root) {
    std::vector<int> members;
    for (int i = 0; i < n; ++i) {
      if (find_root(parent, i) == root) members.push_back(i);
    }
    if (members.empty()) continue;
    SolidBlock block;
    block.lo = block.hi = lines[static_cast<std::size_t>(members[0])].a;
    for (int i : members) {
      const WallLine& l = lines[static_cast<std::size_t>(i)];
      block.lo = block.lo.cwiseMin(l.a).cwiseMin(l.b);
      block.hi = block.hi.cwiseMax(l.a).cwiseMax(l.b);
      block.edges.insert(block.edges.end(), l.edges.begin(), l.edges.end());
    }
    if (members.size() == 1) {
      // One straight wall: a slab behind it, as thick as the solid there allows.
      const WallLine& l = lines[static_cast<std::size_t>(members[0])];
      SolidBlock slab = block;
      double t = thickness;
      for (int halvings = 0; halvings < 60; ++halvings, t *= 0.5) {
        slab.lo = block.lo.cwiseMin(block.lo - t * l.inward);
        slab.hi = block.hi.cwiseMax(block.hi - t * l.inward);
        if (die_area_in(outline, slab) <= 1e-12 * slab.lo.cwiseMax(slab.hi).norm() * size) break;
      }
      block = slab;
    }
    const double reach_in = die_area_in(outline, block);
    if (reach_in > 1e-9 * size * size) {
      throw std::runtime_error(fmt::format(
          "the walls of edges {} cannot be one block of solid: the block ({:g}, {:g})-({:g}, {:g}) that would "
          "carry them reaches into the die; export this die to liggghts (its walls a surface mesh).",
          fmt::join(block.edges, ", "), block.lo.x(), block.lo.y(), block.hi.x(), block.hi.y()));
    }
    for (int i : members) {
      if (!on_boundary(lines[static_cast<std::size_t>(i)], block, tol)) {
        throw std::runtime_error(fmt::format(
            "the walls of edges {} meet at reflex corners but do not all lie on the faces of one block; export "
            "this die to liggghts (its walls a surface mesh).",
            fmt::join(block.edges, ", ")));
      }
    }
    std::sort(block.edges.begin(), block.edges.end());
    blocks.push_back(block);
  }
  return blocks;
}

namespace {

struct Touch {
  double distance = 0.0;
  Vec2 normal = Vec2::Zero();
};

std::vector<Touch> dem_touches(const std::vector<dem::Wall<2>>& walls, const Vec2& c, double reach) {
  std::vector<Touch> out;
  for (const auto& w : walls) {
    if (dem::wall_distance(w, c) >= reach) continue;
    const auto p = dem::wall_proximity(w, walls, c, reach);
    if (p.found && p.distance < reach) out.push_back({p.distance, p.normal});
  }
  return out;
}

std::vector<Touch> block_touches(const std::vector<SolidBlock>& blocks, const Vec2& c, double reach, bool& inside) {
  std::vector<Touch> out;
  inside = false;
  for (const auto& b : blocks) {
    if (inside_box(c, b)) inside = true;
    const Vec2 nearest = c.cwiseMax(b.lo).cwiseMin(b.hi);
    const Vec2 d = c - nearest;
    const double r = d.norm();
    if (r > 0.0 && r < reach) out.push_back({r, d / r});
  }
  return out;
}

bool same_touches(const std::vector<Touch>& a, const std::vector<Touch>& b, double tol) {
  if (a.size() != b.size()) return false;
  std::vector<bool> used(b.size(), false);
  for (const Touch& x : a) {
    bool matched = false;
    for (std::size_t k = 0; k < b.size() && !matched; ++k) {
      if (!used[k] && std::abs(x.distance - b[k].distance) <= tol && (x.normal - b[k].normal).norm() <= 1e-9) {
        used[k] = matched = true;
      }
    }
    if (!matched) return false;
  }
  return true;
}

}  // namespace

std::string blocks_mismatch(const geometry::Outline& outline, const std::vector<SolidBlock>& blocks, double reach,
                            double spacing) {
  const auto walls = dem::walls_from_outline(outline);
  const geometry::Box box = outline.bounding_box();
  const double tol = 1e-12 * std::max(box.width(), box.height());
  std::vector<Vec2> centres;
  for (double x = box.min.x() + 0.5 * spacing; x < box.max.x(); x += spacing) {
    for (double y = box.min.y() + 0.5 * spacing; y < box.max.y(); y += spacing) centres.emplace_back(x, y);
  }
  for (const Vec2& v : outline.vertices()) {
    for (double ring : {0.3, 0.7, 0.99}) {
      for (int k = 0; k < 72; ++k) {
        const double angle = 2.0 * std::numbers::pi * (k + 0.5) / 72.0;
        centres.push_back(v + ring * reach * Vec2(std::cos(angle), std::sin(angle)));
      }
    }
  }
  for (const Vec2& c : centres) {
    if (!outline.contains(c)) continue;
    bool inside = false;
    const auto ours = dem_touches(walls, c, reach);
    const auto theirs = block_touches(blocks, c, reach, inside);
    if (inside) return fmt::format("the centre ({:.9g}, {:.9g}) in the die lies inside a block", c.x(), c.y());
    if (!same_touches(ours, theirs, tol)) {
      std::string detail;
      for (const auto& t : ours)
        detail += fmt::format(" wall {:.6g} ({:.4g}, {:.4g});", t.distance, t.normal.x(), t.normal.y());
      for (const auto& t : theirs)
        detail += fmt::format(" block {:.6g} ({:.4g}, {:.4g});", t.distance, t.normal.x(), t.normal.y());
      return fmt::format("a particle centred at ({:.9g}, {:.9g}) touches {} walls in DieFill and {} blocks:{}", c.x(),
                         c.y(), ours.size(), theirs.size(), detail);
    }
  }
  return {};
}

}  // namespace diefill::engines
