// A Table-3-like experiment made from a run: the front's mean speed over each 0.05 s up to `last`, read as
// the paper read its film, plus Gaussian noise; `time_origin` reads the state of t + time_origin at each
// nominal time t (a release picked late on the film; picked early, the blob at rest before it). The run's
// metrics are interpolated linearly in time.
#pragma once

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "engine/file_util.hpp"

namespace cohesim::test {

inline std::string synthetic_table(const std::filesystem::path& run, double last, double noise, unsigned seed,
                                   double time_origin = 0.0) {
  std::istringstream in(cohesim::read_file((run / "metrics.csv").string()));
  std::string line;
  std::getline(in, line);
  size_t front = 0;
  {
    std::stringstream h(line);
    std::string c;
    for (size_t i = 0; std::getline(h, c, ','); ++i)
      if (c == "front_z_m") front = i;
  }
  std::vector<double> time, z;
  while (std::getline(in, line)) {
    std::stringstream cells(line);
    std::string c;
    std::vector<double> v;
    while (std::getline(cells, c, ',')) v.push_back(std::strtod(c.c_str(), nullptr));
    time.push_back(v[0]), z.push_back(v[front]);
  }
  auto z_at = [&](double t) {
    if (t < time.front()) return z.front();  // at rest before the release: a time origin early reads it there
    for (size_t i = 0; i + 1 < time.size(); ++i)
      if (time[i] - 1e-9 <= t && t <= time[i + 1] + 1e-9)
        return z[i] + (z[i + 1] - z[i]) * (t - time[i]) / (time[i + 1] - time[i]);
    ADD_FAILURE() << "the run has no metrics at " << t << " s";
    return 0.0;
  };
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, noise);
  std::string csv = "# quantity: front_interval\ntime_s,velocity_m_s\n";
  for (double t = 0.05, prev = 0.0; t <= last + 1e-9; prev = t, t += 0.05) {
    char row[64];
    std::snprintf(row, sizeof row, "%.2f,%.6f\n", t,
                  (z_at(prev + time_origin) - z_at(t + time_origin)) / (t - prev) + n(rng));
    csv += row;
  }
  return csv;
}

}  // namespace cohesim::test
