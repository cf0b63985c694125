#include "dem/io/history.hpp"

#include <stdexcept>
#include <unordered_map>

#include "dem/measure.hpp"
#include "io/hdf5.hpp"

namespace diefill::dem {

void ParticleHistory::sample(double time, long cycle, const Particles<2>& p,
                             const std::vector<ContactRecord<2>>& contacts) {
  std::unordered_map<int64_t, size_t> index_of;
  for (size_t i = 0; i < p.size(); ++i) index_of[p.id[i]] = i;
  std::unordered_map<int64_t, Eigen::Vector2d> force;
  for (long id : ids_) force[id] = Eigen::Vector2d::Zero();
  for (const auto& c : contacts) {
    const Eigen::Vector2d f = force_on_i(c);
    if (auto it = force.find(c.id_i); it != force.end()) it->second += f;
    if (!c.wall) {
      if (auto it = force.find(c.id_j_or_wall); it != force.end()) it->second -= f;
    }
  }
  times_.push_back(time);
  cycles_.push_back(cycle);
  for (long id : ids_) {
    const size_t i = index_of.at(id);
    position_.insert(position_.end(), {p.position[i].x(), p.position[i].y()});
    velocity_.insert(velocity_.end(), {p.velocity[i].x(), p.velocity[i].y()});
    force_.insert(force_.end(), {force[id].x(), force[id].y()});
    spin_.push_back(p.spin[i]);
  }
}

void ParticleHistory::write(const std::filesystem::path& path) const {
  const hsize_t s = times_.size(), n = ids_.size();
  std::vector<int64_t> ids(ids_.begin(), ids_.end());
  io::write_hdf5_atomically(path, [&](io::Hdf5File& f) {
    f.set_attribute("/", "format", std::string("diefill-dem-history-1"));
    f.write("id", ids);
    f.write("time", times_);
    f.write("cycle", cycles_);
    f.write("position", position_, {s, n, 2});
    f.write("velocity", velocity_, {s, n, 2});
    f.write("force", force_, {s, n, 2});
    f.write("spin", spin_, {s, n});
  });
}

ParticleHistory ParticleHistory::read(const std::filesystem::path& path, long before_cycle) {
  const io::Hdf5File f = io::Hdf5File::open_read(path);
  const auto ids = f.read_integers("id");
  ParticleHistory h(std::vector<long>(ids.begin(), ids.end()));
  const auto times = f.read_doubles("time");
  const auto cycles = f.read_integers("cycle");
  const auto position = f.read_doubles("position"), velocity = f.read_doubles("velocity");
  const auto force = f.read_doubles("force"), spin = f.read_doubles("spin");
  const size_t n = ids.size();
  for (size_t k = 0; k < times.size() && cycles[k] < before_cycle; ++k) {
    h.times_.push_back(times[k]);
    h.cycles_.push_back(cycles[k]);
    h.position_.insert(h.position_.end(), position.begin() + 2 * n * k, position.begin() + 2 * n * (k + 1));
    h.velocity_.insert(h.velocity_.end(), velocity.begin() + 2 * n * k, velocity.begin() + 2 * n * (k + 1));
    h.force_.insert(h.force_.end(), force.begin() + 2 * n * k, force.begin() + 2 * n * (k + 1));
    h.spin_.insert(h.spin_.end(), spin.begin() + n * k, spin.begin() + n * (k + 1));
  }
  return h;
}

}  // namespace diefill::dem
