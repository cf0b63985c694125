// The study in an engine's terms (engine_study.hpp): its particles, contact
// constants, time step and box, what the engines refuse and what they do
// otherwise than DieFill.
#include "engines/engine_study.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <variant>

#include "dem/generation.hpp"
#include "dem/laws/hertz_mindlin_law.hpp"
#include "dem/laws/hertz_restitution.hpp"
#include "dem/laws/linear_law.hpp"

namespace diefill::engines {
namespace {

// The die's open edges must lie on its bounding box: there, and only there,
// LAMMPS and LIGGGHTS lose a particle that leaves (a non-periodic box face).
void check_open_edges(const Study& study, Engine engine) {
  const geometry::Box box = study.die.outline.bounding_box();
  for (const geometry::Edge& e : study.die.outline.edges()) {
    if (e.kind != geometry::EdgeKind::atmosphere) continue;
    const bool on_box =
        (e.a.x() == box.min.x() && e.b.x() == box.min.x()) || (e.a.x() == box.max.x() && e.b.x() == box.max.x()) ||
        (e.a.y() == box.min.y() && e.b.y() == box.min.y()) || (e.a.y() == box.max.y() && e.b.y() == box.max.y());
    if (!on_box) {
      throw std::runtime_error(fmt::format(
          "{}: open edge {} ({:g}, {:g})-({:g}, {:g}) of die.outline does not lie on the die's bounding box; {} "
          "removes a particle only where it leaves the simulation box, so an open edge inside it cannot be "
          "exported (make it a wall, or move it onto the outline's outer boundary).",
          study.name, e.index, e.a.x(), e.a.y(), e.b.x(), e.b.y(), engine_name(engine)));
    }
  }
}

void refuse_what_no_engine_runs(const Study& study, Engine engine) {
  const std::string to = engine_name(engine);
  if (std::holds_alternative<LocalDamping>(study.powder.damping.model)) {
    throw std::runtime_error(study.name +
                             ": powder.damping.model = \"local\" (PFC's local damping) has no equivalent in " + to +
                             ", whose damping acts in the contacts: export the study with powder.damping.model = "
                             "\"viscous\" (a normal dashpot set from powder.damping.restitution).");
  }
  if (study.die.motion.moves() || !study.dem.walls.empty()) {
    throw std::runtime_error(study.name + ": " + (study.die.motion.moves() ? "die.motion" : "[dem.walls]") +
                             ": moving walls are not exported yet; export a study whose walls stand still.");
  }
  if (!(study.dem.end.time > 0.0)) {
    throw std::runtime_error(study.name + ": dem.end.time is not set: " + to +
                             " runs a fixed number of steps, so the export needs an end time (DieFill's "
                             "equilibrium stop has no equivalent there); set dem.end.time.");
  }
  check_open_edges(study, engine);
}

template <int dim>
void add_particles(const dem::Particles<dim>& p, EngineStudy& out) {
  out.min_mass = std::numeric_limits<double>::infinity();
  out.radius_min = std::numeric_limits<double>::infinity();
  out.radius_max = 0.0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    EngineParticle e;
    e.id = static_cast<long>(p.id[k]) + 1;
    for (int d = 0; d < dim; ++d) {
      e.position[d] = p.position[k][d];
      e.velocity[d] = p.velocity[k][d];
    }
    if constexpr (dim == 2) {
      e.spin.z() = p.spin[k];
    } else {
      e.spin = p.spin[k];
    }
    e.radius = p.radius[k];
    out.particles.push_back(e);
    out.min_mass = std::min(out.min_mass, p.mass[k]);
    out.radius_min = std::min(out.radius_min, e.radius);
    out.radius_max = std::max(out.radius_max, e.radius);
  }
}

// The contact law in the engines' terms, one overload a law: a law without one
// does not compile (a new law must say how it is exported, or refuse).
void set_law(const LinearSprings& springs, const Study& study, EngineStudy& out) {
  const auto laws = dem::contact_laws_of(springs, study.powder);
  const double zeta = dem::damping_ratio_from_restitution(out.restitution);
  out.linear_particle = {laws.particle.normal.kn, laws.particle.shear.ks, laws.particle.shear.friction, zeta};
  out.linear_wall = {laws.wall.normal.kn, laws.wall.shear.ks, laws.wall.shear.friction, zeta};
  out.pfc_slip = laws.particle.slip_on_spring_force;
  // DieFill's adaptive step (Simulation::critical_time_step, times the
  // safety) for the lightest particle held by the most contacts a packing of
  // equal disks (6) or spheres (12) gives it, all of the stiffest spring:
  // 1 / dt^2 = Z max(k / m, k_s R^2 / I), I / R^2 = f m with the engine's
  // bodies' f (1/2 for LAMMPS's disks, 2/5 for spheres, LIGGGHTS's 2D too).
  const double k = std::max({laws.particle.normal.kn, laws.particle.shear.ks, laws.wall.normal.kn, laws.wall.shear.ks});
  const double ks = std::max(laws.particle.shear.ks, laws.wall.shear.ks);
  const int most_contacts = out.dimension == 2 ? 6 : 12;
  const double f = out.dimension == 2 && out.engine == Engine::lammps ? 0.5 : 0.4;
  const double rate = most_contacts * std::max(k / out.min_mass, ks / (f * out.min_mass));
  out.time_step = study.dem.time_step.safety / std::sqrt(rate);
  out.time_step_reason = fmt::format(
      "dem.time_step.safety {:g} / sqrt({} max(k_max / m_min, ks_max / (I/R^2)_min)): DieFill's adaptive step for the "
      "lightest particle with {} contacts of the stiffest spring (I = {:g} m r^2)",
      study.dem.time_step.safety, most_contacts, most_contacts, f);
}

void set_law(const HertzMindlinMaterials& m, const Study& study, EngineStudy& out) {
  const dem::ElasticMaterial particle{m.youngs_modulus, m.poisson_ratio};
  const dem::ElasticMaterial wall{m.wall_youngs_modulus, m.wall_poisson_ratio};
  const auto pp = dem::hertz_mindlin_elasticity(particle, particle);
  const auto pw = dem::hertz_mindlin_elasticity(particle, wall);
  const double zeta = dem::hertz_damping_ratio_from_restitution(out.restitution);
  out.hertz = true;
  out.hertz_particle = {pp.effective_youngs_modulus, pp.effective_shear_modulus, study.powder.friction, zeta};
  out.hertz_wall = {pw.effective_youngs_modulus, pw.effective_shear_modulus, study.powder.particle_wall_friction(),
                    zeta};
  out.youngs_modulus = m.youngs_modulus;
  out.poisson_ratio = m.poisson_ratio;
  out.wall_youngs_modulus = m.wall_youngs_modulus;
  out.wall_poisson_ratio = m.wall_poisson_ratio;
  // DieFill's step for Hertz contacts: the smallest particle's Rayleigh step times the safety.
  out.time_step = study.dem.time_step.safety * dem::rayleigh_time_step(out.radius_min, out.density, particle);
  out.time_step_reason = fmt::format(
      "dem.time_step.safety {:g} x the Rayleigh step of the smallest particle, as DieFill", study.dem.time_step.safety);
}

// LIGGGHTS's radius classes (EngineStudy::radius_classes): a particle's mass
// lies within q^(p/2) of its class's geometric middle (q the classes' radius
// ratio, m ~ r^p), and the damping ratio, ~ 1/sqrt(m_eff), within q^(p/4): as
// many classes as hold that to 1 %, at most 32 (atom types).
void set_radius_classes(EngineStudy& s) {
  if (s.engine != Engine::liggghts || s.hertz || !(s.radius_max > s.radius_min)) return;
  const double p = s.dimension == 2 ? 2.0 : 3.0;
  const double needed = p / 4.0 * std::log(s.radius_max / s.radius_min) / std::log(1.01);
  s.radius_classes = std::clamp(static_cast<int>(std::ceil(needed)), 1, 32);
  s.class_damping_error = std::pow(s.radius_max / s.radius_min, p / (4.0 * s.radius_classes)) - 1.0;
}

// What the engine does otherwise than DieFill for this study: shown in the
// deck's header, the manifest and `diefill export`'s output (docs/engines.md).
std::vector<std::string> differences_of(const Study& study, const EngineStudy& s) {
  std::vector<std::string> out;
  const bool lammps = s.engine == Engine::lammps;
  out.push_back(fmt::format("a fixed time step of {:.4g} s (DieFill's adapts to the contacts present)", s.time_step));
  if (study.dem.end.equilibrium) {
    out.push_back(fmt::format("runs to dem.end.time = {:g} s (DieFill stops once the bed is at rest)", s.end_time));
  }
  const auto& edges = study.die.outline.edges();
  if (std::any_of(edges.begin(), edges.end(), [](const auto& e) { return e.kind == geometry::EdgeKind::atmosphere; })) {
    out.push_back(
        "a particle that crosses an open edge is lost where it leaves the box, at the engine's next "
        "neighbour-list build (DieFill removes it in the cycle its centre crosses)");
  }
  if (!lammps && !s.hertz) {  // LIGGGHTS's tangential_model_history.h; LAMMPS rotates and rescales, as DieFill
    out.push_back(
        "the shear history is a displacement, projected onto the contact plane each step (DieFill rotates its stored "
        "shear force, keeping its magnitude): the two differ by the square of a contact's rotation in one step");
  }
  if (s.pfc_slip) {
    out.push_back(
        "slip against mu times the total normal force (DieFill with stiffness_rule = \"pfc\": the "
        "spring's normal force alone, PFC's test)");
  }
  if (!lammps && !s.hertz && s.radius_max > s.radius_min) {
    out.push_back(
        "the normal dashpot is gamma m_eff per atom-type pair: exact for the middle radii of 8 radius "
        "classes, within a few percent of DieFill's damping ratio between them");
  }
  if (!lammps && s.dimension == 2) {
    out.push_back(
        "runs in 3D with the spheres held in the plane z = 0 (LIGGGHTS 3.8's mesh walls fail with the "
        "periodic z of `dimension 2`): masses are the disks', inertia a sphere's 2/5 m r^2 (DieFill's "
        "disks: 1/2 m r^2)");
  }
  if (!lammps && s.hertz) {
    out.push_back(
        "coefficientRestitution is set so that LIGGGHTS's damping ratio -sqrt(5/6) beta equals DieFill's "
        "(solved for contacts that never pull); the rebound is the study's e in both");
  }
  return out;
}

}  // namespace

EngineStudy engine_study(const Study& study, Engine engine) {
  refuse_what_no_engine_runs(study, engine);
  EngineStudy out;
  out.engine = engine;
  out.study_name = study.name;
  out.dimension = study.die.is_3d() ? 3 : 2;
  out.depth = study.die.depth;
  out.periodic_z = study.die.periodic_depth;
  out.density = study.powder.density;
  out.gravity = standard_gravity;
  out.restitution = study.powder.damping.restitution;
  const geometry::Box box = study.die.outline.bounding_box();
  out.box_lo = box.min;
  out.box_hi = box.max;
  if (out.dimension == 2) {
    add_particles(dem::generate_particles(study), out);
  } else {
    add_particles(dem::generate_particles_3d(study), out);
  }
  std::visit([&](const auto& law) { set_law(law, study, out); }, study.powder.contact_law);
  out.time_step = std::min(out.time_step, study.dem.time_step.fixed);
  out.end_time = study.dem.end.time;
  out.steps = static_cast<long>(std::ceil(out.end_time / out.time_step - 1e-9));
  out.dump_every = std::max(1L, std::lround(study.dem.output.frame_interval / out.time_step));
  out.skin = study.dem_skin();
  set_radius_classes(out);
  out.differences = differences_of(study, out);
  return out;
}

}  // namespace diefill::engines
