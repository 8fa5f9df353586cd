// The calibration statistics (app/study/calibration.hpp) against analytic answers.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>

#include "app/study/calibration.hpp"
#include "app/study/ensemble.hpp"
#include "engine/case.hpp"
#include "engine/errors.hpp"
#include "engine/file_util.hpp"
#include "engine/run.hpp"
#include "fixtures/tiny_liquid.hpp"

using cohesim::app::calibrate;
using cohesim::app::CalibrationData;
using cohesim::app::Predictive;

namespace {

// Observables linear in k, y_j = a_j + b_j k, on a grid of k; `seeds` runs per k with seed-to-seed noise tau
// (drawn), the experiment at k_true with its own seed noise and measurement noise sigma. `common`: a packing's
// shift of every observable together, common u_p (a packing that falls faster is faster at every time).
CalibrationData linear_experiment(double k_true, double sigma, double tau, int seeds, std::mt19937& rng,
                                  double common = 0) {
  const std::vector<double> a = {0.01, 0.02, 0.015, 0.03}, b = {1e-5, 2e-5, 3e-5, 4e-5};
  std::normal_distribution<double> unit(0.0, 1.0);
  CalibrationData d;
  for (double k = 0; k <= 10000; k += 1000) d.k.push_back(k);
  for (double k : d.k) {
    std::vector<std::vector<double>> at_k;
    for (int s = 0; s < seeds; ++s) {
      std::vector<double> y;
      const double packing = common * unit(rng);
      for (size_t j = 0; j < a.size(); ++j) y.push_back(a[j] + b[j] * k + packing + tau * unit(rng));
      at_k.push_back(y);
    }
    d.runs.push_back(at_k);
  }
  const double packing = common * unit(rng);
  for (size_t j = 0; j < a.size(); ++j) {
    d.measured.push_back(a[j] + b[j] * k_true + packing + tau * unit(rng) + sigma * unit(rng));
    d.noise.push_back(sigma);
  }
  return d;
}

}  // namespace

TEST(Calibration, LinearModelGivesTheAnalyticPosterior) {
  // No seed noise: the posterior of a linear Gaussian model with a flat prior is N(k_hat, sigma^2 / sum b^2),
  // k_hat = sum b_j (y_j - a_j) / sum b^2; its 90% interval is k_hat -/+ 1.6449 sd.
  std::mt19937 rng(7);
  const double sigma = 0.0438;  // sd = sigma / |b| = 800 J/m^3
  const CalibrationData d = linear_experiment(5200.0, sigma, 0.0, 3, rng);
  const std::vector<double> a = {0.01, 0.02, 0.015, 0.03}, b = {1e-5, 2e-5, 3e-5, 4e-5};
  double num = 0, b2 = 0;
  for (size_t j = 0; j < a.size(); ++j) num += b[j] * (d.measured[j] - a[j]), b2 += b[j] * b[j];
  const double k_hat = num / b2, sd = sigma / std::sqrt(b2);
  ASSERT_GT(k_hat - 2 * sd, 0.0);
  ASSERT_LT(k_hat + 2 * sd, 10000.0);
  const auto r = calibrate(d);
  EXPECT_NEAR(r.k_best, k_hat, 50.0);  // the fine grid: 50 J/m^3
  EXPECT_NEAR(r.posterior_low, k_hat - 1.6449 * sd, 15.0);
  EXPECT_NEAR(r.posterior_high, k_hat + 1.6449 * sd, 15.0);
  // The reported interval holds the posterior's, and reaches no further than its packing floor does.
  EXPECT_LE(r.k_low, r.posterior_low);
  EXPECT_GE(r.k_high, r.posterior_high);
  EXPECT_GE(r.k_low, std::min(r.posterior_low, r.k_best - r.k_floor_z * r.k_packing_sd) - 1e-6);
  EXPECT_LE(r.k_high, std::max(r.posterior_high, r.k_best + r.k_floor_z * r.k_packing_sd) + 1e-6);
  EXPECT_NEAR(r.k_sd, sd, 0.01 * sd);
  EXPECT_FALSE(r.at_edge);
  // The correlation method: the misfit's minimum lies at the grid point nearest k_hat (or its neighbour).
  EXPECT_LT(std::abs(r.k_correlation - k_hat), 1000.0);
}

TEST(Calibration, AFitPinnedAtTheGridsEndIsCensoredThereNotCountedAsNoError) {
  // 4000 errors of sd 2: the RMS of them all is 2 (within 3%). Those below 0 pinned at an end made at that
  // end (c = 0): counted as 0 the RMS is 2 / √2; censored, the sd is 2 again. Those beyond 1.5 pinned 1.5 off
  // their end: counted there the RMS falls below 2; censored, 2 again.
  std::mt19937 rng(41);
  std::normal_distribution<double> normal(0.0, 2.0);
  std::vector<double> errors(4000), none(4000, -1.0), at_zero(4000, -1.0), beyond(4000, -1.0);
  for (size_t i = 0; i < errors.size(); ++i) {
    errors[i] = normal(rng);
    if (errors[i] < 0) at_zero[i] = 0.0;
    if (errors[i] > 1.5) beyond[i] = 1.5;
  }
  using cohesim::app::censored_rms;
  EXPECT_NEAR(censored_rms(errors, none), 2.0, 0.06);
  std::vector<double> as_zero = errors, as_bound = errors;
  for (size_t i = 0; i < errors.size(); ++i) {
    if (at_zero[i] >= 0) as_zero[i] = 0;
    if (beyond[i] >= 0) as_bound[i] = 1.5;
  }
  EXPECT_NEAR(censored_rms(as_zero, none), 2.0 / std::sqrt(2.0), 0.06);
  EXPECT_NEAR(censored_rms(as_zero, at_zero), 2.0, 0.08);
  EXPECT_LT(censored_rms(as_bound, none), 1.7);
  EXPECT_NEAR(censored_rms(as_bound, beyond), 2.0, 0.08);
  // Every fit pinned: the likelihood has no maximum, the bounds' RMS is what is known.
  EXPECT_NEAR(censored_rms({1.0, -2.0}, {1.0, 2.0}), std::sqrt(2.5), 1e-12);
  // The entries of pinned_beyond.
  using cohesim::app::pinned_beyond;
  EXPECT_EQ(pinned_beyond(2500, 3000, 2500, 3500), 500.0);
  EXPECT_EQ(pinned_beyond(3500, 3500, 2500, 3500), 0.0);
  EXPECT_LT(pinned_beyond(3100, 3000, 2500, 3500), 0.0);
}

TEST(Calibration, APackingsErrorsThatMoveTogetherCarryOneDegreeOfFreedom) {
  // 3 packings read at 5 grid points. Each packing's error the same at every point: 3 degrees of freedom,
  // the floor's reach Student's t(3) of the sd, 2.353. Errors independent of the grid point: near 15, and t(15)
  // is 1.753 (the estimated correlation scatters about 0, so a few more or less).
  std::mt19937 rng(43);
  std::normal_distribution<double> normal;
  std::vector<double> together, apart, free(15, -1.0);
  std::vector<size_t> packing;
  for (size_t p = 0; p < 3; ++p) {
    const double its = normal(rng);
    for (int g = 0; g < 5; ++g) together.push_back(its), apart.push_back(normal(rng)), packing.push_back(p);
  }
  using cohesim::app::packing_scatter;
  const auto one = packing_scatter(together, free, packing, 1.0);
  EXPECT_NEAR(one.z, 2.353, 0.001);
  double rms = 0;
  for (double e : together) rms += e * e / 15;
  EXPECT_NEAR(one.sd, std::sqrt(rms), 1e-12);
  EXPECT_NEAR(one.reach(), one.z * one.sd, 1e-12);
  const auto many = packing_scatter(apart, free, packing, 1.0);
  EXPECT_LT(many.z, 2.0);
  EXPECT_GT(many.z, 1.645);
  // One error a packing (a fit's scatter at one grid point): as many degrees of freedom as packings.
  EXPECT_NEAR(packing_scatter({0.5, -1.0, 0.2}, {-1, -1, -1}, {0, 1, 2}, 1.0).z, 2.353, 0.001);
  EXPECT_THROW(packing_scatter({0.5}, {-1}, {0, 1}, 1.0), cohesim::InputError);
}

TEST(Calibration, NinetyPercentIntervalsCoverTheTruthNinetyPercentOfTheTime) {
  // With seed-to-seed scatter estimated from 3 seeds and measurement noise: over 400 experiments the 90%
  // interval covers the truth close to 90% of the time, and is not wider than the exact posterior would be
  // by more than 60%: the packing floor reaches Student's t of a scatter estimated from the 3 packings at the
  // two grid points about the fit, not the normal's 1.645 of a scatter known.
  std::mt19937 rng(std::getenv("COHESIM_TEST_SEED") ? unsigned(std::atoi(std::getenv("COHESIM_TEST_SEED"))) : 11u);
  std::uniform_real_distribution<double> truth(3000.0, 7000.0);
  int covered = 0;
  double width = 0;
  const int trials = 400;
  const double sigma = 0.02, tau = 0.02;
  for (int i = 0; i < trials; ++i) {
    const double k = truth(rng);
    const auto r = calibrate(linear_experiment(k, sigma, tau, 3, rng));
    covered += r.k_low <= k && k <= r.k_high;
    width += (r.k_high - r.k_low) / trials;
  }
  const double b2 = 1e-10 + 4e-10 + 9e-10 + 16e-10;
  const double exact = 2 * 1.6449 * std::sqrt((sigma * sigma + tau * tau) / b2);  // the truth's own scatter known
  std::printf("coverage %.3f, mean interval width %.0f J/m^3 (exact posterior %.0f)\n", double(covered) / trials, width,
              exact);
  EXPECT_GE(covered, int(0.85 * trials));
  EXPECT_LE(covered, int(0.96 * trials));
  EXPECT_LT(width, 1.6 * exact);
  EXPECT_GT(width, 0.8 * exact);
}

TEST(Calibration, ThePackingSdIsTheScatterOfKOverPackings) {
  // Packings that shift all 4 observables together (sd 0.03, against 0.005 of their own and 0.005 of noise),
  // from 3 seeds a grid point: over 200 experiments the packing sd of k matches the RMS of the fitted k about
  // the truth within 25%, and the 90% interval, which reaches Student's t of it, covers the truth 85-97% of the
  // time.
  std::mt19937 rng(std::getenv("COHESIM_TEST_SEED") ? unsigned(std::atoi(std::getenv("COHESIM_TEST_SEED"))) : 5u);
  std::uniform_real_distribution<double> truth(3000.0, 7000.0);
  const int trials = 200;
  int covered = 0, covered_by_posterior = 0;
  double off2 = 0, packing_sd = 0;
  for (int i = 0; i < trials; ++i) {
    const double k = truth(rng);
    const auto r = calibrate(linear_experiment(k, 0.005, 0.005, 3, rng, 0.03));
    off2 += std::pow(r.k_best - k, 2) / trials;
    packing_sd += r.k_packing_sd / trials;
    covered += r.k_low <= k && k <= r.k_high;
    covered_by_posterior += r.posterior_low <= k && k <= r.posterior_high;
  }
  std::printf("packing sd %.0f J/m^3 against an RMS error of %.0f; coverage %.3f (the posterior alone %.3f)\n",
              packing_sd, std::sqrt(off2), double(covered) / trials, double(covered_by_posterior) / trials);
  EXPECT_NEAR(packing_sd, std::sqrt(off2), 0.25 * std::sqrt(off2));
  EXPECT_GE(covered, int(0.85 * trials));
  EXPECT_LE(covered, int(0.97 * trials));
  EXPECT_GE(covered, covered_by_posterior);
}

TEST(Calibration, ANoiseTheRunsShareIsCountedOnce) {
  // Two observables, 3 seeds at each of 2 grid points. The first: every run reads the same (the blob at rest,
  // on the same pixel), so the shared rounding r is the floor of its variance, r^2, not 0. The second: seeds
  // 0, 0 and 3 r apart, scatter 3 r^2 (sample variance), inflated by 1 + 1/3 for the seed mean: 4 r^2, which
  // holds the rounding already, plus the clip's own noise, sqrt(noise^2 - r^2).
  const double r = 0.4e-3 / std::sqrt(12.0);
  CalibrationData d;
  d.k = {1000, 2000};
  d.runs = {{{1e-2, 5e-3}, {1e-2, 5e-3}, {1e-2, 5e-3 + 3 * r}}, {{1e-2, 5e-3}, {1e-2, 5e-3}, {1e-2, 5e-3 + 3 * r}}};
  d.measured = {1e-2, 5e-3};
  d.noise = {r, 2 * r};
  d.shared_noise = {r, r};
  const Eigen::VectorXd v = Predictive(d, 1.0).covariance(1500).diagonal();
  EXPECT_NEAR(v[0], r * r, 1e-6 * r * r);
  EXPECT_NEAR(v[1], 4 * r * r + 3 * r * r, 1e-6 * r * r);
  EXPECT_NEAR(d.own_noise(1), std::sqrt(3.0) * r, 1e-12);
  // The Student t's degrees of freedom over a subset (Welch-Satterthwaite, 2 grid points x 2 from the seeds):
  // the first's variance is the floor, known, none estimated (infinite); the second's 7 r^2, 4 r^2 of it
  // estimated, 4 (7/4)^2; both, 8 r^2 and 4 r^2, 4 x 2^2.
  const Predictive p(d, 1.0);
  EXPECT_TRUE(std::isinf(p.dof(1500, std::vector<Eigen::Index>{0})));
  EXPECT_NEAR(p.dof(1500, std::vector<Eigen::Index>{1}), 4 * std::pow(7.0 / 4.0, 2), 1e-9);
  EXPECT_NEAR(p.dof(1500, std::vector<Eigen::Index>{0, 1}), 16, 1e-9);
  // Without it the rounding is counted twice on the second and is the only variance of the first.
  d.shared_noise.clear();
  const Eigen::VectorXd twice = Predictive(d, 1.0).covariance(1500).diagonal();
  EXPECT_NEAR(twice[1], 4 * r * r + 4 * r * r, 1e-6 * r * r);
  d.shared_noise = {r};
  EXPECT_THROW(Predictive(d, 1.0), cohesim::InputError);
}

TEST(Calibration, TheSeedScatterIsPooledOverEachMetricsNeighbouringTimes) {
  // A front and a width read at 3 times, interleaved as a clip's readings are; 3 seeds (the same at both grid
  // points). In units of r^2 the seeds' sample variances are, front: 3, 0 (all three on one pixel), 9; width:
  // 0, 3, 0. Each pooled with its neighbours in time of its own metric: front 1.5, 4, 4.5; width 1.5, 1, 1.5;
  // times 1 + 1/3 for the seed mean, plus the noise r^2.
  const double r = 1e-4;
  const std::vector<std::vector<double>> seeds = {{0, 1, 5, 0, 0, 0}, {0, 1, 5, 0, 3, 0}, {3, 1, 5, 3, 6, 0}};
  CalibrationData d;
  d.k = {1000, 2000};
  for (int g = 0; g < 2; ++g) {
    d.runs.emplace_back();
    for (const auto& s : seeds) {
      d.runs.back().emplace_back();
      for (double x : s) d.runs.back().back().push_back(x * r);
    }
  }
  d.measured.assign(6, 0.0);
  d.noise.assign(6, r);
  d.series = {"front_depth", "width", "front_depth", "width", "front_depth", "width"};
  const Eigen::MatrixXd c = Predictive(d, 0.0).covariance(1500) / (r * r);
  const double expected[6] = {1.5, 1.5, 4, 1, 4.5, 1.5};
  for (int j = 0; j < 6; ++j) EXPECT_NEAR(c(j, j), 1 + 4.0 / 3 * expected[j], 1e-9) << j;
  // The correlations are kept: the fronts at the first and last times covary by 4.5 over sds sqrt(3) and 3,
  // rescaled to sds sqrt(1.5) and sqrt(4.5): 2.25, times 4/3.
  EXPECT_NEAR(c(0, 4), 3.0, 1e-9);
  // Without the metrics every observable keeps its own variance (the one on a pixel: the noise alone).
  d.series.clear();
  EXPECT_NEAR(Predictive(d, 0.0).covariance(1500)(2, 2) / (r * r), 1.0, 1e-9);
  d.series = {"front_depth"};
  EXPECT_THROW(Predictive(d, 1.0), cohesim::InputError);
}

TEST(Calibration, RefusesInconsistentData) {
  std::mt19937 rng(3);
  CalibrationData d = linear_experiment(5000.0, 0.01, 0.0, 2, rng);
  CalibrationData bad = d;
  bad.noise[1] = 0;
  EXPECT_THROW(calibrate(bad), cohesim::InputError);
  bad = d;
  bad.runs[3][1].pop_back();
  EXPECT_THROW(calibrate(bad), cohesim::InputError);
  bad = d;
  std::swap(bad.k[2], bad.k[3]);
  EXPECT_THROW(calibrate(bad), cohesim::InputError);
  bad = d;
  bad.k.resize(1), bad.runs.resize(1);
  EXPECT_THROW(calibrate(bad), cohesim::InputError);
}
