#include "dem/wall_motion.hpp"

#include <algorithm>

namespace diefill::dem {

double WallSetMotion::quiet_after() const {
  double t = std::max(motion.end_time(), appear);
  if (std::isfinite(vanish)) t = std::max(t, vanish);
  return t;
}

std::vector<WallSetMotion> study_wall_sets(const Study& study) {
  std::vector<WallSetMotion> sets;
  WallSetMotion die;
  die.name = "die";
  die.motion = study.die.motion;
  die.outline = true;
  sets.push_back(die);
  for (const WallSet& s : study.dem.walls) {
    WallSetMotion set;
    set.name = s.name;
    set.motion = s.motion;
    set.appear = s.appear;
    set.vanish = s.vanish;
    sets.push_back(set);
  }
  return sets;
}

namespace {

// One wall per segment of the set's polyline, numbered from first_index.
template <int dim>
std::vector<Wall<dim>> segment_walls(const WallSet& set, int set_id, int first_index) {
  std::vector<Wall<dim>> walls;
  for (std::size_t k = 0; k + 1 < set.segments.size(); ++k) {
    Wall<dim> w;
    w.index = first_index + static_cast<int>(k);
    w.a = set.segments[k];
    w.b = set.segments[k + 1];
    w.set = set_id;
    walls.push_back(w);
  }
  return walls;
}

}  // namespace

std::vector<Wall<2>> wall_set_walls(const WallSet& set, int set_id, int first_index) {
  std::vector<Wall<2>> walls = segment_walls<2>(set, set_id, first_index);
  connect_walls(walls);
  return walls;
}

std::vector<Wall<3>> wall_set_walls(const WallSet& set, int set_id, int first_index, double z_min, double z_max) {
  std::vector<Wall<3>> walls = segment_walls<3>(set, set_id, first_index);
  for (Wall<3>& w : walls) w.z_min = z_min, w.z_max = z_max;
  connect_walls(walls);
  return walls;
}

}  // namespace diefill::dem
