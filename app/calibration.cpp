#include "app/calibration.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "engine/errors.hpp"

namespace cohesim::app {
namespace {

struct Moments {
  Eigen::VectorXd mean;
  Eigen::MatrixXd cov;  // sample covariance over seeds (n − 1 in the denominator; zero for one seed)
};

Moments moments(const std::vector<std::vector<double>>& seeds, size_t m) {
  const size_t n = seeds.size();
  Moments r{Eigen::VectorXd::Zero(Eigen::Index(m)), Eigen::MatrixXd::Zero(Eigen::Index(m), Eigen::Index(m))};
  for (const auto& s : seeds) r.mean += Eigen::Map<const Eigen::VectorXd>(s.data(), Eigen::Index(m));
  r.mean /= double(n);
  if (n < 2) return r;
  for (const auto& s : seeds) {
    const Eigen::VectorXd d = Eigen::Map<const Eigen::VectorXd>(s.data(), Eigen::Index(m)) - r.mean;
    r.cov += d * d.transpose();
  }
  r.cov /= double(n - 1);
  return r;
}

}  // namespace

CalibrationResult calibrate(const CalibrationData& d) {
  const size_t g = d.k.size(), m = d.measured.size();
  if (g < 2) throw InputError("calibration needs at least 2 values of k");
  if (d.runs.size() != g) throw InputError("calibration: runs for " + std::to_string(d.runs.size()) + " of " + std::to_string(g) + " values of k");
  if (m == 0 || d.noise.size() != m) throw InputError("calibration: no observables, or their noise is missing");
  for (double s : d.noise)
    if (!(s > 0)) throw InputError("calibration: a measurement noise must be > 0");
  for (size_t i = 1; i < g; ++i)
    if (!(d.k[i] > d.k[i - 1])) throw InputError("calibration: the values of k must increase");
  std::vector<Moments> mom;
  size_t seeds = 0;
  for (const auto& at_k : d.runs) {
    if (at_k.empty()) throw InputError("calibration: a value of k without runs");
    for (const auto& r : at_k)
      if (r.size() != m) throw InputError("calibration: a run gives " + std::to_string(r.size()) + " observables, not " + std::to_string(m));
    mom.push_back(moments(at_k, m));
    seeds = at_k.size();
  }
  // The seed covariance from a handful of seeds is itself uncertain (2 degrees of freedom for 3 seeds), which
  // would make the likelihood overconfident: it is pooled over each grid point and its neighbours (the
  // spread changes slowly with k), tripling the degrees of freedom.
  std::vector<Eigen::MatrixXd> pooled(g);
  std::vector<double> dof(g);
  for (size_t i = 0; i < g; ++i) {
    const size_t lo = i ? i - 1 : 0, hi = std::min(g - 1, i + 1);
    pooled[i] = Eigen::MatrixXd::Zero(Eigen::Index(m), Eigen::Index(m));
    for (size_t q = lo; q <= hi; ++q) pooled[i] += mom[q].cov / double(hi - lo + 1);
    dof[i] = double((hi - lo + 1) * (seeds - 1));
  }
  const Eigen::Map<const Eigen::VectorXd> y(d.measured.data(), Eigen::Index(m));
  CalibrationResult r;
  // The correlation method.
  for (size_t i = 0; i < g; ++i) {
    r.misfit.push_back(std::sqrt((mom[i].mean - y).squaredNorm() / double(m)));
    r.spread.push_back(std::sqrt(std::max(0.0, mom[i].cov.diagonal().mean())));
  }
  const size_t best = size_t(std::min_element(r.misfit.begin(), r.misfit.end()) - r.misfit.begin());
  r.k_correlation = d.k[best];
  if (best > 0 && best + 1 < g) {  // the vertex of the parabola through the minimum and its neighbours
    const double x0 = d.k[best - 1], x1 = d.k[best], x2 = d.k[best + 1];
    const double f0 = r.misfit[best - 1], f1 = r.misfit[best], f2 = r.misfit[best + 1];
    const double den = (x0 - x1) * (x0 - x2) * (x1 - x2);
    const double a = (x2 * (f1 - f0) + x1 * (f0 - f2) + x0 * (f2 - f1)) / den;
    const double b = (x2 * x2 * (f0 - f1) + x1 * x1 * (f2 - f0) + x0 * x0 * (f1 - f2)) / den;
    if (a > 0) r.k_correlation = std::clamp(-b / (2 * a), x0, x2);
  }
  // The likelihood on a fine grid: 20 points per grid interval.
  const int per = 20;
  Eigen::MatrixXd noise = Eigen::MatrixXd::Zero(Eigen::Index(m), Eigen::Index(m));
  for (size_t j = 0; j < m; ++j) noise(Eigen::Index(j), Eigen::Index(j)) = d.noise[j] * d.noise[j];
  const double inflate = 1.0 + 1.0 / double(std::max<size_t>(seeds, 1));
  std::vector<double> log_l;
  for (size_t i = 0; i + 1 < g; ++i)
    for (int s = 0; s < per + (i + 2 == g ? 1 : 0); ++s) {
      const double f = double(s) / per;
      const Eigen::VectorXd mu = (1 - f) * mom[i].mean + f * mom[i + 1].mean;
      const Eigen::MatrixXd scatter = inflate * ((1 - f) * pooled[i] + f * pooled[i + 1]);
      const Eigen::MatrixXd sigma = noise + scatter;
      const Eigen::LLT<Eigen::MatrixXd> llt(sigma);
      const Eigen::VectorXd z = llt.matrixL().solve(y - mu);
      double log_det = 0;
      for (Eigen::Index j = 0; j < Eigen::Index(m); ++j) log_det += 2 * std::log(llt.matrixL()(j, j));
      r.k_fine.push_back((1 - f) * d.k[i] + f * d.k[i + 1]);
      // With the scatter estimated from nu degrees of freedom the predictive is a multivariate Student t
      // (heavier tails than the Gaussian it tends to as nu grows). The known measurement noise adds degrees
      // of freedom as in Welch-Satterthwaite, nu_eff = nu (tr Sigma / tr scatter)^2: without seed scatter the
      // likelihood is the Gaussian.
      const double share = scatter.trace() / sigma.trace();
      const double nu = ((1 - f) * dof[i] + f * dof[i + 1]) / std::max(share * share, 1e-12);
      if (seeds > 1 && nu < 1e4)
        log_l.push_back(-0.5 * log_det - 0.5 * (nu + double(m)) * std::log1p(z.squaredNorm() / nu));
      else
        log_l.push_back(-0.5 * (z.squaredNorm() + log_det));
    }
  const double top = *std::max_element(log_l.begin(), log_l.end());
  std::vector<double> cdf(log_l.size(), 0.0);
  r.posterior.resize(log_l.size());
  for (size_t i = 0; i < log_l.size(); ++i) r.posterior[i] = std::exp(log_l[i] - top);
  for (size_t i = 1; i < log_l.size(); ++i)  // trapezoids
    cdf[i] = cdf[i - 1] + 0.5 * (r.posterior[i - 1] + r.posterior[i]) * (r.k_fine[i] - r.k_fine[i - 1]);
  const double total = cdf.back();
  for (auto& p : r.posterior) p /= total;
  for (auto& c : cdf) c /= total;
  auto quantile = [&](double q) {
    const size_t i = size_t(std::lower_bound(cdf.begin(), cdf.end(), q) - cdf.begin());
    if (i == 0) return r.k_fine.front();
    const double f = (q - cdf[i - 1]) / std::max(cdf[i] - cdf[i - 1], 1e-300);
    return r.k_fine[i - 1] + f * (r.k_fine[i] - r.k_fine[i - 1]);
  };
  r.k_best = r.k_fine[size_t(std::max_element(log_l.begin(), log_l.end()) - log_l.begin())];
  r.k_low = quantile(0.05), r.k_high = quantile(0.95);
  double mean = 0, second = 0;
  for (size_t i = 1; i < r.k_fine.size(); ++i) {
    const double w = 0.5 * (r.posterior[i - 1] + r.posterior[i]) * (r.k_fine[i] - r.k_fine[i - 1]);
    const double k = 0.5 * (r.k_fine[i - 1] + r.k_fine[i]);
    mean += w * k, second += w * k * k;
  }
  r.k_mean = mean, r.k_sd = std::sqrt(std::max(0.0, second - mean * mean));
  // The posterior has not fallen off at an end of the grid: the grid cuts the interval.
  const double peak = *std::max_element(r.posterior.begin(), r.posterior.end());
  r.at_edge = r.posterior.front() > 0.1 * peak || r.posterior.back() > 0.1 * peak;
  return r;
}

}  // namespace cohesim::app
