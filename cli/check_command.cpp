// diefill check STUDY: validate a study and summarise what it asks for.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "calibrate/calibration.hpp"
#include "cfd_cases/case_writer.hpp"
#include "cfd_cases/resources.hpp"
#include "cli/commands.hpp"
#include "dem/generation.hpp"
#include "io/atomic_write.hpp"
#include "io/machine.hpp"
#include "geometry/svg.hpp"

namespace diefill::cli {

namespace {

struct CheckOptions {
  StudyOptions study;
  std::string svg;
  bool print = false;
  double packing = 0.83;
};

// One line for a prescribed motion: its legs, or its sine and Gamma.
std::string describe(const Motion& m) {
  if (m.kind == Motion::Kind::none) return "at rest";
  if (m.kind == Motion::Kind::sine) {
    return fmt::format("from {:g} s: sine, amplitude ({:g}, {:g}) m at {:g} Hz, {} (Gamma {:.3g})", m.start,
                       m.amplitude.x(), m.amplitude.y(), m.frequency,
                       m.cycles > 0 ? fmt::format("{} periods", m.cycles) : std::string("for ever"), m.gamma());
  }
  std::string legs;
  for (const MotionLeg& leg : m.legs) {
    legs += fmt::format("{}({:g}, {:g}) m/s for {:g} s", legs.empty() ? "" : ", then ", leg.velocity.x(),
                        leg.velocity.y(), leg.duration);
  }
  return fmt::format("from {:g} s: {}", m.start, legs);
}

void print_moving_walls(const Study& s) {
  if (s.die.motion.moves()) fmt::print("Die motion: {}\n", describe(s.die.motion));
  if (s.dem.walls.empty()) return;
  fmt::print("Wall sets:\n");
  for (const WallSet& w : s.dem.walls) {
    const std::string times = std::isfinite(w.vanish) ? fmt::format(", present from {:g} s to {:g} s", w.appear, w.vanish)
                              : w.appear > 0.0     ? fmt::format(", present from {:g} s", w.appear)
                                                   : std::string();
    fmt::print("  {:<12} {} segments{}; {}\n", w.name, w.segments.size() > 0 ? w.segments.size() - 1 : 0, times,
               describe(w.motion));
  }
}

// Each CFD model's starting powder mass beside the DEM's (the particles it
// generates), and where the model's start column lies.
void print_start_masses(const Study& s) {
  const double dem_solid = dem::generated_solid_area(s);
  const double depth = s.die.is_3d() ? s.die.depth : 1.0;
  const char* unit = s.die.is_3d() ? "kg" : "kg/m";
  const double dem_mass = dem_solid * s.powder.density * depth;
  fmt::print("Starting powder mass{}:\n", s.die.is_3d() ? "" : " (per metre of thickness)");
  fmt::print("  {:<10} {:.6g} {} ({} particles as generated{})\n", "DEM", dem_mass, unit, s.particle_count(),
             s.powder.fill.initial ? " and read" : "");
  const cfd::BlockMesh mesh = cfd::case_cells(s);
  for (const std::string& name : s.cfd.models) {
    const cfd::ModelSetup setup = cfd::find_model(name).setup(s);
    const cfd::StartFill start = cfd::plan_start(s, setup, mesh, dem_solid);
    const double top = start.rows.front().box.max.y(), bottom = start.rows.back().box.min.y();
    if (setup.start_solid_fraction <= 0.0) {
      fmt::print("  {:<10} n/a: a heavy gas, not the powder; it fills the start region y [{:g}, {:g}] m\n", name,
                 bottom, top);
      continue;
    }
    const double mass = start.solid_area * s.powder.density * depth;
    fmt::print("  {:<10} {:.6g} {} ({:.4f} of the DEM's): solid fraction {:.4g} in {} rows, y [{:.4g}, {:.4g}] m\n",
               name, mass, unit, mass / dem_mass, setup.start_solid_fraction, start.rows.size(), bottom, top);
  }
}

// The CFD cases' size: a rectilinear outline's blockMesh plan here; a slanted
// one's mesh is made when its case is written.
// The case's cells as diefill cfd will mesh them (blockMesh, or the cells of the
// background that lie inside a slanted outline) and the memory a case takes.
void print_cfd_mesh(const Study& s) {
  const cfd::BlockMesh mesh = cfd::case_cells(s);
  fmt::print("CFD: models {}, cell size {:g} m, {} cells ({}), end time {:g} s; about {} of memory a case, "
             "{} available\n", fmt::join(s.cfd.models, ", "), s.cfd.cell_size, mesh.cell_count(), cfd::case_geometry(s),
             s.cfd.end_time, io::gib(cfd::case_memory(mesh.cell_count(), 1)), io::gib(io::available_memory()));
  if (cfd::case_memory(mesh.cell_count(), 1) > io::available_memory()) {
    fmt::print("  More than this machine has: diefill cfd writes these cases but will not run them here.\n");
  }
}

void print_summary(const Study& s, double packing) {
  const auto& outline = s.die.outline;
  const Box bb = outline.bounding_box();
  fmt::print("Study {} ({}){}\n", s.name, s.source.string(), s.description.empty() ? "" : ": " + s.description);
  const long slanted = std::count_if(outline.edges().begin(), outline.edges().end(),
                                     [](const geometry::Edge& e) { return e.a.x() != e.b.x() && e.a.y() != e.b.y(); });
  fmt::print("Die: {} edges, area {:.6g} m^2, bounding box [{:g}, {:g}] x [{:g}, {:g}] m, {}\n",
             outline.edges().size(), outline.area(), bb.min.x(), bb.max.x(), bb.min.y(), bb.max.y(),
             outline.is_rectilinear() ? fmt::format("{} CFD blocks", outline.rectangles().size())
                                      : fmt::format("{} of them slanted (no CFD blocks: the CFD case chooses its mesher)",
                                                    slanted));
  for (const auto& e : outline.edges()) {
    fmt::print("  edge {:2d} {:<10} ({:g}, {:g}) -> ({:g}, {:g})  length {:.4g} m\n", e.index,
               geometry::to_string(e.kind), e.a.x(), e.a.y(), e.b.x(), e.b.y(), e.length());
  }
  fmt::print("Regions:\n");
  for (const Region& r : s.die.regions) {
    fmt::print("  {:<12} [{:g}, {:g}] x [{:g}, {:g}] m  area {:.6g} m^2\n", r.name, r.box.min.x(), r.box.max.x(),
               r.box.min.y(), r.box.max.y(), r.box.area());
  }
  const Powder& p = s.powder;
  const Box& f = p.fill.region;
  const int count = s.particle_count();
  // Where the particles come from: the count or packing, and the file's.
  std::string source = p.fill.count     ? std::string("given as count")
                       : p.fill.packing ? fmt::format("packing {:g} of the fill region", *p.fill.packing)
                                        : std::string();
  if (p.fill.initial) {
    const int generated = p.generated_count(s.die.depth);
    source = fmt::format("{} from {} ({}){}", p.fill.file_count(), p.fill.from.string(), p.fill.initial->format,
                         generated > 0 ? fmt::format(" and {} generated, {}", generated, source) : "");
  }
  if (s.die.is_3d()) {
    // Spheres in the outline extruded by the depth; the fractions are of volume.
    const double depth = s.die.depth, mean_volume = p.mean_sphere_volume();
    fmt::print("3D: the outline extruded over z in [0, {:g}] m, front and back {}\n", depth,
               s.die.periodic_depth ? "periodic" : "walls");
    fmt::print("Fill region: [{:g}, {:g}] x [{:g}, {:g}] x [0, {:g}] m  volume {:.6g} m^3\n", f.min.x(), f.max.x(),
               f.min.y(), f.max.y(), depth, f.area() * depth);
    fmt::print("Powder: radius {:g}-{:g} mm (mean sphere volume {:.4g} m^3), density {:g} kg/m^3\n",
               p.radius_min * 1e3, p.radius_max * 1e3, mean_volume, p.density);
    fmt::print("Particles: {} spheres ({}), solid volume {:.6g} m^3, {:.3f} of the fill region\n", count, source,
               s.solid_area() * depth, s.solid_area() * depth / (f.area() * depth));
  } else {
    const double mean_area = p.mean_disk_area();
    fmt::print("Fill region: [{:g}, {:g}] x [{:g}, {:g}] m  area {:.6g} m^2\n", f.min.x(), f.max.x(), f.min.y(),
               f.max.y(), f.area());
    fmt::print("Powder: radius {:g}-{:g} mm (mean disk area {:.4g} m^2), density {:g} kg/m^3\n", p.radius_min * 1e3,
               p.radius_max * 1e3, mean_area, p.density);
    fmt::print("Particles: {} ({}), solid area {:.6g} m^2, {:.3f} of the fill region\n", count, source,
               s.solid_area(), s.solid_area() / f.area());
  }
  // In the outline's plane (3D: the solid volume per metre of depth).
  const double solid = s.solid_area();
  fmt::print("At packing {:g}: the {} particles cover {:.4g} m^2 of the outline's plane, {:.2f} x the die area\n",
             packing, count, solid / packing, solid / packing / outline.area());
  print_moving_walls(s);
  print_cfd_mesh(s);
  // The kinetic start depends on alphaMax: the calibrated one where a calibration of
  // this powder exists (check runs no DEM), else the fallback, said so.
  const auto calibration = calibrate::read_calibration(calibrate::calibration_path(s), calibrate::calibration_fingerprint(s));
  const Study constants = calibration ? calibrate::apply_calibration(s, *calibration) : s;
  const InterfoamModel& interfoam = constants.cfd.model<InterfoamModel>();
  const KineticModel& kinetic = constants.cfd.model<KineticModel>();
  const std::string yield = interfoam.rheology == Rheology::herschel_bulkley
                                ? fmt::format(", yield stress {:.4g} Pa", interfoam.yield_stress.used())
                                : "";
  fmt::print("Continuum constants: alphaMax {:.4g}, bulk packing {:.4g}, friction angle {:.3g} deg{} ({})\n",
             kinetic.alpha_max.used(), interfoam.bulk_packing.used(), kinetic.friction_angle.used(), yield,
             calibration ? "measured by diefill calibrate, unless the study sets them"
                         : "no calibration of this powder yet: those the study leaves unset are fallbacks until "
                           "`diefill calibrate` (or cfd, compare, study) measures them");
  print_start_masses(constants);
  fmt::print("Study is valid.\n");
}

}  // namespace

Command add_check_command(CLI::App& app) {
  auto options = std::make_shared<CheckOptions>();
  CLI::App* sub = app.add_subcommand("check", "Validate a study file and print a summary of the die and the fill");
  options->study.add_to(*sub);
  sub->add_option("--svg", options->svg, "Also draw the die, its regions and the fill region to this SVG file");
  sub->add_flag("--print", options->print, "Print the fully resolved study (defaults filled in) as TOML");
  sub->add_option("--packing", options->packing, "Area fraction for the particle count estimates")
      ->check(CLI::Range(0.01, 0.9069))
      ->capture_default_str();
  return {sub, [options] {
            const Study study = options->study.load();
            if (options->print) {
              fmt::print("{}", to_toml(study));
            } else {
              print_summary(study, options->packing);
            }
            if (!options->svg.empty()) {
              std::error_code ec;
              if (std::filesystem::equivalent(options->svg, options->study.file, ec)) {
                throw std::runtime_error(fmt::format("--svg {}: that is the study file itself; drawing there would "
                                                     "replace the study. Give the drawing another name.", options->svg));
              }
              io::write_file_atomically(options->svg, geometry::die_svg(study));
              if (!options->print) fmt::print("Drew the die to {}\n", options->svg);
            }
            return 0;
          }};
}

}  // namespace diefill::cli
