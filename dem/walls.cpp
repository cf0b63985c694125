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

void connect_walls(std::vector<Wall<2>>& walls) {
  const int n = static_cast<int>(walls.size());
  for (int w = 0; w < n; ++w) {
    Wall<2>& wall = walls[w];
    wall.owns_a = wall.owns_b = true;
    wall.neighbour_a = wall.neighbour_b = -1;
    for (int o = 0; o < n; ++o) {
      if (o == w) continue;
      const Wall<2>& other = walls[o];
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

}  // namespace diefill::dem
