// pipeline::StageRunner and StageMarks: a stage is skipped only when marked done
// for this version of the study and nothing upstream ran; never marked when it
// failed or was interrupted; after a failure no stage starts; at most `jobs`
// stages run at once; an interruption is reported before a failure.

#include "pipeline/stages.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <string>
#include <thread>

namespace diefill::pipeline {
namespace {

namespace fs = std::filesystem;

fs::path fresh(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("diefill-stages-" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  return dir;
}

struct RemoveScratch : ::testing::Environment {
  void TearDown() override {
    fs::remove_all(fs::temp_directory_path() / ("diefill-stages-" + std::to_string(::getpid())));
  }
};
const ::testing::Environment* const remove_scratch = ::testing::AddGlobalTestEnvironment(new RemoveScratch);

TEST(StageRunner, SkipsAStageDoneForThisVersionUnlessUpstreamRanOrForced) {
  const fs::path dir = fresh("skip");
  int runs = 0;
  {
    StageRunner first(StageMarks(dir, "v1"), 1, false);
    EXPECT_TRUE(first.run("dem", false, [&] { ++runs; }));
  }
  StageRunner again(StageMarks(dir, "v1"), 1, false);
  EXPECT_FALSE(again.run("dem", false, [&] { ++runs; }));
  EXPECT_TRUE(again.run("dem", true, [&] { ++runs; }));  // something upstream ran
  StageRunner other_version(StageMarks(dir, "v2"), 1, false);
  EXPECT_TRUE(other_version.run("dem", false, [&] { ++runs; }));
  StageRunner forced(StageMarks(dir, "v2"), 1, true);
  EXPECT_TRUE(forced.run("dem", false, [&] { ++runs; }));
  EXPECT_EQ(runs, 4);
}

TEST(StageRunner, AStageThatFailsOrIsInterruptedIsNotMarkedAndItsOldMarkIsGone) {
  const fs::path dir = fresh("unmarked");
  { StageRunner done(StageMarks(dir, "v1"), 1, false); done.run("cfd", false, [] {}); }
  StageMarks marks(dir, "v1");
  ASSERT_TRUE(marks.up_to_date("cfd"));
  StageRunner forced(StageMarks(dir, "v1"), 1, true);
  EXPECT_THROW(forced.run("cfd", false, [] { throw Interrupted("stopped"); }), Interrupted);
  EXPECT_FALSE(marks.up_to_date("cfd"));  // removed when the stage started, not written again
  StageRunner again(StageMarks(dir, "v1"), 1, true);  // a runner starts nothing after a failure: a new one
  EXPECT_THROW(again.run("cfd", false, [] { throw std::runtime_error("solver failed"); }), std::runtime_error);
  EXPECT_FALSE(marks.up_to_date("cfd"));
}

TEST(StageRunner, NoStageStartsAfterAFailureAndWaitReportsIt) {
  const fs::path dir = fresh("failure");
  StageRunner stages(StageMarks(dir, "v1"), 1, false);
  std::atomic<bool> later_ran{false}, failing{false};
  stages.start([&] {
    stages.run("cfd-a", false, [&] {
      failing = true;
      throw std::runtime_error("cfd-a blew up");
    });
  });
  stages.start([&] {
    while (!failing) std::this_thread::yield();
    // cfd-a's job is freed only after its failure is recorded, so with one job this
    // stage, waiting for it, cannot start.
    stages.run("cfd-b", false, [&] { later_ran = true; });
  });
  try {
    stages.wait();
    FAIL() << "wait() did not throw";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "cfd-a blew up");
  }
  EXPECT_FALSE(later_ran);
  const auto records = stages.records({"cfd-a", "cfd-b"});
  ASSERT_EQ(records.size(), 1u);  // cfd-a has no record: it failed
  EXPECT_EQ(records[0]["name"], "cfd-b");
  EXPECT_EQ(records[0]["status"], "not run: an earlier stage failed or was interrupted");
}

TEST(StageRunner, AnInterruptionIsReportedBeforeAFailureItCaused) {
  const fs::path dir = fresh("interrupted");
  // Ctrl-C reaches both: the CFD solver dies at once (a failure, seen first), the
  // DEM running beside it stops at its next step (the interruption).
  StageRunner stages(StageMarks(dir, "v1"), 2, false);
  std::atomic<bool> dem_running{false}, cfd_failing{false};
  stages.start([&] {
    stages.run("dem", false, [&] {
      dem_running = true;
      while (!cfd_failing) std::this_thread::yield();
      std::this_thread::sleep_for(std::chrono::milliseconds(100));  // the failure is recorded first
      throw Interrupted("interrupted during stage dem");
    });
  });
  stages.start([&] {
    while (!dem_running) std::this_thread::yield();
    stages.run("cfd", false, [&] {
      cfd_failing = true;
      throw std::runtime_error("the solver died");
    });
  });
  EXPECT_THROW(stages.wait(), Interrupted);
}

TEST(StageRunner, RunsAtMostJobsStagesAtOnce) {
  const fs::path dir = fresh("jobs");
  StageRunner stages(StageMarks(dir, "v1"), 2, false);
  std::atomic<int> running{0}, most{0};
  std::atomic<bool> paired{false};
  for (int k = 0; k < 5; ++k) {
    stages.start([&, k] {
      stages.run("stage-" + std::to_string(k), false, [&] {
        const int now = ++running;
        for (int seen = most; now > seen && !most.compare_exchange_weak(seen, now);) {
        }
        // Two jobs: a second stage starts while this one runs (waited for up to 5 s).
        for (int wait = 0; wait < 500 && running < 2 && !paired; ++wait) {
          std::this_thread::sleep_for(std::chrono::milliseconds(10));
        }
        if (running >= 2) paired = true;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        --running;
      });
    });
  }
  stages.wait();
  EXPECT_LE(most, 2);
  EXPECT_TRUE(paired);
  EXPECT_EQ(stages.records({"stage-0", "stage-1", "stage-2", "stage-3", "stage-4"}).size(), 5u);
}

}  // namespace
}  // namespace diefill::pipeline
