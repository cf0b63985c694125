#include "pipeline/process_pool.hpp"

#include <fcntl.h>
#include <signal.h>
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
  // SIGINT and SIGTERM blocked across the fork: a stop that comes now reaches
  // this process once the child exists (and is forwarded to it), and a SIGTERM
  // forwarded to the child before its exec kills it instead of running the
  // handler it inherited.
  sigset_t stop_signals, before;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, &before);
  const pid_t pid = fork();
  if (pid < 0) {
    pthread_sigmask(SIG_SETMASK, &before, nullptr);
    ::close(fd);
    throw std::runtime_error("cannot start a process (fork failed); run fewer at a time (--jobs).");
  }
  if (pid == 0) {
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    pthread_sigmask(SIG_SETMASK, &before, nullptr);
    const int null = ::open("/dev/null", O_RDONLY);
    if (null >= 0) ::dup2(null, 0);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    if (::chdir(command.cwd.c_str()) != 0) _exit(126);
    ::execv(args[0], args.data());
    _exit(127);
  }
  pthread_sigmask(SIG_SETMASK, &before, nullptr);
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
  // A task that cannot start, or whose end cannot be recorded, stops new
  // starts; the running children are waited for, then the error is thrown.
  std::exception_ptr failure;
  const auto fail = [&](std::exception_ptr e) {
    if (failure) return;
    failure = e;
    try {
      std::rethrow_exception(e);
    } catch (const std::exception& error) {
      if (!running.empty()) {
        std::fprintf(stderr, "diefill: error: %s Waiting for the %zu running to end.\n", error.what(), running.size());
      }
    }
  };
  const auto end_of = [&](std::map<pid_t, Running>::iterator it, int wait_status) {
    const Running r = it->second;
    running.erase(it);
    const int code = WIFEXITED(wait_status) ? WEXITSTATUS(wait_status) : 128 + WTERMSIG(wait_status);
    try {
      ended(r.task, {code, std::chrono::duration<double>(Clock::now() - r.start).count()});
    } catch (...) {
      fail(std::current_exception());
    }
  };
  while (next < count || !running.empty()) {
    while (!io::stop_requested() && !failure && next < count && static_cast<int>(running.size()) < jobs) {
      try {
        const std::size_t task = next++;
        const ChildCommand command = start(task);
        if (io::stop_requested()) break;  // asked to stop while the task was prepared: it does not start
        running[spawn(command)] = {task, Clock::now()};
      } catch (...) {
        fail(std::current_exception());
      }
    }
    if (io::stop_requested() && !forwarded) {
      // Each child stops cleanly (a DEM run writes a checkpoint first).
      for (const auto& [pid, r] : running) ::kill(pid, SIGTERM);
      forwarded = true;
    }
    if (io::stop_requested() || failure) next = count;
    if (running.empty()) break;
    // Each of this pool's children polled in turn (no other child of this
    // process is reaped): the stop handlers restart system calls, so a blocking
    // wait would not see a signal until a child ends.
    bool any = false;
    for (auto it = running.begin(); it != running.end();) {
      int wait_status = 0;
      const pid_t pid = ::waitpid(it->first, &wait_status, WNOHANG);
      if (pid == 0) {
        ++it;
        continue;
      }
      any = true;
      const auto this_one = it++;
      // -1: the child was reaped elsewhere (ECHILD); its end is unknown, taken as exit 1.
      constexpr int exited_with_1 = 1 << 8;  // a wait status: exited, status 1
      end_of(this_one, pid == this_one->first ? wait_status : exited_with_1);
    }
    if (!any) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  // A stop asked for is the run's end even where a task also failed (printed above).
  if (const int signal = io::stop_requested()) return signal;
  if (failure) std::rethrow_exception(failure);
  return 0;
}

}  // namespace diefill::pipeline
