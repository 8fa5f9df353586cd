#include "app/study/calibration.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <boost/math/special_functions/erf.hpp>
#include <boost/math/tools/minima.hpp>
#include <cmath>
#include <limits>
#include <map>
#include <random>

#include "engine/errors.hpp"
#include "engine/piecewise_linear.hpp"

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

// The seed covariance with each observable's variance replaced by its mean over the observable and its
// neighbours in time within its metric (the one before and the one after: the mean of a variance that changes
// linearly in time is its value at the middle). The correlations are kept: the rows and columns are scaled by
// the ratio of the sds. A variance of 0 has no correlations to keep and takes the mean alone.
Eigen::MatrixXd pooled_in_time(const Eigen::MatrixXd& c, const std::vector<std::string>& series) {
  const Eigen::Index m = c.rows();
  Eigen::VectorXd v(m), scale = Eigen::VectorXd::Ones(m);
  for (Eigen::Index j = 0; j < m; ++j) {
    double sum = c(j, j);
    int count = 1;
    for (int dir : {-1, 1})
      for (Eigen::Index q = j + dir; q >= 0 && q < m; q += dir)
        if (series[size_t(q)] == series[size_t(j)]) {
          sum += c(q, q), ++count;
          break;
        }
    v[j] = sum / count;
    if (c(j, j) > 0) scale[j] = std::sqrt(v[j] / c(j, j));
  }
  Eigen::MatrixXd r = scale.asDiagonal() * c * scale.asDiagonal();
  for (Eigen::Index j = 0; j < m; ++j) r(j, j) = v[j];
  return r;
}

}  // namespace

Predictive::Predictive(const CalibrationData& d, double shrinkage) : k_(d.k) {
  const size_t g = d.k.size(), m = d.measured.size();
  if (g < 2) throw InputError("calibration needs at least 2 values of k");
  if (d.runs.size() != g)
    throw InputError("calibration: runs for " + std::to_string(d.runs.size()) + " of " + std::to_string(g) +
                     " values of k");
  if (m == 0 || d.noise.size() != m) throw InputError("calibration: no observables, or their noise is missing");
  for (double s : d.noise)
    if (!(s > 0)) throw InputError("calibration: a measurement noise must be > 0");
  for (size_t i = 1; i < g; ++i)
    if (!(d.k[i] > d.k[i - 1])) throw InputError("calibration: the values of k must increase");
  std::vector<Moments> mom;
  for (const auto& at_k : d.runs) {
    if (at_k.empty()) throw InputError("calibration: a value of k without runs");
    for (const auto& r : at_k)
      if (r.size() != m)
        throw InputError("calibration: a run gives " + std::to_string(r.size()) + " observables, not " +
                         std::to_string(m));
    mom.push_back(moments(at_k, m));
    mean_.push_back(mom.back().mean);
    seeds_ = at_k.size();
  }
  // The seed covariance from a handful of seeds is itself uncertain (2 degrees of freedom for 3 seeds), which
  // would make the likelihood overconfident: it is pooled over each grid point and its neighbours (the
  // spread changes slowly with k), tripling the degrees of freedom; and scaled by 1/m + 1/n: the scatter of
  // the mean of the experiment's m drops, and the uncertainty of the seed mean.
  if (!d.series.empty() && d.series.size() != m)
    throw InputError("calibration: " + std::to_string(d.series.size()) + " metric names for " + std::to_string(m) +
                     " observables");
  if (!d.shared_noise.empty() && d.shared_noise.size() != m)
    throw InputError("calibration: " + std::to_string(d.shared_noise.size()) + " shared noises for " +
                     std::to_string(m) + " observables");
  if (d.drops < 1) throw InputError("calibration: an experiment of " + std::to_string(d.drops) + " drops");
  const double inflate = 1.0 / double(d.drops) + 1.0 / double(std::max<size_t>(seeds_, 1));
  for (size_t i = 0; i < g; ++i) {
    const size_t lo = i ? i - 1 : 0, hi = std::min(g - 1, i + 1);
    Eigen::MatrixXd pooled = Eigen::MatrixXd::Zero(Eigen::Index(m), Eigen::Index(m));
    for (size_t q = lo; q <= hi; ++q) pooled += mom[q].cov / double(hi - lo + 1);
    if (!d.series.empty()) pooled = pooled_in_time(pooled, d.series);
    if (shrinkage > 0) pooled = (1 - shrinkage) * pooled + shrinkage * Eigen::MatrixXd(pooled.diagonal().asDiagonal());
    pooled_.push_back(inflate * pooled);
    // A noise the runs share is in the scatter already, or its floor where the runs agree closer than it.
    Eigen::VectorXd estimated = pooled_.back().diagonal();  // 0 where the floor, a known variance, stands instead
    for (size_t j = 0; j < d.shared_noise.size(); ++j) {
      double& v = pooled_.back()(Eigen::Index(j), Eigen::Index(j));
      const double floor = d.shared_noise[j] * d.shared_noise[j];
      if (v <= floor) v = floor, estimated[Eigen::Index(j)] = 0;
    }
    pooled_diagonal_.push_back(pooled_.back().diagonal());
    estimated_diagonal_.push_back(estimated);
    dof_.push_back(double((hi - lo + 1) * (seeds_ - 1)));
  }
  // The error of the linear interpolation between grid points, f(1 − f)h²/2 |μ''| at a fraction f of an
  // interval h (the remainder of linear interpolation), which the seed scatter does not carry: a k response
  // that changes its shape with k leaves it in every experiment between grid points. μ'' from the second
  // divided difference of the seed means at each interior grid point, D = a μ₋ + b μ₀ + c μ₊ with
  // a = 2/(h₋(h₋ + h₊)), c = 2/(h₊(h₋ + h₊)), b = −(a + c); its square less the variance the seed means' own
  // scatter gives it, a² v₋ + b² v₀ + c² v₊ (v the variance of a seed mean), floored at 0; and none at a grid
  // point where the response is straight within that scatter: where Σ D²/var(D) over the observables stays
  // below its chi-square's 99% quantile.
  curvature2_.assign(g, Eigen::VectorXd::Zero(Eigen::Index(m)));
  const double straight_within_scatter =
      boost::math::quantile(boost::math::complement(boost::math::chi_squared_distribution<double>(double(m)), 0.01));
  auto mean_variance = [&](size_t q) { return Eigen::VectorXd(mom[q].cov.diagonal() / double(d.runs[q].size())); };
  for (size_t i = 1; seeds_ >= 2 && i + 1 < g; ++i) {  // one seed: no scatter to tell a bend from
    const double hl = d.k[i] - d.k[i - 1], hr = d.k[i + 1] - d.k[i];
    const double a = 2 / (hl * (hl + hr)), c = 2 / (hr * (hl + hr)), b = -(a + c);
    const Eigen::VectorXd second = a * mom[i - 1].mean + b * mom[i].mean + c * mom[i + 1].mean;
    const Eigen::VectorXd spread =
        a * a * mean_variance(i - 1) + b * b * mean_variance(i) + c * c * mean_variance(i + 1);
    if (!(spread.minCoeff() > 0)) continue;
    if (second.cwiseAbs2().cwiseQuotient(spread).sum() <= straight_within_scatter) continue;
    curvature2_[i] = (second.cwiseAbs2() - spread).cwiseMax(0.0);
  }
  noise_ = Eigen::MatrixXd::Zero(Eigen::Index(m), Eigen::Index(m));
  for (size_t j = 0; j < m; ++j) noise_(Eigen::Index(j), Eigen::Index(j)) = std::pow(d.own_noise(j), 2);
  noise_diagonal_ = noise_.diagonal();
  diagonal_ = shrinkage >= 1;
}

double CalibrationData::own_noise(size_t j) const {
  const double shared = shared_noise.empty() ? 0.0 : std::min(shared_noise[j], noise[j]);
  return std::sqrt(std::max(0.0, noise[j] * noise[j] - shared * shared));  // >= 0 under a fused multiply-add too
}

Eigen::VectorXd Predictive::interpolation_variance(size_t i, double f) const {
  const double h = k_[i + 1] - k_[i], e = 0.5 * f * (1 - f) * h * h;
  // The larger of the two ends' estimates (an end of the grid has none: its neighbour's alone).
  return e * e * curvature2_[i].cwiseMax(curvature2_[i + 1]);
}

Eigen::VectorXd Predictive::variance(double k, const Eigen::VectorXd& extra) const {
  const auto [i, f] = locate(k);
  Eigen::VectorXd v =
      noise_diagonal_ + (1 - f) * pooled_diagonal_[i] + f * pooled_diagonal_[i + 1] + interpolation_variance(i, f);
  if (extra.size()) v += extra;
  return v;
}

std::pair<size_t, double> Predictive::locate(double k) const {
  const Bracket b = bracket(k_, k);
  return {b.lo, b.f};
}

Eigen::VectorXd Predictive::mean(double k) const {
  const auto [i, f] = locate(k);
  return (1 - f) * mean_[i] + f * mean_[i + 1];
}

Eigen::MatrixXd Predictive::covariance(double k) const {
  const auto [i, f] = locate(k);
  Eigen::MatrixXd sigma = noise_ + (1 - f) * pooled_[i] + f * pooled_[i + 1];
  sigma.diagonal() += interpolation_variance(i, f);
  return sigma;
}

Eigen::VectorXd Predictive::whitened(double k, const Eigen::VectorXd& y, const Eigen::VectorXd& shift,
                                     const Eigen::VectorXd& extra) const {
  if (diagonal_) return (y - mean(k) - shift).cwiseQuotient(variance(k, extra).cwiseSqrt());
  Eigen::MatrixXd sigma = covariance(k);
  if (extra.size()) sigma.diagonal() += extra;
  const Eigen::LLT<Eigen::MatrixXd> llt(sigma);
  return llt.matrixL().solve(y - mean(k) - shift);
}

double Predictive::dof(double k) const {
  // With the scatter estimated from nu degrees of freedom the predictive is a multivariate Student t
  // (heavier tails than the Gaussian it tends to as nu grows). The known measurement noise adds degrees
  // of freedom as in Welch-Satterthwaite, nu_eff = nu (tr Sigma / tr scatter)^2: without seed scatter the
  // likelihood is the Gaussian (infinite nu).
  const auto [i, f] = locate(k);
  const double scatter = (1 - f) * pooled_diagonal_[i].sum() + f * pooled_diagonal_[i + 1].sum();
  const double share = scatter / (noise_diagonal_.sum() + scatter);
  if (seeds_ < 2) return std::numeric_limits<double>::infinity();
  return ((1 - f) * dof_[i] + f * dof_[i + 1]) / std::max(share * share, 1e-12);
}

double Predictive::dof(double k, const std::vector<Eigen::Index>& subset) const {
  // Welch-Satterthwaite over the subset's variances alone, a variance at its shared noise's floor known as
  // the measurement noise is: nu_eff = nu (sum Sigma_jj / sum estimated_jj)^2.
  const auto [i, f] = locate(k);
  double total = 0, estimated = 0;
  for (Eigen::Index j : subset) {
    total += noise_diagonal_[j] + (1 - f) * pooled_diagonal_[i][j] + f * pooled_diagonal_[i + 1][j];
    estimated += (1 - f) * estimated_diagonal_[i][j] + f * estimated_diagonal_[i + 1][j];
  }
  if (seeds_ < 2 || !(estimated > 0)) return std::numeric_limits<double>::infinity();
  return ((1 - f) * dof_[i] + f * dof_[i + 1]) * std::pow(total / estimated, 2);
}

double Predictive::log_likelihood(double k, const Eigen::VectorXd& y, const Eigen::VectorXd& shift,
                                  const Eigen::VectorXd& extra) const {
  Eigen::VectorXd z;
  double log_det = 0;
  if (diagonal_) {
    const Eigen::VectorXd v = variance(k, extra);
    z = (y - mean(k) - shift).cwiseQuotient(v.cwiseSqrt());
    log_det = v.array().log().sum();
  } else {
    Eigen::MatrixXd sigma = covariance(k);
    if (extra.size()) sigma.diagonal() += extra;
    const Eigen::LLT<Eigen::MatrixXd> llt(sigma);
    z = llt.matrixL().solve(y - mean(k) - shift);
    for (Eigen::Index j = 0; j < sigma.rows(); ++j) log_det += 2 * std::log(llt.matrixL()(j, j));
  }
  return student_log_density(log_det, z.squaredNorm(), dof(k), double(z.size()));
}

CalibrationResult calibrate(const CalibrationData& d, double shrinkage) {
  return calibrate(d, shrinkage, leave_one_seed_out(d, shrinkage));
}

CalibrationResult calibrate(const CalibrationData& d, double shrinkage, const LeaveOneSeedOut& pseudo) {
  const Predictive predictive(d, shrinkage);
  const size_t g = d.k.size(), m = d.measured.size();
  const Eigen::Map<const Eigen::VectorXd> y(d.measured.data(), Eigen::Index(m));
  const Eigen::VectorXd none = Eigen::VectorXd::Zero(Eigen::Index(m));
  CalibrationResult r;
  // The correlation method.
  for (size_t i = 0; i < g; ++i) {
    const Moments mom = moments(d.runs[i], m);
    r.misfit.push_back(std::sqrt((mom.mean - y).squaredNorm() / double(m)));
    r.spread.push_back(std::sqrt(std::max(0.0, mom.cov.diagonal().mean())));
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
  std::vector<double> log_l;
  for (size_t i = 0; i + 1 < g; ++i)
    for (int s = 0; s < per + (i + 2 == g ? 1 : 0); ++s) {
      const double f = double(s) / per;
      r.k_fine.push_back((1 - f) * d.k[i] + f * d.k[i + 1]);
      log_l.push_back(predictive.log_likelihood(r.k_fine.back(), y, none));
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
  auto quantile = [&](double q) { return piecewise_linear(cdf, r.k_fine, q); };  // the inverse of the cdf
  r.k_best = r.k_fine[size_t(std::max_element(log_l.begin(), log_l.end()) - log_l.begin())];
  r.k_low = r.posterior_low = quantile(0.05), r.k_high = r.posterior_high = quantile(0.95);
  double mean = 0, second = 0;
  for (size_t i = 1; i < r.k_fine.size(); ++i) {
    const double w = 0.5 * (r.posterior[i - 1] + r.posterior[i]) * (r.k_fine[i] - r.k_fine[i - 1]);
    const double k = 0.5 * (r.k_fine[i - 1] + r.k_fine[i]);
    mean += w * k, second += w * k * k;
  }
  r.k_mean = mean, r.k_sd = std::sqrt(std::max(0.0, second - mean * mean));
  // The packing sd of the mode where it lies, and the interval widened to its reach on each side (within the
  // grid): Student's t on its degrees of freedom times it (k_scatter_at).
  if (!pseudo.experiments.empty()) {
    PackingErrors errors;
    for (const auto& e : pseudo.experiments) {
      size_t best = 0;
      double top_l = -std::numeric_limits<double>::infinity();
      for (size_t i = 0; i < r.k_fine.size(); ++i)
        if (const double l = e.base->log_likelihood(r.k_fine[i], e.y, none); l > top_l) top_l = l, best = i;
      errors.add_k(r.k_fine[best], e.grid_index, e.seed, d.k);
    }
    const PackingScatter k_scatter = k_scatter_at(r.k_best, d.k, errors, pseudo.to_full_base);
    r.k_packing_sd = k_scatter.sd, r.k_floor_z = k_scatter.z;
    r.k_low = std::max(d.k.front(), std::min(r.k_low, r.k_best - k_scatter.reach()));
    r.k_high = std::min(d.k.back(), std::max(r.k_high, r.k_best + k_scatter.reach()));
  }
  // The posterior has not fallen off at an end of the grid: the grid cuts the interval.
  const double peak = *std::max_element(r.posterior.begin(), r.posterior.end());
  r.at_edge = r.posterior.front() > 0.1 * peak || r.posterior.back() > 0.1 * peak;
  return r;
}

double censored_rms(const std::vector<double>& errors, const std::vector<double>& pinned_beyond) {
  if (errors.size() != pinned_beyond.size()) throw InputError("censored_rms: one entry per error");
  double sum2 = 0, largest = 0;
  size_t free = 0;
  std::vector<double> beyond;  // the pinned fits' distances to their end
  for (size_t i = 0; i < errors.size(); ++i) {
    largest = std::max({largest, std::abs(errors[i]), pinned_beyond[i]});
    if (pinned_beyond[i] < 0)
      sum2 += errors[i] * errors[i], ++free;
    else if (pinned_beyond[i] > 0)
      beyond.push_back(pinned_beyond[i]);  // c = 0 adds log 1/2 at every sd: nothing to maximise
  }
  if (free == 0 && beyond.empty()) return 0.0;
  if (beyond.empty()) return std::sqrt(sum2 / double(free));
  if (free == 0) {  // every error only bounded from below (the likelihood grows without end): the bounds' RMS
    double c2 = 0;
    for (double c : beyond) c2 += c * c;
    return std::sqrt(c2 / double(beyond.size()));
  }
  // log L(σ) = −n log σ − Σ e² / 2σ² + Σ log Q(c / σ), Q(x) = erfc(x / √2) / 2; maximised over log σ.
  auto minus_log_l = [&](double log_sd) {
    const double sd = std::exp(log_sd);
    double l = -double(free) * log_sd - sum2 / (2 * sd * sd);
    for (double c : beyond) l += std::log(0.5 * boost::math::erfc(c / (sd * std::sqrt(2.0))));
    return -l;
  };
  const double scale = largest > 0 ? largest : 1.0;
  const auto best =
      boost::math::tools::brent_find_minima(minus_log_l, std::log(scale * 1e-3), std::log(scale * 1e3), 40);
  return std::exp(best.first);
}

PackingScatter packing_scatter(const std::vector<double>& errors, const std::vector<double>& pinned_beyond,
                               const std::vector<size_t>& packing, double to_full_base) {
  if (packing.size() != errors.size()) throw InputError("packing_scatter: one packing per error");
  PackingScatter r;
  r.sd = censored_rms(errors, pinned_beyond) * to_full_base;
  // ρ: the mean product of two errors of one packing over the mean square.
  std::map<size_t, std::pair<double, double>> of;  // packing: (sum, sum of squares) of its errors
  std::map<size_t, size_t> count;
  double squares = 0;
  for (size_t i = 0; i < errors.size(); ++i) {
    of[packing[i]].first += errors[i], of[packing[i]].second += errors[i] * errors[i], ++count[packing[i]];
    squares += errors[i] * errors[i];
  }
  double products = 0, pairs = 0;
  for (const auto& [p, sums] : of)
    products += sums.first * sums.first - sums.second, pairs += double(count[p]) * double(count[p] - 1);
  const double n = double(errors.size());
  const double rho = pairs > 0 && squares > 0 ? std::clamp((products / pairs) / (squares / n), 0.0, 1.0) : 0.0;
  const double per_packing = n / double(of.size());
  const double dof = n / (1 + (per_packing - 1) * rho);
  if (dof >= 1) r.z = boost::math::quantile(boost::math::students_t_distribution<double>(dof), 0.95);
  return r;
}

void PackingErrors::add(double error, size_t seed, size_t grid_index) {
  errors.push_back(error), pinned.push_back(-1), packing.push_back(seed), at.push_back(grid_index);
}

void PackingErrors::add_k(double fitted, size_t grid_index, size_t seed, const std::vector<double>& grid) {
  add(fitted - grid[grid_index], seed, grid_index);
  pinned.back() = pinned_beyond(fitted, grid[grid_index], grid.front(), grid.back());
}

PackingScatter packing_scatter(const PackingErrors& e, double to_full_base) {
  return packing_scatter(e.errors, e.pinned, e.packing, to_full_base);
}

PackingScatter k_scatter_at(double k, const std::vector<double>& grid, const PackingErrors& e, double to_full_base) {
  const Bracket b = bracket(grid, k);
  PackingErrors near;
  for (size_t i = 0; i < e.errors.size(); ++i)
    if (e.at[i] == b.lo || e.at[i] == b.hi)
      near.add(e.errors[i], e.packing[i], e.at[i]), near.pinned.back() = e.pinned[i];
  return packing_scatter(near, to_full_base);
}

double pinned_beyond(double fitted, double made_at, double front, double back) {
  const double tolerance = 1e-9 * (back - front);
  if (fitted <= front + tolerance) return std::max(0.0, made_at - front);
  if (fitted >= back - tolerance) return std::max(0.0, back - made_at);
  return -1;
}

LeaveOneSeedOut leave_one_seed_out(const CalibrationData& data, double shrinkage) {
  LeaveOneSeedOut r;
  size_t n = data.runs.front().size();
  for (const auto& at : data.runs) n = std::min(n, at.size());
  if (n < 3) return r;
  r.to_full_base = std::sqrt((1.0 / double(data.drops) + 1.0 / double(n)) / (1 + 1.0 / double(n - 1)));
  std::mt19937_64 stream(20190611);
  std::normal_distribution<double> normal;
  // One drop's data: its noise sqrt(m) times the mean's.
  CalibrationData one = data;
  one.drops = 1;
  const double per_drop = std::sqrt(double(data.drops));
  for (double& s : one.noise) s *= per_drop;
  for (double& s : one.shared_noise) s *= per_drop;
  for (size_t left = 0; left < n; ++left) {
    CalibrationData rest = one;
    for (auto& at : rest.runs) at.erase(at.begin() + std::ptrdiff_t(left));
    const auto base = std::make_shared<const Predictive>(rest, shrinkage);
    for (size_t i = 0; i < data.runs.size(); ++i) {
      const auto& run = data.runs[i][left];
      Eigen::VectorXd y(Eigen::Index(run.size()));
      for (size_t j = 0; j < run.size(); ++j) y[Eigen::Index(j)] = run[j] + one.own_noise(j) * normal(stream);
      r.experiments.push_back({base, y, i, left});
    }
  }
  return r;
}

}  // namespace cohesim::app
