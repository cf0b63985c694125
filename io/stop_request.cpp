#include "io/stop_request.hpp"

#include <atomic>
#include <csignal>
#include <mutex>

namespace diefill::io {

namespace {

std::atomic<int> requested{0};
static_assert(std::atomic<int>::is_always_lock_free, "set from a signal handler");
extern "C" void on_stop_signal(int signal) { requested = signal; }

std::mutex holders_mutex;
int holders = 0;
void (*previous_int)(int) = SIG_DFL;
void (*previous_term)(int) = SIG_DFL;

}  // namespace

StopRequests::StopRequests() {
  const std::lock_guard<std::mutex> guard(holders_mutex);
  if (holders++ == 0) {
    requested = 0;
    previous_int = std::signal(SIGINT, on_stop_signal);
    previous_term = std::signal(SIGTERM, on_stop_signal);
  }
}

StopRequests::~StopRequests() {
  const std::lock_guard<std::mutex> guard(holders_mutex);
  if (--holders == 0) {
    std::signal(SIGINT, previous_int);
    std::signal(SIGTERM, previous_term);
    requested = 0;  // the request was this holder's: nothing later reads it as its own
  }
}

int stop_requested() { return requested; }

}  // namespace diefill::io
