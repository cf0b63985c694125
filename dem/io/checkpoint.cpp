#include "dem/io/checkpoint.hpp"

#include <fmt/format.h>

#include <stdexcept>
#include <type_traits>

#include "dem/io/flat_arrays.hpp"
#include "io/hdf5.hpp"

namespace diefill::dem {

namespace {

const char* const kFormat = "diefill-dem-checkpoint-1";

// Walls as two tables: integers (topology) and doubles (geometry, velocity).
void write_walls(io::Hdf5File& f, const std::vector<Wall<2>>& walls) {
  std::vector<int64_t> ints;
  std::vector<double> geometry;
  for (const auto& w : walls) {
    ints.insert(ints.end(), {w.index, w.owns_a, w.owns_b, w.neighbour_a, w.neighbour_b});
    geometry.insert(geometry.end(), {w.a.x(), w.a.y(), w.b.x(), w.b.y(), w.velocity.x(), w.velocity.y()});
  }
  f.write("walls/topology", ints, {walls.size(), 5});
  f.write("walls/geometry", geometry, {walls.size(), 6});
}

// A 3D wall: index, ownership and neighbours of its vertical edges, kind,
// then per triangle edge k its neighbour and ownership of edge and corner k;
// a, b, z range, point, normal, velocity, then the triangle's three corners.
constexpr size_t kWall3Integers = 6 + 3 * 3, kWall3Doubles = 6 + 3 * 3 + 3 * 3;

void write_walls(io::Hdf5File& f, const std::vector<Wall<3>>& walls) {
  std::vector<int64_t> ints;
  std::vector<double> geometry;
  for (const auto& w : walls) {
    ints.insert(ints.end(), {w.index, w.owns_a, w.owns_b, w.neighbour_a, w.neighbour_b, static_cast<int>(w.kind)});
    for (int k = 0; k < 3; ++k) ints.insert(ints.end(), {w.edge_neighbour[k], w.owns_edge[k], w.owns_corner[k]});
    geometry.insert(geometry.end(), {w.a.x(), w.a.y(), w.b.x(), w.b.y(), w.z_min, w.z_max});
    append_flat(geometry, w.point);
    append_flat(geometry, w.normal);
    append_flat(geometry, w.velocity);
    for (const auto& c : w.corner) append_flat(geometry, c);
  }
  f.write("walls/topology", ints, {walls.size(), kWall3Integers});
  f.write("walls/geometry", geometry, {walls.size(), kWall3Doubles});
}

template <int dim>
void read_topology(Wall<dim>& w, const int64_t* t) {
  w.index = static_cast<int>(t[0]);
  w.owns_a = t[1] != 0;
  w.owns_b = t[2] != 0;
  w.neighbour_a = static_cast<int>(t[3]);
  w.neighbour_b = static_cast<int>(t[4]);
}

// `columns` doubles per wall; a table of another width is a damaged file.
std::vector<double> wall_table(const io::Hdf5File& f, size_t walls, size_t columns) {
  std::vector<double> geometry = f.read_doubles("walls/geometry");
  if (geometry.size() != walls * columns) {
    throw std::runtime_error(f.path().string() + ": walls/geometry does not match walls/topology.");
  }
  return geometry;
}

std::vector<Wall<2>> read_walls(const io::Hdf5File& f, std::integral_constant<int, 2>) {
  const auto topology = f.read_integers("walls/topology");
  std::vector<Wall<2>> walls(topology.size() / 5);
  const auto geometry = wall_table(f, walls.size(), 6);
  for (size_t k = 0; k < walls.size(); ++k) {
    Wall<2>& w = walls[k];
    read_topology(w, &topology[5 * k]);
    const double* g = &geometry[6 * k];
    w.a = {g[0], g[1]};
    w.b = {g[2], g[3]};
    w.velocity = {g[4], g[5]};
  }
  return walls;
}

std::vector<Wall<3>> read_walls(const io::Hdf5File& f, std::integral_constant<int, 3>) {
  const auto topology = f.read_integers("walls/topology");
  std::vector<Wall<3>> walls(topology.size() / kWall3Integers);
  const auto geometry = wall_table(f, walls.size(), kWall3Doubles);
  for (size_t k = 0; k < walls.size(); ++k) {
    Wall<3>& w = walls[k];
    const int64_t* t = &topology[kWall3Integers * k];
    read_topology(w, t);
    if (t[5] < 0 || t[5] > 2) throw std::runtime_error(f.path().string() + ": a wall of unknown kind.");
    w.kind = static_cast<Wall<3>::Kind>(t[5]);
    for (int e = 0; e < 3; ++e) {
      w.edge_neighbour[e] = static_cast<int>(t[6 + 3 * e]);
      w.owns_edge[e] = t[7 + 3 * e] != 0;
      w.owns_corner[e] = t[8 + 3 * e] != 0;
    }
    const double* g = &geometry[kWall3Doubles * k];
    w.a = {g[0], g[1]};
    w.b = {g[2], g[3]};
    w.z_min = g[4];
    w.z_max = g[5];
    w.point = {g[6], g[7], g[8]};
    w.normal = {g[9], g[10], g[11]};
    w.velocity = {g[12], g[13], g[14]};
    for (int c = 0; c < 3; ++c) w.corner[c] = {g[15 + 3 * c], g[16 + 3 * c], g[17 + 3 * c]};
  }
  return walls;
}

}  // namespace

std::filesystem::path checkpoint_path(const std::filesystem::path& dem_dir) { return dem_dir / "checkpoint.h5"; }

template <int dim>
void write_checkpoint(const std::filesystem::path& dem_dir, const Checkpoint<dim>& c) {
  using Spin = typename Particles<dim>::Spin;
  constexpr size_t d = dim, spin_components = components<Spin>();
  const auto& s = c.state;
  const auto& p = s.particles;
  const size_t n = p.size();
  // A scalar spin (2D) is a plain list, a vector spin (3D) an n x 3 table.
  const std::vector<hsize_t> spin_shape = spin_components == 1 ? std::vector<hsize_t>{n}
                                                               : std::vector<hsize_t>{n, spin_components};
  const auto path = checkpoint_path(dem_dir);
  const auto previous = dem_dir / "checkpoint.previous.h5";
  const auto incoming = dem_dir / "checkpoint.incoming.h5";
  io::write_hdf5_atomically(incoming, [&](io::Hdf5File& f) {
    f.set_attribute("/", "format", std::string(kFormat));
    f.set_attribute("/", "study_text", c.study_text);
    f.set_attribute("/", "study_resolved", c.study_resolved);
    f.set_attribute("/", "dimension", int64_t{dim});
    f.set_attribute("/", "hertz_shear_history", c.hertz_shear_history);
    f.set_attribute("/", "time", s.time);
    f.set_attribute("/", "cycle", int64_t{s.cycle});
    f.set_attribute("/", "dt", s.dt);
    f.set_attribute("/", "end_reason", int64_t{static_cast<int64_t>(s.end_reason)});
    f.set_attribute("/", "weight_held_since", s.weight_held_since);
    f.set_attribute("/", "next_frame", int64_t{c.next_frame});
    f.set_attribute("/", "last_frame_cycle", int64_t{c.last_frame_cycle});
    f.set_attribute("/", "next_checkpoint_time", c.next_checkpoint_time);
    f.set_attribute("/", "wall_seconds", c.wall_seconds);
    f.set_attribute("/", "bulk_solid_fraction", c.bulk_solid_fraction);
    f.write("frame_times", c.frame_times);
    f.write("particles/id", p.id);
    f.write("particles/position", flatten(p.position), {n, d});
    f.write("particles/velocity", flatten(p.velocity), {n, d});
    f.write("particles/spin", flatten(p.spin), spin_shape);
    f.write("particles/radius", p.radius);
    f.write("particles/mass", p.mass);
    f.write("particles/inertia", p.inertia);

    std::vector<int64_t> pair_ids, wall_ids;
    std::vector<double> pair_fn, pair_shear, wall_fn, wall_shear;
    for (const auto& h : s.pair_histories) {
      pair_ids.push_back(h.id_i);
      pair_ids.push_back(h.id_j);
      pair_fn.push_back(h.normal_force);
      append_flat(pair_shear, h.shear);
    }
    for (const auto& h : s.wall_histories) {
      wall_ids.push_back(h.id);
      wall_ids.push_back(h.wall);
      wall_fn.push_back(h.normal_force);
      append_flat(wall_shear, h.shear);
    }
    const size_t np = s.pair_histories.size(), nw = s.wall_histories.size();
    f.write("pairs/ids", pair_ids, {np, 2});
    f.write("pairs/normal_force", pair_fn);
    f.write("pairs/shear", pair_shear, {np, d});
    f.write("wall_contacts/ids", wall_ids, {nw, 2});
    f.write("wall_contacts/normal_force", wall_fn);
    f.write("wall_contacts/shear", wall_shear, {nw, d});
    write_walls(f, s.walls);
    // Each wall's set and whether it is there now (wall sets; a table of its own,
    // so that checkpoints from before it still read).
    std::vector<int64_t> sets;
    for (const auto& w : s.walls) sets.insert(sets.end(), {w.set, w.active ? 1 : 0});
    f.write("walls/sets", sets, {s.walls.size(), 2});
    // The particles that left (a group only where some did, so that a run
    // where none leaves writes what earlier versions wrote).
    if (!s.departures.empty()) {
      std::vector<int64_t> integers;
      std::vector<double> values;
      for (const Departure& departure : s.departures) {
        integers.insert(integers.end(), {departure.id, departure.edge, departure.cycle});
        values.insert(values.end(), {departure.time, departure.mass, departure.radius});
      }
      f.write("departures/id_edge_cycle", integers, {s.departures.size(), 3});
      f.write("departures/time_mass_radius", values, {s.departures.size(), 3});
      std::vector<double> motion;
      for (const Departure& departure : s.departures) {
        append_flat(motion, departure.position);
        append_flat(motion, departure.velocity);
      }
      f.write("departures/position_velocity", motion, {s.departures.size(), 6});
    }
  });
  // Keep the last complete checkpoint until the new one is in place.
  std::error_code ec;
  if (std::filesystem::exists(path)) std::filesystem::rename(path, previous, ec);
  std::filesystem::rename(incoming, path);
}

template <int dim>
Checkpoint<dim> read_checkpoint(const std::filesystem::path& dem_dir) {
  using Vec = typename Particles<dim>::Vec;
  using Spin = typename Particles<dim>::Spin;
  const auto path = checkpoint_path(dem_dir);
  if (!std::filesystem::exists(path)) {
    throw std::runtime_error("no checkpoint to resume from: " + path.string() +
                             " does not exist. Run without --resume to start the run afresh.");
  }
  const io::Hdf5File f = io::Hdf5File::open_read(path);
  if (f.string_attribute("/", "format") != kFormat) throw std::runtime_error(path.string() + ": not a DieFill DEM checkpoint.");
  // Checkpoints from before 3D runs carry no dimension: they are 2D.
  const int64_t file_dim = f.has_attribute("/", "dimension") ? f.integer_attribute("/", "dimension") : 2;
  if (file_dim != dim) {
    throw std::runtime_error(fmt::format("{} holds a {}D run, this study is {}D (die.depth): run without --resume.",
                                         path.string(), file_dim, dim));
  }
  Checkpoint<dim> c;
  auto& s = c.state;
  c.study_text = f.string_attribute("/", "study_text");
  if (f.has_attribute("/", "study_resolved")) c.study_resolved = f.string_attribute("/", "study_resolved");
  c.hertz_shear_history = f.has_attribute("/", "hertz_shear_history") ? f.string_attribute("/", "hertz_shear_history") : "";
  s.time = f.double_attribute("/", "time");
  s.cycle = static_cast<long>(f.integer_attribute("/", "cycle"));
  s.dt = f.double_attribute("/", "dt");
  s.end_reason = static_cast<EndReason>(f.integer_attribute("/", "end_reason"));
  // Checkpoints from before the weight test's hold carry none: the hold starts afresh.
  s.weight_held_since =
      f.has_attribute("/", "weight_held_since") ? f.double_attribute("/", "weight_held_since") : -1.0;
  c.next_frame = static_cast<int>(f.integer_attribute("/", "next_frame"));
  c.last_frame_cycle = static_cast<long>(f.integer_attribute("/", "last_frame_cycle"));
  c.next_checkpoint_time = f.double_attribute("/", "next_checkpoint_time");
  c.wall_seconds = f.double_attribute("/", "wall_seconds");
  // Checkpoints from before the discharge's bulk density carry none: measured afresh when due.
  c.bulk_solid_fraction =
      f.has_attribute("/", "bulk_solid_fraction") ? f.double_attribute("/", "bulk_solid_fraction") : -1.0;
  c.frame_times = f.read_doubles("frame_times");
  auto& p = s.particles;
  p.id = f.read_integers("particles/id");
  p.position = unflatten<Vec>(f.read_doubles("particles/position"), "particles/position");
  p.velocity = unflatten<Vec>(f.read_doubles("particles/velocity"), "particles/velocity");
  p.spin = unflatten<Spin>(f.read_doubles("particles/spin"), "particles/spin");
  p.radius = f.read_doubles("particles/radius");
  p.mass = f.read_doubles("particles/mass");
  p.inertia = f.read_doubles("particles/inertia");

  const auto pair_ids = f.read_integers("pairs/ids");
  const auto pair_fn = f.read_doubles("pairs/normal_force");
  const auto pair_shear = unflatten<Vec>(f.read_doubles("pairs/shear"), "pairs/shear");
  for (size_t k = 0; k < pair_fn.size(); ++k) {
    s.pair_histories.push_back({pair_ids[2 * k], pair_ids[2 * k + 1], pair_fn[k], pair_shear[k]});
  }
  const auto wall_ids = f.read_integers("wall_contacts/ids");
  const auto wall_fn = f.read_doubles("wall_contacts/normal_force");
  const auto wall_shear = unflatten<Vec>(f.read_doubles("wall_contacts/shear"), "wall_contacts/shear");
  for (size_t k = 0; k < wall_fn.size(); ++k) {
    s.wall_histories.push_back({wall_ids[2 * k], static_cast<int>(wall_ids[2 * k + 1]), wall_fn[k], wall_shear[k]});
  }
  s.walls = read_walls(f, std::integral_constant<int, dim>{});
  if (f.exists("walls/sets")) {
    const auto sets = f.read_integers("walls/sets");
    if (sets.size() != 2 * s.walls.size()) {
      throw std::runtime_error(path.string() + ": walls/sets does not match walls/topology.");
    }
    for (size_t k = 0; k < s.walls.size(); ++k) {
      s.walls[k].set = static_cast<int>(sets[2 * k]);
      s.walls[k].active = sets[2 * k + 1] != 0;
    }
  }
  if (f.exists("departures/id_edge_cycle")) {
    const auto integers = f.read_integers("departures/id_edge_cycle");
    const auto values = f.read_doubles("departures/time_mass_radius");
    if (integers.size() % 3 != 0 || values.size() != integers.size()) {
      throw std::runtime_error(path.string() + ": the departures tables do not match.");
    }
    const std::vector<double> motion = f.read_doubles("departures/position_velocity");
    if (motion.size() != 2 * integers.size()) throw std::runtime_error(path.string() + ": the departures tables do not match.");
    for (size_t k = 0; 3 * k < integers.size(); ++k) {
      const double* m = &motion[6 * k];
      s.departures.push_back({integers[3 * k], static_cast<int>(integers[3 * k + 1]),
                              static_cast<long>(integers[3 * k + 2]), values[3 * k], values[3 * k + 1],
                              values[3 * k + 2], {m[0], m[1], m[2]}, {m[3], m[4], m[5]}});
    }
  }
  return c;
}

template void write_checkpoint<2>(const std::filesystem::path&, const Checkpoint<2>&);
template void write_checkpoint<3>(const std::filesystem::path&, const Checkpoint<3>&);
template Checkpoint<2> read_checkpoint<2>(const std::filesystem::path&);
template Checkpoint<3> read_checkpoint<3>(const std::filesystem::path&);

}  // namespace diefill::dem
