// Measured velocity tables (the paper's Table 3): CSV `time_s,velocity_m_s`, speed positive downward, with
// `#` comment lines, one of which may say what was measured (`# quantity: front_interval | front_cumulative |
// centroid`; DESIGN.md, "Velocity tables").
#pragma once

#include <string>
#include <vector>

namespace cohesim::app {

struct VelocityTable {
  std::string quantity = "front_interval";
  std::vector<double> time, velocity;  // s; m/s, positive down
};

// InputError naming the file and line when it is missing or malformed.
VelocityTable read_table(const std::string& path);

}  // namespace cohesim::app
