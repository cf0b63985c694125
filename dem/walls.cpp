#include "dem/walls.hpp"

namespace diefill::dem {

std::vector<Wall<2>> walls_from_outline(const geometry::Outline& outline) {
  std::vector<Wall<2>> walls;
  for (const geometry::Edge& edge : outline.particle_walls()) {
    Wall<2> wall;
    wall.index = edge.index;
    wall.a = edge.a;
    wall.b = edge.b;
    walls.push_back(wall);
  }
  connect_walls(walls);
  return walls;
}

namespace {

// An end point shared by several segments belongs to the first of them in list
// order; the neighbour is the first other segment that shares it. W: a wall
// with 2D end points a, b (only those for which `takes_part` holds).
template <typename W, typename TakesPart>
void connect_segments(std::vector<W>& walls, TakesPart takes_part) {
  const int n = static_cast<int>(walls.size());
  for (int w = 0; w < n; ++w) {
    W& wall = walls[w];
    wall.owns_a = wall.owns_b = true;
    wall.neighbour_a = wall.neighbour_b = -1;
    if (!takes_part(wall)) continue;
    for (int o = 0; o < n; ++o) {
      if (o == w || !takes_part(walls[o])) continue;
      const W& other = walls[o];
      const bool shares_a = other.a == wall.a || other.b == wall.a;
      const bool shares_b = other.a == wall.b || other.b == wall.b;
      if (shares_a) {
        if (wall.neighbour_a < 0) wall.neighbour_a = o;
        if (o < w) wall.owns_a = false;
      }
      if (shares_b) {
        if (wall.neighbour_b < 0) wall.neighbour_b = o;
        if (o < w) wall.owns_b = false;
      }
    }
  }
}

}  // namespace

void connect_walls(std::vector<Wall<2>>& walls) {
  connect_segments(walls, [](const Wall<2>&) { return true; });
}

void connect_walls(std::vector<Wall<3>>& walls) {
  connect_segments(walls, [](const Wall<3>& w) { return w.kind == Wall<3>::Kind::face; });
}

std::vector<Wall<3>> walls_from_outline(const geometry::Outline& outline, double depth, bool front_and_back) {
  std::vector<Wall<3>> walls;
  for (const geometry::Edge& edge : outline.particle_walls()) {
    Wall<3> wall;
    wall.index = edge.index;
    wall.a = edge.a;
    wall.b = edge.b;
    wall.z_min = 0.0;
    wall.z_max = depth;
    walls.push_back(wall);
  }
  if (front_and_back) {
    const int edges = static_cast<int>(outline.edges().size());
    for (int side = 0; side < 2; ++side) {
      Wall<3> plane;
      plane.kind = Wall<3>::Kind::plane;
      plane.index = edges + side;
      plane.point = Dimension<3>::Vec(0.0, 0.0, side == 0 ? 0.0 : depth);
      plane.normal = Dimension<3>::Vec(0.0, 0.0, side == 0 ? 1.0 : -1.0);
      walls.push_back(plane);
    }
  }
  connect_walls(walls);
  return walls;
}

}  // namespace diefill::dem
