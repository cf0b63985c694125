// [powder]: the material, its contact law and damping, and the fill.
#include "geometry/study_readers.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace diefill::geometry {

namespace {

// Each contact law's own keys in [powder]: a key of another law is refused.
std::vector<std::string> contact_model_keys(ContactModel model) {
  switch (model) {  // no default: a new ContactModel does not compile until its keys are named
    case ContactModel::linear:
      return {"kn", "ks", "kn_wall", "ks_wall"};
    case ContactModel::hertz_mindlin:
      return {"youngs_modulus", "poisson_ratio", "wall_youngs_modulus", "wall_poisson_ratio"};
  }
  __builtin_unreachable();
}

// The keywords of every value of a model enum, and the value a keyword names
// (one a StudySection::choice has accepted from those keywords).
template <typename Model, std::size_t n>
std::vector<std::string> keywords(const std::array<Model, n>& all) {
  std::vector<std::string> words;
  for (const Model m : all) words.emplace_back(keyword(m));
  return words;
}

template <typename Model, std::size_t n>
Model model_named(const std::string& word, const std::array<Model, n>& all) {
  for (const Model m : all) {
    if (keyword(m) == word) return m;
  }
  throw std::logic_error("no model has the keyword " + word);  // choice() accepted only the keywords
}

Damping read_damping(StudySection s, ContactModel law) {
  Damping d;
  d.model = model_named(s.choice("model", std::string(keyword(d.model)), keywords(all_damping_models)), all_damping_models);
  d.coefficient = s.number("coefficient", d.coefficient, [](double v) { return v >= 0.0 && v < 1.0; },
                           "a local damping coefficient in [0, 1) (PFC's default is 0.7)");
  switch (law) {
    case ContactModel::linear:
      // Below e^-2 a linear dashpot that never pulls would have to be overdamped.
      d.restitution = s.number("restitution", d.restitution, [](double v) { return v >= 0.14 && v <= 1.0; },
                               "a coefficient of restitution in [0.14, 1] (lower needs an overdamped dashpot)");
      break;
    case ContactModel::hertz_mindlin:
      // The Hertz-Mindlin dashpot (damping ratio sqrt(5/6) |beta| < 0.92) stays underdamped for any e > 0.
      d.restitution = s.number("restitution", d.restitution, [](double v) { return v > 0.0 && v <= 1.0; },
                               "a coefficient of restitution in (0, 1] with contact_model = \"hertz_mindlin\"");
      break;
  }
  s.finish();
  return d;
}

Fill read_fill(StudySection s, const Die& die, const Powder& powder) {
  Fill f;
  f.region = s.box("region", "the fill region");
  const double inside = die.outline.area_inside(f.region);
  if (inside < f.region.area() * (1.0 - 1e-9)) {
    s.fail("region", fmt::format("the fill region reaches outside the die: only {:.4g} of its {:.4g} m^2 lie "
                                 "inside the outline. Move it inside.", inside, f.region.area()));
  }
  const bool has_count = s.has("count"), has_packing = s.has("packing");
  if (has_count == has_packing) {
    s.fail_section("give exactly one of count (number of particles) and packing (area fraction of the fill "
                   "region to cover with particles; a volume fraction in 3D).");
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

}  // namespace

Powder read_powder(StudySection s, const Die& die) {
  Powder p;
  p.density = s.number("density", std::nullopt, positive, "a solid density > 0 in kg/m^3");
  p.radius_min = s.number("radius_min", std::nullopt, positive, "a radius > 0 in metres");
  p.radius_max = s.number("radius_max", std::nullopt, positive, "a radius > 0 in metres");
  if (p.radius_min > p.radius_max) {
    s.fail("radius_min", fmt::format("is larger than radius_max = {}; radius_min must be <= radius_max.", p.radius_max));
  }
  // The contact law and its own keys; a key of the other law is an error, not ignored.
  const std::string law = s.choice("contact_model", std::string(keyword(p.contact_model)), keywords(all_contact_models));
  p.contact_model = model_named(law, all_contact_models);
  const bool law_given = s.table().get("contact_model") != nullptr;
  for (const ContactModel other : all_contact_models) {
    if (other == p.contact_model) continue;
    for (const std::string& key : contact_model_keys(other)) {
      if (s.has(key)) {
        s.fail(key, fmt::format("applies only to contact_model = \"{}\", and this powder has contact_model = \"{}\"{}: "
                                "remove the key or change contact_model.",
                                keyword(other), law, law_given ? "" : " (the default)"));
      }
    }
  }
  switch (p.contact_model) {  // each law reads its own keys
    case ContactModel::hertz_mindlin: {
      const auto poisson = [](double v) { return v > -1.0 && v < 0.5; };
      p.youngs_modulus =
          s.number("youngs_modulus", std::nullopt, positive,
                   "the particles' Young's modulus > 0 in Pa, required with contact_model = \"hertz_mindlin\"");
      p.poisson_ratio =
          s.number("poisson_ratio", std::nullopt, poisson,
                   "the particles' Poisson ratio in (-1, 0.5), required with contact_model = \"hertz_mindlin\"");
      p.wall_youngs_modulus =
          s.number("wall_youngs_modulus", p.youngs_modulus, positive, "the walls' Young's modulus > 0 in Pa");
      p.wall_poisson_ratio =
          s.number("wall_poisson_ratio", p.poisson_ratio, poisson, "the walls' Poisson ratio in (-1, 0.5)");
      break;
    }
    case ContactModel::linear:
      p.kn = s.number("kn", p.kn, positive, "a normal stiffness > 0 in N/m");
      p.ks = s.number("ks", p.ks, positive, "a shear stiffness > 0 in N/m");
      p.kn_wall = s.number("kn_wall", p.kn, positive, "a normal stiffness > 0 in N/m");
      p.ks_wall = s.number("ks_wall", p.ks, positive, "a shear stiffness > 0 in N/m");
      break;
  }
  p.friction = s.number("friction", p.friction, non_negative, "a friction coefficient >= 0");
  p.wall_friction = s.number("wall_friction", p.wall_friction, non_negative, "a friction coefficient >= 0");
  p.damping = read_damping(s.section("damping"), p.contact_model);
  p.fill = read_fill(s.section("fill", true), die, p);
  s.finish();
  return p;
}

}  // namespace diefill::geometry
