// A sweep's parts alone: the plan (value lists, the product's order, every
// point checked), where a point stands from its markers, the metrics table, the
// Slurm script, the shell words, and child processes run a few at a time and
// stopped on SIGTERM.

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <set>
#include <stdexcept>
#include <thread>

#include "io/atomic_write.hpp"
#include "pipeline/process_pool.hpp"
#include "pipeline/shell.hpp"
#include "pipeline/slurm.hpp"
#include "pipeline/sweep_collect.hpp"
#include "pipeline/sweep_plan.hpp"

namespace diefill::pipeline {
namespace {

namespace fs = std::filesystem;
const fs::path kStudy = fs::path(DIEFILL_SOURCE_DIR) / "studies" / "ci-small.toml";

struct ScratchFolder {
  fs::path path;
  ScratchFolder() {
    char pattern[] = "/tmp/diefill-sweep-test.XXXXXX";
    const char* made = mkdtemp(pattern);
    if (!made) throw std::runtime_error("cannot make a scratch folder in /tmp");
    path = made;
  }
  ~ScratchFolder() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

template <typename Call>
std::string failure_of(Call&& call) {
  try {
    call();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

// What /bin/sh makes of a word: the word back, if it was quoted right.
std::string as_the_shell_reads(const std::string& word) {
  const std::string command = "printf '%s' " + shell_word(word);
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return "(popen failed)";
  std::string out;
  for (int c; (c = std::fgetc(pipe)) != EOF;) out += static_cast<char>(c);
  pclose(pipe);
  return out;
}

TEST(ShellWord, TheShellReadsEveryWordBackUnchanged) {
  EXPECT_EQ(shell_word("studies/ci-small.toml"), "studies/ci-small.toml");  // nothing to quote
  for (const std::string word : {"a b", "it's", "'", "$HOME", "a\"b", "x;echo injected", "", "[1, 2]", "tab\there"}) {
    EXPECT_EQ(as_the_shell_reads(word), word) << shell_word(word);
  }
}

TEST(SweepValues, SplitOnCommasOutsideBracketsAndQuotes) {
  EXPECT_EQ(split_sweep_values("k", "0.1, 0.2,0.3"), (std::vector<std::string>{"0.1", "0.2", "0.3"}));
  EXPECT_EQ(split_sweep_values("k", "[1, 2],[3, 4]"), (std::vector<std::string>{"[1, 2]", "[3, 4]"}));
  EXPECT_EQ(split_sweep_values("k", "\"a,b\",c"), (std::vector<std::string>{"\"a,b\"", "c"}));
  EXPECT_NE(failure_of([] { split_sweep_values("powder.friction", "0.1,,0.3"); })
                .find("--set powder.friction=0.1,,0.3: value 2 of the list is empty"),
            std::string::npos);
}

TEST(SweepPlan, IsTheProductWithTheFirstKeySlowest) {
  ScratchFolder out;
  const SweepPlan plan = plan_sweep(kStudy, {"powder.friction=0.1,0.2", "powder.wall_friction=0.3,0.4,0.5",
                                             "dem.seed=7"},
                                    SweepMode::dem, out.path);
  ASSERT_EQ(plan.points.size(), 6u);
  EXPECT_EQ(plan.points[0].id, "p000");
  EXPECT_EQ(plan.points[5].id, "p005");
  EXPECT_EQ(plan.points[1].values, (std::vector<std::string>{"0.1", "0.4", "7"}));
  EXPECT_EQ(plan.points[3].values, (std::vector<std::string>{"0.2", "0.3", "7"}));
  EXPECT_EQ(plan.describe(plan.points[3]), "powder.friction=0.2 powder.wall_friction=0.3");  // the fixed key left out
  EXPECT_EQ(plan.points[3].dir, out.path / "p003");
  EXPECT_EQ(&plan.point("3"), &plan.points[3]);
  EXPECT_EQ(&plan.point("p004"), &plan.points[4]);
  EXPECT_NE(failure_of([&] { plan.point("6"); }).find("the sweep has points p000 to p005 (0 to 5)"), std::string::npos);
  // Each point's resolved study holds its values.
  EXPECT_NE(plan.points[3].resolved.find("wall_friction = 0.3"), std::string::npos);
  EXPECT_EQ(plan.points_csv().substr(0, 48), "point,powder.friction,powder.wall_friction,dem.s");
  EXPECT_EQ(plan.result_dir(plan.points[0]), plan.points[0].dir);
}

TEST(SweepPlan, RefusesWhatCannotBeASweepAndNamesTheBadPoint) {
  ScratchFolder scratch;
  const fs::path out = scratch.path / "sweep";
  EXPECT_NE(failure_of([&] { plan_sweep(kStudy, {"powder.friction=0.1"}, SweepMode::study, out); })
                .find("a sweep needs at least one --set KEY=V1,V2,... with two or more values"),
            std::string::npos);
  EXPECT_NE(failure_of([&] {
              plan_sweep(kStudy, {"powder.friction=0.1,0.2", "powder.friction=0.3"}, SweepMode::study, out);
            }).find("--set powder.friction is given twice"),
            std::string::npos);
  const std::string bad = failure_of([&] { plan_sweep(kStudy, {"powder.friction=0.1,-1"}, SweepMode::study, out); });
  EXPECT_NE(bad.find("point p001 of the sweep (powder.friction=-1) is not a valid study, so nothing was run"),
            std::string::npos)
      << bad;
}

TEST(SweepPlan, APointsMarkersSayWhereItStands) {
  ScratchFolder out;
  const SweepPlan plan = plan_sweep(kStudy, {"powder.friction=0.1,0.2"}, SweepMode::study, out.path);
  const SweepPoint& p = plan.points[0];
  EXPECT_EQ(plan.status(p), PointStatus::pending);
  fs::create_directories(p.dir);
  io::write_file_atomically(io::SweepLayout::point_attempt(p.dir), R"({"id": "p000"})");
  EXPECT_EQ(plan.status(p), PointStatus::unfinished);
  io::write_file_atomically(io::SweepLayout::point_attempt(p.dir), R"({"id": "p000", "exit": 1})");
  EXPECT_EQ(plan.status(p), PointStatus::failed);
  nlohmann::json done{{"mode", "study"}, {"study", p.resolved}};
  io::write_file_atomically(io::SweepLayout::point_done(p.dir), done.dump());
  EXPECT_EQ(plan.status(p), PointStatus::done);
  done["study"] = plan.points[1].resolved;  // another version of the study
  io::write_file_atomically(io::SweepLayout::point_done(p.dir), done.dump());
  EXPECT_EQ(plan.status(p), PointStatus::stale);
  done = {{"mode", "dem"}, {"study", p.resolved}};  // the other mode
  io::write_file_atomically(io::SweepLayout::point_done(p.dir), done.dump());
  EXPECT_EQ(plan.status(p), PointStatus::stale);
}

TEST(SweepTable, HoldsEachFinishedPointsMetricsAndLeavesTheOthersEmpty) {
  ScratchFolder out;
  const SweepPlan plan = plan_sweep(kStudy, {"powder.friction=0.1,0.2"}, SweepMode::dem, out.path);
  const SweepPoint& p = plan.points[1];
  fs::create_directories(p.dir / "dem");
  io::write_file_atomically(p.dir / "dem" / "summary.json", R"({"cycles": 1200, "end_reason": "equilibrium reached"})");
  io::write_file_atomically(p.dir / "dem" / "measurements.csv", "circle,solid_fraction\n0,0.5\n1,1.0\n");
  fs::create_directories(p.dir / "feed");
  io::write_file_atomically(p.dir / "feed" / "metrics.json", R"({"fill_ratio": 0.75, "profile": [1, 2]})");
  io::write_file_atomically(io::SweepLayout::point_done(p.dir),
                            nlohmann::json{{"mode", "dem"}, {"study", p.resolved}}.dump());
  const SweepTable table = sweep_table(plan);
  EXPECT_EQ(table.done, 1);
  EXPECT_EQ(table.csv,
            "point,powder.friction,status,fill_ratio,dem.cycles,dem.end_reason,dem.solid_fraction_mean,dem.circles,"
            "feed.fill_ratio\n"
            "p000,0.1,pending,,,,,,\n"
            "p001,0.2,done,0.75,1200,equilibrium reached,0.75,2,0.75\n");
  EXPECT_EQ(table.points[1]["status"], "done");
  EXPECT_EQ(table.points[0]["overrides"]["powder.friction"], "0.1");
}

TEST(SweepTable, GivesADischargesFlagsAsTrueOrFalseAndNoOtherBooleans) {
  // summary.json's discharge block: its numbers and its steady and clogged flags
  // become columns (the flags as true and false); a boolean elsewhere (resumed)
  // and an array (the block rates) do not.
  ScratchFolder out;
  const SweepPlan plan = plan_sweep(kStudy, {"powder.friction=0.1,0.2"}, SweepMode::dem, out.path);
  const SweepPoint& p = plan.points[0];
  fs::create_directories(p.dir / "dem");
  io::write_file_atomically(p.dir / "dem" / "summary.json",
                            R"({"resumed": false, "discharge": {"rate": 2.5, "block_rates": [2, 3], "steady": true,)"
                            R"( "clogged": false}})");
  io::write_file_atomically(io::SweepLayout::point_done(p.dir),
                            nlohmann::json{{"mode", "dem"}, {"study", p.resolved}}.dump());
  EXPECT_EQ(sweep_table(plan).csv,
            "point,powder.friction,status,dem.discharge.rate,dem.discharge.steady,dem.discharge.clogged\n"
            "p000,0.1,done,2.5,true,false\n"
            "p001,0.2,pending,,,\n");
}

TEST(SlurmScript, IsValidBashWithEveryPathQuoted) {
  ScratchFolder out;
  const fs::path folder = out.path / "it's a sweep";
  const SweepPlan plan = plan_sweep(kStudy, {"powder.friction=0.1,0.2,0.3"}, SweepMode::dem, folder);
  SlurmSweep slurm;
  slurm.script = out.path / "it's.sbatch";
  slurm.assignments = {"powder.friction=0.1,0.2,0.3"};
  slurm.threads = 4;
  slurm.diefill = "/opt/die fill/bin/diefill";
  slurm.cwd = out.path;
  const std::string text = slurm_script(plan, slurm);
  EXPECT_NE(text.find("#SBATCH --array=0-2\n"), std::string::npos);
  EXPECT_NE(text.find("#SBATCH --cpus-per-task=4\n"), std::string::npos);
  EXPECT_NE(text.find("diefill='/opt/die fill/bin/diefill'\n"), std::string::npos);
  EXPECT_NE(text.find("--out " + shell_word(folder.string()) + " --dem-only --threads 4 --point \"$task\""),
            std::string::npos);
  io::write_file_atomically(slurm.script, text);
  EXPECT_EQ(std::system(("bash -n " + shell_word(slurm.script.string())).c_str()), 0);
}

TEST(ProcessPool, RunsEveryTaskAtMostJobsAtOnce) {
  ScratchFolder out;
  std::atomic<int> running{0}, most{0};
  std::vector<int> exits(5, -1);
  const int stopped = run_processes(
      5, 2,
      [&](std::size_t k) {
        most = std::max(most.load(), ++running);
        return ChildCommand{{"/bin/sh", "-c", "sleep 0.2; echo task " + std::to_string(k) + "; exit " + std::to_string(k)},
                            out.path, out.path / ("log" + std::to_string(k))};
      },
      [&](std::size_t k, const ChildEnd& end) {
        --running;
        exits[k] = end.exit;
        EXPECT_GT(end.seconds, 0.1);
      });
  EXPECT_EQ(stopped, 0);
  EXPECT_EQ(exits, (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_EQ(most.load(), 2);
  std::ifstream log(out.path / "log3");
  std::string line;
  std::getline(log, line);
  EXPECT_EQ(line, "task 3");
}

TEST(ProcessPool, ASigtermStopsTheRunningChildrenAndStartsNoMore) {
  ScratchFolder out;
  std::vector<std::size_t> started, ended;
  std::vector<int> exits;
  std::thread signaller;
  const auto begin = std::chrono::steady_clock::now();
  const int stopped = run_processes(
      4, 2,
      [&](std::size_t k) {
        started.push_back(k);
        if (k == 1) signaller = std::thread([] {
          std::this_thread::sleep_for(std::chrono::milliseconds(300));
          std::raise(SIGTERM);
        });
        return ChildCommand{{"/bin/sh", "-c", "exec sleep 10"}, out.path, out.path / "log"};
      },
      [&](std::size_t k, const ChildEnd& end) {
        ended.push_back(k);
        exits.push_back(end.exit);
      });
  ASSERT_TRUE(signaller.joinable());
  signaller.join();
  // The children were stopped, not waited out.
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count(), 5.0);
  EXPECT_EQ(stopped, SIGTERM);
  EXPECT_EQ(started, (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(std::set<std::size_t>(ended.begin(), ended.end()), (std::set<std::size_t>{0, 1}));
  EXPECT_EQ(exits, (std::vector<int>{128 + SIGTERM, 128 + SIGTERM}));
}

TEST(ProcessPool, AChildThatCannotStartIsAnErrorAfterTheOthersEnd) {
  ScratchFolder out;
  int ended = 0;
  const std::string message = failure_of([&] {
    run_processes(
        3, 2,
        [&](std::size_t k) {
          const fs::path log = k == 1 ? out.path / "no such folder" / "log" : out.path / "log";
          return ChildCommand{{"/bin/sh", "-c", "sleep 0.2"}, out.path, log};
        },
        [&](std::size_t, const ChildEnd&) { ++ended; });
  });
  EXPECT_NE(message.find("cannot write the log"), std::string::npos) << message;
  EXPECT_EQ(ended, 1);  // task 0 ran to its end; task 2 never started
}

TEST(ProcessPool, AnEndThatCannotBeRecordedIsAnErrorAfterTheOthersEnd) {
  ScratchFolder out;
  std::vector<std::size_t> ended;
  const std::string message = failure_of([&] {
    run_processes(
        3, 2,
        [&](std::size_t k) {
          // Task 0 ends first; task 1 is still running when its end is not recorded.
          return ChildCommand{{"/bin/sh", "-c", k == 0 ? "exit 0" : "sleep 0.5"}, out.path, out.path / "log"};
        },
        [&](std::size_t k, const ChildEnd&) {
          ended.push_back(k);
          if (k == 0) throw std::runtime_error("the done marker cannot be written");
        });
  });
  EXPECT_EQ(message, "the done marker cannot be written");
  EXPECT_EQ(ended, (std::vector<std::size_t>{0, 1}));  // task 1 waited for, task 2 never started
}

}  // namespace
}  // namespace diefill::pipeline
