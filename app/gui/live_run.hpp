// One simulation running live for the desktop app: a Simulation on its own thread that advances in
// publish intervals (5 ms of simulated time) while playing, or one interval per step() while paused, and
// after each interval publishes what the UI shows (a render snapshot and the metrics row, kept as a history
// for the plots). The UI thread only ever reads published copies, so drawing never waits on the solver.
#pragma once

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "engine/case.hpp"
#include "engine/metrics.hpp"
#include "engine/particles.hpp"
#include "render/scene.hpp"

namespace cohesim::app::gui {

class LiveRun {
 public:
  static constexpr double kPublishInterval = 0.005;  // s of simulated time

  // Starts from `start` (the packing at the release), paused or playing.
  LiveRun(const Case& c, const Particles& start, bool playing);
  ~LiveRun();
  LiveRun(const LiveRun&) = delete;
  LiveRun& operator=(const LiveRun&) = delete;

  const Case& case_data() const { return case_; }
  void play(bool on);
  bool playing() const { return playing_; }
  // One publish interval while paused.
  void step();
  // Blocks until no step is pending and, when paused, the worker is idle (scripts and tests).
  void wait_idle();
  // At most this much simulated time per second of wall time (0: as fast as it computes).
  void set_speed_limit(double sim_seconds_per_second) { speed_limit_ = sim_seconds_per_second; }

  render::Scene scene() const;
  std::vector<MetricsRow> history() const;  // one row per publish interval, from t = 0
  bool latest(MetricsRow& row) const;       // the last row (false before the first publish)
  // The particles as they were at about `t` (kept every kFrameInterval, the camera's 25 Hz; no liquid slice).
  render::Scene scene_at(double t) const;
  static constexpr double kFrameInterval = 0.04;  // s
  double time() const;
  uint64_t version() const { return version_; }  // grows with every publish
  bool finished() const;                         // at the case's duration, or stopped by an error
  std::string error() const;                     // why the solver stopped, if it did

 private:
  void loop();
  Case case_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  render::Scene scene_;
  std::vector<MetricsRow> history_;
  std::vector<render::Scene> frames_;
  std::string error_;
  std::atomic<bool> playing_, stop_{false}, busy_{true};  // busy until the first publish
  std::atomic<int> steps_pending_{0};
  std::atomic<double> speed_limit_{0.0};
  std::atomic<uint64_t> version_{0};
  Particles start_;
  std::thread worker_;
};

}  // namespace cohesim::app::gui
