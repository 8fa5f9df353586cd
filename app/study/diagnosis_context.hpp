// What the fits of one diagnosis share (FitContext) and every candidate's response (Responses): the single
// candidate's fit (diagnosis_single) and the pair's (diagnosis_mixture) read both.
#pragma once

#include <Eigen/Dense>
#include <functional>
#include <vector>

#include "app/study/calibration.hpp"
#include "app/study/diagnosis.hpp"
#include "app/study/diagnosis_grids.hpp"
#include "app/study/diagnosis_response.hpp"

namespace cohesim::app::diag {

// What every fit of one diagnosis shares: the data, the base's predictive and the experiment y, the fine k grid,
// the base's packings read as experiments, the fit of k alone and the base's covariance at its k, the
// chi-square's scale, the base's AIC, and the tests of a residual (its p-value with `fitted` parameters taken
// off, and the release frame's).
struct FitContext {
  const DiagnosisData& d;
  const Predictive& base;
  const Eigen::VectorXd& y;
  const std::vector<double>& k_fine;
  const LeaveOneSeedOut& pseudo;
  const Fit& alone;
  const Eigen::MatrixXd& sigma0;
  double chi2_scale, aic0;
  std::function<double(double k, const Eigen::VectorXd& z, double fitted)> p_value;
  std::function<double(double k, const Eigen::VectorXd& z)> p_release_frame;

  // A single candidate's improvement is significant below alpha over the number of candidates (Bonferroni).
  double bonferroni() const { return d.alpha / double(d.candidates.size()); }
};

// Every candidate's response: as given, without each seed's runs in turn, and the strengths its fit ranges over.
struct Responses {
  std::vector<std::vector<Read>> as_given;              // [candidate]
  std::vector<std::vector<std::vector<Read>>> without;  // [candidate][seed left out]
  std::vector<std::vector<double>> s_grids;             // [candidate]
};

}  // namespace cohesim::app::diag
