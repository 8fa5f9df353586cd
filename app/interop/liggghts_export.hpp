// The same case as a LIGGGHTS 3.8 input: the peer in cross-checks and benchmarks. It writes the particles
// as a data file (the packing cohesim would start from) and an input script with the same contact law,
// walls, gravity, linear drag (fix viscous), time step and neighbour skin, whose thermo output reports
// the quantities cohesim's metrics.csv reports for pair contacts.
#pragma once

#include <string>

#include "engine/case.hpp"
#include "engine/particles.hpp"

namespace cohesim::app {

struct LiggghtsOptions {
  int64_t steps = 0;         // 0: the case's run.duration
  int64_t thermo_every = 0;  // 0: one line per output.metrics_every
  int processors_x = 0;      // 0: "*" (LIGGGHTS decides); 2 splits the domain across x, through the blob
};

// Writes DIR/in.liggghts and DIR/particles.data. Throws InputError for what LIGGGHTS cannot express.
void write_liggghts_input(const Case& c, const Particles& particles, const std::string& dir,
                          const LiggghtsOptions& options);

}  // namespace cohesim::app
