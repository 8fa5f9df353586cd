#include "app/velocity_table.hpp"

#include <cstdio>
#include <filesystem>
#include <sstream>

#include "engine/errors.hpp"
#include "engine/file_util.hpp"

namespace fs = std::filesystem;

namespace cohesim::app {

VelocityTable read_table(const std::string& path) {
  if (!fs::is_regular_file(path)) throw InputError("velocity table " + path + " does not exist");
  VelocityTable t;
  std::istringstream in(read_file(path));
  std::string line;
  bool header = false;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    if (line[0] == '#') {
      const auto q = line.find("quantity:");
      if (q != std::string::npos) {
        std::istringstream v(line.substr(q + 9));
        v >> t.quantity;
      }
      continue;
    }
    if (!header) {
      if (line.rfind("time_s,velocity_m_s", 0) != 0) throw InputError(path + ":" + std::to_string(n) + ": expected the header time_s,velocity_m_s");
      header = true;
      continue;
    }
    double a = 0, b = 0;
    char tail = 0;
    if (std::sscanf(line.c_str(), "%lf,%lf%c", &a, &b, &tail) != 2) throw InputError(path + ":" + std::to_string(n) + ": not time_s,velocity_m_s");
    if (!t.time.empty() && a <= t.time.back()) throw InputError(path + ":" + std::to_string(n) + ": times must increase");
    t.time.push_back(a), t.velocity.push_back(b);
  }
  if (t.time.empty()) throw InputError(path + ": no rows");
  if (t.quantity != "front_interval" && t.quantity != "front_cumulative" && t.quantity != "centroid")
    throw InputError(path + ": quantity '" + t.quantity + "' (front_interval, front_cumulative, centroid)");
  return t;
}

}  // namespace cohesim::app
