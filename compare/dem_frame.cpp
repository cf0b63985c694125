#include "compare/dem_frame.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "io/hdf5.hpp"

namespace diefill::compare {

namespace fs = std::filesystem;

DemFrame read_dem_frame(const fs::path& dem_dir, double time) {
  const fs::path frames = dem_dir / "frames";
  if (!fs::is_directory(frames)) {
    throw std::runtime_error(fmt::format("no DEM result in {}: {} does not exist. Run `diefill dem STUDY` first.",
                                         dem_dir.string(), frames.string()));
  }
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(frames)) {
    const std::string name = entry.path().filename().string();
    if (name.starts_with("frame_") && name.ends_with(".h5")) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw std::runtime_error("no DEM frames in " + frames.string() + ". Run `diefill dem STUDY` first.");

  fs::path chosen = files.back();
  if (time >= 0.0) {
    double best = INFINITY;
    for (const fs::path& f : files) {
      const double t = io::Hdf5File::open_read(f).double_attribute("/", "time");
      if (std::abs(t - time) < best) {
        best = std::abs(t - time);
        chosen = f;
      }
    }
  }

  const io::Hdf5File f = io::Hdf5File::open_read(chosen);
  if (f.integer_attribute("/", "dimension") != 2) {
    throw std::runtime_error(chosen.string() + ": a 3D frame; the comparison grid is 2D (compare a 2D study).");
  }
  DemFrame frame;
  frame.path = chosen;
  frame.index = static_cast<int>(f.integer_attribute("/", "frame"));
  frame.time = f.double_attribute("/", "time");
  frame.cycle = static_cast<long>(f.integer_attribute("/", "cycle"));
  const auto ids = f.read_integers("particles/id");
  const auto position = f.read_doubles("particles/position");
  const auto velocity = f.read_doubles("particles/velocity");
  const auto spin = f.read_doubles("particles/spin");
  const auto radius = f.read_doubles("particles/radius");
  const auto mass = f.read_doubles("particles/mass");
  const size_t n = ids.size();
  if (position.size() != 2 * n || velocity.size() != 2 * n || radius.size() != n || mass.size() != n) {
    throw std::runtime_error(chosen.string() + ": particle datasets of different lengths (a damaged frame).");
  }
  auto& p = frame.particles;
  for (size_t i = 0; i < n; ++i) {
    p.id.push_back(ids[i]);
    p.position.emplace_back(position[2 * i], position[2 * i + 1]);
    p.velocity.emplace_back(velocity[2 * i], velocity[2 * i + 1]);
    p.spin.push_back(spin[i]);
    p.radius.push_back(radius[i]);
    p.mass.push_back(mass[i]);
    p.inertia.push_back(0.5 * mass[i] * radius[i] * radius[i]);
    p.force.emplace_back(0.0, 0.0);
    p.torque.push_back(0.0);
  }
  const auto kind = f.read_integers("contacts/kind");
  const auto id_i = f.read_integers("contacts/id_i");
  const auto id_j = f.read_integers("contacts/id_j");
  const auto point = f.read_doubles("contacts/point");
  const auto normal = f.read_doubles("contacts/normal");
  const auto normal_force = f.read_doubles("contacts/normal_force");
  const auto shear = f.read_doubles("contacts/shear_force");
  for (size_t c = 0; c < kind.size(); ++c) {
    dem::ContactRecord<2> r;
    r.wall = kind[c] == 1;
    r.id_i = id_i[c];
    r.id_j_or_wall = id_j[c];
    r.contact_point = {point[2 * c], point[2 * c + 1]};
    r.normal = {normal[2 * c], normal[2 * c + 1]};
    r.normal_force = normal_force[c];
    r.shear_force = {shear[2 * c], shear[2 * c + 1]};
    frame.contacts.push_back(r);
  }
  return frame;
}

}  // namespace diefill::compare
