#pragma once
// The die outline: one closed simple polygon holding feed column and die
// cavity together. Its edges may lie at any angle: each is a DEM wall segment
// as it stands. A rectilinear outline (every edge axis-parallel) also tiles
// into rectangles, which blockMesh takes as its blocks without loss.

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "geometry/box.hpp"

namespace diefill::geometry {

// What an edge of the outline is to each method.
enum class EdgeKind {
  wall,        // solid wall: DEM wall segment, CFD wall patch
  atmosphere,  // open to the atmosphere: no DEM wall, CFD outlet
  vent,        // an air vent: a screen that holds the powder (DEM wall) and lets air out (CFD outlet)
};

const char* to_string(EdgeKind kind);

// A straight edge of the outline. Edge i runs from vertex i to vertex i+1.
struct Edge {
  int index = 0;
  Vec2 a, b;
  Vec2 inward_normal;  // unit normal pointing into the domain
  EdgeKind kind = EdgeKind::wall;
  double length() const { return (b - a).norm(); }
};

// Two edges of the outline that face each other across its inside, and their
// closest points: a passage `width` wide between them.
struct Gap {
  int edge_a = 0, edge_b = 0;  // edge_a < edge_b
  double width = 0.0;
  Vec2 on_a = Vec2::Zero(), on_b = Vec2::Zero();
};

// Thrown when vertices do not make a valid outline; the message says what to change.
struct OutlineError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Outline {
 public:
  Outline() = default;  // empty: a placeholder until a study is loaded
  // `vertices` lists each corner once (the ring is closed implicitly);
  // `kinds[i]` is the kind of edge i. Throws OutlineError on a bad outline:
  // fewer than 3 corners, an edge of zero length, or edges that cross, touch or
  // overlap (a simple polygon, so that its inside is one region).
  Outline(std::vector<Vec2> vertices, std::vector<EdgeKind> kinds);

  const std::vector<Vec2>& vertices() const { return vertices_; }
  const std::vector<Edge>& edges() const { return edges_; }
  // Edges that are solid for the particles (walls and vents).
  std::vector<Edge> particle_walls() const;

  double area() const { return area_; }
  Box bounding_box() const { return bounds_; }
  // A point on the boundary counts as inside (the outline is a closed set).
  bool contains(const Vec2& p) const;
  // Whether every edge is axis-parallel (keeps x or y exactly constant).
  bool is_rectilinear() const { return rectilinear_; }
  // For a rectilinear outline: axis-aligned rectangles that tile it exactly,
  // without overlap: the cells of the tensor grid of vertex x and y coordinates
  // that lie inside. Neighbouring rectangles share whole faces, as blockMesh
  // blocks must. Empty for an outline with a slanted edge, which no set of
  // such rectangles tiles.
  const std::vector<Box>& rectangles() const { return rectangles_; }
  // The sorted distinct vertex coordinates that make up that tensor grid;
  // empty, as the rectangles are, for an outline with a slanted edge.
  const std::vector<double>& x_breaks() const { return x_breaks_; }
  const std::vector<double>& y_breaks() const { return y_breaks_; }
  // Area of the part of `box` that lies inside the outline: exact up to
  // round-off for any outline (the polygon clipped to the box; for a
  // rectilinear one the sum of its rectangles' overlaps, as before).
  double area_inside(const Box& box) const;
  // The length of the straight side that edge `i` lies on: the edge itself
  // where both its ends turn, or the parts of a split edge (e.g. a vent in a
  // wall) together, which are one straight side to a particle.
  double side_length(int i) const { return side_lengths_.at(i); }
  // The first and last edge of that side (both `i` for an edge that is not split).
  std::pair<int, int> side_edges(int i) const { return side_edges_.at(i); }

  // The gaps narrower than `width` between edges on straight sides that do not
  // meet (a corner or a split edge is no gap), across the inside (not across
  // the solid between two pockets), narrowest first. Edges on sides that meet
  // are left out: their distance is zero at the corner.
  std::vector<Gap> gaps_narrower_than(double width) const;

  bool operator==(const Outline& other) const {
    return vertices_ == other.vertices_ && kinds_ == other.kinds_;
  }

 private:
  std::vector<Vec2> vertices_;
  std::vector<EdgeKind> kinds_;
  std::vector<Edge> edges_;
  std::vector<Box> rectangles_;
  std::vector<double> x_breaks_, y_breaks_;
  std::vector<double> side_lengths_;
  std::vector<std::pair<int, int>> side_edges_;
  bool rectilinear_ = true;
  double area_ = 0.0;
  Box bounds_;
};

}  // namespace diefill::geometry
