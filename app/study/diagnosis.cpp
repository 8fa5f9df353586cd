#include "app/study/diagnosis.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "app/study/diagnosis_alike.hpp"
#include "app/study/diagnosis_checks.hpp"
#include "app/study/diagnosis_distributions.hpp"
#include "app/study/diagnosis_grids.hpp"
#include "app/study/diagnosis_mixture.hpp"
#include "app/study/diagnosis_response.hpp"
#include "app/study/diagnosis_single.hpp"
#include "engine/errors.hpp"
#include "engine/metrics.hpp"

namespace cohesim::app {

using namespace diag;

std::vector<double> DiagnosisData::Candidate::strengths_read() const {
  std::vector<double> s{strength};
  for (const auto& level : more) s.push_back(level.strength);
  return s;
}

double DiagnosisData::Candidate::weakest_read() const {
  double weakest = std::numeric_limits<double>::infinity();
  for (double s : strengths_read())
    if (s > 0) weakest = std::min(weakest, s);
  return weakest;
}

const std::vector<std::vector<double>>& DiagnosisData::Candidate::runs_at(double s) const {
  if (strength == s) return runs;
  for (const auto& level : more)
    if (level.strength == s) return level.runs;
  throw InputError("diagnosis: candidate " + effect + " was not read at strength " + std::to_string(s));
}

std::vector<std::vector<double>>& DiagnosisData::Candidate::runs_at(double s) {
  return const_cast<std::vector<std::vector<double>>&>(std::as_const(*this).runs_at(s));
}

std::string time_window(double t) {
  // Ends included: a reading at 0.2 s (Table 3's first, the mean speed since the release) is the acceleration's.
  const double e = 1e-9;
  return t <= 0.2 + e ? "acceleration" : t <= 0.5 + e ? "deceleration" : t <= 1.0 + e ? "quasi-terminal" : "dispersion";
}

DiagnosisResult diagnose(const DiagnosisData& d) {
  // The seed covariance from a few seeds pooled over neighbouring k has fewer degrees of freedom than there
  // are observables: the fit of a strength would trust the directions it has not seen. Its diagonal alone.
  const Predictive base(d.base, 1.0);
  const size_t m = d.base.measured.size();
  if (d.metric.size() != m || d.window.size() != m || d.time.size() != m)
    throw InputError("diagnosis: names, windows and times must be given for each of the " + std::to_string(m) +
                     " observables");
  const Eigen::Map<const Eigen::VectorXd> y(d.base.measured.data(), Eigen::Index(m));
  const Eigen::VectorXd none = Eigen::VectorXd::Zero(Eigen::Index(m));
  const std::vector<double>& grid = base.grid();
  std::vector<double> k_fine;
  for (size_t i = 0; i + 1 < grid.size(); ++i)
    for (int s = 0; s < 20 + (i + 2 == grid.size() ? 1 : 0); ++s)
      k_fine.push_back(grid[i] + (grid[i + 1] - grid[i]) * s / 20.0);

  // The best k alone for y under a predictive: the fit every test is measured from.
  auto fit_k = [&](const Predictive& p, const Eigen::VectorXd& at) {
    Fit f;
    for (double k : k_fine)
      if (const double l = p.log_likelihood(k, at, none); l > f.log_l) f = {k, 0, l};
    return f;
  };

  // The chi-square's calibration. The likelihood takes each observable's scatter as independent; observables
  // that follow one another (a clip's front, centroid and area all follow the same packing's fall) make a null
  // experiment's chi-square larger than its nominal distribution, an observable read r times over r times as
  // large. Each of the base's packings read as an experiment (leave_one_seed_out) is such a null: the median
  // of its chi-square at its own best k over the nominal median is the scale every chi-square here is read at
  // (at least 1: the nominal test is never made more liberal). The median, so that one packing that fell
  // oddly does not decide it.
  const LeaveOneSeedOut pseudo = leave_one_seed_out(d.base, 1.0);
  std::vector<double> ratios;
  for (const auto& e : pseudo.experiments) {
    const Fit f = fit_k(*e.base, e.y);
    const double dof = double(m) - 1, nu = e.base->dof(f.k);
    const double median = t_squares_upper_quantile(0.5, dof, nu);
    ratios.push_back(e.base->whitened(f.k, e.y, none).squaredNorm() / median);
  }
  const double chi2_scale = ratios.empty() ? 1.0 : std::max(1.0, quantile(ratios, 0.5));
  // The statistic of a residual: |z|² of the standardised residuals over that scale, fitted parameters taken
  // off the count.
  auto p_value = [&](double k, const Eigen::VectorXd& z, double fitted) {
    return t_squares_survival(z.squaredNorm() / chi2_scale, double(z.size()) - fitted, base.dof(k));
  };
  // The release frame's (the observables at t = 0, a clip's first): nothing in the fluid has acted on the
  // blob yet, so only the reading can move it there, and a fit that moves it where the experiment shows it
  // unmoved is contradicted by the one frame that tells the reading from the physics. 1 when there is none (a
  // table's first velocity is a mean over the first interval).
  std::vector<Eigen::Index> release_frame;
  for (size_t j = 0; j < m; ++j)
    if (std::abs(d.time[j]) < 1e-9) release_frame.push_back(Eigen::Index(j));
  auto p_release_frame = [&](double k, const Eigen::VectorXd& z) {
    if (release_frame.empty()) return 1.0;
    double chi2 = 0;
    for (Eigen::Index j : release_frame) chi2 += z[j] * z[j];
    return t_squares_survival(chi2 / chi2_scale, double(release_frame.size()), base.dof(k, release_frame));
  };

  // Where: the base's best k, and its residuals.
  DiagnosisResult r;
  r.chi2_scale = chi2_scale;
  const Fit b = fit_k(base, y);
  r.k = b.k;
  // k's interval, as calibrate gives it (the same likelihood on the same fine grid, floored at k's packing sd).
  {
    const CalibrationResult cal = calibrate(d.base, 1.0, pseudo);
    r.k_low = std::min(cal.k_low, r.k), r.k_high = std::max(cal.k_high, r.k), r.k_packing_sd = cal.k_packing_sd;
  }
  const Eigen::VectorXd z0 = base.whitened(b.k, y, none);
  r.chi2 = z0.squaredNorm();
  r.p = p_value(b.k, z0, 1);
  r.gap = r.p < d.alpha;
  const Eigen::MatrixXd sigma0 = base.covariance(b.k);
  const Eigen::VectorXd mu0 = base.mean(b.k);
  for (size_t j = 0; j < m; ++j) {
    const double sd = std::sqrt(sigma0(Eigen::Index(j), Eigen::Index(j)));
    r.mean.push_back(mu0[Eigen::Index(j)]), r.sd.push_back(sd),
        r.residual.push_back((y[Eigen::Index(j)] - mu0[Eigen::Index(j)]) / sd);
  }
  // Per metric and window: the marginal standardised residuals, each a t(ν) (correlations inside a window
  // are left out, which makes these summaries, not the verdict's test).
  std::map<std::pair<std::string, std::string>, std::vector<size_t>> groups;
  for (size_t j = 0; j < m; ++j) groups[{d.metric[j], d.window[j]}].push_back(j);
  for (const auto& [key, members] : groups) {
    WindowGap w{key.first, key.second, int(members.size())};
    for (size_t j : members) w.chi2 += r.residual[j] * r.residual[j];
    w.p = t_squares_survival(w.chi2 / chi2_scale, double(members.size()), base.dof(b.k));
    w.significant = w.p < d.alpha;
    r.where.push_back(w);
  }

  // Which: each candidate's k and strength fitted together.
  const double aic0 = -2 * b.log_l + 2;
  std::vector<Eigen::VectorXd> signature;
  const FitContext context{d, base, y, k_fine, pseudo, b, sigma0, chi2_scale, aic0, p_value, p_release_frame};
  Responses responses;
  for (const auto& c : d.candidates) {
    SingleFit one = fit_single(context, c);
    if (one.fit.p_improvement < context.bonferroni()) r.gap = true;
    r.which.push_back(std::move(one.fit));
    signature.push_back(std::move(one.signature));
    responses.as_given.push_back(std::move(one.reads));
    responses.without.push_back(std::move(one.without));
    responses.s_grids.push_back(std::move(one.s_grid));
  }

  // k's own direction in the observables at the base's k (a central difference over 1% of the grid): the
  // detectable strengths and the alike test both take it out, since k is refitted with every candidate.
  const double dk = 0.01 * (grid.back() - grid.front());
  const double k_lo = std::max(grid.front(), b.k - dk), k_hi = std::min(grid.back(), b.k + dk);
  const Eigen::VectorXd dmu = (base.mean(k_hi) - base.mean(k_lo)) / (k_hi - k_lo);

  set_detectable_strengths(r.which, d.candidates, signature, sigma0, dmu, chi2_scale,
                           d.alpha / double(d.candidates.size()));
  r.alike = alike_candidates(d, r.which, signature, sigma0, dmu);

  std::stable_sort(r.which.begin(), r.which.end(),
                   [](const CandidateFit& a, const CandidateFit& b) { return a.criterion < b.criterion; });
  if (r.gap && r.which.size() >= 2) r.mixture = fit_mixture(context, r, responses);

  auto at_end = [&](double k) { return k <= grid.front() || k >= grid.back(); };
  r.k_at_grid_end = at_end(r.k) || (!r.which.empty() && at_end(r.which.front().k));
  if (!r.gap)
    r.verdict = "no significant gap";
  else if (r.mixture && r.mixture->explains)
    r.verdict = r.mixture->a + " + " + r.mixture->b;
  else if (!r.which.empty() && r.which.front().explains)
    r.verdict = r.which.front().effect;
  else
    r.verdict = "unexplained";
  return r;
}

}  // namespace cohesim::app
