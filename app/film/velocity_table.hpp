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
  std::vector<int> line;               // each row's line in the file, for messages
};

// The bounds of a row: a time after the release (the first interval starts there) and a sedimentation speed.
inline constexpr double kTableTimeMax = 3600.0;  // s
inline constexpr double kTableSpeedMax = 10.0;   // m/s

// InputError naming the file and line when it is missing or malformed: a row that is not two numbers, a time
// outside (0, kTableTimeMax] or not after the previous one, a velocity not finite or beyond kTableSpeedMax.
VelocityTable read_table(const std::string& path);
// The same from the file's text; `path` names it in messages.
VelocityTable parse_table(const std::string& text, const std::string& path);

}  // namespace cohesim::app
