#include "compare/engine_dump.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "compare/dump_table.hpp"
#include "dem/dimension.hpp"
#include "engines/dump_commands.hpp"
#include "geometry/segment.hpp"
#include "geometry/study_file.hpp"

namespace diefill::compare {

namespace fs = std::filesystem;
using engines::Engine;

namespace {

std::string engine_title(Engine e) { return e == Engine::lammps ? "LAMMPS" : "LIGGGHTS"; }

// "KIND.STEP.dump" -> STEP, or -1 for another name.
long step_of(const std::string& name, const std::string& kind) {
  if (!name.starts_with(kind + ".") || !name.ends_with(".dump")) return -1;
  const std::string digits = name.substr(kind.size() + 1, name.size() - kind.size() - 6);
  if (digits.empty() || !std::all_of(digits.begin(), digits.end(), ::isdigit) || digits.size() > 18) return -1;
  return std::stol(digits);
}

fs::path dump_file(const EngineDump& d, const std::string& kind, long step) {
  return d.dir / d.manifest.dump_folder / fmt::format("{}.{}.dump", kind, step);
}

// Refuses the dumps of another study: the die, the powder, the particle count
// differ, or what the deck was made of: the seed (another generated bed), the
// end time, the time step, the dump interval, the skin.
void refuse_another_study(const fs::path& manifest_file, const engines::ExportManifest& m, const Study& study) {
  std::vector<std::string> differ;
  const auto matters = [](const std::string& key) {
    for (const char* prefix :
         {"die.", "powder.", "dem.seed", "dem.end.time", "dem.time_step.", "dem.output.frame_interval", "dem.skin"}) {
      if (key.starts_with(prefix)) return true;
    }
    return false;
  };
  for (const KeyChange& c : study_changes(m.study_resolved, to_toml(study))) {
    if (matters(c.key)) {
      differ.push_back(fmt::format("{}: {} in the export, {} now", c.key, c.before, c.after));
    }
  }
  if (m.particles != study.particle_count()) {
    differ.push_back(fmt::format("particle count: {} in the export, {} now", m.particles, study.particle_count()));
  }
  if (differ.empty()) return;
  throw std::runtime_error(fmt::format(
      "{}: the dumps are of another study than {} ({}). Export this study again (`diefill export {} --to {}`) and run "
      "its deck, or compare with the study the export was made from ({}).",
      manifest_file.string(), study.name, fmt::join(differ, "; "), study.name, engines::engine_name(m.engine),
      m.study_name));
}

// What a wall contact may touch: an outline edge (a segment in x-y) or, in 3D,
// the front (z = 0) or back (z = depth) wall; `index` as DieFill records it.
struct WallTarget {
  int index = 0;
  bool plane = false;
  double z = 0.0;
  Eigen::Vector2d a = Eigen::Vector2d::Zero(), b = Eigen::Vector2d::Zero();
  double distance(const Eigen::Vector3d& p) const {
    return plane ? std::abs(p.z() - z) : geometry::distance_to_segment(p.head<2>(), a, b);
  }
};

std::vector<WallTarget> targets_of(const EngineDump& d, const Study& study, const engines::WallFix& fix) {
  const auto& edges = study.die.outline.edges();
  const int count = static_cast<int>(edges.size());
  std::vector<WallTarget> targets;
  for (const int e : fix.edges) {
    WallTarget t;
    if (e >= 0 && e < count) {
      t.index = e;
      t.a = edges[static_cast<std::size_t>(e)].a;
      t.b = edges[static_cast<std::size_t>(e)].b;
    } else if (e == -1 || e == -2) {
      t.index = count + (e == -1 ? 0 : 1);
      t.plane = true;
      t.z = e == -1 ? 0.0 : d.manifest.depth;
    } else {
      throw std::runtime_error(
          fmt::format("{}: wall fix {} carries edge {}; the die has edges 0 to {} (-1, -2: the "
                      "front and back walls)",
                      (d.dir / "diefill-export.json").string(), fix.id, e, count - 1));
    }
    targets.push_back(t);
  }
  return targets;
}

int nearest_target(const std::vector<WallTarget>& targets, const Eigen::Vector3d& point, const fs::path& file) {
  if (targets.empty())
    throw std::runtime_error(file.string() + ": a wall contact, but its wall fix carries no edges in the manifest");
  const auto best = std::min_element(targets.begin(), targets.end(), [&](const WallTarget& x, const WallTarget& y) {
    return x.distance(point) < y.distance(point);
  });
  return best->index;
}

template <int dim>
typename dem::Particles<dim>::Vec cut(const Eigen::Vector3d& v) {
  if constexpr (dim == 2) {
    return v.head<2>();
  } else {
    return v;
  }
}

template <int dim>
struct FrameBuilder {
  using Vec = typename dem::Particles<dim>::Vec;
  FrameBuilder(const EngineDump& d, const Study& s) : dump(d), study(s) {}
  const EngineDump& dump;
  const Study& study;
  double period_z = 0.0;
  dem::Particles<dim> particles;
  std::vector<dem::ContactRecord<dim>> contacts;
  std::unordered_map<int64_t, std::size_t> index_of;

  Eigen::Vector3d row_vector(const DumpTable& t, std::size_t row, int first) const {
    return {t.at(row, first), t.at(row, first + 1), t.at(row, first + 2)};
  }

  void read_particles(const DumpTable& t) {
    const std::string needed = dim == 2 ? "id radius mass x y vx vy (omegaz for the spin)"
                                        : "id radius mass x y z vx vy vz (omegax omegay omegaz)";
    const int id = t.column("id", needed), radius = t.column("radius", needed), mass = t.column("mass", needed);
    const int x = t.column("x", needed), y = t.column("y", needed), vx = t.column("vx", needed),
              vy = t.column("vy", needed);
    const int z = dim == 3 ? t.column("z", needed) : -1, vz = dim == 3 ? t.column("vz", needed) : -1;
    const int wx = t.find("omegax"), wy = t.find("omegay"), wz = t.find("omegaz");
    // Rows in id order, whatever order the ranks wrote them in.
    std::vector<std::size_t> order(t.rows());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return t.at(a, id) < t.at(b, id); });
    for (const std::size_t r : order) {
      const auto particle_id = static_cast<int64_t>(t.at(r, id));
      const double rad = t.at(r, radius), m = t.at(r, mass);
      if (!(rad > 0.0 && m > 0.0)) {
        throw std::runtime_error(fmt::format("{}: particle {} has radius {} and mass {}; both must be positive",
                                             t.file.string(), particle_id, rad, m));
      }
      if (!index_of.emplace(particle_id, particles.size()).second) {
        throw std::runtime_error(fmt::format("{}: particle {} is listed twice", t.file.string(), particle_id));
      }
      const Eigen::Vector3d position(t.at(r, x), t.at(r, y), z >= 0 ? t.at(r, z) : 0.0);
      const Eigen::Vector3d velocity(t.at(r, vx), t.at(r, vy), vz >= 0 ? t.at(r, vz) : 0.0);
      particles.id.push_back(particle_id);
      particles.position.push_back(cut<dim>(position));
      particles.velocity.push_back(cut<dim>(velocity));
      if constexpr (dim == 2) {
        particles.spin.push_back(wz >= 0 ? t.at(r, wz) : 0.0);
      } else {
        particles.spin.push_back(
            Eigen::Vector3d(wx >= 0 ? t.at(r, wx) : 0.0, wy >= 0 ? t.at(r, wy) : 0.0, wz >= 0 ? t.at(r, wz) : 0.0));
      }
      particles.radius.push_back(rad);
      particles.mass.push_back(m);
      particles.inertia.push_back(dem::Dimension<dim>::inertia(m, rad));
    }
  }

  std::size_t particle(const DumpTable& t, double id) const {
    const auto it = index_of.find(static_cast<int64_t>(id));
    if (it == index_of.end()) {
      throw std::runtime_error(
          fmt::format("{}: a contact of particle {}, which the particle dump of step {} lacks "
                      "(dumps of different steps or runs mixed?)",
                      t.file.string(), static_cast<int64_t>(id), t.step));
    }
    return it->second;
  }

  // From i's centre toward j's, the short way across a periodic depth.
  Eigen::Vector3d separation(const Eigen::Vector3d& from_i_to_j) const {
    Eigen::Vector3d d = from_i_to_j;
    if (period_z > 0.0) d.z() -= period_z * std::round(d.z() / period_z);
    if constexpr (dim == 2) d.z() = 0.0;
    return d;
  }

  // A pair contact from the separation i -> j and the force on i; ids ordered i < j.
  void add_pair(std::size_t i, std::size_t j, Eigen::Vector3d d, Eigen::Vector3d force_on_i) {
    if (particles.id[i] > particles.id[j]) {
      std::swap(i, j);
      d = -d;
      force_on_i = -force_on_i;
    }
    const double distance = d.norm(), ri = particles.radius[i], rj = particles.radius[j];
    if (!(distance > 0.0) || distance >= ri + rj) return;  // listed as neighbours, not touching
    const Eigen::Vector3d n = d / distance;
    dem::ContactRecord<dim> c;
    c.id_i = particles.id[i];
    c.id_j_or_wall = particles.id[j];
    c.normal = cut<dim>(n);
    c.normal_force = -force_on_i.dot(n);
    c.shear_force = cut<dim>(force_on_i + c.normal_force * n);
    const double overlap = ri + rj - distance;
    c.contact_point = particles.position[i] + (ri - 0.5 * overlap) * c.normal;
    contacts.push_back(c);
  }

  void add_wall(std::size_t i, const Eigen::Vector3d& point, const Eigen::Vector3d& force_on_i, int edge) {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    centre.head<dim>() = particles.position[i];
    const Eigen::Vector3d d = separation(point - centre);
    const double distance = d.norm();
    if (!(distance > 0.0)) return;
    const Eigen::Vector3d n = d / distance;
    dem::ContactRecord<dim> c;
    c.wall = true;
    c.id_i = particles.id[i];
    c.id_j_or_wall = edge;
    c.normal = cut<dim>(n);
    c.normal_force = -force_on_i.dot(n);
    c.shear_force = cut<dim>(force_on_i + c.normal_force * n);
    c.contact_point = particles.position[i] + distance * c.normal;
    contacts.push_back(c);
  }

  // A dump of the other engine's columns is named as such.
  static void refuse_other_engine(const DumpTable& t, Engine engine, bool other_engine_columns) {
    if (!other_engine_columns) return;
    throw std::runtime_error(
        fmt::format("{}: this is a {} dump, but the folder's manifest and --dem-from say {}; give "
                    "--dem-from {}:DIR for it",
                    t.file.string(), engine_title(engine == Engine::lammps ? Engine::liggghts : Engine::lammps),
                    engine_title(engine), engine == Engine::lammps ? "liggghts" : "lammps"));
  }

  void read_lammps_pairs(const DumpTable& t) {
    const std::string pair = std::string("c_") + engines::pair_compute,
                      ids = std::string("c_") + engines::pair_ids_compute;
    refuse_other_engine(t, Engine::lammps, t.find(ids + "[1]") < 0 && t.find(pair + "[12]") >= 0);
    const std::string needed = fmt::format("{0}[1] {0}[2] {1}[1] ... {1}[9]", ids, pair);
    const int i = t.column(ids + "[1]", needed), j = t.column(ids + "[2]", needed);
    const int f = t.column(pair + "[1]", needed);
    for (int k = 2; k <= engines::lammps_pair_columns; ++k) t.column(fmt::format("{}[{}]", pair, k), needed);
    for (std::size_t r = 0; r < t.rows(); ++r) {
      // Columns: the normal force on I, the tangential force on I, x_I - x_J.
      const Eigen::Vector3d force = row_vector(t, r, f) + row_vector(t, r, f + 3);
      add_pair(particle(t, t.at(r, i)), particle(t, t.at(r, j)), separation(-row_vector(t, r, f + 6)), force);
    }
  }

  void read_liggghts_pairs(const DumpTable& t) {
    const std::string pair = std::string("c_") + engines::pair_compute;
    refuse_other_engine(t, Engine::liggghts, t.find(std::string("c_") + engines::pair_ids_compute + "[1]") >= 0);
    const std::string needed = fmt::format("{0}[1] ... {0}[12] (pair/gran/local pos id force)", pair);
    for (int k = 1; k <= engines::liggghts_local_columns; ++k) t.column(fmt::format("{}[{}]", pair, k), needed);
    const int first = t.column(pair + "[1]", needed);
    for (std::size_t r = 0; r < t.rows(); ++r) {
      const Eigen::Vector3d d = separation(row_vector(t, r, first + 3) - row_vector(t, r, first));
      add_pair(particle(t, t.at(r, first + 6)), particle(t, t.at(r, first + 7)), d, row_vector(t, r, first + 9));
    }
  }

  void read_lammps_walls(const DumpTable& t, const engines::WallFix& fix) {
    const std::vector<WallTarget> targets = targets_of(dump, study, fix);
    const std::string f = "f_" + fix.id;
    const std::string needed = fmt::format("id {0}[1] ... {0}[8] (the fix's contacts array)", f);
    const int id = t.column("id", needed);
    for (int k = 1; k <= engines::lammps_wall_columns; ++k) t.column(fmt::format("{}[{}]", f, k), needed);
    const int flag = t.column(f + "[1]", needed);
    for (std::size_t r = 0; r < t.rows(); ++r) {
      if (t.at(r, flag) < 0.5) continue;  // not touching
      const Eigen::Vector3d point = row_vector(t, r, flag + 4);
      add_wall(particle(t, t.at(r, id)), point, row_vector(t, r, flag + 1), nearest_target(targets, point, t.file));
    }
  }

  void read_liggghts_walls(const DumpTable& t) {
    // wall/gran/local reports the mesh wall fix's contacts: any wall's edges may be meant.
    engines::WallFix all;
    for (const engines::WallFix& w : dump.manifest.walls)
      all.edges.insert(all.edges.end(), w.edges.begin(), w.edges.end());
    const std::vector<WallTarget> targets = targets_of(dump, study, all);
    const std::string wall = std::string("c_") + engines::wall_compute;
    const std::string needed = fmt::format("{0}[1] ... {0}[12] (wall/gran/local pos id force)", wall);
    for (int k = 1; k <= engines::liggghts_local_columns; ++k) t.column(fmt::format("{}[{}]", wall, k), needed);
    const int first = t.column(wall + "[1]", needed);
    for (std::size_t r = 0; r < t.rows(); ++r) {
      const Eigen::Vector3d point = row_vector(t, r, first);
      add_wall(particle(t, t.at(r, first + 8)), point, row_vector(t, r, first + 9),
               nearest_target(targets, point, t.file));
    }
  }
};

template <int dim>
void read_frame(const EngineDump& d, const Study& study, long step, DemFrame& frame, dem::Particles<dim>& particles,
                std::vector<dem::ContactRecord<dim>>& contacts) {
  FrameBuilder<dim> b(d, study);
  b.period_z = d.manifest.periodic_z ? d.manifest.depth : 0.0;
  b.read_particles(read_dump_table(frame.path));
  const bool lammps = d.manifest.engine == Engine::lammps;
  // The deck dumps the pairs and every wall's contacts at each particle dump
  // (an empty file where there are none): a missing one is a run cut short or
  // a damaged folder, whose frame would silently lack those contacts.
  const auto need = [&](const fs::path& file) {
    if (!fs::exists(file)) {
      throw std::runtime_error(fmt::format(
          "{}: missing, though {} is there: the deck writes both at every dump step; the run was cut short or the "
          "folder damaged (run the deck again)",
          file.string(), frame.path.filename().string()));
    }
    return read_dump_table(file);
  };
  const DumpTable pairs = need(dump_file(d, "pairs", step));
  lammps ? b.read_lammps_pairs(pairs) : b.read_liggghts_pairs(pairs);
  if (lammps) {
    for (const engines::WallFix& fix : d.manifest.walls)
      b.read_lammps_walls(need(dump_file(d, "walls-" + fix.id, step)), fix);
  } else {
    b.read_liggghts_walls(need(dump_file(d, "walls", step)));
  }
  particles = std::move(b.particles);
  contacts = std::move(b.contacts);
}

double total_mass(const DemFrame& f) {
  double m = 0.0;
  for (double v : f.dimension == 3 ? f.particles_3d.mass : f.particles.mass) m += v;
  return m;
}

DemFrame read_step(const EngineDump& d, const Study& study, std::size_t index) {
  DemFrame frame;
  const long step = d.steps.at(index);
  frame.path = dump_file(d, "particles", step);
  frame.index = static_cast<int>(index);
  frame.cycle = step;
  frame.time = static_cast<double>(step) * d.manifest.time_step;
  frame.dimension = d.manifest.dimension;
  if (frame.dimension == 2) {
    read_frame<2>(d, study, step, frame, frame.particles, frame.contacts);
  } else {
    frame.depth = d.manifest.depth;
    frame.period_z = d.manifest.periodic_z ? d.manifest.depth : 0.0;
    read_frame<3>(d, study, step, frame, frame.particles_3d, frame.contacts_3d);
  }
  return frame;
}

}  // namespace

EngineDump open_engine_dump(const fs::path& dir, Engine engine, const Study& study) {
  const fs::path manifest_file = dir / "diefill-export.json";
  if (!fs::is_directory(dir)) {
    throw std::runtime_error(fmt::format("--dem-from {}:{}: no such folder (the folder `diefill export --out` wrote)",
                                         engines::engine_name(engine), dir.string()));
  }
  if (!fs::exists(manifest_file)) {
    throw std::runtime_error(
        fmt::format("{}: no diefill-export.json: not a folder `diefill export STUDY --to {} --out "
                    "DIR` wrote, whose manifest says which study and time step the dumps are of",
                    dir.string(), engines::engine_name(engine)));
  }
  EngineDump d;
  d.dir = dir;
  d.manifest = engines::read_manifest(manifest_file);
  if (d.manifest.engine != engine) {
    throw std::runtime_error(fmt::format("{}: the deck was written for {}, not {}; give --dem-from {}:{}",
                                         manifest_file.string(), engine_title(d.manifest.engine), engine_title(engine),
                                         engines::engine_name(d.manifest.engine), dir.string()));
  }
  refuse_another_study(manifest_file, d.manifest, study);
  const fs::path folder = dir / d.manifest.dump_folder;
  if (fs::is_directory(folder)) {
    for (const auto& e : fs::directory_iterator(folder)) {
      const long step = step_of(e.path().filename().string(), "particles");
      if (step >= 0) d.steps.push_back(step);
    }
  }
  std::sort(d.steps.begin(), d.steps.end());
  if (d.steps.empty()) {
    throw std::runtime_error(
        fmt::format("{}: no particle dumps (particles.STEP.dump): run the deck in {} with {} first", folder.string(),
                    dir.string(), engine_title(engine)));
  }
  // The deck dumps every dump_every steps to its last: an earlier last dump is a
  // run that has not finished (or stopped: its log says why).
  if (d.steps.back() + d.manifest.dump_every <= d.manifest.steps) {
    std::fprintf(stderr,
                 "warning: %s: the last dump is at step %ld of the deck's %ld (t = %.4g of %.4g s): the %s run did not "
                 "finish (see its log); its last dump is what is compared\n",
                 folder.string().c_str(), d.steps.back(), d.manifest.steps,
                 static_cast<double>(d.steps.back()) * d.manifest.time_step,
                 static_cast<double>(d.manifest.steps) * d.manifest.time_step, engine_title(engine).c_str());
  }
  return d;
}

std::size_t engine_step_near(const EngineDump& d, double time) {
  if (time < 0.0) return d.steps.size() - 1;
  std::size_t best = 0;
  for (std::size_t k = 1; k < d.steps.size(); ++k) {
    const auto at = [&](std::size_t i) {
      return std::abs(static_cast<double>(d.steps[i]) * d.manifest.time_step - time);
    };
    if (at(k) < at(best)) best = k;
  }
  return best;
}

DemFrame read_engine_frame(const EngineDump& d, const Study& study, std::size_t index) {
  DemFrame frame = read_step(d, study, index);
  // What left: the engine drops a particle that leaves its box; the first dump had them all.
  if (index > 0) {
    const DemFrame first = read_step(d, study, 0);
    const std::size_t n0 = first.dimension == 3 ? first.particles_3d.size() : first.particles.size();
    const std::size_t n = frame.dimension == 3 ? frame.particles_3d.size() : frame.particles.size();
    frame.particles_departed = static_cast<long>(n0) - static_cast<long>(n);
    frame.mass_departed = std::max(0.0, total_mass(first) - total_mass(frame));
  }
  return frame;
}

}  // namespace diefill::compare
