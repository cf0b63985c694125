#include "dem/io/checkpoint.hpp"

#include <stdexcept>

#include "io/hdf5.hpp"

namespace diefill::dem {

namespace {

using Vec = Eigen::Vector2d;

std::vector<double> flatten(const std::vector<Vec>& v) {
  std::vector<double> out;
  out.reserve(2 * v.size());
  for (const Vec& x : v) {
    out.push_back(x.x());
    out.push_back(x.y());
  }
  return out;
}

std::vector<Vec> unflatten(const std::vector<double>& flat) {
  std::vector<Vec> out(flat.size() / 2);
  for (size_t i = 0; i < out.size(); ++i) out[i] = Vec(flat[2 * i], flat[2 * i + 1]);
  return out;
}

const char* const kFormat = "diefill-dem-checkpoint-1";

}  // namespace

std::filesystem::path checkpoint_path(const std::filesystem::path& dem_dir) { return dem_dir / "checkpoint.h5"; }

void write_checkpoint(const std::filesystem::path& dem_dir, const Checkpoint& c) {
  const auto& s = c.state;
  const auto& p = s.particles;
  const size_t n = p.size();
  const auto path = checkpoint_path(dem_dir);
  const auto previous = dem_dir / "checkpoint.previous.h5";
  const auto incoming = dem_dir / "checkpoint.incoming.h5";
  io::write_hdf5_atomically(incoming, [&](io::Hdf5File& f) {
    f.set_attribute("/", "format", std::string(kFormat));
    f.set_attribute("/", "study_text", c.study_text);
    f.set_attribute("/", "time", s.time);
    f.set_attribute("/", "cycle", int64_t{s.cycle});
    f.set_attribute("/", "dt", s.dt);
    f.set_attribute("/", "end_reason", int64_t{static_cast<int64_t>(s.end_reason)});
    f.set_attribute("/", "next_frame", int64_t{c.next_frame});
    f.set_attribute("/", "last_frame_cycle", int64_t{c.last_frame_cycle});
    f.set_attribute("/", "next_checkpoint_time", c.next_checkpoint_time);
    f.set_attribute("/", "wall_seconds", c.wall_seconds);
    f.write("frame_times", c.frame_times);
    f.write("particles/id", p.id);
    f.write("particles/position", flatten(p.position), {n, 2});
    f.write("particles/velocity", flatten(p.velocity), {n, 2});
    f.write("particles/spin", p.spin);
    f.write("particles/radius", p.radius);
    f.write("particles/mass", p.mass);
    f.write("particles/inertia", p.inertia);
    f.write("particles/force", flatten(p.force), {n, 2});
    f.write("particles/torque", p.torque);

    std::vector<int64_t> pair_ids, wall_ids;
    std::vector<double> pair_fn, pair_shear, wall_fn, wall_shear;
    for (const auto& h : s.pair_histories) {
      pair_ids.push_back(h.id_i);
      pair_ids.push_back(h.id_j);
      pair_fn.push_back(h.normal_force);
      pair_shear.push_back(h.shear.x());
      pair_shear.push_back(h.shear.y());
    }
    for (const auto& h : s.wall_histories) {
      wall_ids.push_back(h.id);
      wall_ids.push_back(h.wall);
      wall_fn.push_back(h.normal_force);
      wall_shear.push_back(h.shear.x());
      wall_shear.push_back(h.shear.y());
    }
    const size_t np = s.pair_histories.size(), nw = s.wall_histories.size();
    f.write("pairs/ids", pair_ids, {np, 2});
    f.write("pairs/normal_force", pair_fn);
    f.write("pairs/shear", pair_shear, {np, 2});
    f.write("wall_contacts/ids", wall_ids, {nw, 2});
    f.write("wall_contacts/normal_force", wall_fn);
    f.write("wall_contacts/shear", wall_shear, {nw, 2});

    std::vector<int64_t> wall_ints;
    std::vector<double> wall_geometry;
    for (const auto& w : s.walls) {
      wall_ints.insert(wall_ints.end(), {w.index, w.owns_a, w.owns_b, w.neighbour_a, w.neighbour_b});
      wall_geometry.insert(wall_geometry.end(), {w.a.x(), w.a.y(), w.b.x(), w.b.y(), w.velocity.x(), w.velocity.y()});
    }
    f.write("walls/topology", wall_ints, {s.walls.size(), 5});
    f.write("walls/geometry", wall_geometry, {s.walls.size(), 6});
  });
  // Keep the last complete checkpoint until the new one is in place.
  std::error_code ec;
  if (std::filesystem::exists(path)) std::filesystem::rename(path, previous, ec);
  std::filesystem::rename(incoming, path);
}

Checkpoint read_checkpoint(const std::filesystem::path& dem_dir) {
  const auto path = checkpoint_path(dem_dir);
  if (!std::filesystem::exists(path)) {
    throw std::runtime_error("no checkpoint to resume from: " + path.string() +
                             " does not exist. Run without --resume to start the run afresh.");
  }
  const io::Hdf5File f = io::Hdf5File::open_read(path);
  if (f.string_attribute("/", "format") != kFormat) throw std::runtime_error(path.string() + ": not a DieFill DEM checkpoint.");
  Checkpoint c;
  auto& s = c.state;
  c.study_text = f.string_attribute("/", "study_text");
  s.time = f.double_attribute("/", "time");
  s.cycle = static_cast<long>(f.integer_attribute("/", "cycle"));
  s.dt = f.double_attribute("/", "dt");
  s.end_reason = static_cast<EndReason>(f.integer_attribute("/", "end_reason"));
  c.next_frame = static_cast<int>(f.integer_attribute("/", "next_frame"));
  c.last_frame_cycle = static_cast<long>(f.integer_attribute("/", "last_frame_cycle"));
  c.next_checkpoint_time = f.double_attribute("/", "next_checkpoint_time");
  c.wall_seconds = f.double_attribute("/", "wall_seconds");
  c.frame_times = f.read_doubles("frame_times");
  auto& p = s.particles;
  p.id = f.read_integers("particles/id");
  p.position = unflatten(f.read_doubles("particles/position"));
  p.velocity = unflatten(f.read_doubles("particles/velocity"));
  p.spin = f.read_doubles("particles/spin");
  p.radius = f.read_doubles("particles/radius");
  p.mass = f.read_doubles("particles/mass");
  p.inertia = f.read_doubles("particles/inertia");
  p.force = unflatten(f.read_doubles("particles/force"));
  p.torque = f.read_doubles("particles/torque");

  const auto pair_ids = f.read_integers("pairs/ids");
  const auto pair_fn = f.read_doubles("pairs/normal_force");
  const auto pair_shear = unflatten(f.read_doubles("pairs/shear"));
  for (size_t k = 0; k < pair_fn.size(); ++k) {
    s.pair_histories.push_back({pair_ids[2 * k], pair_ids[2 * k + 1], pair_fn[k], pair_shear[k]});
  }
  const auto wall_ids = f.read_integers("wall_contacts/ids");
  const auto wall_fn = f.read_doubles("wall_contacts/normal_force");
  const auto wall_shear = unflatten(f.read_doubles("wall_contacts/shear"));
  for (size_t k = 0; k < wall_fn.size(); ++k) {
    s.wall_histories.push_back({wall_ids[2 * k], static_cast<int>(wall_ids[2 * k + 1]), wall_fn[k], wall_shear[k]});
  }
  const auto topology = f.read_integers("walls/topology");
  const auto geometry = f.read_doubles("walls/geometry");
  for (size_t k = 0; k < topology.size() / 5; ++k) {
    Wall<2> w;
    w.index = static_cast<int>(topology[5 * k]);
    w.owns_a = topology[5 * k + 1] != 0;
    w.owns_b = topology[5 * k + 2] != 0;
    w.neighbour_a = static_cast<int>(topology[5 * k + 3]);
    w.neighbour_b = static_cast<int>(topology[5 * k + 4]);
    w.a = Vec(geometry[6 * k], geometry[6 * k + 1]);
    w.b = Vec(geometry[6 * k + 2], geometry[6 * k + 3]);
    w.velocity = Vec(geometry[6 * k + 4], geometry[6 * k + 5]);
    s.walls.push_back(w);
  }
  return c;
}

}  // namespace diefill::dem
