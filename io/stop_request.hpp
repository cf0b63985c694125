#pragma once
// SIGINT and SIGTERM as a request to stop cleanly, shared by everything a
// command runs at once (the DEM's step loop checks it and writes a checkpoint,
// the CFD runner stops its solver). Held by StopRequests: the outermost holder
// installs the handlers, the last one to end puts the previous ones back.

namespace diefill::io {

class StopRequests {
 public:
  StopRequests();
  ~StopRequests();
  StopRequests(const StopRequests&) = delete;
  StopRequests& operator=(const StopRequests&) = delete;
};

// The signal (SIGINT, SIGTERM) that asked to stop since the outermost holder
// began, or 0 (always 0 while no holder exists). Async-signal-safe to set, read
// from any thread.
int stop_requested();

}  // namespace diefill::io
