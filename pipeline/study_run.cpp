// A whole study's stages: the calibration, the DEM and its replicates, each
// CFD model and its comparison (side by side, at most `jobs` at once), the
// sensitivity variants, the plots and the report (study_run.hpp).
#include "pipeline/study_run.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <chrono>
#include <future>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "calibrate/calibration.hpp"
#include "cfd_cases/runner.hpp"
#include "compare/dem_source.hpp"
#include "compare/replicates.hpp"
#include "compare/run.hpp"
#include "compare/sensitivity.hpp"
#include "dem/generation.hpp"
#include "dem/io/run.hpp"
#include "geometry/study_file.hpp"
#include "io/atomic_write.hpp"
#include "io/output_folder.hpp"
#include "io/stop_request.hpp"
#include "io/study_layout.hpp"
#include "pipeline/shell.hpp"
#include "pipeline/stages.hpp"

namespace diefill::pipeline {

namespace fs = std::filesystem;

// As many stages at once as the cores hold, each taking --threads or --np of them.
int default_stage_jobs(int threads, int processors) {
  const int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  return std::max(1, cores / std::max(threads, processors));
}

namespace {

// A study's outputs, or those of diefill dem, cfd or calibrate run on it alone (before io::OutputFolder's mark).
bool holds_study_output(const fs::path& dir) {
  for (const char* part : {"study.toml", ".stages", "calibrate", "dem", "cfd", "compare"}) {
    if (fs::exists(dir / part)) return true;
  }
  return false;
}

// What an interrupted stage leaves: no mark, so the same command runs it again.
std::string interrupted_stage(const std::string& stage) {
  return fmt::format("interrupted during stage {}; it is not marked done: run the same command again to run it "
                     "and those after it.", stage);
}

// The script's exit status; an interrupted script (run_script) is the study's interruption.
int run_stage_script(const std::string& command, const std::string& stage) {
  const ScriptResult result = run_script(command);
  if (result.interrupted) throw Interrupted(interrupted_stage(stage));
  return result.exit;
}

std::string quoted(const fs::path& p) { return shell_word(p.string()); }

// The CFD cases have the die's outline only: no wall sets (a feed shoe, a gate)
// and no moving die. For such a study the CFD and compare stages run only when
// the study says where the CFD powder starts (cfd.fill_region: the shoe's powder
// column at rest over the die opening, docs/cfd-models.md "Feed shoe"); else
// they are skipped, saying so.
std::vector<std::string> cfd_models_to_run(const Study& study) {
  std::vector<std::string> moving;
  for (const WallSet& set : study.dem.walls) moving.push_back("dem.walls." + set.name);
  if (study.die.motion.moves()) moving.push_back("die.motion");
  if (moving.empty()) return study.cfd.models;
  const std::string what = fmt::format("{}", fmt::join(moving, ", "));
  if (study.cfd.fill_region) {
    fmt::print("== note: the CFD cases have none of the DEM's {}: they fill the die from cfd.fill_region at rest "
               "(the powder column over the opening), and compare sets that fill against the DEM's.\n",
               what);
    return study.cfd.models;
  }
  for (const std::string& model : study.cfd.models) {
    fmt::print("== cfd-{0}, compare-{0}: skipped: the study has walls the CFD cases cannot have ({1}; the CFD mesh is "
               "the die's fixed outline). To compare the fill of the shoe's powder column at rest over the die opening "
               "instead, give the column: --set 'cfd.fill_region={{min = [X0, Y0], max = [X1, Y1]}}' "
               "(docs/cfd-models.md, \"Feed shoe\").\n",
               model, what);
  }
  return {};
}

}  // namespace

void run_study(const Study& loaded, const StudyRunOptions& options) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const fs::path& data = options.data_dir;
  const io::StudyLayout out(options.out.empty() ? default_output_dir(loaded) : options.out);
  // An engine's dumps as the DEM result: refused here, before anything runs, if they are not this study's.
  const compare::DemSource dem_source = options.dem_from.empty() ? compare::DemSource{.kind = compare::DemSource::Kind::diefill, .dir = out.dem()}
                                                                 : compare::parse_dem_from(options.dem_from);
  compare::check_source(dem_source, loaded);
  // Held to the end: a second study into the same folder is refused while this one runs.
  const io::OutputFolder folder(out.root(), io::this_command(), holds_study_output);
  // The continuum models' constants the study leaves unset, measured on its
  // powder (cached in STUDY_DIR/calibrate/ for as long as the powder is the same).
  fmt::print("== calibrate\n");
  const auto calibrate_start = Clock::now();
  bool calibration_ran = false;
  const Study study = calibrate::apply_calibration(
      loaded, calibrate::calibration_for(loaded, {options.threads, options.quiet, {}, out.root()}, &calibration_ran));
  const double calibrate_seconds = std::chrono::duration<double>(Clock::now() - calibrate_start).count();
  if (!calibration_ran) fmt::print("== calibrate: up to date, skipped\n");
  // From here SIGINT and SIGTERM ask every stage to stop (a DEM writes its
  // checkpoint, a CFD solver is stopped), and the study ends with exit 130.
  const io::StopRequests stop_requests;
  const std::string resolved = to_toml(study);
  fs::create_directories(out.plots());
  io::write_file_atomically(out.resolved_study(), resolved);
  // A stage's inputs: the resolved study and the program that runs it (a rebuilt
  // diefill reruns every stage).
  std::error_code ec;
  const auto built = fs::last_write_time("/proc/self/exe", ec).time_since_epoch().count();
  const int jobs = options.jobs > 0 ? options.jobs : default_stage_jobs(options.threads, options.processors);
  const fs::path scripts = data / "scripts";
  const fs::path report = data / "report";
  std::vector<std::string> order{"dem"};  // study.json lists the stages in this order

  // What the stages share, all made before the stages start: each lives longer than the
  // StageRunner, whose end waits for every stage's thread.
  const std::vector<compare::ReplicateRun> replicates =
      dem_source.is_engine() ? std::vector<compare::ReplicateRun>{} : compare::dem_replicates(study, out);
  if (!replicates.empty()) order.push_back("dem-replicates");
  const std::vector<std::string> cfd_models = cfd_models_to_run(study);
  const std::vector<compare::SensitivityVariant> variants =
      options.sensitivity ? compare::sensitivity_variants(study) : std::vector<compare::SensitivityVariant>{};
  std::promise<bool> dem_promise;  // whether the DEM ran (its comparisons then run again)
  std::shared_future<bool> dem_ran = dem_promise.get_future().share();
  // The comparisons read HDF5 files, and the serial HDF5 library is for one thread at a time.
  std::mutex hdf5;
  const bool side_by_side = jobs > 1;
  // A CFD case written and run; beside other stages its progress comes as whole lines now and then.
  auto run_cfd_case = [&](StageRunner& stages, const Study& s, const std::string& model, const fs::path& dir,
                          const std::string& stage) {
    const io::OutputFolder case_folder(dir, io::this_command(), cfd::is_case_folder);
    const cfd::CaseInfo info = cfd::write_case(s, model, dir, {options.processors, dem::generated_solid_area(study)});
    cfd::RunOptions run;
    run.quiet = options.quiet;
    if (side_by_side) {
      run.on_progress = [&stages, stage, last = Clock::time_point{}](const std::string& line) mutable {
        if (Clock::now() - last < std::chrono::seconds(30)) return;
        last = Clock::now();
        stages.say(fmt::format("   [{}] {}", stage, line));
      };
    }
    try {
      return cfd::run_case(info, run);
    } catch (const cfd::CfdInterrupted&) {
      throw Interrupted(interrupted_stage(stage));
    }
  };
  StageRunner stages(StageMarks(out.stage_marks(), std::to_string(std::hash<std::string>{}(resolved)) + "-" +
                                                     std::to_string(built)),
                     jobs, options.force);
  // The DEM, then its replicates (other seeds, dem.replicates) for the spread of its metrics.
  stages.start([&, promise = &dem_promise] {
    try {
      if (dem_source.is_engine()) {
        // The dumps stand for the DEM stage: checked again (they may have changed since), and the
        // comparisons always run again on them.
        stages.run("dem", true, [&] {
          const compare::DemFrame last = compare::read_source_frame(dem_source, study);
          stages.say(fmt::format("DEM: {} dumps from {}: {} particles at t = {:.4g} s (diefill dem not run)",
                                 dem_source.engine_title(), dem_source.dir.string(),
                                 last.dimension == 3 ? last.particles_3d.size() : last.particles.size(), last.time));
        });
        promise->set_value(true);
        return;
      }
      bool ran = stages.run("dem", false, [&] {
        dem::RunOptions run;
        run.out_dir = out.dem();
        run.quiet = options.quiet;
        run.threads = options.threads;
        const auto s = dem::run_study(study, run);
        if (s.interrupted) throw Interrupted(interrupted_stage("dem"));
        stages.say(fmt::format("DEM: {} particles, {} cycles, t = {:.4g} s, {}; {:.1f} s", s.particles,
                               s.cycles, s.time, s.end_reason, s.wall_seconds));
      });
      if (!replicates.empty()) {
        ran = stages.run("dem-replicates", ran, [&] {
          fs::remove_all(out.dem_replicates());
          for (const compare::ReplicateRun& replicate : replicates) {
            dem::RunOptions run;
            run.out_dir = replicate.dir;
            run.quiet = options.quiet;
            run.threads = options.threads;
            const auto s = dem::run_study(compare::with_seed(study, replicate.seed), run);
            if (s.interrupted) throw Interrupted(interrupted_stage("dem-replicates"));
            stages.say(fmt::format("DEM seed {}: {} particles, t = {:.4g} s, {}; {:.1f} s", replicate.seed,
                                   s.particles, s.time, s.end_reason, s.wall_seconds));
          }
        }) || ran;
      }
      promise->set_value(ran);
    } catch (...) {
      promise->set_exception(std::current_exception());
      throw;
    }
  });

  if (cfd_models.empty()) {
    for (const std::string& model : study.cfd.models) {
      for (const std::string& name : {"cfd-" + model, "compare-" + model}) {
        order.push_back(name);
        stages.record(name, "skipped: moving walls the CFD cannot have");
      }
    }
  }
  for (const std::string& model : cfd_models) {
    order.push_back("cfd-" + model);
    order.push_back("compare-" + model);
    stages.start([&, model] {
      const bool cfd_ran = stages.run("cfd-" + model, false, [&] {
        const cfd::RunSummary s = run_cfd_case(stages, study, model, out.cfd_case(model), "cfd-" + model);
        stages.say(fmt::format("CFD {}: t = {} s, {:.1f} s", model, s.last_time, s.wall_seconds));
      });
      const bool upstream_ran = dem_ran.get() || cfd_ran;  // the DEM's failure is this chain's too
      stages.run("compare-" + model, upstream_ran, [&] {
        compare::CompareOptions o;
        o.model = model;
        o.study_dir = out.root();
        o.dem = dem_source;
        compare::run_compare(study, o);
        stages.say(fmt::format("compare {}: {}", model, out.comparison(model).string()));
      }, &hdf5);
    });
  }
  // Each model again at half the cell size and half the time step, against the same DEM.
  for (const std::string& model : options.sensitivity ? cfd_models : std::vector<std::string>{}) {
    for (const compare::SensitivityVariant& variant : variants) {
      const std::string name = "sensitivity-" + model + "-" + variant.name;
      order.push_back(name);
      stages.start([&, model, variant, name] {
        const bool upstream_ran = dem_ran.get();
        stages.run(name, upstream_ran, [&] {
          const fs::path dir = out.sensitivity(model, variant.name);
          stages.say(fmt::format("{} {}: {}", model, variant.name, variant.description));
          run_cfd_case(stages, variant.study, model, dir / "case", name);
          const std::lock_guard<std::mutex> one_at_a_time(hdf5);
          compare::CompareOptions o;
          o.model = model;
          o.study_dir = out.root();
          o.cfd_case = dir / "case";
          o.out_dir = dir / "compare";
          o.dem = dem_source;
          compare::run_compare(variant.study, o);
          nlohmann::json record_variant{{"model", model}, {"variant", variant.name},
                                        {"description", variant.description}};
          io::write_file_atomically(dir / "variant.json", record_variant.dump(2) + "\n");
        });
      });
    }
  }
  stages.wait();

  // Plots and report are cheap: always redrawn.
  order.push_back("plots");
  stages.run("plots", true, [&] {
    const std::string py = "/usr/bin/python3 ";
    auto plot = [](const std::string& command) { return run_stage_script(command, "plots"); };
    int failures = plot(py + quoted(scripts / "plot_die.py") + " " + quoted(out.resolved_study()) + " -o " +
                              quoted(out.plots() / "die") + " >/dev/null");
    if (fs::exists(out.calibration() / "packing.csv") && fs::exists(out.calibration() / "repose.csv")) {
      failures += plot(py + quoted(scripts / "plot_calibration.py") + " " + quoted(out.calibration()) +
                             " -o " + quoted(out.plots() / "calibration.png") + " >/dev/null");
    }
    // Plots of DieFill's DEM folder: not of an engine's dumps (a DEM folder there is another run's).
    const bool own_dem = !dem_source.is_engine();
    if (own_dem) {
      failures += plot(py + quoted(scripts / "plot_dem_measurements.py") + " " + quoted(out.dem()) + " -o " +
                       quoted(out.plots()) + " >/dev/null");
    }
    // What left through the open edges, if anything did.
    if (own_dem && fs::exists(out.dem() / "outflow.csv")) {
      failures += plot(py + quoted(scripts / "plot_outflow.py") + " " + quoted(out.dem()) + " -o " +
                             quoted(out.plots()) + " >/dev/null");
    }
    // DEM snapshots at a few times, like the reference study's figures 19-25.
    std::vector<fs::path> frames;
    if (own_dem) {
      for (const auto& e : fs::directory_iterator(out.dem() / "frames")) frames.push_back(e.path());
    }
    std::sort(frames.begin(), frames.end());
    for (size_t k : {frames.size() / 4, frames.size() / 2, frames.size() - 1}) {
      if (frames.empty()) break;
      failures += plot(py + quoted(scripts / "plot_dem_snapshot.py") + " " + quoted(frames[k]) + " -o " +
                             quoted(out.plots() / fmt::format("dem_snapshot_{:06d}.png", k)) + " >/dev/null");
    }
    // Feed-shoe and vibration results (dem/fill_metrics.json): the density map and wall forces.
    if (own_dem && fs::exists(out.dem() / "fill_metrics.json") && fs::exists(out.dem() / "density_map.csv")) {
      failures += plot(py + quoted(scripts / "plot_feed_shoe.py") + " " + quoted(out.dem()) + " -o " +
                             quoted(out.plots()) + " >/dev/null");
    }
    for (const std::string& model : cfd_models) {
      const fs::path c = out.comparison(model);
      for (const char* script : {"plot_compare_fields.py", "plot_profiles.py", "plot_fill_history.py",
                                 "plot_cfd_snapshots.py"}) {
        failures += plot(py + quoted(scripts / script) + " " + quoted(c) + " -o " + quoted(out.plots()) +
                               " >/dev/null");
      }
    }
    failures += plot(py + quoted(scripts / "plot_animation.py") + (own_dem ? " " : " --cfd-only ") + quoted(out.root()) + " -o " +
                           quoted(out.plots()) + " >/dev/null");
    if (failures) throw std::runtime_error(fmt::format("{} plot script(s) failed; see their messages above.", failures));
  });
  nlohmann::json record{{"study", study.name}, {"jobs", jobs}, {"scripts", scripts.string()}};
  // Which DEM the report is of: DieFill's own run, or an engine's dumps (docs/compare.md, "--dem-from").
  record["dem_source"] = {{"engine", dem_source.engine_title()}, {"dir", dem_source.dir.string()}};
  record["stages"] = stages.records(order);
  record["stages"].insert(record["stages"].begin(),
                          calibration_ran
                              ? nlohmann::json{{"name", "calibrate"}, {"status", "ran"}, {"seconds", calibrate_seconds}}
                              : nlohmann::json{{"name", "calibrate"}, {"status", "skipped, up to date"}});
  record["total_seconds"] = std::chrono::duration<double>(Clock::now() - start).count();
  io::write_file_atomically(out.run_record(), record.dump(2) + "\n");
  stages.run("report", true, [&] {
    if (run_stage_script("/usr/bin/python3 " + quoted(report / "make_report.py") + " " + quoted(out.root()) + " >/dev/null", "report") != 0) {
      throw std::runtime_error("the report generator failed; see its message above.");
    }
  });
  fmt::print("\nStudy {} done in {:.1f} s. Report: {}\n", study.name,
             std::chrono::duration<double>(Clock::now() - start).count(), (out.report() / "index.html").string());
}

}  // namespace diefill::pipeline
