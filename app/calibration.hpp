// Calibrating k against an experiment from an ensemble of runs on a grid of k values and several seeds.
//
// Observables y_j (the measured velocities at a table's times, or the blob's front depth and width at the
// footage's times) are set against the same quantities of every run. Two estimates:
//  - the paper's correlation method: the RMS difference between the seed-mean run and the measurement at each
//    grid k; the best k is the minimum (refined by a parabola through it and its neighbours);
//  - a likelihood: the experiment is one more realisation of the random packing, measured with noise, so
//    y ~ N(mu(k), Sigma(k)) with mu the seed mean, Sigma = diag(sigma_m^2) + (1 + 1/n) C(k) and C the
//    seed-to-seed covariance of the n seeds (between grid points mu and C are interpolated linearly in k).
//    With a flat prior on the grid's range the posterior gives the best k (its mode) and the 90% central
//    credible interval (its 5% and 95% quantiles).
#pragma once

#include <string>
#include <vector>

namespace cohesim::app {

struct CalibrationData {
  std::vector<double> k;                               // the grid, increasing (J/m^3)
  std::vector<std::vector<std::vector<double>>> runs;  // [grid point][seed][observable]
  std::vector<double> measured, noise;                 // [observable]; noise: the measurement's sd
};

struct CalibrationResult {
  std::vector<double> misfit;  // [grid point] RMS of seed mean − measured
  std::vector<double> spread;  // [grid point] RMS over observables of the seed-to-seed sd
  double k_correlation = 0;    // the correlation method's best k
  std::vector<double> k_fine, posterior;  // the posterior density on a fine grid (1/(J/m^3))
  double k_best = 0, k_low = 0, k_high = 0;  // mode and 90% interval
  double k_mean = 0, k_sd = 0;
  bool at_edge = false;  // the interval touches the grid's end: widen the grid
};

// InputError when the shapes disagree, the grid has fewer than 2 points or a noise is not positive.
CalibrationResult calibrate(const CalibrationData& data);

}  // namespace cohesim::app
