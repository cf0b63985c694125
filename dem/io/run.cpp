#include "dem/io/run.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "dem/io/checkpoint.hpp"
#include "dem/io/frame.hpp"
#include "dem/io/history.hpp"
#include "dem/io/outflow.hpp"
#include "dem/io/progress.hpp"
#include "dem/io/resources.hpp"
#include "dem/io/wall_output.hpp"
#include "dem/io/wall_vtk.hpp"
#include "dem/measure.hpp"
#include "dem/simulation.hpp"
#include "geometry/study_file.hpp"
#include "io/atomic_write.hpp"
#include "io/output_folder.hpp"
#include "io/stop_request.hpp"

namespace diefill::dem {

namespace {

// The equilibrium measures of the last check, for summary.json: how far from
// static a run was where it ended (at a time or cycle limit too). Null before
// the first check.
nlohmann::json balance_json(const Balance& b) {
  if (b.cycle < 0) return nullptr;
  return {{"cycle", b.cycle},
          {"force_ratio", b.force_ratio},
          {"max_force_ratio", b.max_force_ratio},
          {"kinetic_ratio", b.kinetic_ratio},
          {"weight_tested", b.weight_tested},
          {"weight_ratio", b.weight_ratio},
          {"weight_held", b.weight_held}};
}

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// A DEM output of a version before io::OutputFolder's mark.
bool holds_dem_output(const std::filesystem::path& dir) {
  return std::filesystem::exists(dir / "summary.json") || std::filesystem::exists(dir / "checkpoint.h5");
}

// Keys a resumed run may change: they do not alter the run up to the checkpoint
// nor what it has written (what the CFD and the comparison do, the replicates,
// how often it checkpoints). The frames, measurements and histories it writes
// stay as they began; anything else (the die, the powder, the seed, the time
// step) would make a run no uninterrupted run could give.
bool may_change_on_resume(const std::string& key) {
  // The initial state's path: its bytes are pinned by powder.fill.from_digest, which may not change.
  if (key == "powder.fill.from") return true;
  // study.name: a label (the file's name when the study sets none), so a renamed study file still resumes.
  for (const char* prefix : {"study.name", "study.description", "dem.output.checkpoint_interval", "dem.output.checkpoint_wall_seconds",
                             "dem.replicates", "cfd.", "compare.", "metrics."}) {
    if (key.rfind(prefix, 0) == 0) return true;
  }
  return false;
}

// Whether a change of an end limit lets the run go on as an uninterrupted run of
// the new study would have: a time or cycle limit past the checkpoint (or none),
// the equilibrium stop switched off, its thresholds once it is off.
bool end_change_keeps_the_run(const KeyChange& c, const Study& study, double time, long cycle) {
  const DemEnd& end = study.dem.end;
  if (c.key == "dem.end.time") return end.time <= 0.0 || end.time > time;
  if (c.key == "dem.end.cycles") return end.cycles <= 0 || end.cycles > cycle;
  if (c.key == "dem.end.equilibrium") return !end.equilibrium;
  return c.key.rfind("dem.end.", 0) == 0 && !end.equilibrium;
}

// Throws, naming each key, unless `study` differs from the checkpoint's (at
// `time`, `cycle`) only in changes that keep the run so far.
void refuse_another_trajectory(const std::filesystem::path& dir, const std::string& checkpoint_resolved,
                               const Study& study, double time, long cycle) {
  if (checkpoint_resolved.empty()) {  // a checkpoint of a version that kept only the text
    throw std::runtime_error("the checkpoint in " + dir.string() + " belongs to another version of study " + study.name +
                             " (its text or --set overrides differ); run without --resume to start afresh.");
  }
  std::vector<std::string> refused;
  for (const KeyChange& c : study_changes(checkpoint_resolved, to_toml(study))) {
    if (!may_change_on_resume(c.key) && !end_change_keeps_the_run(c, study, time, cycle)) {
      refused.push_back(fmt::format("{}: {} in the checkpoint, {} now", c.key, c.before, c.after));
    }
  }
  if (refused.empty()) return;
  throw std::runtime_error(fmt::format(
      "cannot resume from the checkpoint in {} (t = {:.6g} s, cycle {}): {} would change the run or its outputs so far "
      "({}). On --resume a time or cycle limit may move past the checkpoint and the equilibrium stop may be switched "
      "off; cfd, compare, metrics, dem.replicates, the checkpoint intervals, the name and the description may change. Run "
      "without --resume to start afresh.", dir.string(), time, cycle,
      refused.size() == 1 ? "a key" : fmt::format("{} keys", refused.size()), fmt::join(refused, "; ")));
}

// When the gate opens: the latest time a wall set vanishes; 0 when none does.
double opening_time(const Study& study) {
  double t = 0.0;
  for (const WallSet& w : study.dem.walls) {
    if (std::isfinite(w.vanish)) t = std::max(t, w.vanish);
  }
  return t;
}

// summary.json's discharge block: the open edges as one outlet, its width, the
// steady rate (dem/io/outflow.hpp) and the bulk density of the bed at the opening.
template <int dim>
nlohmann::json discharge_json(const Study& study, const Simulation<dim>& sim, double bulk_solid_fraction) {
  nlohmann::json edges = nlohmann::json::array();
  double width = 0.0;
  for (const EdgeOutflow& e : outflow_by_edge(study.die.outline, sim.departures())) {
    edges.push_back(e.edge);
    width += e.length;
  }
  double remaining = 0.0;
  for (const double m : sim.particles().mass) remaining += m;
  const SteadyDischarge s = steady_discharge(sim.departures(), remaining);
  nlohmann::json json{{"edges", edges},
                      {"width", width},
                      {"opening_time", opening_time(study)},
                      {"gravity", sim.settings().gravity.norm()},
                      {"particles_in_window", s.particles_in_window}};
  if (s.particles_in_window > 0) {
    json["window_start"] = s.window_start;
    json["window_end"] = s.window_end;
    json["mass_in_window"] = s.mass_in_window;
    json["mean_diameter"] = s.mean_diameter;
  }
  if (s.has_rate) {
    json["rate"] = s.rate;
    json["rate_standard_error"] = s.rate_standard_error;
    json["block_rate_standard_error"] = s.block_rate_standard_error;
    json["block_rates"] = s.block_rates;
    json["trend_relative_change"] = s.trend_relative_change;
    if (std::isfinite(s.trend_t)) json["trend_t"] = s.trend_t;
    json["trend_p"] = s.trend_p;
    json["steady"] = s.steady;
  } else {
    json["no_rate_because"] = fmt::format("{} departures in the steady window; the rate needs {}",
                                          s.particles_in_window, SteadyWindowRule{}.min_departures);
  }
  std::vector<geometry::Vec2> centres;
  for (const auto& x : sim.particles().position) centres.emplace_back(x.x(), x.y());
  const Clogging c =
      clogging(sim.departures(), s, sim.time(), sim.end_reason() == EndReason::equilibrium,
               particles_above_opening(study.die.outline, centres, sim.settings().gravity.template head<2>()));
  json["clogged"] = c.clogged;
  json["quiet_time"] = c.quiet_time;
  json["clog_quiet_time"] = c.quiet_needed;
  json["particles_above_opening"] = c.particles_above_opening;
  if (bulk_solid_fraction >= 0.0) {
    json["bulk_region"] = study.metrics.bulk_region;
    json["bulk_solid_fraction"] = bulk_solid_fraction;
    json["bulk_density"] = bulk_solid_fraction * study.powder.density;
  }
  return json;
}

// Whether the file the run started from (powder.fill.from) holds other bytes
// now than when the checkpoint's run began: the study's text may be the same.
bool initial_state_changed(const std::string& checkpoint_resolved, const Study& study) {
  if (checkpoint_resolved.empty()) return false;
  for (const KeyChange& c : study_changes(checkpoint_resolved, to_toml(study))) {
    if (c.key == "powder.fill.from_digest") return true;
  }
  return false;
}

bool end_limits_changed(const std::string& checkpoint_resolved, const Study& study) {
  for (const KeyChange& c : study_changes(checkpoint_resolved, to_toml(study))) {
    if (c.key.rfind("dem.end.", 0) == 0) return true;
  }
  return false;
}

// Clears what a run of ours left in the folder this run holds (io::OutputFolder).
void prepare_output(const std::filesystem::path& dir, bool resume) {
  std::error_code ec;
  // A killed run may leave temporaries (never a half-written file under a final name).
  for (const auto& sub : {dir, dir / "frames", dir / "vtk"}) {
    if (!std::filesystem::is_directory(sub, ec)) continue;
    for (const auto& entry : std::filesystem::directory_iterator(sub, ec)) {
      if (entry.path().filename().string().find(".tmp.") != std::string::npos) std::filesystem::remove(entry.path(), ec);
    }
  }
  if (!resume) {
    // A fresh run replaces a previous run's output rather than mixing with it.
    for (const char* stale : {"frames", "vtk"}) std::filesystem::remove_all(dir / stale, ec);
    for (const char* stale : {"checkpoint.h5", "checkpoint.previous.h5", "summary.json", "history.h5",
                              "measurements.csv", "regions.csv", "wall_forces.csv", "outflow.csv", "fill_metrics.json",
                              "density_map.csv"}) {
      std::filesystem::remove(dir / stale, ec);
    }
  }
}

// The run for disks (dim 2) or spheres (dim 3).
template <int dim>
RunSummary run_dem(const Study& study, const RunOptions& options) {
  const auto& dir = options.out_dir;
  Simulation<dim> sim(study);
  Checkpoint<dim> book;  // output bookkeeping, saved with every checkpoint
  book.study_text = study.text;
  book.study_resolved = to_toml(study);
  book.next_checkpoint_time = study.dem.output.checkpoint_interval;
  if (options.resume) {
    book = read_checkpoint<dim>(dir);
    if (std::holds_alternative<HertzMindlinMaterials>(study.powder.contact_law) &&
        book.hertz_shear_history != "displacement") {
      throw std::runtime_error(
          "cannot resume from the checkpoint in " + dir.string() +
          ": it was written by an earlier version, whose hertz_mindlin contacts kept their shear history as a force "
          "(now a displacement, as LIGGGHTS): run without --resume.");
    }
    book.hertz_shear_history = "displacement";
    if (book.study_text != study.text || initial_state_changed(book.study_resolved, study)) {
      refuse_another_trajectory(dir, book.study_resolved, study, book.state.time, book.state.cycle);
    }
    const bool ends_moved = book.study_text != study.text && end_limits_changed(book.study_resolved, study);
    book.study_text = study.text;  // the next resume compares with this version
    book.study_resolved = to_toml(study);
    try {
      sim.restore(book.state);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error("cannot resume from the checkpoint in " + dir.string() + ": " + e.what());
    }
    // The end limits moved (--extend-to): a finished run goes on if they allow it.
    // Unchanged, a finished run stays finished: resuming it adds nothing.
    if (ends_moved) sim.reconsider_end();
  }
  sim.set_threads(options.threads);
  // Samples at the checkpoint's own cycle are taken again in the pass below.
  ParticleHistory<dim> history = options.resume && std::filesystem::exists(dir / "history.h5")
                                     ? ParticleHistory<dim>::read(dir / "history.h5", sim.cycle())
                                     : ParticleHistory<dim>(study.history_ids());
  WallForceLog<dim> wall_forces(study, sim.walls());
  if (options.resume) wall_forces.resume(dir / "wall_forces.csv", sim.cycle());

  const auto start = Clock::now();
  auto last_checkpoint = start;
  const double wall_before = book.wall_seconds;
  auto save_checkpoint = [&] {
    if (!history.empty()) history.write(dir / "history.h5");  // before the checkpoint that refers to it
    wall_forces.write(dir / "wall_forces.csv");
    write_outflow_csv(dir, sim.departures());
    book.state = sim.snapshot();
    book.wall_seconds = wall_before + seconds_since(start);
    write_checkpoint(dir, book);
  };
  auto write_frame = [&] {
    FrameInfo info{book.next_frame, sim.time(), sim.cycle(), sim.dt(), sim.kinetic_energy(),
                   to_string(sim.end_reason()), outflow_by_edge(study.die.outline, sim.departures())};
    const auto contacts = sim.contacts();
    book.frame_times.push_back(sim.time());
    const FrameMeasurements<dim> measured = measure_frame(study, sim.particles(), contacts);
    write_frame_hdf5(dir, study, info, sim.particles(), contacts, measured);
    if (sim.end_reason() != EndReason::running) write_measurement_csvs(dir, info, measured);
    if (study.dem.output.vtk) {
      write_frame_vtk(dir, info, sim.particles(), contacts, book.frame_times);
      write_walls_vtk(dir, info.index, study, sim.walls(), book.frame_times);
    }
    ++book.next_frame;
    book.last_frame_cycle = sim.cycle();
  };

  // SIGINT or SIGTERM: a checkpoint, then the run ends as interrupted.
  const io::StopRequests stop_requests;

  Progress progress(study, options.quiet);
  progress.start_at(sim.time(), sim.cycle());
  const double frame_interval = study.dem.output.frame_interval;
  // Frames are due every frame_interval. A finished run's last frame may lie between
  // those times (at its end); extended, its series goes on at the interval, that
  // frame one more in it.
  long off_interval = 0;
  for (size_t k = 0; k < book.frame_times.size(); ++k) {
    const double due = (static_cast<double>(k) - static_cast<double>(off_interval)) * frame_interval;
    if (book.frame_times[k] < due * (1.0 - 1e-12)) ++off_interval;
  }
  // The bed's bulk density, once, at the first pass at or after the gate's opening.
  const Region* bulk_region = study.region(study.metrics.bulk_region);
  const double opens_at = opening_time(study);
  auto measure_bulk = [&] {
    if (!bulk_region || book.bulk_solid_fraction >= 0.0 || sim.time() < opens_at) return;
    if constexpr (dim == 2) {
      book.bulk_solid_fraction = measure_region(bulk_region->box, sim.particles()).solid_fraction;
    } else {
      book.bulk_solid_fraction = measure_region(bulk_region->box, sim.particles(), study.die.depth).solid_fraction;
    }
  };
  RunSummary summary;
  double particle_steps = 0.0;  // of this run: the count falls as particles leave
  // The order inside one pass (frame, end, checkpoint, step) is the same in a
  // fresh and a resumed run, so both take the same steps.
  while (true) {
    measure_bulk();
    if (!history.empty() && sim.cycle() % study.dem.history.interval == 0) {
      history.sample(sim.time(), sim.cycle(), sim.particles(), sim.contacts());
    }
    if (sim.cycle() % study.dem.output.wall_force_interval == 0) wall_forces.sample(sim);
    if (sim.time() >= static_cast<double>(book.next_frame - off_interval) * frame_interval * (1.0 - 1e-12)) write_frame();
    if (sim.end_reason() != EndReason::running) break;
    // A checkpoint every checkpoint_interval of simulated time, and at least every
    // checkpoint_wall_seconds of run time: neither changes the trajectory.
    const bool due_by_time = sim.time() >= book.next_checkpoint_time;
    if (due_by_time || seconds_since(last_checkpoint) >= study.dem.output.checkpoint_wall_seconds) {
      if (due_by_time) book.next_checkpoint_time += study.dem.output.checkpoint_interval;
      save_checkpoint();
      last_checkpoint = Clock::now();
    }
    if (io::stop_requested() != 0) {
      save_checkpoint();
      summary.interrupted = true;
      break;
    }
    particle_steps += static_cast<double>(sim.particles().size());
    try {
      sim.step();
    } catch (const std::runtime_error&) {
      write_outflow_csv(dir, sim.departures());  // what left before the fault, also since the last checkpoint
      throw;
    }
    progress.update(sim, seconds_since(start), particle_steps);
  }
  progress.update(sim, seconds_since(start), particle_steps, true);
  progress.finish();

  if (!summary.interrupted) {
    // The final state is always a frame, once: resuming a finished run adds none.
    if (book.last_frame_cycle != sim.cycle()) write_frame();
    save_checkpoint();
    write_fill_metrics(dir, study, sim);
  }
  summary.particles = sim.particles().size();
  summary.departed = sim.departures().size();
  for (const Departure& d : sim.departures()) summary.mass_departed += d.mass;
  summary.cycles = sim.cycle();
  summary.time = sim.time();
  summary.end_reason = summary.interrupted ? "interrupted" : to_string(sim.end_reason());
  summary.frames = book.next_frame;
  summary.wall_seconds = seconds_since(start);
  summary.particle_steps_per_second =
      summary.wall_seconds > 0 ? particle_steps / summary.wall_seconds : 0.0;
  if (!summary.interrupted) {
    nlohmann::json outflow = nlohmann::json::array();
    for (const EdgeOutflow& e : outflow_by_edge(study.die.outline, sim.departures())) {
      outflow.push_back({{"edge", e.edge}, {"length", e.length}, {"count", e.count}, {"mass", e.mass}});
    }
    nlohmann::json json{{"study", study.name},
                              {"dimension", dim},
                              {"particles", summary.particles},
                              {"particles_departed", summary.departed},
                              {"mass_departed", summary.mass_departed},
                              {"outflow", outflow},
                              {"cycles", summary.cycles},
                              {"time", summary.time},
                              {"end_reason", summary.end_reason},
                              {"frames", summary.frames},
                              {"wall_seconds_total", wall_before + summary.wall_seconds},
                              {"particle_steps_per_second", summary.particle_steps_per_second},
                              {"resumed", options.resume},
                              {"balance", balance_json(sim.balance())}};
    // A discharge only where something left (an open-topped die that kept its powder has none).
    if (!outflow.empty() && !sim.departures().empty()) json["discharge"] = discharge_json(study, sim, book.bulk_solid_fraction);
    io::write_file_atomically(dir / "summary.json", json.dump(2) + "\n");
  }
  return summary;
}

}  // namespace

RunSummary run_study(const Study& study, const RunOptions& options) {
  check_resources(study, options.out_dir);  // before anything is allocated or written
  // Held to the end of the run: no other run writes into this folder meanwhile.
  const io::OutputFolder folder(options.out_dir, io::this_command(), holds_dem_output);
  prepare_output(options.out_dir, options.resume);
  return study.die.is_3d() ? run_dem<3>(study, options) : run_dem<2>(study, options);
}

}  // namespace diefill::dem
