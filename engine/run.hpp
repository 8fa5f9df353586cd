// The run loop: from a case to a run directory.
//
//   DIR/case.toml               the resolved case, every default included
//   DIR/initial_particles.csv   the particles at the release, t = 0
//   DIR/metrics.csv             one row per output.metrics_every (metrics.hpp has the columns)
//   DIR/particles.pvd           ParaView collection of DIR/snapshots/particles_NNNNNN.vtu
//   DIR/checkpoint.bin          the last checkpoint (every output.checkpoint_every, at the end, on interrupt)
//   DIR/summary.json            wall time, steps, throughput, the blob preparation, the final metrics
//
// Outputs happen at whole steps: a metrics row every round(metrics_every / dt) steps, and so on, counted
// from the release. A resumed run truncates the outputs to its checkpoint and continues bit for bit.
// Progress goes to stderr (step, simulated time, wall time, ETA). SIGINT/SIGTERM (through request_stop)
// end the run cleanly at the next chunk of steps with a checkpoint.
#pragma once

#include <functional>
#include <string>

#include "engine/case.hpp"
#include "engine/stop_request.hpp"  // request_stop(): a running run_case stops at its next chunk

namespace cohesim {

enum class DirectoryMode { fresh, replace, resume };
enum class RunStatus { completed, interrupted };

class Simulation;

struct RunOptions {
  DirectoryMode mode = DirectoryMode::fresh;
  bool progress = true;  // the progress line on stderr
  // Called with the live state every `frame_every` seconds of simulated time (rounded to whole coupling
  // intervals), from t = 0 or the resumed step: the app renders video frames there without the states
  // being stored. 0: never.
  double frame_every = 0.0;
  std::function<void(const Simulation&, double time)> on_frame;
  StopToken stop;  // asked: the run ends at its next chunk with a checkpoint, its packing with Interrupted
};

RunStatus run_case(const Case& c, const std::string& dir, const RunOptions& options);

}  // namespace cohesim
