// A run's metrics.csv read back as columns, and the run read the way a measured table was (its quantity on
// its times): what `compare --table` and `calibrate` set against an experiment.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "app/film/velocity_table.hpp"
#include "engine/measurement.hpp"

namespace cohesim::app {

struct Metrics {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  // Linear interpolation in time (InputError when the run does not reach `time` or lacks the column).
  double at(double time, const std::string& column) const;
};

// InputError when the file is missing or has no rows.
Metrics read_metrics(const std::filesystem::path& file);

// The run's value of the table's quantity at each of its times (m/s, downward): front_interval, the front's
// mean speed since the previous row (or the release); front_cumulative, since the release; centroid, u_p.
std::vector<double> table_reading(const Metrics& m, const VelocityTable& t);
// The same reading as an experiment with measurement effects made it (engine/measurement.hpp): at nominal
// time t the state of t + time_origin, lengths times the scale, v over the velocity window when one is set.
std::vector<double> table_reading(const Metrics& m, const VelocityTable& t, const Measurement& measurement);

}  // namespace cohesim::app
