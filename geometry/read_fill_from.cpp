// powder.fill.from: the file a study's particles start from, read and
// checked against the die and the powder (initial_state.hpp), and
// powder.fill.from_digest, which pins the file's bytes in a resolved study.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "geometry/segment.hpp"
#include "geometry/study_readers.hpp"

namespace diefill::geometry {

namespace {

// Overlap between two of the file's particles that is still a contact, as a
// fraction of the smaller radius: a settled bed's overlaps are far smaller
// (DEM stiffnesses are chosen to keep them near 0.1 % to 1 %); more is a bed
// that would burst apart at its first step, or two beds laid over each other.
constexpr double overlap_tolerance = 0.05;

std::string where(const InitialParticle& p) {
  return fmt::format("({:g}, {:g}, {:g})", p.position.x(), p.position.y(), p.position.z());
}

// A periodic depth repeats along z: a file's atom that crossed it (LAMMPS's
// write_data adds the image flag, so z may lie a period or more out) is put
// back into [0, depth), as the run puts centres back.
void wrap_periodic_depth(InitialState& s, const Die& die) {
  if (!die.is_3d() || !die.periodic_depth) return;
  for (InitialParticle& p : s.particles) p.position.z() -= die.depth * std::floor(p.position.z() / die.depth);
}

// Each particle in the die: in 2D in the outline's plane (z = 0 within
// round-off), in 3D with 0 <= z <= depth; radii as the powder's.
void check_places(const InitialState& s, const Die& die, const Powder& powder) {
  const Box bb = die.outline.bounding_box();
  const double round_off = 1e-9 * std::max({bb.width(), bb.height(), die.depth});
  if (s.dimension != 0 && s.dimension != (die.is_3d() ? 3 : 2)) {
    throw InitialStateError(
        fmt::format("a frame of a {} run, and this study is {}: a study starts only from a "
                    "frame of its own dimension",
                    s.dimension == 2 ? "2D (disks)" : "3D (spheres)",
                    die.is_3d() ? fmt::format("3D (die.depth = {:g})", die.depth) : "2D (die.depth = 0)"));
  }
  for (const InitialParticle& p : s.particles) {
    if (p.radius < powder.radius_min * (1.0 - 1e-9) || p.radius > powder.radius_max * (1.0 + 1e-9)) {
      throw InitialStateError(
          fmt::format("particle {} at {} has radius {:g} m, outside the powder's [radius_min, "
                      "radius_max] = [{:g}, {:g}] m (the solver's neighbour search and time step "
                      "are sized by them): give the powder the file's radii",
                      p.id, where(p), p.radius, powder.radius_min, powder.radius_max));
    }
    const double z = p.position.z();
    if (!die.is_3d() && std::abs(z) > round_off) {
      throw InitialStateError(
          fmt::format("particle {} at {} lies off the plane z = 0 of a 2D study (die.depth = "
                      "0): a 3D bed needs a 3D study",
                      p.id, where(p)));
    }
    if (die.is_3d() && (z < -round_off || z > die.depth + round_off)) {
      throw InitialStateError(
          fmt::format("particle {} at {} lies outside the die's depth, 0 <= z <= {:g} m", p.id, where(p), die.depth));
    }
    if (!die.outline.contains(Vec2(p.position.x(), p.position.y()))) {
      throw InitialStateError(fmt::format("particle {} at {} lies outside the die outline", p.id, where(p)));
    }
  }
}

// No particle overlaps a wall (a wall or vent edge, in 3D also the front and
// back walls) by more than the pair tolerance: a bed laid over the die's walls
// would be shot off them at its first step.
void check_wall_overlaps(const InitialState& s, const Die& die) {
  for (const InitialParticle& p : s.particles) {
    const Vec2 c(p.position.x(), p.position.y());
    const double allowed = overlap_tolerance * p.radius;
    for (const Edge& e : die.outline.edges()) {
      if (e.kind == EdgeKind::atmosphere) continue;
      const double overlap = p.radius - distance_to_segment(c, e.a, e.b);
      if (overlap > allowed) {
        throw InitialStateError(fmt::format(
            "particle {} at {} overlaps the die's edge {} ({:g}, {:g})-({:g}, {:g}) by {:.4g} m, {:.3g} % of its "
            "radius; at most {:g} % is a contact of a settled bed",
            p.id, where(p), e.index, e.a.x(), e.a.y(), e.b.x(), e.b.y(), overlap, 100.0 * overlap / p.radius,
            100.0 * overlap_tolerance));
      }
    }
    if (die.is_3d() && !die.periodic_depth) {
      const double overlap = p.radius - std::min(p.position.z(), die.depth - p.position.z());
      if (overlap > allowed) {
        throw InitialStateError(
            fmt::format("particle {} at {} overlaps the {} wall by {:.4g} m, {:.3g} % of its "
                        "radius; at most {:g} % is a contact of a settled bed",
                        p.id, where(p), p.position.z() < 0.5 * die.depth ? "front" : "back", overlap,
                        100.0 * overlap / p.radius, 100.0 * overlap_tolerance));
      }
    }
  }
}

// No two particles overlap by more than the tolerance: neighbours found in a
// grid of cells one largest diameter wide.
void check_overlaps(const InitialState& s) {
  double largest = 0.0;
  for (const InitialParticle& p : s.particles) largest = std::max(largest, p.radius);
  const double cell = 2.0 * largest;
  auto key = [&](const Eigen::Vector3d& x, int dx, int dy, int dz) {
    const auto c = [&](double v, int d) { return static_cast<std::int64_t>(std::floor(v / cell)) + d; };
    return ((c(x.x(), dx) * 73856093) ^ (c(x.y(), dy) * 19349663) ^ (c(x.z(), dz) * 83492791));
  };
  std::unordered_multimap<std::int64_t, std::size_t> grid;
  for (std::size_t i = 0; i < s.particles.size(); ++i) grid.emplace(key(s.particles[i].position, 0, 0, 0), i);
  for (std::size_t i = 0; i < s.particles.size(); ++i) {
    const InitialParticle& a = s.particles[i];
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto [first, last] = grid.equal_range(key(a.position, dx, dy, dz));
          for (auto it = first; it != last; ++it) {
            if (it->second <= i) continue;  // each pair once
            const InitialParticle& b = s.particles[it->second];
            const double overlap = a.radius + b.radius - (a.position - b.position).norm();
            if (overlap > overlap_tolerance * std::min(a.radius, b.radius)) {
              throw InitialStateError(fmt::format(
                  "particles {} at {} and {} at {} overlap by {:.4g} m, {:.3g} % of the smaller radius; at most "
                  "{:g} % is a contact of a settled bed",
                  a.id, where(a), b.id, where(b), overlap, 100.0 * overlap / std::min(a.radius, b.radius),
                  100.0 * overlap_tolerance));
            }
          }
        }
  }
}

// The smallest box around the file's particles (their extent, not centres).
Box extent(const InitialState& s) {
  Box b{Vec2(INFINITY, INFINITY), Vec2(-INFINITY, -INFINITY)};
  for (const InitialParticle& p : s.particles) {
    b.min = b.min.cwiseMin(Vec2(p.position.x() - p.radius, p.position.y() - p.radius));
    b.max = b.max.cwiseMax(Vec2(p.position.x() + p.radius, p.position.y() + p.radius));
  }
  return b;
}

}  // namespace

void read_fill_from(StudySection& s, const Die& die, const Powder& powder, Fill& fill) {
  const std::string written = s.text("from", std::nullopt);
  if (written.empty()) s.fail("from", "must name a LAMMPS data file or a DieFill frame.");
  // Relative to the study file, so that a study and its bed move together.
  fill.from =
      std::filesystem::absolute(std::filesystem::path(s.context().file).parent_path() / written).lexically_normal();
  try {
    InitialState state = read_initial_state(fill.from);
    wrap_periodic_depth(state, die);
    check_places(state, die, powder);
    check_wall_overlaps(state, die);
    check_overlaps(state);
    fill.initial = std::make_shared<const InitialState>(std::move(state));
  } catch (const InitialStateError& e) {
    s.fail("from", fmt::format("{}{}.", e.what(),
                               std::string(e.what()).rfind(fill.from.string(), 0) == 0
                                   ? ""
                                   : fmt::format(" (in {})", fill.from.string())));
  }
  if (s.has("from_digest")) {
    const std::string pinned = s.text("from_digest", std::nullopt);
    if (pinned != fill.initial->digest) {
      s.fail("from_digest", fmt::format("{} has changed since this study was resolved: its digest is now {}. "
                                        "Leave from_digest out to take the file as it is now.",
                                        fill.from.string(), fill.initial->digest));
    }
  }
  // From alone (nothing generated on top), the region may be left out.
  if (!s.has("region") && !s.has("count") && !s.has("packing")) {
    fill.region = extent(*fill.initial);
    fill.region_given = false;
  }
}

}  // namespace diefill::geometry
