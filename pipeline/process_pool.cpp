#include "pipeline/process_pool.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <thread>

#include "io/stop_request.hpp"

namespace diefill::pipeline {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

pid_t spawn(const ChildCommand& command) {
  std::vector<char*> args;
  for (const std::string& a : command.argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const int fd = ::open(command.log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot write the log " + command.log.string() + ".");
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = fork();
  if (pid < 0) {
    ::close(fd);
    throw std::runtime_error("cannot start a process (fork failed); run fewer at a time (--jobs).");
  }
  if (pid == 0) {
    const int null = ::open("/dev/null", O_RDONLY);
    if (null >= 0) ::dup2(null, 0);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    if (::chdir(command.cwd.c_str()) != 0) _exit(126);
    ::execv(args[0], args.data());
    _exit(127);
  }
  ::close(fd);
  return pid;
}

}  // namespace

fs::path self_executable() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find the diefill executable (/proc/self/exe): " + ec.message() + ".");
  return exe;
}

int run_processes(std::size_t count, int jobs, const std::function<ChildCommand(std::size_t)>& start,
                  const std::function<void(std::size_t, const ChildEnd&)>& ended) {
  const io::StopRequests stop_requests;
  struct Running {
    std::size_t task;
    Clock::time_point start;
  };
  std::map<pid_t, Running> running;
  std::size_t next = 0;
  bool forwarded = false;
  std::exception_ptr start_failure;
  while (next < count || !running.empty()) {
    while (!io::stop_requested() && !start_failure && next < count && static_cast<int>(running.size()) < jobs) {
      try {
        const std::size_t task = next++;
        const pid_t pid = spawn(start(task));
        running[pid] = {task, Clock::now()};
      } catch (...) {
        start_failure = std::current_exception();
      }
    }
    if ((io::stop_requested() || start_failure) && !forwarded) {
      // Each child stops cleanly (a DEM run writes a checkpoint first).
      if (io::stop_requested()) {
        for (const auto& [pid, r] : running) ::kill(pid, SIGTERM);
      }
      forwarded = io::stop_requested() != 0;
      next = count;
    }
    if (running.empty()) break;
    // Polled: the stop handlers restart system calls, so a blocking wait would
    // not see a signal until a child ends.
    int wait_status = 0;
    const pid_t pid = ::waitpid(-1, &wait_status, WNOHANG);
    if (pid <= 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      continue;
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const Running r = it->second;
    running.erase(it);
    const int code = WIFEXITED(wait_status) ? WEXITSTATUS(wait_status) : 128 + WTERMSIG(wait_status);
    ended(r.task, {code, std::chrono::duration<double>(Clock::now() - r.start).count()});
  }
  if (start_failure) std::rethrow_exception(start_failure);
  return io::stop_requested();
}

}  // namespace diefill::pipeline
