// Error types. Every message is one line that names the problem (a key, a file position, a particle...).
#pragma once

#include <cstdio>
#include <stdexcept>
#include <string>
#include <string_view>

namespace cohesim {

// Bad input from the user: a malformed or non-physical case, an unusable file or run directory.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The simulation itself failed (a blow-up, a preparation that cannot succeed).
struct SimulationError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Text from a file shown in a message (a key, a value): control characters escaped (\n, \xNN), so that the
// message stays on one line.
inline std::string printable(std::string_view text) {
  std::string out;
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (u < 0x20 || u == 0x7f) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", u);
      out += hex;
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace cohesim
