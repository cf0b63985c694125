#pragma once
// A study: one die, one powder and how each method runs on them. Filled in one
// place (the section readers, study_readers.hpp) from a TOML study file, SI
// units throughout, y up. Each default is written once, here or in its
// model's struct (contact_laws/, damping_models.hpp, cfd_models.hpp).
// docs/study-file.md documents every key.

#include <algorithm>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "geometry/cfd_models.hpp"
#include "geometry/contact_laws.hpp"
#include "geometry/damping_models.hpp"
#include "geometry/initial_state.hpp"
#include "geometry/motion.hpp"
#include "geometry/outline.hpp"

namespace diefill {

using geometry::Box;
using geometry::Vec2;

struct Region {
  std::string name;
  Box box;
  bool operator==(const Region&) const = default;
};

struct Die {
  geometry::Outline outline;
  std::vector<Region> regions;  // in file order; names are unique
  double depth = 0.0;           // extrusion depth for 3D runs; 0 in 2D
  // 3D: the front and back (z = 0, z = depth) are walls, or the die repeats
  // periodically along z (a slice of a wide die, without front/back wall friction).
  bool periodic_depth = false;
  // The die's own walls (every wall and vent edge of the outline) moving
  // together, e.g. vibrated after filling; none by default.
  Motion motion;
  bool is_3d() const { return depth > 0.0; }
  bool operator==(const Die&) const = default;
};

// The DEM's gravity, m/s^2, straight down (-y).
inline constexpr double standard_gravity = 9.81;

// Where the particles start and how many there are: the particles of a file
// (from), and lattice particles generated at rest, without overlap, in the
// region (count or packing), clear of the file's.
struct Fill {
  Box region;
  // Without count or packing, with from alone: no key; the box around the file's particles.
  bool region_given = true;
  std::optional<int> count;       // at most one of count and packing is set; one without from
  std::optional<double> packing;  // area fraction of the fill region to cover
  std::filesystem::path from;     // absolute; empty: none
  // The file's particles, read with the study (shared: a Study is copied freely).
  std::shared_ptr<const InitialState> initial;
  int file_count() const { return initial ? static_cast<int>(initial->particles.size()) : 0; }
  // The file's content is its digest: two studies of the same file bytes are equal.
  bool operator==(const Fill& o) const {
    return region == o.region && region_given == o.region_given && count == o.count && packing == o.packing &&
           from == o.from && (initial ? initial->digest : "") == (o.initial ? o.initial->digest : "");
  }
};

// Which friction coefficient a particle-wall contact has.
enum class WallFrictionRule {
  wall,  // powder.wall_friction
  pfc,   // the smaller of powder.friction and powder.wall_friction, as PFC's linear model takes it
};

struct Powder {
  double density = 7800.0;  // solid density, kg/m^3
  double radius_min = 0.0, radius_max = 0.0;  // radii uniform in [min, max], m
  // powder.contact_model and its own keys (contact_laws.hpp, docs/dem.md).
  ContactLawChoice contact_law;
  double friction = 0.1;                // particle-particle Coulomb coefficient
  double wall_friction = 0.3;           // the walls' Coulomb coefficient
  WallFrictionRule wall_friction_rule = WallFrictionRule::wall;
  Damping damping;
  Fill fill;

  // The Coulomb coefficient of a particle-wall contact, by wall_friction_rule.
  double particle_wall_friction() const {
    return wall_friction_rule == WallFrictionRule::pfc ? std::min(friction, wall_friction) : wall_friction;
  }
  // Expected disk area for radii uniform in [radius_min, radius_max].
  double mean_disk_area() const;
  // Expected sphere volume for radii uniform in [radius_min, radius_max].
  double mean_sphere_volume() const;
  // Lattice particles: the given count, or, with a packing, the fill region's
  // area times the packing over the mean disk area (2D, depth 0), or its
  // volume (area x depth) times the packing over the mean sphere volume (3D);
  // none with from alone.
  int generated_count(double depth = 0.0) const;
  // Every particle the run starts with: the file's and the lattice's.
  int particle_count(double depth = 0.0) const { return fill.file_count() + generated_count(depth); }
  bool operator==(const Powder&) const = default;
};

// powder.wall_friction_rule's words.
inline constexpr EnumKey<Powder, WallFrictionRule, 2> wall_friction_rule_key{
    "wall_friction_rule",
    &Powder::wall_friction_rule,
    {{{"wall", WallFrictionRule::wall}, {"pfc", WallFrictionRule::pfc}}}};

struct DemTimeStep {
  double fixed = 1e-4;       // s, used for the first fixed_cycles cycles
  long fixed_cycles = 1000;  // then adaptive: critical step times safety
  double safety = 0.8;        // a study takes its contact law's default (default_safety)
  bool operator==(const DemTimeStep&) const = default;
};

// The run ends at whichever limit comes first.
struct DemEnd {
  long cycles = 0;           // 0: no cycle limit
  double time = 0.0;         // s; 0: no time limit
  bool equilibrium = true;   // stop once the packing is at rest:
  double force_ratio = 1e-3;     // mean unbalanced force / mean contact force below this
  double max_force_ratio = 1e-2; // largest unbalanced force / mean applied force (Z F_contact + m g) below this (PFC's maximum ratio)
  double kinetic_ratio = 1e-4;   // mean kinetic energy / mean (m g r) below this
  double weight_ratio = 5e-3;    // |sum of wall reactions - weight| / weight below this (once every wall is at rest)
  double weight_window = 0.05;   // s: the weight test must hold at every check for this long (over half the bed's slowest ringing period)
  bool operator==(const DemEnd&) const = default;
};

struct DemOutput {
  double frame_interval = 0.05;       // s of simulated time between HDF5/VTK frames
  long wall_force_interval = 100;     // cycles between samples of wall_forces.csv
  double checkpoint_interval = 0.25;  // s of simulated time between checkpoints
  double checkpoint_wall_seconds = 300.0;  // and at most this much run time between two
  bool vtk = true;                    // also write ParaView files per frame
  bool operator==(const DemOutput&) const = default;
};

struct Circle {
  Vec2 centre{0.0, 0.0};
  double radius = 0.0;
  bool operator==(const Circle&) const = default;
};

// A regular pattern of measurement circles over a named region: centres on a
// square grid of `spacing`, each circle wholly inside the region.
struct CirclePattern {
  std::string region;
  double radius = 0.0;
  double spacing = 0.0;
  bool operator==(const CirclePattern&) const = default;
};

struct DemMeasure {
  std::vector<Circle> circles;          // given one by one
  std::optional<CirclePattern> pattern;  // and/or a pattern over a region
  bool operator==(const DemMeasure&) const = default;
};

// Particles whose position, velocity and force are recorded every `interval` cycles.
struct DemHistory {
  std::vector<long> ids;  // particle ids
  long every = 0;         // and every Nth id (0: none)
  long interval = 100;    // cycles between samples
  bool operator==(const DemHistory&) const = default;
};

// A set of walls that moves as one rigid body with a prescribed motion and
// may appear or vanish at given times (a feed shoe, a gate): a polyline of
// segments, or a box's sides less its open one.
struct WallSet {
  std::string name;
  std::vector<Vec2> segments;  // polyline corners at rest: segment k runs from corner k to k + 1
  Motion motion;
  double appear = 0.0;                                       // s: no wall before
  double vanish = std::numeric_limits<double>::infinity();   // s: no wall from then on
  bool active(double t) const { return t >= appear && t < vanish; }
  bool operator==(const WallSet&) const = default;
};

struct DemSettings {
  unsigned seed = 1;   // particle generation; the same seed gives the same run
  // DEM runs of the study, seeds seed, seed + 1, ...: the first is the DEM result,
  // the others give each DEM metric its spread over seeds (compare/replicates.hpp).
  int replicates = 1;
  double skin = 0.0;   // Verlet skin, m; 0 picks 0.5 radius_min
  DemTimeStep time_step;
  DemEnd end;
  DemOutput output;
  DemMeasure measure;
  DemHistory history;
  std::vector<WallSet> walls;  // [dem.walls.NAME], in file order
  bool operator==(const DemSettings&) const = default;
};

struct CfdSettings {
  std::vector<std::string> models{"interfoam"};  // the keywords of the models to run (cfd_models.hpp)
  double cell_size = 0.0;       // m
  double end_time = 1.0;        // s
  double write_interval = 0.05; // s
  double max_courant = 0.5;
  double time_step = 0.0;       // s; 0: adaptive, limited by max_courant; > 0: fixed
  // Each model's own settings (cfd_models.hpp). Their material constants are
  // set by the study file, else measured on the study's own powder by
  // `diefill calibrate` (calibrate/), else (a library caller that gave no
  // calibration) each constant's fallback.
  CfdModelSettings model_settings;
  template <typename Model>
  Model& model() { return std::get<Model>(model_settings); }
  template <typename Model>
  const Model& model() const { return std::get<Model>(model_settings); }
  std::optional<Box> fill_region;  // where the CFD phases start; unset: powder.fill.region
  // Stop at rest: once the powder's rms speed (alpha-weighted over the domain,
  // averaged over rest_window) falls below the rest speed after rest_after
  // (unset: twice the free-fall time from the top of the start column to the
  // die's floor), end_time the cap.
  bool stop_at_rest = true;
  std::optional<double> rest_speed;  // m/s; unset: the DEM's rest test as a speed (Study::cfd_rest_speed)
  std::optional<double> rest_after;  // s
  double rest_window = 0.1;          // s: the speed is averaged over this before the test
  const Box& start_region(const Fill& fill) const { return fill_region ? *fill_region : fill.region; }
  bool operator==(const CfdSettings&) const = default;
};

struct CompareSettings {
  double spacing = 0.0;  // m; 0 takes the CFD cell size
  std::string profile_region = "main";   // columns of the pressure-depth profile
  std::vector<std::string> die_regions;  // regions that make up the die cavity; empty: all
  // The report's tolerance on the continuum's density against the DEM's where
  // both have powder, relative (report/verdicts.py).
  double density_margin = 0.02;
  bool operator==(const CompareSettings&) const = default;
};

// [metrics]: the fill ratio of a region (the die cavity) and the density map.
struct FillMetrics {
  std::string region;              // the region whose fill is measured; empty: none
  double slow_fill_packing = 0.0;  // its solid fraction after a slow fill; 0: no fill ratio
  double map_spacing = 0.0;        // density map cells, m; 0: 4 radius_max
  std::string bulk_region;         // the region whose solid fraction at the gate's opening is a discharge's bulk density; empty: none
  bool operator==(const FillMetrics&) const = default;
};

struct Study {
  std::string name;
  std::string description;
  Die die;
  Powder powder;
  DemSettings dem;
  CfdSettings cfd;
  CompareSettings compare;
  FillMetrics metrics;

  // Provenance, not compared: where the study came from and its text.
  std::filesystem::path source;
  std::string text;

  const Region* region(const std::string& name) const;
  // Every measurement circle: the listed ones, then the pattern's row by row.
  std::vector<Circle> measurement_circles() const;
  // The particle ids whose histories are recorded, ascending.
  std::vector<long> history_ids() const;
  // Disks (2D) or spheres (3D, die.depth > 0).
  int particle_count() const { return powder.particle_count(die.depth); }
  // The particles' solid area in the outline's plane: their area in 2D, their
  // volume over the depth in 3D (what a 2D continuum holding the same mass holds).
  double solid_area() const;
  // The DEM's rest test (dem.end.kinetic_ratio) as an rms speed of the
  // powder's translation: mean kinetic energy below kinetic_ratio mean(m g r)
  // is sqrt(sum m v^2 / sum m) below sqrt(2 kinetic_ratio g r_m), r_m the
  // mass-weighted mean radius. The CFD's rest speed unless cfd.rest_speed is set.
  double dem_rest_speed() const;
  double cfd_rest_speed() const { return cfd.rest_speed ? *cfd.rest_speed : dem_rest_speed(); }
  double dem_skin() const { return dem.skin > 0.0 ? dem.skin : 0.5 * powder.radius_min; }
  double compare_spacing() const { return compare.spacing > 0.0 ? compare.spacing : cfd.cell_size; }

  bool operator==(const Study& o) const {
    return name == o.name && description == o.description && die == o.die &&
           powder == o.powder && dem == o.dem && cfd == o.cfd && compare == o.compare &&
           metrics == o.metrics;
  }
};

}  // namespace diefill
