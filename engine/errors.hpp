// Error types. Every message is one line that names the problem (a key, a file position, a particle...).
#pragma once

#include <stdexcept>
#include <string>

namespace cohesim {

// Bad input from the user: a malformed or non-physical case, an unusable file or run directory.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The simulation itself failed (a blow-up, a preparation that cannot succeed).
struct SimulationError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace cohesim
