#include "dem/io/history.hpp"

#include <limits>
#include <stdexcept>
#include <unordered_map>

#include "dem/io/flat_arrays.hpp"
#include "dem/measure.hpp"
#include "io/hdf5.hpp"

namespace diefill::dem {

namespace {

template <int dim>
constexpr size_t spin_components = components<typename Particles<dim>::Spin>();

}  // namespace

template <int dim>
void ParticleHistory<dim>::sample(double time, long cycle, const Particles<dim>& p,
                                  const std::vector<ContactRecord<dim>>& contacts) {
  using Vec = typename Particles<dim>::Vec;
  std::unordered_map<int64_t, size_t> index_of;
  for (size_t i = 0; i < p.size(); ++i) index_of[p.id[i]] = i;
  std::unordered_map<int64_t, Vec> force;
  for (long id : ids_) force[id] = Vec::Zero();
  for (const auto& c : contacts) {
    const Vec f = force_on_i(c);
    if (auto it = force.find(c.id_i); it != force.end()) it->second += f;
    if (!c.wall) {
      if (auto it = force.find(c.id_j_or_wall); it != force.end()) it->second -= f;
    }
  }
  times_.push_back(time);
  cycles_.push_back(cycle);
  for (long id : ids_) {
    const auto found = index_of.find(id);
    if (found == index_of.end()) {
      // It left through an open edge: its history ends in NaN samples (gaps in a plot).
      const double nan = std::numeric_limits<double>::quiet_NaN();
      position_.insert(position_.end(), dim, nan);
      velocity_.insert(velocity_.end(), dim, nan);
      force_.insert(force_.end(), dim, nan);
      spin_.insert(spin_.end(), spin_components<dim>, nan);
      continue;
    }
    const size_t i = found->second;
    append_flat(position_, p.position[i]);
    append_flat(velocity_, p.velocity[i]);
    append_flat(force_, force[id]);
    append_flat(spin_, p.spin[i]);
  }
}

template <int dim>
void ParticleHistory<dim>::write(const std::filesystem::path& path) const {
  const hsize_t s = times_.size(), n = ids_.size(), d = dim, spin = spin_components<dim>;
  std::vector<int64_t> ids(ids_.begin(), ids_.end());
  io::write_hdf5_atomically(path, [&](io::Hdf5File& f) {
    f.set_attribute("/", "format", std::string("diefill-dem-history-1"));
    f.write("id", ids);
    f.write("time", times_);
    f.write("cycle", cycles_);
    f.set_attribute("/", "dimension", int64_t{dim});
    f.write("position", position_, {s, n, d});
    f.write("velocity", velocity_, {s, n, d});
    f.write("force", force_, {s, n, d});
    if (spin == 1) {
      f.write("spin", spin_, {s, n});
    } else {
      f.write("spin", spin_, {s, n, spin});
    }
  });
}

template <int dim>
ParticleHistory<dim> ParticleHistory<dim>::read(const std::filesystem::path& path, long before_cycle) {
  const io::Hdf5File f = io::Hdf5File::open_read(path);
  const auto ids = f.read_integers("id");
  ParticleHistory<dim> h(std::vector<long>(ids.begin(), ids.end()));
  const auto times = f.read_doubles("time");
  const auto cycles = f.read_integers("cycle");
  const auto position = f.read_doubles("position"), velocity = f.read_doubles("velocity");
  const auto force = f.read_doubles("force"), spin = f.read_doubles("spin");
  const size_t n = ids.size(), d = dim, w = spin_components<dim>;
  const size_t samples = times.size();
  if (cycles.size() != samples || position.size() != samples * n * d || velocity.size() != samples * n * d ||
      force.size() != samples * n * d || spin.size() != samples * n * w) {
    throw std::runtime_error(path.string() + ": the history's tables do not match its particles and samples "
                                             "(written for another dimension, or damaged).");
  }
  auto take = [](std::vector<double>& to, const std::vector<double>& from, size_t per_sample, size_t k) {
    to.insert(to.end(), from.begin() + static_cast<long>(per_sample * k),
              from.begin() + static_cast<long>(per_sample * (k + 1)));
  };
  for (size_t k = 0; k < samples && cycles[k] < before_cycle; ++k) {
    h.times_.push_back(times[k]);
    h.cycles_.push_back(cycles[k]);
    take(h.position_, position, d * n, k);
    take(h.velocity_, velocity, d * n, k);
    take(h.force_, force, d * n, k);
    take(h.spin_, spin, w * n, k);
  }
  return h;
}

template class ParticleHistory<2>;
template class ParticleHistory<3>;

}  // namespace diefill::dem
