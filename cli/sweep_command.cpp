// diefill sweep STUDY --set KEY=V1,V2,... [--set ...]: a parameter sweep. The
// Cartesian product of the value lists, each point a separate study run in its
// own folder (out/sweeps/STUDY/pNNN/) by a child process of this same diefill
// (`diefill dem` with --dem-only, else `diefill study`), N at a time. Every
// point is validated before anything runs. A point whose done marker holds
// its resolved study (and the same mode) is not run again; a failed or killed
// one is. Every point's metrics go into one table, sweep.csv, and the first
// swept key is plotted against a metric by scripts/plot_sweep.py, which also
// fits the fill-ratio law delta = (v_c / v)^n when the key is a speed.
// --emit-slurm writes the same sweep as a Slurm job array instead.
// The plan, the runs, the table and the Slurm script are pipeline/'s
// (sweep_plan, sweep_run, sweep_collect, slurm); this file parses and calls.

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <chrono>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "cli/data_dir.hpp"
#include "io/atomic_write.hpp"
#include "io/stop_request.hpp"
#include "pipeline/json_file.hpp"
#include "pipeline/process_pool.hpp"
#include "pipeline/shell.hpp"
#include "pipeline/slurm.hpp"
#include "pipeline/sweep_collect.hpp"
#include "pipeline/sweep_plan.hpp"
#include "pipeline/sweep_run.hpp"

namespace diefill::cli {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using Json = nlohmann::ordered_json;  // keys in the order written
using pipeline::PointStatus;
using pipeline::shell_word;
using pipeline::SweepPlan;
using pipeline::SweepPoint;

struct SweepOptions {
  std::string file;
  std::vector<std::string> assignments;
  std::string out;
  int jobs = 1;
  int threads = 1;
  bool dem_only = false;
  bool force = false;
  bool collect_only = false;
  bool no_plot = false;
  std::string point;  // run this one point only (a Slurm array task)
  std::string emit_slurm;
  std::string metric;
};

void prepare_folder(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  const fs::path probe = dir / ".write-test";
  try {
    if (ec) throw std::runtime_error(ec.message());
    io::write_file_atomically(probe, "");
  } catch (const std::exception& e) {
    throw std::runtime_error(
        fmt::format("cannot write the sweep folder {} ({}); give another with --out.", dir.string(), e.what()));
  }
  fs::remove(probe, ec);
}

// sweep.csv, the plot, sweep.json and the sweep's report page; returns false
// when the plot failed.
bool collect(const SweepPlan& s, const SweepOptions& o) {
  const pipeline::SweepTable table = pipeline::sweep_table(s);
  io::write_file_atomically(s.layout.metrics_table(), table.csv);
  Json record{{"study", s.name},
              {"study_file", s.study_file.string()},
              {"mode", pipeline::keyword(s.mode)},
              {"keys", Json::array()},
              {"sets", o.assignments},
              {"csv", s.layout.metrics_table().string()},
              {"points", table.points},
              {"done", table.done}};
  for (const pipeline::SweepAxis& a : s.axes) record["keys"].push_back({{"key", a.key}, {"values", a.values}});
  bool plotted = true;
  std::error_code ec;
  fs::remove(s.layout.fit(), ec);
  if (!o.no_plot && table.done > 0) {
    std::string command = "/usr/bin/python3 " + shell_word((data_dir() / "scripts" / "plot_sweep.py").string()) + " " +
                          shell_word(s.layout.metrics_table().string()) + " -o " + shell_word(s.layout.plots().string()) +
                          " --fit-json " + shell_word(s.layout.fit().string()) + " --title " + shell_word(s.name);
    if (!o.metric.empty()) command += " --metric " + shell_word(o.metric);
    std::fflush(stdout);
    plotted = pipeline::run_script(command).exit == 0;
    const Json fit = pipeline::read_json_file(s.layout.fit());
    if (fit.is_object()) record["plot"] = fit;
  }
  io::write_file_atomically(s.layout.record(), record.dump(2) + "\n");
  const std::string report = "/usr/bin/python3 " +
                             shell_word((data_dir() / "report" / "make_sweep_report.py").string()) + " " +
                             shell_word(s.layout.root().string()) + " >/dev/null";
  std::fflush(stdout);
  if (pipeline::run_script(report).exit != 0) {
    fmt::print(stderr, "diefill: warning: the sweep's report (report/make_sweep_report.py) failed; see its message above.\n");
  }
  return plotted;
}

void emit_slurm(const SweepPlan& s, const SweepOptions& o) {
  pipeline::SlurmSweep slurm;
  slurm.script = fs::absolute(o.emit_slurm);
  slurm.assignments = o.assignments;
  slurm.threads = o.threads;
  slurm.metric = o.metric;
  slurm.diefill = pipeline::self_executable();
  slurm.cwd = fs::current_path();
  io::write_file_atomically(slurm.script, pipeline::slurm_script(s, slurm));
  fs::permissions(slurm.script, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                  fs::perm_options::add);
  fmt::print("Wrote the Slurm job array {} ({} tasks, points in {}). Submit it with: sbatch {}\n",
             slurm.script.string(), s.points.size(), s.layout.points_table().string(), slurm.script.string());
}

}  // namespace

Command add_sweep_command(CLI::App& app) {
  auto options = std::make_shared<SweepOptions>();
  CLI::App* sub = app.add_subcommand(
      "sweep",
      "Run a study for every combination of values (--set KEY=V1,V2,...), N at a time, resumable; collect the metrics");
  sub->add_option("study", options->file, "Study file (TOML), e.g. studies/ci-small.toml")->required();
  sub->add_option(
      "--set", options->assignments,
      "A key and its values, as section.key=V1,V2,... (repeatable; one value: a fixed override). Values are "
      "split on commas outside brackets, braces and quotes: --set 'die.open_edges=[9],[9, 10]' is two values");
  sub->add_option("--out", options->out, "Sweep folder (default: out/sweeps/STUDY)");
  sub->add_option("--jobs", options->jobs, "Points run at a time")->capture_default_str();
  sub->add_flag("--dem-only", options->dem_only,
                "Run only the DEM (`diefill dem`) for each point, not the whole study");
  sub->add_option("--threads", options->threads, "DEM solver threads of each point (with --dem-only)")
      ->capture_default_str();
  sub->add_flag("--force", options->force, "Run every point again, even those finished earlier");
  sub->add_flag("--collect-only", options->collect_only,
                "Run nothing: collect the finished points into sweep.csv and the plot");
  sub->add_option("--point", options->point,
                  "Run this one point only (its id, p003, or index, 3), without collecting: a Slurm array task");
  sub->add_option("--emit-slurm", options->emit_slurm,
                  "Run nothing: write the sweep as a Slurm job array script to this file");
  sub->add_option(
      "--metric", options->metric,
      "Column of sweep.csv to plot against the first swept key (default: fill_ratio, else dem.solid_fraction_mean)");
  sub->add_flag("--no-plot", options->no_plot, "Write sweep.csv and sweep.json but no plot");
  return {
      sub, [options] {
        const SweepOptions& o = *options;
        if (o.jobs < 1)
          throw std::runtime_error(
              fmt::format("--jobs {}: give the number of points to run at a time, 1 or more.", o.jobs));
        if (o.threads < 1) throw std::runtime_error(fmt::format("--threads {}: give 1 or more.", o.threads));
        const auto start = Clock::now();
        // SIGINT and SIGTERM from here on stop the sweep cleanly: while planning,
        // nothing runs; while running, every point is asked to stop; while
        // collecting, the table is finished. Each ends with exit 130.
        const io::StopRequests stop_requests;
        const SweepPlan s = pipeline::plan_sweep(
            o.file, o.assignments, o.dem_only ? pipeline::SweepMode::dem : pipeline::SweepMode::study, o.out);
        if (io::stop_requested()) {
          fmt::print("Sweep {} interrupted while it was planned; nothing ran.\n", s.name);
          return 130;
        }
        const SweepPoint* only = o.point.empty() ? nullptr : &s.point(o.point);
        prepare_folder(s.layout.root());
        io::write_file_atomically(s.layout.points_table(), s.points_csv());
        const pipeline::SweepRunOptions run{o.jobs, o.threads, o.force};
        if (!o.emit_slurm.empty()) {
          emit_slurm(s, o);
          return 0;
        }
        if (only) {
          const pipeline::SweepRunCounts c = pipeline::run_sweep_points(s, {only}, run);
          return c.failed.empty() ? 0 : c.stop_signal ? 130 : 1;
        }
        pipeline::SweepRunCounts counts;
        if (!o.collect_only) {
          std::vector<std::string> shape;
          for (const pipeline::SweepAxis& a : s.axes) {
            if (a.values.size() > 1) shape.push_back(fmt::format("{} x {}", a.key, a.values.size()));
          }
          fmt::print("Sweep {}: {} points ({}), {}, {} at a time, in {}\n", s.name, s.points.size(),
                     fmt::join(shape, ", "), o.dem_only ? "DEM only" : "whole studies", o.jobs, s.layout.root().string());
          std::vector<const SweepPoint*> all;
          for (const SweepPoint& p : s.points) all.push_back(&p);
          counts = pipeline::run_sweep_points(s, all, run);
        }
        const bool plotted = collect(s, o);
        const bool interrupted = counts.stop_signal != 0 || io::stop_requested() != 0;
        if (interrupted) {
          fmt::print("Sweep {} interrupted; run the same command again to go on (finished points are kept).\n", s.name);
          return 130;
        }
        int done = 0;
        for (const SweepPoint& p : s.points) done += s.status(p) == PointStatus::done;
        if (o.collect_only) {
          fmt::print("Sweep {}: {} of {} points done. Table: {}\n", s.name, done, s.points.size(),
                     s.layout.metrics_table().string());
        } else {
          fmt::print("Sweep {}: {} points: {} ran, {} finished earlier (skipped), {} failed; {:.1f} s. Table: {}\n",
                     s.name, s.points.size(), counts.ran, counts.skipped, counts.failed.size(),
                     std::chrono::duration<double>(Clock::now() - start).count(), s.layout.metrics_table().string());
        }
        if (!counts.failed.empty()) {
          fmt::print(stderr,
                     "diefill: error: {} of {} points failed ({}); each one's log.txt says why. Run the same command "
                     "again to retry them (finished points are kept).\n",
                     counts.failed.size(), s.points.size(), fmt::join(counts.failed, ", "));
          return 1;
        }
        if (!plotted) {
          fmt::print(stderr,
                     "diefill: error: the sweep's plot (scripts/plot_sweep.py) failed; see its message above. "
                     "sweep.csv is written.\n");
          return 1;
        }
        return 0;
      }};
}

}  // namespace diefill::cli
