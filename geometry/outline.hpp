#pragma once
// The die outline: one closed rectilinear polygon holding feed column and die
// cavity together. Every edge is axis-parallel, so the outline maps onto
// blockMesh blocks and DEM wall segments without loss.

#include <stdexcept>
#include <string>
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

// Thrown when vertices do not make a valid outline; the message says what to change.
struct OutlineError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Outline {
 public:
  Outline() = default;  // empty: a placeholder until a study is loaded
  // `vertices` lists each corner once (the ring is closed implicitly);
  // `kinds[i]` is the kind of edge i. Throws OutlineError on a bad outline.
  Outline(std::vector<Vec2> vertices, std::vector<EdgeKind> kinds);

  const std::vector<Vec2>& vertices() const { return vertices_; }
  const std::vector<Edge>& edges() const { return edges_; }
  // Edges that are solid for the particles (walls and vents).
  std::vector<Edge> particle_walls() const;

  double area() const { return area_; }
  Box bounding_box() const { return bounds_; }
  // A point on the boundary counts as inside (the outline is a closed set).
  bool contains(const Vec2& p) const;
  // Axis-aligned rectangles that tile the outline exactly, without overlap:
  // the cells of the tensor grid of vertex x and y coordinates that lie inside.
  // Neighbouring rectangles share whole faces, as blockMesh blocks must.
  const std::vector<Box>& rectangles() const { return rectangles_; }
  // The sorted distinct vertex coordinates that make up that tensor grid.
  const std::vector<double>& x_breaks() const { return x_breaks_; }
  const std::vector<double>& y_breaks() const { return y_breaks_; }
  // Area of the part of `box` that lies inside the outline (exact).
  double area_inside(const Box& box) const;

  bool operator==(const Outline& other) const {
    return vertices_ == other.vertices_ && kinds_ == other.kinds_;
  }

 private:
  std::vector<Vec2> vertices_;
  std::vector<EdgeKind> kinds_;
  std::vector<Edge> edges_;
  std::vector<Box> rectangles_;
  std::vector<double> x_breaks_, y_breaks_;
  double area_ = 0.0;
  Box bounds_;
};

}  // namespace diefill::geometry
