#include "app/study/diagnosis_checks.hpp"

#include <cmath>
#include <cstdio>

namespace cohesim::app::diag {

void predict(const Predictive& base, double k, const Eigen::VectorXd& y, const Eigen::VectorXd& shift,
             const Eigen::VectorXd& extra, std::vector<double>& mean, std::vector<double>& sd,
             std::vector<double>& residual) {
  const Eigen::VectorXd mu = base.mean(k) + shift, v = base.covariance(k).diagonal() + extra;
  for (Eigen::Index j = 0; j < mu.size(); ++j) {
    const double s = std::sqrt(v[j]);
    mean.push_back(mu[j]), sd.push_back(s), residual.push_back((y[j] - mu[j]) / s);
  }
}

double gap_reduction(const Predictive& base, const Eigen::VectorXd& y, double k0, double k,
                     const Eigen::VectorXd& shift, const Eigen::VectorXd& extra) {
  const Eigen::VectorXd mu0 = base.mean(k0), mu = base.mean(k);
  // whitened(k, y, shift) reads y − mu(k) − shift: the other model's residual is a shift between the means.
  const double base_under_base = base.whitened(k0, y, Eigen::VectorXd::Zero(y.size())).squaredNorm();
  const double fit_under_base = base.whitened(k0, y, mu + shift - mu0).squaredNorm();
  const double base_under_fit = base.whitened(k, y, mu0 - mu, extra).squaredNorm();
  const double fit_under_fit = base.whitened(k, y, shift, extra).squaredNorm();
  if (!(base_under_base > 0 && base_under_fit > 0)) return 0;
  return 1 - 0.5 * (fit_under_base / base_under_base + fit_under_fit / base_under_fit);
}

std::string not_named_because(bool improves, double p_release_frame, double gap_reduction, double alpha) {
  if (!improves) return "";
  if (p_release_frame < alpha) {
    char p[32];
    std::snprintf(p, sizeof p, "%.4g", p_release_frame);
    return std::string("it moves the release frame (p ") + p + ")";
  }
  return gap_reduction <= 0 ? "the gap does not shrink" : "";
}

}  // namespace cohesim::app::diag
