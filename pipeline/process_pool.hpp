#pragma once
// Child processes run a few at a time (a sweep's points): each started with
// its output appended to a log, and on SIGINT or SIGTERM (io::stop_requested)
// every running child asked to stop with SIGTERM and no further one started.

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace diefill::pipeline {

struct ChildCommand {
  std::vector<std::string> argv;  // argv[0] a path to an executable
  std::filesystem::path cwd;      // where it runs
  std::filesystem::path log;      // stdout and stderr appended here; stdin is /dev/null
};

// How a child ended.
struct ChildEnd {
  int exit = 0;  // its exit status, or 128 + the signal that ended it
  double seconds = 0.0;
};

// Runs tasks 0 .. count-1 in order, at most `jobs` at once: start(k) gives task
// k's command just before it starts, ended(k, end) is called as each ends (in
// the order they end). Returns the signal that stopped the run (then tasks not
// started were skipped, and the running ones got SIGTERM and were waited for),
// or 0. When a task cannot start (start throws, fork fails, the log cannot be
// written) or ended throws, no further task starts, the error is printed, the
// running children are waited for, and then it is thrown (unless a stop was
// asked for meanwhile: the signal is returned). Only this pool's children are
// waited for.
int run_processes(std::size_t count, int jobs, const std::function<ChildCommand(std::size_t)>& start,
                  const std::function<void(std::size_t, const ChildEnd&)>& ended);

// This process's executable (/proc/self/exe), to run itself as a child.
std::filesystem::path self_executable();

}  // namespace diefill::pipeline
