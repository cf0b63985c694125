#include "pipeline/stages.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cstring>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <thread>

#include "io/atomic_write.hpp"
#include "io/stop_request.hpp"

namespace diefill::pipeline {

namespace fs = std::filesystem;

namespace {

// Thrown into a task whose stage may not start after another stage failed; not itself a failure.
struct NotStarted {};

}  // namespace

StageMarks::StageMarks(fs::path dir, std::string fingerprint) : dir_(std::move(dir)), fingerprint_(std::move(fingerprint)) {
  fs::create_directories(dir_);
}

bool StageMarks::up_to_date(const std::string& name) const {
  std::ifstream in(dir_ / (name + ".done"));
  std::stringstream s;
  s << in.rdbuf();
  return in && s.str() == fingerprint_;
}

void StageMarks::started(const std::string& name) const { fs::remove(dir_ / (name + ".done")); }

void StageMarks::done(const std::string& name) const { io::write_file_atomically(dir_ / (name + ".done"), fingerprint_); }

StageRunner::StageRunner(StageMarks marks, int jobs, bool force)
    : marks_(std::move(marks)), jobs_(jobs), force_(force), free_jobs_(jobs) {}

StageRunner::~StageRunner() {
  for (std::thread& t : threads_) {
    if (t.joinable()) t.join();
  }
}

void StageRunner::say(const std::string& line) {
  const std::lock_guard<std::mutex> guard(mutex_);
  fmt::print("{}\n", line);
  std::fflush(stdout);
}

void StageRunner::record(const std::string& name, const std::string& status) {
  const std::lock_guard<std::mutex> guard(mutex_);
  records_[name] = {{"name", name}, {"status", status}};
}

bool StageRunner::run(const std::string& name, bool upstream_ran, const std::function<void()>& body,
                      std::mutex* exclusive) {
  if (!force_ && !upstream_ran && marks_.up_to_date(name)) {
    say(fmt::format("== {}: up to date, skipped (--force runs it)", name));
    record(name, "skipped, up to date");
    return false;
  }
  free_jobs_.acquire();
  struct Release {
    std::counting_semaphore<1024>& s;
    ~Release() { s.release(); }
  } release{free_jobs_};
  std::unique_lock<std::mutex> alone;
  if (exclusive) alone = std::unique_lock<std::mutex>(*exclusive);
  {
    const std::lock_guard<std::mutex> guard(mutex_);
    if (failure_) {
      records_[name] = {{"name", name}, {"status", "not run: an earlier stage failed or was interrupted"}};
      throw NotStarted{};
    }
  }
  if (const int signal = io::stop_requested()) {  // asked to stop (SIGINT, SIGTERM): no stage starts
    const Interrupted stopped(fmt::format("stopped by {} before stage {}; run the same command again to run it and "
                                          "those after it.", strsignal(signal), name));
    failed(std::make_exception_ptr(stopped));
    throw stopped;
  }
  say("== " + name);
  marks_.started(name);
  const auto t0 = std::chrono::steady_clock::now();
  // A failure is recorded before this stage's job is freed, so no stage waiting for it starts.
  try {
    body();
  } catch (const Interrupted&) {
    failed(std::current_exception());
    throw;
  } catch (...) {
    failed(std::current_exception());
    say(fmt::format("== {}: failed; the study stops once the stages running beside it end", name));
    throw;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  marks_.done(name);
  const std::lock_guard<std::mutex> guard(mutex_);
  records_[name] = {{"name", name}, {"status", "ran"}, {"seconds", seconds}};
  return true;
}

void StageRunner::failed(std::exception_ptr error) {
  bool interruption = false;
  try {
    std::rethrow_exception(error);
  } catch (const NotStarted&) {
    return;
  } catch (const Interrupted&) {
    interruption = true;
  } catch (...) {
  }
  const std::lock_guard<std::mutex> guard(mutex_);
  // An interruption is what the user did: it is told before a failure it caused in another stage.
  if (!failure_ || (interruption && !interrupted_)) {
    failure_ = error;
    interrupted_ = interruption;
  }
}

void StageRunner::start(std::function<void()> task) {
  threads_.emplace_back([this, task = std::move(task)] {
    try {
      task();
    } catch (...) {
      failed(std::current_exception());
    }
  });
}

void StageRunner::wait() {
  for (std::thread& t : threads_) {
    if (t.joinable()) t.join();
  }
  threads_.clear();
  const std::lock_guard<std::mutex> guard(mutex_);
  if (failure_) std::rethrow_exception(failure_);
}

nlohmann::json StageRunner::records(const std::vector<std::string>& order) const {
  const std::lock_guard<std::mutex> guard(mutex_);
  nlohmann::json list = nlohmann::json::array();
  for (const std::string& name : order) {
    if (auto it = records_.find(name); it != records_.end()) list.push_back(it->second);
  }
  return list;
}

}  // namespace diefill::pipeline
