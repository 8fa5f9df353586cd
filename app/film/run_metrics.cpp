#include "app/film/run_metrics.hpp"

#include <algorithm>
#include <sstream>

#include "engine/errors.hpp"
#include "engine/file_util.hpp"
#include "engine/measurement.hpp"
#include "engine/piecewise_linear.hpp"
#include "engine/run_manifest.hpp"
#include "engine/text_fields.hpp"

namespace fs = std::filesystem;

namespace cohesim::app {

double Metrics::at(double time, const std::string& column) const {
  const size_t c = size_t(std::find(names.begin(), names.end(), column) - names.begin());
  if (c >= names.size()) throw InputError("metrics.csv has no column " + column);
  if (rows.empty() || time < rows.front()[0] - 1e-9 || time > rows.back()[0] + 1e-9)
    throw InputError("the run does not cover t = " + std::to_string(time) + " s");
  const Bracket b = bracket(
      rows.size(), [&](size_t i) { return rows[i][0]; }, time);
  return blend(rows[b.lo][c], rows[b.hi][c], b.f);
}

Metrics read_metrics(const fs::path& file) {
  if (!fs::is_regular_file(file)) throw InputError(file.string() + " does not exist: not a run directory");
  check_run_file(file);
  Metrics m;
  std::istringstream in(read_file(file.string()));
  std::string line;
  std::getline(in, line);
  m.names = csv_cells(line);
  while (std::getline(in, line)) {
    std::vector<double> row;
    for (const std::string& c : csv_cells(line)) row.push_back(std::strtod(c.c_str(), nullptr));
    if (row.size() == m.names.size()) m.rows.push_back(row);
  }
  if (m.rows.empty()) throw InputError(file.string() + " has no rows");
  return m;
}

std::vector<double> table_reading(const Metrics& m, const VelocityTable& t) {
  std::vector<double> v(t.time.size());
  for (size_t i = 0; i < t.time.size(); ++i) {
    const double ti = t.time[i];
    if (t.quantity == "front_interval") {  // s/t over the interval since the previous row (or the release)
      const double from = i ? t.time[i - 1] : 0.0;
      v[i] = (m.at(from, "front_z_m") - m.at(ti, "front_z_m")) / (ti - from);
    } else if (t.quantity == "front_cumulative") {
      v[i] = (m.at(0.0, "front_z_m") - m.at(ti, "front_z_m")) / ti;
    } else {
      v[i] = -m.at(ti, "centroid_vz_m_s");
    }
  }
  return v;
}

std::vector<double> table_reading(const Metrics& m, const VelocityTable& t, const Measurement& e) {
  std::vector<double> v(t.time.size());
  const double t0 = e.time_origin;
  auto state = [&](double time) { return std::max(0.0, time + t0); };  // before the release the blob rests as released
  for (size_t i = 0; i < t.time.size(); ++i) {
    const double ti = t.time[i];
    if (t.quantity == "centroid") {
      v[i] = -e.scale * m.at(state(ti), "centroid_vz_m_s");
      continue;
    }
    const double from = e.velocity_window > 0            ? std::max(0.0, ti - e.velocity_window)
                        : t.quantity == "front_interval" ? (i ? t.time[i - 1] : 0.0)
                                                         : 0.0;
    v[i] = e.scale * (m.at(state(from), "front_z_m") - m.at(state(ti), "front_z_m")) / (ti - from);
  }
  return v;
}

}  // namespace cohesim::app
