// Checkpoints: the complete state of a run (particles, contact histories, the neighbour list exactly as it
// was, the clock and the run loop's own state), so that a resumed run continues bit for bit.
#pragma once

#include <memory>
#include <string>

#include "engine/case.hpp"
#include "engine/dem_solver.hpp"
#include "engine/metrics.hpp"

namespace cohesim {

// What the run loop carries from one output to the next.
struct RunLoopState {
  bool has_last_metrics = false;
  MetricsRow last_metrics;    // the front velocity is a difference with this row
  double wall_seconds = 0.0;  // of all segments so far
  int64_t steps_timed = 0;    // steps those seconds covered
};

class Simulation;

void save_checkpoint(const std::string& path, const Case& c, const Simulation& sim, const RunLoopState& state);

struct Checkpoint {
  std::string case_toml;  // the case the checkpoint was written with
  RunLoopState state;
  std::unique_ptr<Simulation> simulation;
};
// Restores the simulation for case `c` (walls, contact law and forces come from the case). InputError if the
// file is not a checkpoint of this format, fails its length or CRC-32, or was written for another case (keys
// other than run.duration, run.threads and name differ).
Checkpoint load_checkpoint(const std::string& path, const Case& c);

// The file's bytes around a body: magic, format, length and CRC-32 first. checkpoint_body checks them and
// returns the body; restore_checkpoint reads a body (`path` names it in messages).
std::string checkpoint_bytes(const std::string& body);
std::string checkpoint_body(const std::string& data, const std::string& path);
Checkpoint restore_checkpoint(const std::string& body, const Case& c, const std::string& path);

}  // namespace cohesim
