// A stop asked for by SIGINT or SIGTERM, or of one piece of work by its caller. Setting the process-wide one
// is async-signal-safe (a lock-free atomic, constant-initialised); the loops that can take long read a
// StopToken, which sees both: the run loop at each chunk boundary (a checkpoint, then the summary
// "interrupted"), the blob's packing (Interrupted is thrown: nothing was written yet) and an ensemble between
// its runs.
#pragma once

#include <atomic>

namespace cohesim {

inline std::atomic<bool> g_stop_request{false};

inline void request_stop() { g_stop_request.store(true); }
inline bool stop_requested() { return g_stop_request.load(); }

// The stop a piece of work obeys: the process-wide one, and its caller's own flag if it has one (the desktop
// app cancels a diagnosis it runs on a worker thread with it, leaving its other work alone). The flag must
// outlive the work.
class StopToken {
 public:
  StopToken() = default;
  explicit StopToken(const std::atomic<bool>* own) : own_(own) {}
  bool requested() const { return stop_requested() || (own_ && own_->load()); }

 private:
  const std::atomic<bool>* own_ = nullptr;
};

}  // namespace cohesim
