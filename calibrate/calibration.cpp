#include "calibrate/calibration.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "dem/generation.hpp"
#include "dem/measure.hpp"
#include "dem/simulation.hpp"
#include "geometry/study_file.hpp"
#include "io/atomic_write.hpp"
#include "io/output_folder.hpp"
#include "io/study_layout.hpp"

namespace diefill::calibrate {

namespace fs = std::filesystem;
using geometry::Box;
using geometry::EdgeKind;
using geometry::Vec2;

namespace {

constexpr double kPi = 3.14159265358979323846;
// Bumped when a measurement's method changes, so that cached results are redone.
constexpr const char* kMethodVersion = "calibration-2";
// Simulated time a calibration run may take before it is cut off (it then says so).
constexpr double kTimeCap = 10.0;
// Simulated time the repose run may take after the gate opened.
constexpr double kReposeTime = 4.0;
// The repose platform: its length beyond the gate and its teeth's height, in diameters.
constexpr double kPlatformRun = 40.0;
constexpr double kToothHeight = 0.3;
// Interior of the packing box: this many particle diameters clear of every wall and the surface.
constexpr double kClearance = 3.0;

double diameter(const Study& s) { return 2.0 * s.powder.radius_max; }

// A box open at the top: floor, right wall, the open top, left wall.
geometry::Outline open_box(double width, double height) {
  return geometry::Outline({Vec2(0.0, 0.0), Vec2(width, 0.0), Vec2(width, height), Vec2(0.0, height)},
                           {EdgeKind::wall, EdgeKind::wall, EdgeKind::atmosphere, EdgeKind::wall});
}

// The repose platform: teeth one diameter wide and kToothHeight high with gaps
// of one diameter between them (a rough floor the bottom layer locks into),
// running from x = 0 to about `run`; then a drop into a pit half as deep as
// the box is high and 40 diameters wide. The top is open.
geometry::Outline rough_platform(double run, double d, double height) {
  const int teeth = static_cast<int>(std::ceil(run / (2.0 * d)));
  const double end = (2 * teeth + 1) * d, tooth = kToothHeight * d;
  std::vector<Vec2> v{Vec2(0.0, 0.0)};
  for (int k = 0; k < teeth; ++k) {
    const double x0 = (2 * k + 1) * d, x1 = (2 * k + 2) * d;
    v.insert(v.end(), {Vec2(x0, 0.0), Vec2(x0, tooth), Vec2(x1, tooth), Vec2(x1, 0.0)});
  }
  const double pit_depth = 0.5 * height, pit_end = end + 40.0 * d;
  v.insert(v.end(), {Vec2(end, 0.0), Vec2(end, -pit_depth), Vec2(pit_end, -pit_depth), Vec2(pit_end, height),
                     Vec2(0.0, height)});
  std::vector<EdgeKind> kinds(v.size(), EdgeKind::wall);
  kinds[v.size() - 2] = EdgeKind::atmosphere;  // the top, from (pit_end, height) to (0, height)
  return geometry::Outline(std::move(v), std::move(kinds));
}

// Where the platform ends (the drop): its first vertex at the pit's depth.
double platform_end(const Study& r) {
  for (const Vec2& p : r.die.outline.vertices()) {
    if (p.y() < 0.0) return p.x();
  }
  return r.die.outline.bounding_box().max.x();
}

// The study's powder and DEM settings in another die: no wall sets, no motion,
// no measurement circles or histories, the same end criteria with a time cap.
Study derived_study(const Study& s, const std::string& name, double depth) {
  Study d;
  d.name = s.name + "-" + name;
  d.description = "calibration run (" + name + ") of " + s.name;
  d.powder = s.powder;
  // The calibration's own bed of the powder, never the study's (powder.fill.from).
  d.powder.fill = Fill{};
  d.dem.seed = s.dem.seed;
  d.dem.skin = s.dem.skin;
  // The critical step from the first cycle: a fixed start step suits the study's
  // die, not a tall column falling onto a floor.
  d.dem.time_step = s.dem.time_step;
  d.dem.time_step.fixed_cycles = 0;
  d.dem.end = s.dem.end;
  d.dem.end.equilibrium = true;
  d.dem.end.cycles = 0;
  d.dem.end.time = kTimeCap;
  d.dem.output.vtk = false;
  d.die.depth = depth;
  d.die.periodic_depth = depth > 0.0;  // the bulk of a wide die: no front and back walls
  d.cfd.cell_size = diameter(s);  // not used: the runs are the DEM's alone
  d.compare = {};
  d.metrics = {};
  return d;
}

// The smallest fill region, from the floor up, whose lattice holds the study's
// count: generation says how many sites a region holds; grown by a quarter at a time.
void fit_fill_region(Study& d, double x0, double x1, double floor_gap, double start_height) {
  const double depth = d.die.depth;
  for (double h = start_height;; h *= 1.25) {
    d.powder.fill.region = Box{Vec2(x0, floor_gap), Vec2(x1, floor_gap + h)};
    d.die.outline = open_box(d.die.outline.bounding_box().width(), floor_gap + h + 2.0 * diameter(d));
    try {
      dem::GenerationSpec spec{d.powder.fill.region, *d.powder.fill.count, d.powder.radius_min, d.powder.radius_max,
                               d.powder.density, d.dem.seed};
      if (depth > 0.0) {
        (void)dem::generate_particles(d.die.outline, spec, depth);
      } else {
        (void)dem::generate_particles(d.die.outline, spec);
      }
      return;
    } catch (const std::runtime_error&) {
      if (h > 1e3 * diameter(d)) throw;
    }
  }
}

double mean_particle_size(const Study& s, bool three_d) {
  return three_d ? s.powder.mean_sphere_volume() : s.powder.mean_disk_area();
}

template <int dim>
struct Settled {
  dem::Particles<dim> particles;
  double time = 0.0;
  std::string end_reason;
};

template <int dim>
void write_particles(const fs::path& file, const dem::Particles<dim>& p) {
  std::string csv = dim == 2 ? "x,y,r\n" : "x,y,z,r\n";
  for (size_t i = 0; i < p.size(); ++i) {
    for (int k = 0; k < dim; ++k) csv += fmt::format("{:.9g},", p.position[i][k]);
    csv += fmt::format("{:.9g}\n", p.radius[i]);
  }
  fs::create_directories(file.parent_path());
  io::write_file_atomically(file, csv);
}

template <int dim>
Settled<dim> settle(const Study& d, const std::string& run, const CalibrationOptions& o) {
  dem::Simulation<dim> sim(d);
  sim.set_threads(o.threads);
  const dem::EndReason reason = sim.run();
  if (!o.particles_dir.empty()) write_particles(o.particles_dir / (run + ".csv"), sim.particles());
  return {sim.particles(), sim.time(), dem::to_string(reason)};
}

Vec2 plane(const Eigen::Vector2d& x) { return x; }
Vec2 plane(const Eigen::Vector3d& x) { return x.head<2>(); }

template <int dim>
double surface_height(const dem::Particles<dim>& p) {
  double top = 0.0;
  for (size_t i = 0; i < p.size(); ++i) top = std::max(top, plane(p.position[i]).y() + p.radius[i]);
  return top;
}

template <int dim>
PackingMeasurement packing_of(const Study& d, const Settled<dim>& settled) {
  const double clearance = kClearance * diameter(d);
  const double width = d.die.outline.bounding_box().width();
  PackingMeasurement m;
  m.interior = Box{Vec2(clearance, clearance), Vec2(width - clearance, surface_height(settled.particles) - clearance)};
  if (m.interior.height() < diameter(d)) {
    throw std::runtime_error(fmt::format("calibrate: the settled bed of {} is too shallow to measure its packing "
                                         "({:.3g} m of interior)", d.name, m.interior.height()));
  }
  if constexpr (dim == 2) {
    m.solid_fraction = dem::measure_region(m.interior, settled.particles).solid_fraction;
  } else {
    m.solid_fraction = dem::measure_region(m.interior, settled.particles, d.die.depth).solid_fraction;
  }
  m.particles = static_cast<int>(settled.particles.size());
  m.settled_time = settled.time;
  m.end_reason = settled.end_reason;
  return m;
}

// Least-squares slope of y over x.
double slope(const std::vector<Vec2>& points) {
  double mx = 0.0, my = 0.0;
  for (const Vec2& p : points) mx += p.x(), my += p.y();
  mx /= points.size();
  my /= points.size();
  double sxy = 0.0, sxx = 0.0;
  for (const Vec2& p : points) sxy += (p.x() - mx) * (p.y() - my), sxx += (p.x() - mx) * (p.x() - mx);
  return sxx > 0.0 ? sxy / sxx : 0.0;
}

template <int dim>
ReposeMeasurement repose_of(const Study& r, const Settled<dim>& settled) {
  // The flank's surface over the platform: the highest particle top above the
  // platform's base (y = 0) in each column one diameter wide, smoothed by a
  // running median of three columns (a single gap or a perched disk is no slope).
  const double column = diameter(r), edge = platform_end(r);
  const int columns = static_cast<int>(std::floor(edge / column));
  std::vector<double> top(columns, 0.0);
  ReposeMeasurement m;
  for (size_t i = 0; i < settled.particles.size(); ++i) {
    const Vec2 x = plane(settled.particles.position[i]);
    if (x.y() < 0.0) {
      ++m.fell_off;
      continue;
    }
    const int c = static_cast<int>(std::floor(x.x() / column));
    if (c >= 0 && c < columns) top[c] = std::max(top[c], x.y() + settled.particles.radius[i]);
  }
  std::vector<double> smooth(top);
  for (int c = 1; c + 1 < columns; ++c) {
    double a = top[c - 1], b = top[c], e = top[c + 1];
    smooth[c] = std::max(std::min(a, b), std::min(std::max(a, b), e));
  }
  const int crest = static_cast<int>(std::max_element(smooth.begin(), smooth.end()) - smooth.begin());
  m.heap_height = smooth[crest];
  // From the crest on: the columns between 20 % and 80 % of the crest's height,
  // up to the first below that band or the platform's edge.
  std::vector<Vec2> flank;
  for (int c = crest; c < columns; ++c) {
    if (smooth[c] < 0.2 * m.heap_height) break;
    if (smooth[c] <= 0.8 * m.heap_height) flank.push_back(Vec2((c + 0.5) * column, smooth[c]));
  }
  m.flank_columns = static_cast<int>(flank.size());
  if (flank.size() < 3) {
    throw std::runtime_error(fmt::format("calibrate: the repose run of {} left no flank to fit ({} columns between 20 % "
                                         "and 80 % of the deposit's height); its deposit is {:.3g} m high",
                                         r.name, flank.size(), m.heap_height));
  }
  const double k = slope(flank);
  m.angle_degrees = std::atan(std::abs(k)) * 180.0 / kPi;
  // The fitted line over the flank's columns, for plots: through the flank's centroid.
  Vec2 centroid = Vec2::Zero();
  for (const Vec2& p : flank) centroid += p / double(flank.size());
  m.flank_from = Vec2(flank.front().x(), centroid.y() + k * (flank.front().x() - centroid.x()));
  m.flank_to = Vec2(flank.back().x(), centroid.y() + k * (flank.back().x() - centroid.x()));
  m.particles = static_cast<int>(settled.particles.size());
  m.settled_time = settled.time;
  m.end_reason = settled.end_reason;
  return m;
}

void say(const CalibrationOptions& o, const std::string& line) {
  if (!o.quiet) fmt::print("{}\n", line);
  std::fflush(stdout);
}

}  // namespace

Study packing_study(const Study& s) {
  const bool three_d = s.die.is_3d();
  const double d = diameter(s);
  // 2D: 24 x 16 diameters of bed; 3D: 16 x 12 in a periodic slice 4 diameters deep
  // (some 900 spheres: the interior, 10 x 6 x 4 diameters, holds about 300).
  const double width = (three_d ? 16.0 : 24.0) * d, bed = (three_d ? 12.0 : 16.0) * d, depth = three_d ? 4.0 * d : 0.0;
  Study p = derived_study(s, "packing", depth);
  const double packing_guess = three_d ? 0.6 : 0.82;
  const double solid = packing_guess * width * bed * (three_d ? depth : 1.0);
  p.powder.fill.count = std::max(10, static_cast<int>(std::lround(solid / mean_particle_size(s, three_d))));
  p.powder.fill.packing.reset();
  p.die.outline = open_box(width, 2.0 * bed);
  fit_fill_region(p, 0.0, width, 0.5 * d, 1.5 * bed);
  p.die.regions = {{"box", p.die.outline.bounding_box()}};
  return p;
}

Study repose_study(const Study& s, double gate_time) {
  // The packing run's particles, from the same seed, behind a gate where the box's
  // right wall was, on a rough platform that ends in a drop: at gate_time (once the
  // bed is at rest) the gate vanishes and the bed slumps. What runs past the
  // platform's edge falls into the pit, so the flank left on the platform is the
  // powder's own (a fixed-base heap), not set by how much floor there is.
  Study r = packing_study(s);
  r.name = s.name + "-repose";
  r.description = "calibration run (repose) of " + s.name;
  const double d = diameter(s), box_width = r.die.outline.bounding_box().width();
  const double height = r.die.outline.bounding_box().height();
  r.die.outline = rough_platform(box_width + kPlatformRun * d, d, height);
  r.die.regions = {{"platform", Box{Vec2(0.0, 0.0), Vec2(platform_end(r), height)}}};
  WallSet gate;
  gate.name = "gate";
  gate.segments = {Vec2(box_width, kToothHeight * d), Vec2(box_width, height)};
  gate.vanish = gate_time;
  r.dem.walls = {gate};
  // The platform's teeth interlock with the bottom layer as a bed of the powder
  // would; their friction is the particles' own.
  r.powder.wall_friction = s.powder.friction;
  // Disks roll without resistance: some that fell into the pit keep the run from
  // the static end for long after the flank has stopped.
  r.dem.end.time = gate_time + kReposeTime;
  return r;
}

std::string calibration_fingerprint(const Study& s) {
  // The repose run is the packing run's bed with a gate (repose_study): the same inputs.
  const std::string inputs = std::string(kMethodVersion) + "\n" + to_toml(packing_study(s));
  return fmt::format("{:016x}", std::hash<std::string>{}(inputs));
}

PackingMeasurement measure_packing(const Study& s, const CalibrationOptions& o) {
  const Study packing = packing_study(s);
  say(o, fmt::format("calibrate: packing: {} {} settling in a box {:.3g} m wide", *packing.powder.fill.count,
                     s.die.is_3d() ? "spheres" : "disks", packing.die.outline.bounding_box().width()));
  const PackingMeasurement m = s.die.is_3d() ? packing_of(packing, settle<3>(packing, "packing", o))
                                             : packing_of(packing, settle<2>(packing, "packing", o));
  say(o, fmt::format("calibrate: packing: solid fraction {:.4f} ({} at t = {:.3g} s)", m.solid_fraction, m.end_reason,
                     m.settled_time));
  return m;
}

ReposeMeasurement measure_repose(const Study& s, double gate_time, const CalibrationOptions& o) {
  const Study repose = repose_study(s, gate_time);
  say(o, fmt::format("calibrate: repose: the bed released through a gate at t = {:.3g} s onto a platform {:.3g} m long",
                     gate_time, platform_end(repose)));
  const ReposeMeasurement m = s.die.is_3d() ? repose_of(repose, settle<3>(repose, "repose", o))
                                            : repose_of(repose, settle<2>(repose, "repose", o));
  say(o, fmt::format("calibrate: repose: angle {:.2f} degrees (fitted over {} columns; deposit {:.3g} m high, {} "
                     "particles fell off; {} at t = {:.3g} s)",
                     m.angle_degrees, m.flank_columns, m.heap_height, m.fell_off, m.end_reason, m.settled_time));
  return m;
}

Calibration run_calibration(const Study& s, const CalibrationOptions& o) {
  Calibration c;
  c.fingerprint = calibration_fingerprint(s);
  c.three_d = s.die.is_3d();
  c.packing = measure_packing(s, o);
  // The gate opens a tenth after the packing run's bed was at rest (the same bed until then).
  c.repose = measure_repose(s, 1.1 * c.packing.settled_time, o);
  return c;
}

double heap_yield_stress(const Calibration& c, double solid_density) {
  // A yield-stress material at rest on a slope theta under a layer h high yields
  // where rho g h tan(theta) reaches tau_y (the shallow heap's balance, tau_y =
  // rho g h dh/dx; Coussot, Proust and Ancey 1996). The flank was fitted between
  // 20 % and 80 % of the crest's height H: at its middle, h = H / 2.
  constexpr double g = 9.81;
  constexpr double pi = 3.14159265358979323846;
  return c.packing.solid_fraction * solid_density * g * 0.5 * c.repose.heap_height *
         std::tan(c.repose.angle_degrees * pi / 180.0);
}

Study apply_calibration(Study s, const Calibration& c) {
  const std::string packing_source =
      fmt::format("calibrated: settled packing of {} {} in a box", c.packing.particles, c.three_d ? "spheres" : "disks");
  KineticModel& kinetic = s.cfd.model<KineticModel>();
  InterfoamModel& interfoam = s.cfd.model<InterfoamModel>();
  if (!kinetic.alpha_max.value) kinetic.alpha_max.set(c.packing.solid_fraction, packing_source);
  if (!interfoam.bulk_packing.value) interfoam.bulk_packing.set(c.packing.solid_fraction, packing_source);
  if (!interfoam.yield_stress.value) {
    interfoam.yield_stress.set(heap_yield_stress(c, s.powder.density),
                               "calibrated: the yield stress that holds the slumped heap's flank at its slope at half "
                               "the crest's height, rho_bulk g (H / 2) tan(angle)");
  }
  if (!kinetic.friction_angle.value) {
    kinetic.friction_angle.set(c.repose.angle_degrees,
                               fmt::format("calibrated: angle of repose of {} {} slumped through a gate",
                                           c.repose.particles, c.three_d ? "spheres" : "disks"));
  }
  return s;
}

fs::path calibration_path(const Study& s, const fs::path& study_dir) {
  return io::StudyLayout(study_dir.empty() ? default_output_dir(s) : study_dir).calibration_file();
}

io::OutputFolder hold_calibration_folder(const fs::path& file) {
  return io::OutputFolder(file.parent_path(), io::this_command(), [](const fs::path& dir) {
    return fs::exists(dir / "calibration.json") || fs::exists(dir / "packing.csv");
  });
}

void write_calibration(const fs::path& file, const Calibration& c) {
  const auto box = [](const Box& b) { return nlohmann::json{{"min", {b.min.x(), b.min.y()}}, {"max", {b.max.x(), b.max.y()}}}; };
  const nlohmann::json j{
      {"fingerprint", c.fingerprint},
      {"dimension", c.three_d ? 3 : 2},
      {"packing",
       {{"solid_fraction", c.packing.solid_fraction}, {"particles", c.packing.particles},
        {"interior", box(c.packing.interior)}, {"settled_time", c.packing.settled_time},
        {"end_reason", c.packing.end_reason},
        {"method", "generated on a lattice in a box and settled to the DEM's static equilibrium; solid fraction of the interior "
                   "three diameters clear of the walls, the floor and the surface"}}},
      {"repose",
       {{"angle_degrees", c.repose.angle_degrees}, {"flank_columns", c.repose.flank_columns},
        {"flank_line", {{c.repose.flank_from.x(), c.repose.flank_from.y()}, {c.repose.flank_to.x(), c.repose.flank_to.y()}}},
        {"heap_height", c.repose.heap_height}, {"fell_off", c.repose.fell_off},
        {"particles", c.repose.particles}, {"settled_time", c.repose.settled_time}, {"end_reason", c.repose.end_reason},
        {"method", "the packing run's particles settled behind a gate on a rough platform (teeth of 0.3 diameter, "
                   "the particles' friction) that ends in a drop; the gate vanishes, the bed slumps and what runs past "
                   "the edge falls off; a line fitted to the surface between 20 % and 80 % of the crest's height"}}}};
  fs::create_directories(file.parent_path());
  io::write_file_atomically(file, j.dump(2) + "\n");
}

std::optional<Calibration> read_calibration(const fs::path& file, const std::string& fingerprint) {
  std::ifstream in(file);
  if (!in) return std::nullopt;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    if (j.at("fingerprint").get<std::string>() != fingerprint) return std::nullopt;
    Calibration c;
    c.fingerprint = fingerprint;
    c.three_d = j.at("dimension").get<int>() == 3;
    const auto& p = j.at("packing");
    c.packing.solid_fraction = p.at("solid_fraction").get<double>();
    c.packing.particles = p.at("particles").get<int>();
    const auto& lo = p.at("interior").at("min");
    const auto& hi = p.at("interior").at("max");
    c.packing.interior = Box{Vec2(lo.at(0).get<double>(), lo.at(1).get<double>()),
                             Vec2(hi.at(0).get<double>(), hi.at(1).get<double>())};
    c.packing.settled_time = p.at("settled_time").get<double>();
    c.packing.end_reason = p.at("end_reason").get<std::string>();
    const auto& r = j.at("repose");
    c.repose.angle_degrees = r.at("angle_degrees").get<double>();
    c.repose.flank_columns = r.at("flank_columns").get<int>();
    c.repose.heap_height = r.at("heap_height").get<double>();
    c.repose.fell_off = r.at("fell_off").get<int>();
    c.repose.particles = r.at("particles").get<int>();
    c.repose.settled_time = r.at("settled_time").get<double>();
    c.repose.end_reason = r.at("end_reason").get<std::string>();
    if (!(c.packing.solid_fraction > 0.0 && c.packing.solid_fraction < 1.0) ||
        !(c.repose.angle_degrees >= 0.0 && c.repose.angle_degrees < 90.0)) {
      throw std::runtime_error("a value out of range");
    }
    return c;
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("{}: not a calibration DieFill can read ({}); remove it and run diefill "
                                         "calibrate again.",
                                         file.string(), e.what()));
  }
}

Calibration calibration_for(const Study& s, const CalibrationOptions& o, bool* ran) {
  const fs::path file = calibration_path(s, o.study_dir);
  if (auto cached = read_calibration(file, calibration_fingerprint(s))) {
    if (ran) *ran = false;
    return *cached;
  }
  const io::OutputFolder folder = hold_calibration_folder(file);
  CalibrationOptions with_particles = o;
  if (with_particles.particles_dir.empty()) with_particles.particles_dir = file.parent_path();
  Calibration c = run_calibration(s, with_particles);
  write_calibration(file, c);
  if (ran) *ran = true;
  return c;
}

}  // namespace diefill::calibrate
