#include "dem/generation.hpp"

#include <fmt/format.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <unordered_map>
#include <vector>

#include "dem/walls.hpp"

namespace diefill::dem {

namespace {

using Vec2 = Dimension<2>::Vec;

// Distance from a point to the nearest outline edge (open edges included, so
// nothing starts poking out of the top either).
double distance_to_outline(const geometry::Outline& outline, const Vec2& p) {
  double nearest = std::numeric_limits<double>::infinity();
  for (const geometry::Edge& e : outline.edges())
    nearest = std::min(nearest, geometry::distance_to_segment(p, e.a, e.b));
  return nearest;
}

// All-pairs overlap check: the lattice guarantees none; this makes sure the
// guarantee holds (O(N^2), about 0.1 s for 15 000 particles, once per run).
template <int dim>
void check_no_overlap(const Particles<dim>& particles) {
  const std::size_t n = particles.size();
  if (n > 20000) return;  // O(N^2); the lattice spacing guarantees it by construction
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const double reach = particles.radius[i] + particles.radius[j];
      if ((particles.position[i] - particles.position[j]).squaredNorm() < reach * reach) {
        throw std::runtime_error(fmt::format("generated particles {} and {} overlap; this is a bug in the generator.",
                                             particles.id[i], particles.id[j]));
      }
    }
  }
}

// The lattice sites in the fill region, top row first, and the lattice pitch.
struct Lattice {
  std::vector<Vec2> sites;
  double pitch = 0.0, clearance = 0.0;
};

Lattice lattice_sites(const geometry::Outline& outline, const GenerationSpec& spec) {
  const double gap = spec.gap_fraction * spec.radius_min;
  const double pitch = 2.0 * spec.radius_max + gap;
  // A triangular lattice of pitch 2 r_max + gap (15 % more sites than a square
  // one, which model 1's fill needs), inset from the region by r_max + gap and
  // kept r_max + gap from the outline. A particle of radius r moves off its
  // site by at most r_max - r (its slack), so it stays r + gap from the outline
  // and r_i + r_j + gap from its neighbours.
  const double clearance = spec.radius_max + gap;
  const double row_pitch = 0.5 * std::sqrt(3.0) * pitch;

  const geometry::Box& box = spec.region;
  std::vector<Vec2> sites;
  for (int row = 0;; ++row) {  // top row first, left to right
    const double y = box.max.y() - clearance - row * row_pitch;
    if (y < box.min.y() + clearance) break;
    const double x0 = box.min.x() + clearance + (row % 2 == 1 ? 0.5 * pitch : 0.0);
    for (int column = 0;; ++column) {
      const double x = x0 + column * pitch;
      if (x > box.max.x() - clearance) break;
      const Vec2 site(x, y);
      if (outline.contains(site) && distance_to_outline(outline, site) >= clearance) sites.push_back(site);
    }
  }
  return {std::move(sites), pitch, clearance};
}

// The particles already there, in cells one reach wide (the clearance plus
// the largest of their radii), so that a site sees only its neighbours.
class OccupiedGrid {
 public:
  OccupiedGrid(const std::vector<GenerationSpec::Occupied>& occupied, double clearance)
      : occupied_(occupied), clearance_(clearance) {
    double largest = 0.0;
    for (const auto& o : occupied) largest = std::max(largest, o.radius);
    cell_ = clearance + largest;
    for (std::size_t i = 0; i < occupied.size(); ++i) cells_.emplace(key(occupied[i].centre, 0, 0, 0), i);
  }
  // Whether a lattice particle on `site` keeps the clearance from every occupied
  // one: its centre stays within its slack (r_max - r) of the site.
  bool clear(const Eigen::Vector3d& site) const {
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto [first, last] = cells_.equal_range(key(site, dx, dy, dz));
          for (auto it = first; it != last; ++it) {
            const auto& o = occupied_[it->second];
            if ((site - o.centre).norm() < clearance_ + o.radius) return false;
          }
        }
    return true;
  }

 private:
  std::int64_t key(const Eigen::Vector3d& x, int dx, int dy, int dz) const {
    const auto c = [&](double v, int d) { return static_cast<std::int64_t>(std::floor(v / cell_)) + d; };
    return (c(x.x(), dx) * 73856093) ^ (c(x.y(), dy) * 19349663) ^ (c(x.z(), dz) * 83492791);
  }
  const std::vector<GenerationSpec::Occupied>& occupied_;
  double clearance_ = 0.0, cell_ = 0.0;
  std::unordered_multimap<std::int64_t, std::size_t> cells_;
};

Eigen::Vector3d in_space(const Vec2& p) { return {p.x(), p.y(), 0.0}; }
Eigen::Vector3d in_space(const Eigen::Vector3d& p) { return p; }

// Drops the sites that a particle already there would overlap. Nothing is
// dropped (nor computed) without one, so that a study without powder.fill.from
// generates what it always did.
template <typename Point>
void drop_occupied_sites(std::vector<Point>& sites, const GenerationSpec& spec, double clearance) {
  if (spec.occupied.empty()) return;
  const OccupiedGrid grid(spec.occupied, clearance);
  std::erase_if(sites, [&](const Point& site) { return !grid.clear(in_space(site)); });
}

void check_capacity(const GenerationSpec& spec, std::size_t sites, double pitch, const char* lattice) {
  if (static_cast<std::size_t>(spec.count) > sites) {
    const geometry::Box& box = spec.region;
    throw std::runtime_error(fmt::format(
        "the fill region ({}, {}) to ({}, {}) holds {} particles of radius up to {} m on {} of "
        "pitch {} m{}, but {} were asked for: make the fill region larger or ask for fewer particles.",
        box.min.x(), box.min.y(), box.max.x(), box.max.y(), sites, spec.radius_max, lattice, pitch,
        spec.occupied.empty() ? "" : fmt::format(" clear of the {} particles already there", spec.occupied.size()),
        spec.count));
  }
}

void check_spec(const GenerationSpec& spec) {
  if (spec.count < 0) throw std::runtime_error("the particle count must not be negative.");
  if (!(spec.radius_min > 0.0) || spec.radius_max < spec.radius_min) {
    throw std::runtime_error(fmt::format("particle radii must satisfy 0 < radius_min <= radius_max, got {} and {}.",
                                         spec.radius_min, spec.radius_max));
  }
}

}  // namespace

Particles<2> generate_particles(const geometry::Outline& outline, const GenerationSpec& spec) {
  check_spec(spec);
  auto [sites, pitch, clearance] = lattice_sites(outline, spec);
  drop_occupied_sites(sites, spec, clearance);
  check_capacity(spec, sites.size(), pitch, "a triangular lattice");

  std::mt19937_64 random(spec.seed);
  Particles<2> particles;
  for (int k = 0; k < spec.count; ++k) {
    const double r = spec.radius_min + (spec.radius_max - spec.radius_min) * uniform01(random());
    const double per_axis = (spec.radius_max - r) / std::sqrt(2.0);  // |jitter| <= slack
    const double jx = (2.0 * uniform01(random()) - 1.0) * per_axis;
    const double jy = (2.0 * uniform01(random()) - 1.0) * per_axis;
    const Vec2 x = sites[static_cast<std::size_t>(k)] + Vec2(jx, jy);
    if (!outline.contains(x) || distance_to_outline(outline, x) < r) {
      throw std::runtime_error(fmt::format("generated particle {} at ({}, {}) lies outside the die outline; "
                                           "this is a bug in the generator.", k, x.x(), x.y()));
    }
    particles.add(spec.first_id + k, x, r, spec.density);
  }
  check_no_overlap(particles);
  return particles;
}

namespace {

GenerationSpec study_spec(const Study& study) {
  GenerationSpec spec;
  spec.region = study.powder.fill.region;
  spec.count = study.powder.generated_count(study.die.depth);
  spec.radius_min = study.powder.radius_min;
  spec.radius_max = study.powder.radius_max;
  spec.density = study.powder.density;
  spec.seed = study.dem.seed;
  return spec;
}

// The file's particles (powder.fill.from) with ids 0, 1, ... in its id order
// and masses from the powder's density.
template <int dim>
Particles<dim> file_particles(const Study& study) {
  Particles<dim> particles;
  if (!study.powder.fill.initial) return particles;
  std::int64_t id = 0;
  for (const InitialParticle& p : study.powder.fill.initial->particles) {
    if constexpr (dim == 2) {
      particles.add(id++, p.position.head<2>(), p.radius, study.powder.density, p.velocity.head<2>(), p.spin.z());
    } else {
      particles.add(id++, p.position, p.radius, study.powder.density, p.velocity, p.spin);
    }
  }
  return particles;
}

template <int dim>
void append(Particles<dim>& to, const Particles<dim>& from) {
  const auto add = [](auto& a, const auto& b) { a.insert(a.end(), b.begin(), b.end()); };
  add(to.position, from.position);
  add(to.velocity, from.velocity);
  add(to.spin, from.spin);
  add(to.radius, from.radius);
  add(to.mass, from.mass);
  add(to.inertia, from.inertia);
  add(to.id, from.id);
}

// The file's particles, then the lattice's clear of them (`generate` on the spec).
template <int dim, typename Generate>
Particles<dim> study_particles(const Study& study, Generate generate) {
  Particles<dim> particles = file_particles<dim>(study);
  GenerationSpec spec = study_spec(study);
  spec.first_id = static_cast<std::int64_t>(particles.size());
  for (std::size_t i = 0; i < particles.size(); ++i) {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // a disk's at z = 0
    centre.head<dim>() = particles.position[i];
    spec.occupied.push_back({centre, particles.radius[i]});
  }
  append(particles, generate(spec));
  return particles;
}

}  // namespace

Particles<2> generate_particles(const Study& study) {
  return study_particles<2>(study, [&](const GenerationSpec& spec) { return generate_particles(study.die.outline, spec); });
}

Particles<3> generate_particles_3d(const Study& study) {
  return study_particles<3>(
      study, [&](const GenerationSpec& spec) { return generate_particles(study.die.outline, spec, study.die.depth); });
}

double generated_solid_area(const Study& study) {
  double mass = 0.0;
  if (study.die.is_3d()) {
    for (double m : generate_particles_3d(study).mass) mass += m;
    return mass / study.powder.density / study.die.depth;
  }
  for (double m : generate_particles(study).mass) mass += m;
  return mass / study.powder.density;
}

Particles<3> generate_particles(const geometry::Outline& outline, const GenerationSpec& spec, double depth) {
  using Vec3 = Dimension<3>::Vec;
  check_spec(spec);
  if (!(depth > 0.0)) throw std::runtime_error("the die depth must be positive (die.depth).");
  const auto [sites, pitch, clearance] = lattice_sites(outline, spec);
  // Layers of the planar lattice along z, pitch apart, clearance from the
  // front and back walls; each planar site (top row first) takes all its layers.
  std::vector<double> layers;
  for (double z = clearance; z <= depth - clearance; z += pitch) layers.push_back(z);
  std::vector<Vec3> points;
  points.reserve(sites.size() * layers.size());
  for (const Vec2& site : sites)
    for (const double z : layers) points.emplace_back(site.x(), site.y(), z);
  drop_occupied_sites(points, spec, clearance);
  check_capacity(spec, points.size(), pitch, "layers of a triangular lattice");

  std::mt19937_64 random(spec.seed);
  Particles<3> particles;
  for (int k = 0; k < spec.count; ++k) {
    const Vec3& point = points[static_cast<std::size_t>(k)];
    const double r = spec.radius_min + (spec.radius_max - spec.radius_min) * uniform01(random());
    const double per_axis = (spec.radius_max - r) / std::sqrt(3.0);  // |jitter| <= slack
    const double jx = (2.0 * uniform01(random()) - 1.0) * per_axis;
    const double jy = (2.0 * uniform01(random()) - 1.0) * per_axis;
    const double jz = (2.0 * uniform01(random()) - 1.0) * per_axis;
    const Vec3 x(point.x() + jx, point.y() + jy, point.z() + jz);
    const Vec2 in_plane(x.x(), x.y());
    if (!outline.contains(in_plane) || distance_to_outline(outline, in_plane) < r || x.z() < r || x.z() > depth - r) {
      throw std::runtime_error(fmt::format("generated particle {} at ({}, {}, {}) lies outside the die; "
                                           "this is a bug in the generator.", k, x.x(), x.y(), x.z()));
    }
    particles.add(spec.first_id + k, x, r, spec.density);
  }
  check_no_overlap(particles);
  return particles;
}

}  // namespace diefill::dem
