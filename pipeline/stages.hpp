#pragma once
// The stages of `diefill study`: each marked done for one version of the
// study, skipped while up to date, and run side by side where independent
// (the CFD models beside each other and beside the DEM), at most `jobs` at once.

#include <exception>
#include <filesystem>
#include <functional>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <semaphore>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace diefill::pipeline {

// A run stopped by SIGINT or SIGTERM: the command prints it and exits 130 (a
// shell's code for SIGINT). A stage that throws it was interrupted, not failed.
struct Interrupted : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Marks a stage done for one version of the study (FOLDER/NAME.done holds the
// version's fingerprint); a later run with the same study and nothing upstream
// rerun skips it. A stage's mark is removed before it runs and written only
// once it has finished, so a stage interrupted at any point (SIGINT, SIGKILL,
// a failure) is never taken as done.
class StageMarks {
 public:
  StageMarks(std::filesystem::path dir, std::string fingerprint);
  bool up_to_date(const std::string& name) const;
  void started(const std::string& name) const;
  void done(const std::string& name) const;

 private:
  std::filesystem::path dir_;
  std::string fingerprint_;
};

// Runs stages from several threads. After a stage fails no other starts (those
// running end first); wait() then throws the failure, an interruption first.
class StageRunner {
 public:
  StageRunner(StageMarks marks, int jobs, bool force);
  ~StageRunner();  // waits for every task: no thread outlives the study

  // Runs `body` as stage `name` unless it is up to date and nothing upstream
  // ran (`upstream_ran`) and --force is not given. Returns whether it ran.
  // Waits for a free job, then for `exclusive` if given (stages that must not
  // run beside each other: always a job first, then the mutex, so none waits
  // for a job while holding it). Thread-safe.
  bool run(const std::string& name, bool upstream_ran, const std::function<void()>& body,
           std::mutex* exclusive = nullptr);
  // A stage not run, and why, for study.json.
  void record(const std::string& name, const std::string& status);
  // `task` on a thread of its own; its exception is kept for wait().
  void start(std::function<void()> task);
  // Waits for every task started; rethrows the first failure.
  void wait();
  // study.json's stages in the order given (stages not recorded left out).
  nlohmann::json records(const std::vector<std::string>& order) const;
  // Prints a line whole, never inside another thread's.
  void say(const std::string& line);
  int jobs() const { return jobs_; }

 private:
  void failed(std::exception_ptr error);

  StageMarks marks_;
  int jobs_;
  bool force_;
  std::counting_semaphore<1024> free_jobs_;
  mutable std::mutex mutex_;
  std::map<std::string, nlohmann::json> records_;
  std::exception_ptr failure_;
  bool interrupted_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace diefill::pipeline
