// [powder]: the material, its contact law and damping, and the fill.
#include "geometry/study_readers.hpp"

#include "geometry/read_model.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace diefill::geometry {

namespace {

// [powder.damping]: the model and its own keys, and the restitution, whose
// range the contact law's dashpot sets.
Damping read_damping(StudySection s, const ContactLawChoice& law) {
  Damping d;
  d.model = read_model_choice(s, "model", d.model);
  const Interval restitutions = std::visit([](const auto& l) { return l.restitutions; }, law);
  const std::string_view restitutions_text = std::visit([](const auto& l) { return l.restitutions_text; }, law);
  d.restitution = s.number("restitution", d.restitution, [&](double v) { return restitutions.contains(v); },
                           std::string(restitutions_text));
  s.finish();
  return d;
}

Fill read_fill(StudySection s, const Die& die, const Powder& powder) {
  Fill f;
  const bool has_count = s.has("count"), has_packing = s.has("packing"), has_from = s.has("from");
  if (has_count && has_packing) {
    s.fail_section("give exactly one of count (number of particles) and packing (area fraction of the fill "
                   "region to cover with particles; a volume fraction in 3D); with from, at most one.");
  }
  if (!has_count && !has_packing && !has_from) {
    s.fail_section("give exactly one of count (number of particles) and packing (area fraction of the fill "
                   "region to cover with particles; a volume fraction in 3D), or from (a file of particles to "
                   "start from).");
  }
  if (has_from) read_fill_from(s, die, powder, f);
  // With from alone, the region is optional: the box around the file's particles.
  if (f.region_given) {
    f.region = s.box("region", "the fill region");
    const double inside = die.outline.area_inside(f.region);
    if (inside < f.region.area() * (1.0 - 1e-9)) {
      s.fail("region", fmt::format("the fill region reaches outside the die: only {:.4g} of its {:.4g} m^2 lie "
                                   "inside the outline. Move it inside.", inside, f.region.area()));
    }
  }
  if (has_count) f.count = static_cast<int>(s.integer("count", std::nullopt, 1, 100'000'000, "a particle count >= 1"));
  // Hexagonal packing of equal disks is the densest a plane can hold; in 3D,
  // the face-centred cubic packing of equal spheres (Kepler).
  const bool in_3d = die.is_3d();
  const double densest = in_3d ? M_PI / (3.0 * std::sqrt(2.0)) : M_PI / (2.0 * std::sqrt(3.0));
  const double fill_size = in_3d ? f.region.area() * die.depth : f.region.area();
  const double particle_size = in_3d ? powder.mean_sphere_volume() : powder.mean_disk_area();
  if (has_packing) {
    f.packing = s.number("packing", std::nullopt, [&](double v) { return v > 0.0 && v <= densest; },
                         in_3d ? fmt::format("a volume fraction in (0, {:.4f}] (face-centred cubic packing)", densest)
                               : fmt::format("an area fraction in (0, {:.4f}] (hexagonal packing)", densest));
    const double count = *f.packing * fill_size / particle_size;
    if (count > 100'000'000.0) {
      s.fail("packing", fmt::format("gives {:.3g} particles of radius {:g}-{:g} m in the fill region, more than the "
                                    "100 million a study may ask for: use larger particles or a smaller region.",
                                    count, powder.radius_min, powder.radius_max));
    }
  }
  if (f.count) {
    const double needed = *f.count * particle_size / fill_size;
    if (needed > densest) {
      s.fail("count", fmt::format("{} particles would fill {:.3f} of the fill region, more than the densest "
                                  "packing of {} ({:.4f}): enlarge the region or lower the count.",
                                  *f.count, needed, in_3d ? "spheres" : "disks", densest));
    }
  }
  s.finish();
  return f;
}

// A straight side of the die shorter than the largest particle is a feature
// the particles cannot follow (and a slanted outline's corners come from a
// drawing, where a slip leaves such a stub). A split edge's parts count
// together: a vent in a wall is no corner to a particle.
void refuse_sides_shorter_than_a_particle(StudySection& s, const Outline& outline, double radius_max) {
  const double diameter = 2.0 * radius_max;
  for (const Edge& e : outline.edges()) {
    const double side = outline.side_length(e.index);
    if (side >= diameter) continue;
    const auto [first, last] = outline.side_edges(e.index);
    const std::string edges = first == last ? fmt::format("edge {}", e.index)
                                            : fmt::format("edges {} to {} (one straight side)", first, last);
    s.fail("radius_max",
           fmt::format("the die outline's {} from ({}, {}) to ({}, {}) is {:.4g} m long, shorter than the largest particle's "
                       "diameter {:.4g} m (2 radius_max): a particle cannot follow it. Lengthen or remove that side, "
                       "or use smaller particles.",
                       edges, outline.edges()[first].a.x(), outline.edges()[first].a.y(), outline.edges()[last].b.x(),
                       outline.edges()[last].b.y(), side, diameter));
  }
}

// Two edges closer than the largest particle across the die's inside leave a
// passage no particle passes and a sliver the CFD mesh cannot resolve; a
// drawing's slip makes such gaps. No shipped or test study has one (the
// narrowest, ci-small's step beside its vent, is 2 diameters wide); a feed
// shoe's plate gap is between wall sets, not outline edges, and not seen here.
void refuse_gaps_narrower_than_a_particle(StudySection& s, const Outline& outline, double radius_max) {
  const double diameter = 2.0 * radius_max;
  const std::vector<Gap> gaps = outline.gaps_narrower_than(diameter);
  if (gaps.empty()) return;
  const Gap& g = gaps.front();
  auto edge = [&](int i) {
    const Edge& e = outline.edges()[i];
    return fmt::format("edge {} from ({}, {}) to ({}, {})", i, e.a.x(), e.a.y(), e.b.x(), e.b.y());
  };
  s.fail(
      "radius_max",
      fmt::format("the die outline's {} and {} come within {:.4g} m of each other across the die, between ({}, {}) "
                  "and ({}, {}): a gap narrower than the largest particle's diameter {:.4g} m (2 radius_max), "
                  "which no particle passes and the CFD mesh cannot resolve{}. Widen the gap or close it, or use "
                  "smaller particles.",
                  edge(g.edge_a), edge(g.edge_b), g.width, g.on_a.x(), g.on_a.y(), g.on_b.x(), g.on_b.y(), diameter,
                  gaps.size() > 1 ? fmt::format(" ({} pairs of edges in all are closer than that)", gaps.size()) : ""));
}

}  // namespace

Powder read_powder(StudySection s, const Die& die) {
  Powder p;
  p.density = s.number("density", std::nullopt, positive, "a solid density > 0 in kg/m^3");
  p.radius_min = s.number("radius_min", std::nullopt, positive, "a radius > 0 in metres");
  p.radius_max = s.number("radius_max", std::nullopt, positive, "a radius > 0 in metres");
  if (p.radius_min > p.radius_max) {
    s.fail("radius_min", fmt::format("is larger than radius_max = {}; radius_min must be <= radius_max.", p.radius_max));
  }
  refuse_sides_shorter_than_a_particle(s, die.outline, p.radius_max);
  refuse_gaps_narrower_than_a_particle(s, die.outline, p.radius_max);
  // The contact law and its own keys; a key of another law is an error, not ignored.
  p.contact_law = read_model_choice(s, "contact_model", p.contact_law);
  std::visit(
      [&](const auto& law) {
        if (law.spheres_only && !die.is_3d()) {
          s.fail("contact_model",
                 "is a law for spheres (Hertz's point contact), and this die is 2D (disks of unit thickness, "
                 "die.depth = 0), whose contacts are lines: use contact_model = \"linear\" in 2D, or set "
                 "die.depth > 0 for spheres.");
        }
      },
      p.contact_law);
  p.friction = s.number("friction", p.friction, non_negative, "a friction coefficient >= 0");
  p.wall_friction = s.number("wall_friction", p.wall_friction, non_negative, "a friction coefficient >= 0");
  read_word_key(s, wall_friction_rule_key, p);
  p.damping = read_damping(s.section("damping"), p.contact_law);
  p.fill = read_fill(s.section("fill", true), die, p);
  s.finish();
  return p;
}

}  // namespace diefill::geometry
