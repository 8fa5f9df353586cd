#include "app/film/velocity_table.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "engine/errors.hpp"
#include "engine/file_util.hpp"

namespace fs = std::filesystem;

namespace cohesim::app {

VelocityTable read_table(const std::string& path) {
  if (!fs::is_regular_file(path)) throw InputError("velocity table " + path + " does not exist");
  return parse_table(read_file(path), path);
}

VelocityTable parse_table(const std::string& text, const std::string& path) {
  VelocityTable t;
  std::istringstream in(text);
  std::string line;
  bool header = false, stated = false;
  auto number = [](double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", v);
    return std::string(text);
  };
  for (int n = 1; std::getline(in, line); ++n) {
    const std::string at = path + ":" + std::to_string(n) + ": ";
    if (line.find('\0') != std::string::npos) throw InputError(at + "a NUL byte: not a text file");
    if (line.empty()) continue;
    if (line[0] == '#') {
      const auto q = line.find("quantity:");
      if (q != std::string::npos) {
        std::istringstream v(line.substr(q + 9));
        std::string quantity;
        v >> quantity;
        if (quantity.empty()) throw InputError(at + "'quantity:' names no quantity");
        if (stated && quantity != t.quantity)
          throw InputError(at + "a second quantity, '" + printable(quantity) + "' after '" + printable(t.quantity) +
                           "'");
        t.quantity = quantity, stated = true;
      }
      continue;
    }
    if (!header) {
      if (line.rfind("time_s,velocity_m_s", 0) != 0) throw InputError(at + "expected the header time_s,velocity_m_s");
      header = true;
      continue;
    }
    double a = 0, b = 0;
    char tail = 0;
    if (std::sscanf(line.c_str(), "%lf,%lf%c", &a, &b, &tail) != 2) throw InputError(at + "not time_s,velocity_m_s");
    if (!(a > 0 && a <= kTableTimeMax))
      throw InputError(at + "time " + number(a) + " s is not in (0, 3600] s after the release");
    if (!(std::fabs(b) <= kTableSpeedMax))
      throw InputError(at + "velocity " + number(b) + " m/s is not a speed within 10 m/s");
    if (!t.time.empty() && a <= t.time.back()) throw InputError(at + "times must increase");
    t.time.push_back(a), t.velocity.push_back(b), t.line.push_back(n);
  }
  if (t.time.empty()) throw InputError(path + ": no rows");
  if (t.quantity != "front_interval" && t.quantity != "front_cumulative" && t.quantity != "centroid")
    throw InputError(path + ": quantity '" + printable(t.quantity) + "' (front_interval, front_cumulative, centroid)");
  return t;
}

}  // namespace cohesim::app
