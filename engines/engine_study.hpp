#pragma once
// A study as another DEM engine runs it: the generated particles, the contact
// constants in that engine's terms, its fixed time step, the box, and what the
// engine does differently. Built once by engine_study(); the LAMMPS and
// LIGGGHTS decks (lammps_deck.hpp, liggghts_deck.hpp) only print it.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "engines/manifest.hpp"
#include "geometry/study.hpp"

namespace diefill::engines {

// One particle as the data file holds it (id from 1, as LAMMPS counts): the
// study's initial state, generated or read (powder.fill.from).
struct EngineParticle {
  long id = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d spin = Eigen::Vector3d::Zero();  // rad/s (2D: about z)
  double radius = 0.0;
};

// One kind of contact (particle-particle or particle-wall) of the linear law:
// the contact's stiffnesses and friction as DieFill's law takes them (PFC's
// series rule already applied), and the damping ratio zeta of DieFill's normal
// dashpot c = 2 zeta sqrt(kn m_eff), solved for contacts that never pull.
struct LinearContact {
  double kn = 0.0, kt = 0.0, friction = 0.0, damping_ratio = 0.0;
};

// One kind of contact of the Hertz-Mindlin law: the effective moduli E*, G*,
// friction and zeta of DieFill's dashpots gamma = 2 zeta sqrt(S m*).
struct HertzContact {
  double effective_youngs_modulus = 0.0, effective_shear_modulus = 0.0, friction = 0.0, damping_ratio = 0.0;
};

struct EngineStudy {
  Engine engine = Engine::lammps;
  std::string study_name;
  int dimension = 2;
  double depth = 0.0;  // 3D
  bool periodic_z = false;
  std::vector<EngineParticle> particles;
  double density = 0.0;                       // the powder's solid density, kg/m^3
  double radius_min = 0.0, radius_max = 0.0;  // of the particles
  double min_mass = 0.0;                      // the lightest particle's (kg per metre in 2D)
  Eigen::Vector2d box_lo = Eigen::Vector2d::Zero(), box_hi = Eigen::Vector2d::Zero();  // the die's bounding box
  double gravity = 0.0;                                                                // m/s^2, along -y

  bool hertz = false;  // the law: linear (false) or hertz_mindlin
  LinearContact linear_particle, linear_wall;
  HertzContact hertz_particle, hertz_wall;
  // The materials as the study gives them (LIGGGHTS takes E and nu per type).
  double youngs_modulus = 0.0, poisson_ratio = 0.0, wall_youngs_modulus = 0.0, wall_poisson_ratio = 0.0;
  double restitution = 1.0;
  bool pfc_slip = false;  // stiffness_rule = "pfc": slip against the spring's normal force
  // LIGGGHTS's linear dashpot is gamma m_eff per atom-type pair: the particles
  // are put in this many radius classes, equal in ratio (r_max / r_min)^(1/K),
  // and the damping ratio of any contact is within this relative error of
  // DieFill's (the class's middle mass against the particle's).
  int radius_classes = 1;
  double class_damping_error = 0.0;

  double time_step = 0.0;  // s
  long steps = 0;
  long dump_every = 0;
  double skin = 0.0;  // m
  double end_time = 0.0;
  std::string time_step_reason;  // how time_step was chosen, for the deck's comment

  // What the engine does differently from DieFill for this study (docs/engines.md).
  std::vector<std::string> differences;
};

// Throws std::runtime_error, naming the study key and what to change, for what
// the engine cannot run as the study says: PFC's local damping, wall sets and a
// moving die (not exported yet), a run without an end time, an open edge off
// the die's bounding box (the engines delete particles only where they leave
// the box), and what one engine lacks (see the messages).
EngineStudy engine_study(const Study& study, Engine engine);

}  // namespace diefill::engines
