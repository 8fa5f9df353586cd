#include "app/gui/live_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "engine/simulation.hpp"
#include "render/snapshot.hpp"

namespace cohesim::app::gui {

LiveRun::LiveRun(const Case& c, const Particles& start, bool playing) : case_(c), playing_(playing), start_(start) {
  worker_ = std::thread([this] { loop(); });
}

LiveRun::~LiveRun() {
  stop_ = true;
  changed_.notify_all();
  worker_.join();
}

void LiveRun::play(bool on) {
  playing_ = on;
  changed_.notify_all();
}

void LiveRun::step() {
  ++steps_pending_;
  changed_.notify_all();
}

void LiveRun::wait_idle() {
  std::unique_lock<std::mutex> lock(mutex_);
  // Polled as well as notified: the worker signals without holding the lock.
  while (!changed_.wait_for(lock, std::chrono::milliseconds(20),
                            [this] { return (steps_pending_ == 0 && !busy_) || !error_.empty() || stop_; })) {
  }
}

render::Scene LiveRun::scene() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return scene_;
}

std::vector<MetricsRow> LiveRun::history() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return history_;
}

render::Scene LiveRun::scene_at(double t) const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (frames_.empty()) return scene_;
  const size_t i = size_t(std::clamp(std::lround(t / kFrameInterval), 0L, long(frames_.size()) - 1));
  return frames_[i];
}

bool LiveRun::latest(MetricsRow& row) const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (history_.empty()) return false;
  row = history_.back();
  return true;
}

double LiveRun::time() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return scene_.time;
}

bool LiveRun::finished() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return !error_.empty() || scene_.time >= case_.run.duration - 1e-12;
}

std::string LiveRun::error() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return error_;
}

void LiveRun::loop() {
  std::unique_ptr<Simulation> sim;
  int64_t chunk = 1;
  auto publish = [&] {
    render::Scene s = render::snapshot_of(*sim);
    std::lock_guard<std::mutex> lock(mutex_);
    const MetricsRow* previous = history_.empty() ? nullptr : &history_.back();
    history_.push_back(measure_metrics(sim->dem(), sim->time(), previous, sim->coupling()));
    if (frames_.empty() || s.time >= double(frames_.size()) * kFrameInterval - 1e-9) {
      frames_.push_back(s);
      frames_.back().slice.reset();
    }
    scene_ = std::move(s);
    ++version_;
  };
  try {
    sim = std::make_unique<Simulation>(case_, std::move(start_));
    // Whole liquid steps of about kPublishInterval.
    const int64_t n = sim->coupling_interval();
    chunk = std::max<int64_t>(1, std::llround(kPublishInterval / case_.time.dem_dt / double(n))) * n;
    publish();
  } catch (const std::exception& e) {
    std::lock_guard<std::mutex> lock(mutex_);
    error_ = e.what();
  }
  busy_ = false;
  changed_.notify_all();
  auto last = std::chrono::steady_clock::now();
  while (!stop_ && sim) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      changed_.wait_for(lock, std::chrono::milliseconds(50),
                        [this] { return stop_ || playing_ || steps_pending_ > 0; });
      if (!error_.empty()) break;
    }
    if (stop_) break;
    const bool done = sim->time() >= case_.run.duration - 1e-12;
    if (done) steps_pending_ = 0;
    if (done || (!playing_ && steps_pending_ == 0)) {
      changed_.notify_all();
      continue;
    }
    busy_ = true;
    try {
      sim->advance(chunk);
      publish();
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(mutex_);
      error_ = e.what();
      playing_ = false;
    }
    if (steps_pending_ > 0) --steps_pending_;
    busy_ = false;
    changed_.notify_all();
    // The speed limit: wait until the wall clock has caught up with the simulated interval.
    const double limit = speed_limit_;
    if (limit > 0 && playing_) {
      const auto due = last + std::chrono::duration<double>(double(chunk) * case_.time.dem_dt / limit);
      while (!stop_ && std::chrono::steady_clock::now() < due)
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    last = std::chrono::steady_clock::now();
  }
  busy_ = false;
  changed_.notify_all();
}

}  // namespace cohesim::app::gui
