// diefill study STUDY: the whole study end to end. DEM, the CFD models the
// study names, the comparison for each, the plots and the report; a stage
// whose output is newer than its inputs (the same resolved study, no upstream
// stage run again) is skipped unless --force.

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "calibrate/calibration.hpp"
#include "cfd_cases/runner.hpp"
#include "cli/commands.hpp"
#include "dem/generation.hpp"
#include "compare/replicates.hpp"
#include "compare/run.hpp"
#include "compare/sensitivity.hpp"
#include "dem/io/run.hpp"
#include "io/atomic_write.hpp"
#include "io/output_folder.hpp"

namespace diefill::cli {

namespace {

namespace fs = std::filesystem;

struct StudyCommandOptions {
  StudyOptions study;
  bool force = false;
  bool quiet = false;
  bool sensitivity = false;
  int threads = 1;     // DEM solver threads (the result is the same for any count)
  int processors = 1;  // CFD processes (> 1: decomposed, mpirun)
};

// Marks a stage done for one version of the study; a later run with the same
// study and nothing upstream rerun skips it. A stage's mark is removed before
// it runs and written only once it has finished, so a stage interrupted at any
// point (SIGINT, SIGKILL, a failure) is never taken as done.
class Stages {
 public:
  Stages(fs::path dir, std::string fingerprint) : dir_(std::move(dir)), fingerprint_(std::move(fingerprint)) {
    fs::create_directories(dir_);
  }
  bool up_to_date(const std::string& name) const {
    std::ifstream in(dir_ / (name + ".done"));
    std::stringstream s;
    s << in.rdbuf();
    return in && s.str() == fingerprint_;
  }
  void started(const std::string& name) const { fs::remove(dir_ / (name + ".done")); }
  void done(const std::string& name) const { io::write_file_atomically(dir_ / (name + ".done"), fingerprint_); }

 private:
  fs::path dir_;
  std::string fingerprint_;
};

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

// The script's exit status. std::system ignores SIGINT in this process while the
// script runs, so a Ctrl-C stops only the script: taken here as the study's interruption.
int run_script(const std::string& command, const std::string& stage) {
  const int status = std::system(command.c_str());
  const bool interrupted = (WIFSIGNALED(status) && (WTERMSIG(status) == SIGINT || WTERMSIG(status) == SIGTERM)) ||
                           (WIFEXITED(status) && WEXITSTATUS(status) == 130);
  if (interrupted) throw Interrupted(interrupted_stage(stage));
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1;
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

Command add_study_command(CLI::App& app) {
  auto options = std::make_shared<StudyCommandOptions>();
  CLI::App* sub = app.add_subcommand("study", "Run a whole study: DEM, CFD models, comparison, plots and the report");
  options->study.add_to(*sub);
  sub->add_flag("--force", options->force, "Run every stage, even those whose output is up to date");
  sub->add_flag("--quiet", options->quiet, "No progress lines");
  sub->add_option("--threads", options->threads,
                  "Threads for the DEM runs (calibration, the study's run, its replicates); the result is the same "
                  "for any count")
      ->check(whole_count(1024))
      ->capture_default_str();
  sub->add_option("--np", options->processors, "Processes for each CFD case: > 1 decomposes it and runs the solver with mpirun")
      ->check(whole_count(1024))
      ->capture_default_str();
  sub->add_flag("--sensitivity", options->sensitivity,
                "Also run each CFD model with half the cell size and with half the time step, and compare each with "
                "the DEM (out/STUDY/sensitivity/; the report says how far each metric moved)");
  return {sub, [options] {
            using Clock = std::chrono::steady_clock;
            const auto start = Clock::now();
            const Study loaded = options->study.load();
            // Held to the end: a second study of the same name is refused while this one runs.
            const io::OutputFolder folder(fs::path("out") / loaded.name, io::this_command(), holds_study_output);
            // The continuum models' constants the study leaves unset, measured on its
            // powder (cached in out/STUDY/calibrate/ for as long as the powder is the same).
            fmt::print("== calibrate\n");
            const auto calibrate_start = Clock::now();
            bool calibration_ran = false;
            const Study study = calibrate::apply_calibration(loaded, calibrate::calibration_for(loaded, {options->threads, options->quiet, {}}, &calibration_ran));
            const double calibrate_seconds = std::chrono::duration<double>(Clock::now() - calibrate_start).count();
            if (!calibration_ran) fmt::print("== calibrate: up to date, skipped\n");
            const fs::path out = fs::path("out") / study.name;
            const std::string resolved = to_toml(study);
            fs::create_directories(out / "plots");
            io::write_file_atomically(out / "study.toml", resolved);
            // A stage's inputs: the resolved study and the program that runs it (a rebuilt
            // diefill reruns every stage).
            std::error_code ec;
            const auto built = fs::last_write_time("/proc/self/exe", ec).time_since_epoch().count();
            const Stages stages(out / ".stages", std::to_string(std::hash<std::string>{}(resolved)) + "-" + std::to_string(built));
            const fs::path scripts = fs::path(DIEFILL_SOURCE_DIR) / "scripts";
            const fs::path report = fs::path(DIEFILL_SOURCE_DIR) / "report";

            nlohmann::json record{{"study", study.name}, {"stages", nlohmann::json::array()}};
            record["stages"].push_back(calibration_ran ? nlohmann::json{{"name", "calibrate"}, {"status", "ran"}, {"seconds", calibrate_seconds}}
                                                       : nlohmann::json{{"name", "calibrate"}, {"status", "skipped, up to date"}});
            bool upstream_ran = options->force;
            // Runs a stage unless it is up to date; `always_after_upstream`: a downstream stage.
            auto stage = [&](const std::string& name, const std::function<void()>& body) {
              if (!upstream_ran && stages.up_to_date(name)) {
                fmt::print("== {}: up to date, skipped (--force runs it)\n", name);
                record["stages"].push_back({{"name", name}, {"status", "skipped, up to date"}});
                return;
              }
              fmt::print("== {}\n", name);
              std::fflush(stdout);
              stages.started(name);
              const auto t0 = Clock::now();
              body();
              const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
              stages.done(name);
              upstream_ran = true;
              record["stages"].push_back({{"name", name}, {"status", "ran"}, {"seconds", seconds}});
            };

            stage("dem", [&] {
              dem::RunOptions run;
              run.out_dir = out / "dem";
              run.quiet = options->quiet;
              run.threads = options->threads;
              const auto s = dem::run_study(study, run);
              if (s.interrupted) throw Interrupted(interrupted_stage("dem"));
              fmt::print("DEM: {} particles, {} cycles, t = {:.4g} s, {}; {:.1f} s\n", s.particles, s.cycles, s.time,
                         s.end_reason, s.wall_seconds);
            });
            // The DEM again with other seeds (dem.replicates), for the spread of its metrics.
            const std::vector<compare::ReplicateRun> replicates = compare::dem_replicates(study, out);
            if (!replicates.empty()) {
              stage("dem-replicates", [&] {
                fs::remove_all(out / "dem-replicates");
                for (const compare::ReplicateRun& replicate : replicates) {
                  dem::RunOptions run;
                  run.out_dir = replicate.dir;
                  run.quiet = options->quiet;
                  run.threads = options->threads;
                  const auto s = dem::run_study(compare::with_seed(study, replicate.seed), run);
                  if (s.interrupted) throw Interrupted(interrupted_stage("dem-replicates"));
                  fmt::print("DEM seed {}: {} particles, t = {:.4g} s, {}; {:.1f} s\n", replicate.seed, s.particles,
                             s.time, s.end_reason, s.wall_seconds);
                }
              });
            }
            const bool dem_ran = upstream_ran;
            const std::vector<std::string> cfd_models = cfd_models_to_run(study);
            if (cfd_models.empty()) {
              for (const std::string& model : study.cfd.models) {
                for (const std::string& name : {"cfd-" + model, "compare-" + model}) {
                  record["stages"].push_back({{"name", name}, {"status", "skipped: moving walls the CFD cannot have"}});
                }
              }
            }
            for (const std::string& model : cfd_models) {
              upstream_ran = options->force;  // CFD models do not depend on DEM
              stage("cfd-" + model, [&] {
                const io::OutputFolder case_folder(out / "cfd" / model, io::this_command(), cfd::is_case_folder);
                const cfd::CaseInfo info = cfd::write_case(study, model, out / "cfd" / model, {options->processors, dem::generated_solid_area(study)});
                cfd::RunOptions run;
                run.quiet = options->quiet;
                const cfd::RunSummary s = cfd::run_case(info, run);
                fmt::print("CFD {}: t = {} s, {:.1f} s\n", model, s.last_time, s.wall_seconds);
              });
              upstream_ran = upstream_ran || dem_ran;
              stage("compare-" + model, [&] {
                compare::CompareOptions o;
                o.model = model;
                compare::run_compare(study, o);
                fmt::print("compare {}: {}\n", model, (out / "compare" / model).string());
              });
            }
            // Each model again at half the cell size and half the time step, against the same DEM.
            for (const std::string& model : options->sensitivity ? cfd_models : std::vector<std::string>{}) {
              for (const compare::SensitivityVariant& variant : compare::sensitivity_variants(study)) {
                upstream_ran = options->force || dem_ran;
                stage("sensitivity-" + model + "-" + variant.name, [&] {
                  const fs::path dir = compare::sensitivity_dir(out, model, variant.name);
                  fmt::print("{} {}: {}\n", model, variant.name, variant.description);
                  const cfd::CaseInfo info = cfd::write_case(variant.study, model, dir / "case",
                                                             {options->processors, dem::generated_solid_area(study)});
                  cfd::RunOptions run;
                  run.quiet = options->quiet;
                  cfd::run_case(info, run);
                  compare::CompareOptions o;
                  o.model = model;
                  o.cfd_case = dir / "case";
                  o.out_dir = dir / "compare";
                  compare::run_compare(variant.study, o);
                  nlohmann::json record_variant{{"model", model}, {"variant", variant.name},
                                                {"description", variant.description}};
                  io::write_file_atomically(dir / "variant.json", record_variant.dump(2) + "\n");
                });
              }
            }
            upstream_ran = true;  // plots and report are cheap: always redrawn
            stage("plots", [&] {
              const std::string py = "/usr/bin/python3 ";
              auto plot = [](const std::string& command) { return run_script(command, "plots"); };
              int failures = plot(py + quoted(scripts / "plot_die.py") + " " + quoted(out / "study.toml") + " -o " +
                                        quoted(out / "plots" / "die") + " >/dev/null");
              if (fs::exists(out / "calibrate" / "packing.csv") && fs::exists(out / "calibrate" / "repose.csv")) {
                failures += plot(py + quoted(scripts / "plot_calibration.py") + " " + quoted(out / "calibrate") +
                                       " -o " + quoted(out / "plots" / "calibration.png") + " >/dev/null");
              }
              failures += plot(py + quoted(scripts / "plot_dem_measurements.py") + " " + quoted(out / "dem") +
                                     " -o " + quoted(out / "plots") + " >/dev/null");
              // DEM snapshots at a few times, like the reference study's figures 19-25.
              std::vector<fs::path> frames;
              for (const auto& e : fs::directory_iterator(out / "dem" / "frames")) frames.push_back(e.path());
              std::sort(frames.begin(), frames.end());
              for (size_t k : {frames.size() / 4, frames.size() / 2, frames.size() - 1}) {
                if (frames.empty()) break;
                failures += plot(py + quoted(scripts / "plot_dem_snapshot.py") + " " + quoted(frames[k]) + " -o " +
                                       quoted(out / "plots" / fmt::format("dem_snapshot_{:06d}.png", k)) + " >/dev/null");
              }
              // Feed-shoe and vibration results (dem/fill_metrics.json): the density map and wall forces.
              if (fs::exists(out / "dem" / "fill_metrics.json") && fs::exists(out / "dem" / "density_map.csv")) {
                failures += plot(py + quoted(scripts / "plot_feed_shoe.py") + " " + quoted(out / "dem") + " -o " +
                                       quoted(out / "plots") + " >/dev/null");
              }
              for (const std::string& model : cfd_models) {
                const fs::path c = out / "compare" / model;
                for (const char* script : {"plot_compare_fields.py", "plot_profiles.py", "plot_fill_history.py",
                                           "plot_cfd_snapshots.py"}) {
                  failures += plot(py + quoted(scripts / script) + " " + quoted(c) + " -o " + quoted(out / "plots") +
                                         " >/dev/null");
                }
              }
              failures += plot(py + quoted(scripts / "plot_animation.py") + " " + quoted(out) + " -o " +
                                     quoted(out / "plots") + " >/dev/null");
              if (failures) throw std::runtime_error(fmt::format("{} plot script(s) failed; see their messages above.", failures));
            });
            record["total_seconds"] = std::chrono::duration<double>(Clock::now() - start).count();
            io::write_file_atomically(out / "study.json", record.dump(2) + "\n");
            stage("report", [&] {
              if (run_script("/usr/bin/python3 " + quoted(report / "make_report.py") + " " + quoted(out) + " >/dev/null", "report") != 0) {
                throw std::runtime_error("the report generator failed; see its message above.");
              }
            });
            fmt::print("\nStudy {} done in {:.1f} s. Report: {}\n", study.name,
                       std::chrono::duration<double>(Clock::now() - start).count(), (out / "report" / "index.html").string());
            return 0;
          }};
}

}  // namespace diefill::cli
