#include "app/study/diagnosis.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/special_functions/beta.hpp>
#include <boost/math/special_functions/gamma.hpp>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <tuple>
#include <utility>

#include "engine/errors.hpp"

namespace cohesim::app {
namespace {

// P(F > x) for F with (d1, d2) degrees of freedom: I_{d2/(d2 + d1 x)}(d2/2, d1/2); d2 = ∞ is the chi-square of
// d1 over d1.
double f_survival(double x, double d1, double d2) {
  if (!std::isfinite(d2) || d2 > 1e6) return chi2_survival(x * d1, d1);
  if (!(x > 0)) return 1;
  return boost::math::ibeta(0.5 * d2, 0.5 * d1, d2 / (d2 + d1 * x));
}

// P(Σ z_j² > x) for n independent Student t's with ν degrees of freedom each (each observable's variance is
// estimated on its own): a scaled chi-square c χ²_f with the sum's mean n ν/(ν − 2) and variance
// n · 2ν²(ν − 1)/((ν − 2)²(ν − 4)) (Satterthwaite). For ν ≤ 4, where that variance is infinite, the
// multivariate t's F(n, ν), which is heavier-tailed still.
struct TSquares {
  enum class Law { chi2, f, scaled_chi2 } law;
  double scale = 1, dof = 0, dof2 = 0;  // x / scale follows χ²(dof), or F(dof, dof2)
};

TSquares t_squares(double n, double nu) {
  if (!std::isfinite(nu) || nu > 1e6) return {TSquares::Law::chi2, 1, n};
  if (nu <= 4.5) return {TSquares::Law::f, n, n, nu};
  const double mean = n * nu / (nu - 2), var = n * 2 * nu * nu * (nu - 1) / ((nu - 2) * (nu - 2) * (nu - 4));
  return {TSquares::Law::scaled_chi2, var / (2 * mean), 2 * mean * mean / var};
}

double t_squares_survival(double x, double n, double nu) {
  const TSquares t = t_squares(n, nu);
  return t.law == TSquares::Law::f ? f_survival(x / t.scale, t.dof, t.dof2) : chi2_survival(x / t.scale, t.dof);
}

// The x above which the sum lies with probability `tail`.
double t_squares_upper_quantile(double tail, double n, double nu) {
  namespace bm = boost::math;
  const TSquares t = t_squares(n, nu);
  if (t.law == TSquares::Law::f)
    return t.scale * bm::quantile(bm::complement(bm::fisher_f_distribution<double>(t.dof, t.dof2), tail));
  return t.scale * bm::quantile(bm::complement(bm::chi_squared_distribution<double>(t.dof), tail));
}

struct Fit {
  double k = 0, s = 0, log_l = -std::numeric_limits<double>::infinity();
};

// The mode of (k, s) on the grids: every 4th point of each, then every point around the best of those, then
// s 40 times finer over the grid steps either side of it (k over its neighbours). The packing sd is the RMS
// of such modes: on the grid alone, a strength the data fix to a fraction of a step lands on 0 or a step off
// (a release's steps are 0.0017 m/s, three drops fix it to about 0.0003: its packing sd came out 0).
template <class Response>
Fit coarse_to_fine(const Predictive& base, const Eigen::VectorXd& y, const std::vector<double>& k_grid,
                   const std::vector<double>& s_grid, const Response& response) {
  Eigen::VectorXd shift, extra;
  Fit best;
  size_t bi = 0, bq = 0;
  auto try_at = [&](size_t i, double s) {  // whether (k_i, s) is the best yet
    response(s, shift, extra);
    const double l = base.log_likelihood(k_grid[i], y, shift, extra);
    if (!(l > best.log_l)) return false;
    best = {k_grid[i], s, l}, bi = i;
    return true;
  };
  auto try_on_grid = [&](size_t i, size_t q) {
    if (try_at(i, s_grid[q])) bq = q;
  };
  const size_t step = 4;
  for (size_t i = 0; i < k_grid.size(); i += step)
    for (size_t q = 0; q < s_grid.size(); q += step) try_on_grid(i, q);
  const size_t ci = bi, cq = bq;
  for (size_t i = ci > step ? ci - step : 0; i <= std::min(k_grid.size() - 1, ci + step); ++i)
    for (size_t q = cq > step ? cq - step : 0; q <= std::min(s_grid.size() - 1, cq + step); ++q) try_on_grid(i, q);
  if (s_grid.size() < 2) return best;
  const size_t fi = bi, fq = bq, per = 40;
  const double from = s_grid[fq > 0 ? fq - 1 : 0], to = s_grid[std::min(s_grid.size() - 1, fq + 1)];
  const size_t points = per * (fq > 0 && fq + 1 < s_grid.size() ? 2 : 1);
  for (size_t i = fi > 0 ? fi - 1 : 0; i <= std::min(k_grid.size() - 1, fi + 1); ++i)
    for (size_t q = 0; q <= points; ++q) try_at(i, from + (to - from) * double(q) / double(points));
  return best;
}

// A candidate's mean response and the sd of that mean at one strength read (0: the base itself).
struct Read {
  double s = 0;
  Eigen::VectorXd mean, sd;
};

// The response at strength s: between the two strengths read around it, or along the outermost segment
// beyond them; `extra` the variance of that shift.
void response_at(const std::vector<Read>& reads, double s, Eigen::VectorXd& shift, Eigen::VectorXd& extra) {
  size_t a = 0;
  while (a + 2 < reads.size() && s > reads[a + 1].s) ++a;
  const Read &lo = reads[a], &hi = reads[a + 1];
  const double f = (s - lo.s) / (hi.s - lo.s);
  shift = lo.mean + f * (hi.mean - lo.mean);
  const Eigen::VectorXd sd = (lo.sd + f * (hi.sd - lo.sd)).cwiseAbs();
  extra = sd.cwiseProduct(sd);
}

// The 90% highest-density interval of a posterior density tabulated on an increasing `grid` (weights
// unnormalised; a k grid's fine points are closer in some of its intervals than in others): the narrowest
// [a, b] holding 90% of it, so that a mode at the range's end (no effect) gives an interval from it, not an
// equal-tailed one that leaves it out.
std::pair<double, double> highest_density_90(const std::vector<double>& grid, const std::vector<double>& weight) {
  const size_t n = grid.size();
  std::vector<double> cdf(n, 0.0);
  for (size_t q = 1; q < n; ++q) cdf[q] = cdf[q - 1] + 0.5 * (weight[q - 1] + weight[q]) * (grid[q] - grid[q - 1]);
  auto s_at = [&](double mass) {
    const size_t q = size_t(std::lower_bound(cdf.begin(), cdf.end(), mass) - cdf.begin());
    if (q == 0) return grid.front();
    if (q >= n) return grid.back();
    const double f = (mass - cdf[q - 1]) / std::max(cdf[q] - cdf[q - 1], 1e-300);
    return grid[q - 1] + f * (grid[q] - grid[q - 1]);
  };
  std::pair<double, double> best{grid.front(), grid.back()};
  for (int q = 0; q <= 400; ++q) {
    const double from = 0.1 * cdf.back() * q / 400;
    const double a = s_at(from), b = s_at(from + 0.9 * cdf.back());
    if (b - a < best.second - best.first) best = {a, b};
  }
  return best;
}

// A 90% interval narrower than 20 steps of the grid it was read on is as coarse as that grid: its mode and
// its ends land on grid points. The window to read it again over: the interval widened by its width on each
// side (a normal's 90% interval so widened is ±4.9 sd, which holds all of it but 1e-6) and 2 steps more,
// within [bottom, top]; none when the interval is wide enough.
std::optional<std::pair<double, double>> read_again_window(std::pair<double, double> interval, double step,
                                                           double bottom, double top) {
  const double width = interval.second - interval.first;
  if (!(step > 0) || width >= 20 * step) return std::nullopt;
  return std::pair{std::max(bottom, interval.first - width - 2 * step),
                   std::min(top, interval.second + width + 2 * step)};
}

// n + 1 points evenly from `from` to `to`.
std::vector<double> uniform_grid(double from, double to, int n) {
  std::vector<double> grid(size_t(n) + 1);
  for (int q = 0; q <= n; ++q) grid[size_t(q)] = from + (to - from) * q / n;
  return grid;
}

// A candidate's response tabulated on its strength grid.
struct Tabulated {
  std::vector<double> s;
  std::vector<Eigen::VectorXd> shift, extra;
};

Tabulated tabulate(const std::vector<Read>& reads, const std::vector<double>& s_grid) {
  Tabulated t{s_grid, {}, {}};
  for (double s : s_grid) {
    Eigen::VectorXd shift, extra;
    response_at(reads, s, shift, extra);
    t.shift.push_back(shift), t.extra.push_back(extra);
  }
  return t;
}

// A one-sided strength grid [0, top] extended by its mirror image below 0 (a two-sided one as it is): the
// packing scatter of a strength is fitted there, so that a mode pinned at 0 does not hide it.
std::vector<double> mirrored_below_zero(const std::vector<double>& grid) {
  std::vector<double> wide;
  if (grid.front() == 0)
    for (size_t q = grid.size() - 1; q >= 1; --q) wide.push_back(-grid[q]);
  wide.insert(wide.end(), grid.begin(), grid.end());
  return wide;
}

// With the observables' correlations left out the posterior is narrower than the packings' scatter of the
// mode: each side of the interval reaches at least the 90% two-sided normal bound of that scatter (z = 1.645),
// within the grid.
std::pair<double, double> floored_at_packing_sd(std::pair<double, double> interval, double mode, double packing_sd,
                                                const std::vector<double>& grid) {
  return {std::max(grid.front(), std::min(interval.first, mode - 1.645 * packing_sd)),
          std::min(grid.back(), std::max(interval.second, mode + 1.645 * packing_sd))};
}

// The same where the packing scatter changes with the strength (`sd_at(s)`): the floor holds every s whose own
// scatter reaches the mode, |mode − s| ≤ 1.645 sd(s) (the 90% confidence set of that test, inverted), on a
// grid ten times the fit's, its ends found between that grid's points by bisection. A response that flattens
// is told apart from its flat part less well than from below it: the floor reaches further up than down.
// With sd constant, mode ± 1.645 sd.
template <class SdAt>
std::pair<double, double> floored_at_packing_sd(std::pair<double, double> interval, double mode, const SdAt& sd_at,
                                                const std::vector<double>& grid) {
  auto held = [&](double s) { return std::abs(mode - s) <= 1.645 * sd_at(s); };
  const int n = 10 * int(grid.size() - 1);
  const double ds = (grid.back() - grid.front()) / n;
  double low = mode, high = mode;
  for (int q = 0; q <= n; ++q)
    if (const double s = grid.front() + ds * q; held(s)) low = std::min(low, s), high = std::max(high, s);
  // The last point held and the first beyond it, the end between them.
  auto edge = [&](double in, double out) {
    for (int i = 0; i < 40; ++i) (held(0.5 * (in + out)) ? in : out) = 0.5 * (in + out);
    return in;
  };
  if (high + ds <= grid.back()) high = edge(high, high + ds);
  if (low - ds >= grid.front()) low = edge(low, low - ds);
  return {std::max(grid.front(), std::min(interval.first, low)),
          std::min(grid.back(), std::max(interval.second, high))};
}

// The prediction at k with a shift of variance `extra`: per observable its mean, sd and y's standardised
// residual.
void predict(const Predictive& base, double k, const Eigen::VectorXd& y, const Eigen::VectorXd& shift,
             const Eigen::VectorXd& extra, std::vector<double>& mean, std::vector<double>& sd,
             std::vector<double>& residual) {
  const Eigen::VectorXd mu = base.mean(k) + shift, v = base.covariance(k).diagonal() + extra;
  for (Eigen::Index j = 0; j < mu.size(); ++j) {
    const double s = std::sqrt(v[j]);
    mean.push_back(mu[j]), sd.push_back(s), residual.push_back((y[j] - mu[j]) / s);
  }
}

// How far a fit at (k, shift, extra) shrinks the base's gap at k0: its residuals' chi-square against the
// base's, both read under the same variances, the base's at k0 and the fit's at k (with its response's own
// variance) in turn, the mean of the two reductions. Each model's residuals read under its own variances would
// compare them in different units: a base whose k sits where the packings scatter most (the blob beginning to
// break up) has a small chi-square for its large variances, not for small residuals, and a fit at a k where
// they scatter less would seem to widen the gap it closes. A fit that raises the likelihood only through a k
// whose seeds scatter less, its residuals no smaller, shrinks nothing under either.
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

// Why a fit that improves (`improves`) explains nothing, where one of the last two tests decides it: the
// release frame's, or the chi-square's; empty otherwise.
std::string not_named_because(bool improves, double p_release_frame, double gap_reduction, double alpha) {
  if (!improves) return "";
  if (p_release_frame < alpha) {
    char p[32];
    std::snprintf(p, sizeof p, "%.4g", p_release_frame);
    return std::string("it moves the release frame (p ") + p + ")";
  }
  return gap_reduction <= 0 ? "the gap does not shrink" : "";
}

// The cross term of a physical and a measurement candidate read together (DiagnosisData::Joint), on a pair's
// two grids: tabulated over the measurement's grid at each physical strength read (0 first, where it is 0),
// and linear in the physical strength between them, extended along the outermost segment beyond.
struct Cross {
  bool physical_is_a = true;
  std::vector<Tabulated> at;  // [physical strength read] over the measurement's grid
  std::vector<size_t> lo;     // [physical grid point] the segment of `at` it lies on
  std::vector<double> f;      // [physical grid point] the fraction along it
  // The pair's point (a, b), as the tables are indexed: the segment's two ends and their weights.
  void weights(size_t a, size_t b, const double*& shift_lo, const double*& shift_hi, const double*& extra_lo,
               const double*& extra_hi, double& w_lo, double& w_hi) const {
    const size_t p = physical_is_a ? a : b, q = physical_is_a ? b : a;
    shift_lo = at[lo[p]].shift[q].data(), shift_hi = at[lo[p] + 1].shift[q].data();
    extra_lo = at[lo[p]].extra[q].data(), extra_hi = at[lo[p] + 1].extra[q].data();
    w_hi = f[p], w_lo = 1 - f[p];
  }
  void add(size_t a, size_t b, Eigen::VectorXd& shift, Eigen::VectorXd& extra) const {
    const double *sl, *sh, *el, *eh;
    double wl, wh;
    weights(a, b, sl, sh, el, eh, wl, wh);
    for (Eigen::Index j = 0; j < shift.size(); ++j)
      shift[j] += wl * sl[j] + wh * sh[j], extra[j] += wl * wl * el[j] + wh * wh * eh[j];
  }
};

// The cross term of candidates `a` and `b` on their grids, when one was read on the other's runs; none
// otherwise. Per seed, (both) − (physical alone) − (measurement alone − base): what the two read together add
// to the sum of the two read apart; its mean over the seeds read (but the seed `left`, if any) and the sd of
// that mean.
constexpr size_t kNoSeedLeft = std::numeric_limits<size_t>::max();

// The readings of candidates `a` and `b` together (DiagnosisData::Joint), either way round.
std::vector<const DiagnosisData::Joint*> joints_of(const DiagnosisData& d, size_t a, size_t b) {
  std::vector<const DiagnosisData::Joint*> joints;
  for (const auto& j : d.joints)
    if ((j.physical == a && j.measurement == b) || (j.physical == b && j.measurement == a)) joints.push_back(&j);
  return joints;
}

std::optional<Cross> cross_term(const DiagnosisData& d, size_t a, size_t b, const std::vector<double>& grid_a,
                                const std::vector<double>& grid_b, size_t left = kNoSeedLeft) {
  const std::vector<const DiagnosisData::Joint*> joints = joints_of(d, a, b);
  if (joints.empty()) return std::nullopt;
  Cross x;
  x.physical_is_a = joints.front()->physical == a;
  const DiagnosisData::Candidate &phys = d.candidates[joints.front()->physical],
                                 &meas = d.candidates[joints.front()->measurement];
  const std::vector<double>& grid_p = x.physical_is_a ? grid_a : grid_b;
  const std::vector<double>& grid_m = x.physical_is_a ? grid_b : grid_a;
  const auto& paired = d.base.runs[phys.grid_index];
  const Eigen::Index m = Eigen::Index(d.base.measured.size());
  auto row = [&](const std::vector<double>& v) {
    if (Eigen::Index(v.size()) != m)
      throw InputError("diagnosis: a joint reading gives " + std::to_string(v.size()) + " observables");
    return Eigen::Map<const Eigen::VectorXd>(v.data(), m);
  };
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(m);
  std::vector<std::pair<double, Tabulated>> levels{{0.0, tabulate({{0.0, zero, zero}, {1.0, zero, zero}}, grid_m)}};
  for (const DiagnosisData::Joint* j : joints) {
    const auto& alone = phys.runs_at(j->physical_strength);
    std::vector<Read> reads{{0.0, zero, zero}};
    for (const auto& level : j->levels) {
      const auto& measured = meas.runs_at(level.strength);
      const size_t runs = level.runs.size(), n = runs - (left < runs ? 1 : 0);
      if (n < 1 || runs > alone.size() || runs > measured.size())
        throw InputError("diagnosis: a joint reading of " + meas.effect + " has another number of runs");
      Eigen::VectorXd sum = zero, sum2 = zero;
      for (size_t q = 0; q < runs; ++q) {
        if (q == left) continue;
        const Eigen::VectorXd one = row(level.runs[q]) - row(alone[q]) - row(measured[q]) + row(paired[q]);
        sum += one, sum2 += one.cwiseProduct(one);
      }
      const Eigen::VectorXd mean = sum / double(n);
      const Eigen::VectorXd var =
          n > 1 ? Eigen::VectorXd(((sum2 / double(n) - mean.cwiseProduct(mean)) / double(n - 1)).cwiseMax(0.0)) : zero;
      reads.push_back({level.strength, mean, var.cwiseSqrt()});
    }
    std::sort(reads.begin(), reads.end(), [](const Read& p, const Read& q) { return p.s < q.s; });
    levels.emplace_back(j->physical_strength, tabulate(reads, grid_m));
  }
  std::sort(levels.begin(), levels.end(), [](const auto& p, const auto& q) { return p.first < q.first; });
  for (auto& level : levels) x.at.push_back(std::move(level.second));
  for (double s : grid_p) {
    size_t k = 0;
    while (k + 2 < levels.size() && s > levels[k + 1].first) ++k;
    x.lo.push_back(k), x.f.push_back((s - levels[k].first) / (levels[k + 1].first - levels[k].first));
  }
  return x;
}

struct PairMode {
  double k = 0;
  size_t a = 0, b = 0;  // indices into the two tables
  double log_l = -std::numeric_limits<double>::infinity();
};

// The likelihood of two responses added, at one k of a diagonal predictive, for any pair of strengths: the
// residual and the variances at k computed once, nothing allocated per pair (a grid search's inner loop).
class PairLikelihood {
 public:
  PairLikelihood(const Predictive& base, const Eigen::VectorXd& y, double k)
      : residual_(y - base.mean(k)), variance_(base.variance(k)), nu_(base.dof(k)) {
    if (!base.diagonal()) throw std::logic_error("diagnosis: a mixture's fit needs the diagonal predictive");
  }
  double operator()(const Tabulated& ta, size_t a, const Tabulated& tb, size_t b, const Cross* cross = nullptr) const {
    const double *sa = ta.shift[a].data(), *sb = tb.shift[b].data(), *ea = ta.extra[a].data(), *eb = tb.extra[b].data();
    double z2 = 0, log_det = 0;
    if (cross) {
      const double *sl, *sh, *el, *eh;
      double wl, wh;
      cross->weights(a, b, sl, sh, el, eh, wl, wh);
      for (Eigen::Index j = 0; j < residual_.size(); ++j) {
        const double v = variance_[j] + ea[j] + eb[j] + wl * wl * el[j] + wh * wh * eh[j],
                     r = residual_[j] - sa[j] - sb[j] - wl * sl[j] - wh * sh[j];
        z2 += r * r / v, log_det += std::log(v);
      }
    } else {
      for (Eigen::Index j = 0; j < residual_.size(); ++j) {
        const double v = variance_[j] + ea[j] + eb[j], r = residual_[j] - sa[j] - sb[j];
        z2 += r * r / v, log_det += std::log(v);
      }
    }
    return student_log_density(log_det, z2, nu_, double(residual_.size()));
  }

 private:
  Eigen::VectorXd residual_, variance_;
  double nu_;
};

// The mode of (k, s_a, s_b), the two responses added (and their cross term where they were read together):
// every `step`-th point of each grid, then every point around the best of those.
PairMode pair_mode(const Predictive& base, const Eigen::VectorXd& y, const std::vector<double>& k_grid,
                   const Tabulated& ta, const Tabulated& tb, const Cross* cross, size_t step = 4) {
  PairMode best;
  size_t bi = 0;
  auto scan = [&](size_t i0, size_t i1, size_t a0, size_t a1, size_t b0, size_t b1, size_t by) {
    for (size_t i = i0; i <= i1; i += by) {
      const PairLikelihood at(base, y, k_grid[i]);
      for (size_t a = a0; a <= a1; a += by)
        for (size_t b = b0; b <= b1; b += by)
          if (const double l = at(ta, a, tb, b, cross); l > best.log_l) best = {k_grid[i], a, b, l}, bi = i;
    }
  };
  scan(0, k_grid.size() - 1, 0, ta.s.size() - 1, 0, tb.s.size() - 1, step);
  auto from = [&](size_t c) { return c > step ? c - step : 0; };
  const size_t ci = bi, ca = best.a, cb = best.b;
  scan(from(ci), std::min(k_grid.size() - 1, ci + step), from(ca), std::min(ta.s.size() - 1, ca + step), from(cb),
       std::min(tb.s.size() - 1, cb + step), 1);
  return best;
}

// A pair's mode (k, s_a, s_b) polished: both strengths within a step of the points of the tables it was found
// on (`ta`, `tb`) about it, 10 times finer, and k within two of its grid's points; the responses `ra`, `rb`
// and the cross term with seed `left` out. On the tables alone a mode is as coarse as they are, and so is the
// RMS of such modes (the pair's packing sd: a time origin's step is 0.00083 s, its scatter a fraction of it).
struct PairPoint {
  double k = 0, a = 0, b = 0, log_l = -std::numeric_limits<double>::infinity();
};
PairPoint polished(const DiagnosisData& d, size_t ia, size_t ib, bool crossed, const Predictive& base,
                   const Eigen::VectorXd& y, const std::vector<double>& k_fine, const Tabulated& ta,
                   const Tabulated& tb, const std::vector<Read>& ra, const std::vector<Read>& rb, PairPoint mode,
                   size_t left = kNoSeedLeft) {
  auto around = [](const Tabulated& t, double at) {
    const double ds = t.s[1] - t.s[0];
    std::vector<double> near;
    for (int q = -10; q <= 10; ++q)
      if (const double s = at + ds * q / 10; s >= t.s.front() && s <= t.s.back()) near.push_back(s);
    return near;
  };
  const Tabulated na = tabulate(ra, around(ta, mode.a)), nb = tabulate(rb, around(tb, mode.b));
  const std::optional<Cross> nx = crossed ? cross_term(d, ia, ib, na.s, nb.s, left) : std::nullopt;
  const size_t i0 = size_t(std::lower_bound(k_fine.begin(), k_fine.end(), mode.k) - k_fine.begin());
  for (size_t i = i0 > 2 ? i0 - 2 : 0; i < std::min(k_fine.size(), i0 + 3); ++i) {
    const PairLikelihood at(base, y, k_fine[i]);
    for (size_t qa = 0; qa < na.s.size(); ++qa)
      for (size_t qb = 0; qb < nb.s.size(); ++qb)
        if (const double l = at(na, qa, nb, qb, nx ? &*nx : nullptr); l > mode.log_l)
          mode = {k_fine[i], na.s[qa], nb.s[qb], l};
  }
  return mode;
}

// Two effects at once: every pair of candidates, (k, s_a, s_b) fitted together, the two responses added (their
// variances too, and their cross term where the two were read together: cross_term). The best pair is kept when it
// passes the screen: the likelihood ratio against the better of its two alone below alpha / (pairs tried) at the
// chi-square's scale, and its criterion 2 below the leading single candidate's; then its strengths' marginal
// posteriors, their packing sds and the tests a single candidate's naming passes. `a` is the one of the two that fits
// better alone.
template <class PValue, class PRelease>
std::optional<MixtureFit> fit_mixture(const DiagnosisData& d, const Predictive& base, const Eigen::VectorXd& y,
                                      const std::vector<double>& k_fine, const LeaveOneSeedOut& pseudo,
                                      double chi2_scale, const DiagnosisResult& r,
                                      const std::vector<std::vector<Read>>& responses,
                                      const std::vector<std::vector<std::vector<Read>>>& responses_without,
                                      const std::vector<std::vector<double>>& s_grids, double aic0,
                                      const PValue& p_value, const PRelease& p_release_frame) {
  const size_t n = d.candidates.size();
  std::vector<const CandidateFit*> alone(n);
  for (const CandidateFit& f : r.which)
    for (size_t e = 0; e < n; ++e)
      if (d.candidates[e].effect == f.effect) alone[e] = &f;
  std::vector<Tabulated> table;
  for (size_t e = 0; e < n; ++e) table.push_back(tabulate(responses[e], s_grids[e]));
  PairMode best;
  size_t ia = 0, ib = 0;
  for (size_t e = 0; e < n; ++e)
    for (size_t f = e + 1; f < n; ++f) {
      // `a` the better alone (the lower criterion), as the tables are indexed
      const bool swap = alone[f]->criterion < alone[e]->criterion;
      const size_t a = swap ? f : e, b = swap ? e : f;
      const std::optional<Cross> cross = cross_term(d, a, b, table[a].s, table[b].s);
      const PairMode m = pair_mode(base, y, k_fine, table[a], table[b], cross ? &*cross : nullptr);
      if (m.log_l > best.log_l) best = m, ia = a, ib = b;
    }
  const double alone_log_l = -0.5 * (alone[ia]->criterion + aic0 - 4);  // from its criterion, (−2 ln L + 4) − aic0
  const double p_ratio = chi2_survival(std::max(0.0, 2 * (best.log_l - alone_log_l)) / chi2_scale, 1);
  const double bonferroni = d.alpha / (0.5 * double(n) * double(n - 1));
  const double criterion = (-2 * best.log_l + 6) - aic0;
  if (!(p_ratio < bonferroni && criterion < r.which.front().criterion - 2)) return std::nullopt;

  const Tabulated &ta = table[ia], &tb = table[ib];
  const std::optional<Cross> cross = cross_term(d, ia, ib, ta.s, tb.s);
  const Cross* x = cross ? &*cross : nullptr;
  MixtureFit mix;
  mix.joint = x != nullptr;
  mix.a = d.candidates[ia].effect, mix.b = d.candidates[ib].effect, mix.k = best.k, mix.criterion = criterion,
  mix.p_improvement = p_ratio;
  // The marginal posteriors of s_a and s_b (flat priors) and of k, on every `step_a`-th point of a's table,
  // every `step_b`-th of b's and every other point of k's grid; the most likely point met kept as the mode.
  struct Marginals {
    std::vector<double> a, b, k, weight_a, weight_b, weight_k;
  };
  PairPoint mode{best.k, ta.s[best.a], tb.s[best.b], best.log_l};  // the most likely point met
  auto marginals = [&](const Tabulated& at_a, size_t step_a, const Tabulated& at_b, size_t step_b, const Cross* cx) {
    Marginals g;
    for (size_t q = 0; q < at_a.s.size(); q += step_a) g.a.push_back(at_a.s[q]);
    for (size_t q = 0; q < at_b.s.size(); q += step_b) g.b.push_back(at_b.s[q]);
    g.weight_a.assign(g.a.size(), 0.0), g.weight_b.assign(g.b.size(), 0.0);
    for (size_t i = 0; i < k_fine.size(); i += 2) {
      const PairLikelihood at(base, y, k_fine[i]);
      g.k.push_back(k_fine[i]), g.weight_k.push_back(0);
      for (size_t qa = 0; qa < g.a.size(); ++qa)
        for (size_t qb = 0; qb < g.b.size(); ++qb) {
          const double l = at(at_a, step_a * qa, at_b, step_b * qb, cx);
          if (l > mode.log_l) mode = {k_fine[i], g.a[qa], g.b[qb], l};
          const double w = std::exp(l - best.log_l);
          g.weight_a[qa] += w, g.weight_b[qb] += w, g.weight_k.back() += w;
        }
    }
    return g;
  };
  const Marginals coarse = marginals(ta, 2, tb, 2, x);
  // A strength's marginal narrower than 20 of its points (read_again_window) is read again over the window on
  // 80 steps, the two together when both are so narrow (each integrated over the other), else the other on
  // every other point of its table.
  std::pair<double, double> interval_a = highest_density_90(coarse.a, coarse.weight_a),
                            interval_b = highest_density_90(coarse.b, coarse.weight_b);
  auto finer = [&](const Tabulated& t, const std::vector<double>& every_other, std::pair<double, double> interval,
                   const std::vector<Read>& reads, bool& narrow) {
    const double step = every_other.size() > 1 ? every_other[1] - every_other[0] : 0;
    const auto window = read_again_window(interval, step, t.s.front(), t.s.back());
    narrow = window.has_value();
    return tabulate(reads, narrow ? uniform_grid(window->first, window->second, 80) : every_other);
  };
  bool narrow_a = false, narrow_b = false;
  const Tabulated fa = finer(ta, coarse.a, interval_a, responses[ia], narrow_a),
                  fb = finer(tb, coarse.b, interval_b, responses[ib], narrow_b);
  if (narrow_a || narrow_b) {
    const std::optional<Cross> xf = x ? cross_term(d, ia, ib, fa.s, fb.s) : std::nullopt;
    const Marginals g = marginals(fa, 1, fb, 1, xf ? &*xf : nullptr);
    if (narrow_a) interval_a = highest_density_90(g.a, g.weight_a);
    if (narrow_b) interval_b = highest_density_90(g.b, g.weight_b);
  }
  mode = polished(d, ia, ib, x != nullptr, base, y, k_fine, ta, tb, responses[ia], responses[ib], mode);
  mix.k = mode.k, mix.strength_a = mode.a, mix.strength_b = mode.b;
  mix.criterion = (-2 * mode.log_l + 6) - aic0;
  mix.p_improvement = chi2_survival(std::max(0.0, 2 * (mode.log_l - alone_log_l)) / chi2_scale, 1);

  // Each strength's scatter over the packings, as a single candidate's: each of the base's seeds read as an
  // experiment, the pair fitted on ranges mirrored below 0 where they are one-sided.
  if (!pseudo.experiments.empty()) {
    const Tabulated wa = tabulate(responses[ia], mirrored_below_zero(s_grids[ia])),
                    wb = tabulate(responses[ib], mirrored_below_zero(s_grids[ib]));
    const std::optional<Cross> wide = cross_term(d, ia, ib, wa.s, wb.s);
    for (const auto& e : pseudo.experiments) {
      const PairMode coarse_mode = pair_mode(*e.base, e.y, k_fine, wa, wb, wide ? &*wide : nullptr, 8);
      const PairPoint m =
          polished(d, ia, ib, wide.has_value(), *e.base, e.y, k_fine, wa, wb, responses[ia], responses[ib],
                   {coarse_mode.k, wa.s[coarse_mode.a], wb.s[coarse_mode.b], coarse_mode.log_l});
      mix.packing_sd_a += std::pow(m.a, 2) / double(pseudo.experiments.size());
      mix.packing_sd_b += std::pow(m.b, 2) / double(pseudo.experiments.size());
      mix.k_packing_sd += std::pow(m.k - base.grid()[e.grid_index], 2) / double(pseudo.experiments.size());
    }
    mix.packing_sd_a = std::sqrt(mix.packing_sd_a) * pseudo.to_full_base;
    mix.packing_sd_b = std::sqrt(mix.packing_sd_b) * pseudo.to_full_base;
    mix.k_packing_sd = std::sqrt(mix.k_packing_sd) * pseudo.to_full_base;
  }
  // And where the two were read together, as a single candidate's at its strengths read: each seed's run with
  // both effects read as an experiment (its pseudo-experiment plus that seed's response) against the other
  // seeds' base, responses and cross term; the RMS of the two fitted strengths about the ones read. At the
  // joint reading nearest the mode; never below the scatter under no effect.
  mix.interval_sd_a = mix.packing_sd_a, mix.interval_sd_b = mix.packing_sd_b;
  const std::vector<const DiagnosisData::Joint*> joints = joints_of(d, ia, ib);
  // Every reading of the two together by two seeds or more, so that one is left when a seed is.
  const bool read_by_two_seeds = std::all_of(joints.begin(), joints.end(), [](const DiagnosisData::Joint* j) {
    return std::all_of(j->levels.begin(), j->levels.end(), [](const auto& level) { return level.runs.size() >= 2; });
  });
  if (x && !pseudo.experiments.empty() && !responses_without[ia].empty() && !responses_without[ib].empty() &&
      read_by_two_seeds) {
    const size_t phys = x->physical_is_a ? ia : ib;
    const double mode_p = x->physical_is_a ? mix.strength_a : mix.strength_b,
                 mode_m = x->physical_is_a ? mix.strength_b : mix.strength_a;
    const DiagnosisData::Joint* joint = joints.front();
    for (const DiagnosisData::Joint* j : joints)
      if (std::abs(j->physical_strength - mode_p) < std::abs(joint->physical_strength - mode_p)) joint = j;
    const DiagnosisData::Candidate::Level* level = nullptr;
    for (const auto& l : joint->levels)
      if (!level || std::abs(l.strength - mode_m) < std::abs(level->strength - mode_m)) level = &l;
    const double read_a = x->physical_is_a ? joint->physical_strength : level->strength,
                 read_b = x->physical_is_a ? level->strength : joint->physical_strength;
    const auto& paired = d.base.runs[d.candidates[phys].grid_index];
    const Eigen::Index m = Eigen::Index(y.size());
    double sum2_a = 0, sum2_b = 0;
    int read = 0;
    for (const auto& e : pseudo.experiments) {
      if (e.grid_index != d.candidates[phys].grid_index || e.seed >= level->runs.size() ||
          e.seed >= responses_without[ia].size() || e.seed >= responses_without[ib].size())
        continue;
      const Eigen::VectorXd with = e.y + Eigen::Map<const Eigen::VectorXd>(level->runs[e.seed].data(), m) -
                                   Eigen::Map<const Eigen::VectorXd>(paired[e.seed].data(), m);
      const Tabulated wa = tabulate(responses_without[ia][e.seed], ta.s),
                      wb = tabulate(responses_without[ib][e.seed], tb.s);
      const std::optional<Cross> its = cross_term(d, ia, ib, ta.s, tb.s, e.seed);
      const PairMode coarse_fit = pair_mode(*e.base, with, k_fine, wa, wb, its ? &*its : nullptr);
      const PairPoint fit = polished(d, ia, ib, its.has_value(), *e.base, with, k_fine, wa, wb,
                                     responses_without[ia][e.seed], responses_without[ib][e.seed],
                                     {coarse_fit.k, wa.s[coarse_fit.a], wb.s[coarse_fit.b], coarse_fit.log_l}, e.seed);
      sum2_a += std::pow(fit.a - read_a, 2), sum2_b += std::pow(fit.b - read_b, 2), ++read;
    }
    if (read) {
      mix.interval_sd_a = std::max(mix.packing_sd_a, std::sqrt(sum2_a / read) * pseudo.to_full_base);
      mix.interval_sd_b = std::max(mix.packing_sd_b, std::sqrt(sum2_b / read) * pseudo.to_full_base);
    }
  }
  std::tie(mix.k_low, mix.k_high) =
      floored_at_packing_sd(highest_density_90(coarse.k, coarse.weight_k), mix.k, mix.k_packing_sd, k_fine);
  std::tie(mix.low_a, mix.high_a) = floored_at_packing_sd(interval_a, mix.strength_a, mix.interval_sd_a, ta.s);
  std::tie(mix.low_b, mix.high_b) = floored_at_packing_sd(interval_b, mix.strength_b, mix.interval_sd_b, tb.s);
  // Pinned as a single candidate's mode is: within half a step of its table's top (not a physical end) or of
  // the bottom of a two-sided range.
  auto pinned = [](const DiagnosisData::Candidate& c, const Tabulated& t, double s) {
    const double half = 0.5 * (t.s[1] - t.s[0]);
    return (!c.top_is_physical && s >= t.s.back() - half) || (t.s.front() < 0 && s <= t.s.front() + half);
  };
  mix.at_range_end = pinned(d.candidates[ia], ta, mix.strength_a) || pinned(d.candidates[ib], tb, mix.strength_b);
  if (mix.packing_sd_a > 0)
    mix.p_improvement = std::max(mix.p_improvement, chi2_survival(std::pow(mix.strength_a / mix.packing_sd_a, 2), 1));
  if (mix.packing_sd_b > 0)
    mix.p_improvement = std::max(mix.p_improvement, chi2_survival(std::pow(mix.strength_b / mix.packing_sd_b, 2), 1));
  // The prediction at the mode, the two responses (and their cross term) read at its strengths.
  const Tabulated at_a = tabulate(responses[ia], {mix.strength_a}), at_b = tabulate(responses[ib], {mix.strength_b});
  Eigen::VectorXd shift = at_a.shift[0] + at_b.shift[0], extra = at_a.extra[0] + at_b.extra[0];
  if (x) cross_term(d, ia, ib, at_a.s, at_b.s)->add(0, 0, shift, extra);
  const Eigen::VectorXd z = base.whitened(mix.k, y, shift, extra);
  mix.chi2 = z.squaredNorm();
  mix.p = p_value(mix.k, z, 3);
  mix.p_release_frame = p_release_frame(mix.k, z);
  mix.gap_reduction = gap_reduction(base, y, r.k, mix.k, shift, extra);
  mix.explains = mix.p_improvement < bonferroni && mix.p >= d.alpha && (mix.low_a > 0 || mix.high_a < 0) &&
                 (mix.low_b > 0 || mix.high_b < 0) && !mix.at_range_end && mix.gap_reduction > 0 &&
                 mix.p_release_frame >= d.alpha;
  if (!mix.explains) mix.not_named_because = not_named_because(true, mix.p_release_frame, mix.gap_reduction, d.alpha);
  predict(base, mix.k, y, shift, extra, mix.mean, mix.sd, mix.residual);
  return mix;
}

}  // namespace

double chi2_survival(double chi2, double dof) {
  // Q(dof/2, chi2/2), the regularised upper incomplete gamma function; no degrees of freedom, no evidence.
  if (!(chi2 > 0) || !(dof > 0)) return 1;
  return boost::math::gamma_q(0.5 * dof, 0.5 * chi2);
}

std::vector<double> DiagnosisData::Candidate::strengths_read() const {
  std::vector<double> s{strength};
  for (const auto& level : more) s.push_back(level.strength);
  return s;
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
  double chi2_scale = 1;
  if (!ratios.empty()) {
    std::sort(ratios.begin(), ratios.end());
    const size_t n = ratios.size();
    chi2_scale = std::max(1.0, n % 2 ? ratios[n / 2] : 0.5 * (ratios[n / 2 - 1] + ratios[n / 2]));
  }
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
  std::vector<std::vector<Read>> responses;  // [candidate] as given
  std::vector<std::vector<std::vector<Read>>>
      responses_without;                     // [candidate][seed] the response without that seed's runs
  std::vector<std::vector<double>> s_grids;  // [candidate] its fit's strengths
  for (const auto& c : d.candidates) {
    if (c.grid_index >= grid.size())
      throw InputError("diagnosis: candidate " + c.effect + " names a grid point beyond the grid");
    if (!(c.strength != 0)) throw InputError("diagnosis: candidate " + c.effect + " has no strength");
    const auto& paired = d.base.runs[c.grid_index];
    // Paired with the first seeds of its grid point: a signature may come from fewer packings than the base.
    if (c.runs.empty() || c.runs.size() > paired.size())
      throw InputError("diagnosis: candidate " + c.effect + " has " + std::to_string(c.runs.size()) +
                       " runs, not 1 to " + std::to_string(paired.size()) + " (the seeds of its grid point)");
    // The mean response and the sd of that mean at each strength read, 0 (the base itself) included; the seed
    // `left` out of it (none: kNoSeedLeft).
    auto read_at = [&](double strength, const std::vector<std::vector<double>>& runs, size_t left) {
      const double n = double(runs.size() - (left < runs.size() ? 1 : 0));
      Eigen::VectorXd sum = Eigen::VectorXd::Zero(Eigen::Index(m)), sum2 = Eigen::VectorXd::Zero(Eigen::Index(m));
      for (size_t q = 0; q < runs.size(); ++q) {
        if (runs[q].size() != m)
          throw InputError("diagnosis: a run of " + c.effect + " gives " + std::to_string(runs[q].size()) +
                           " observables");
        if (q == left) continue;
        const Eigen::VectorXd one = Eigen::Map<const Eigen::VectorXd>(runs[q].data(), Eigen::Index(m)) -
                                    Eigen::Map<const Eigen::VectorXd>(paired[q].data(), Eigen::Index(m));
        sum += one, sum2 += one.cwiseProduct(one);
      }
      const Eigen::VectorXd mean = sum / n;
      // The variance of the mean response (zero from a single seed: then trusted as it is).
      const Eigen::VectorXd var =
          n > 1 ? Eigen::VectorXd(((sum2 / n - mean.cwiseProduct(mean)) * (n / (n - 1)) / n).cwiseMax(0.0))
                : Eigen::VectorXd::Zero(Eigen::Index(m));
      return Read{strength, mean, var.cwiseSqrt()};
    };
    for (const auto& level : c.more)
      if (level.runs.size() != c.runs.size() || !(level.strength != 0))
        throw InputError("diagnosis: candidate " + c.effect +
                         " has a further strength without a strength or with another number of runs");
    // Every strength read, in increasing strength: the response the fit interpolates.
    auto reads_without = [&](size_t left) {
      std::vector<Read> reads{{0.0, none, none}, read_at(c.strength, c.runs, left)};
      for (const auto& level : c.more) reads.push_back(read_at(level.strength, level.runs, left));
      // Each weaker strength's response as h times the pattern at `strength`: h its whitened projection. An
      // effect with no response there (a wall friction the blob never reaches) has no pattern to scale: its
      // further strengths are left as read. A stronger one's pattern stands out of its packings' scatter more
      // than the default's: it is read as it is.
      const Eigen::VectorXd w = sigma0.diagonal().cwiseInverse();
      if (const double norm = reads[1].mean.dot(w.cwiseProduct(reads[1].mean)); c.scalar_response && norm > 0) {
        for (size_t q = 2; q < reads.size(); ++q) {
          if (std::abs(reads[q].s) > std::abs(c.strength)) continue;
          const double h = reads[q].mean.dot(w.cwiseProduct(reads[1].mean)) / norm;
          reads[q].mean = h * reads[1].mean, reads[q].sd = std::abs(h) * reads[1].sd;
        }
      }
      std::sort(reads.begin(), reads.end(), [](const Read& a, const Read& b) { return a.s < b.s; });
      return reads;
    };
    const std::vector<Read> reads = reads_without(kNoSeedLeft);
    // The signature per unit strength (what the report gives and the alike test compares): at `strength`.
    const Read& own = *std::find_if(reads.begin(), reads.end(), [&](const Read& r) { return r.s == c.strength; });
    const Eigen::VectorXd g = own.mean / c.strength, sd_g = own.sd / std::abs(c.strength);
    auto response = [&](double s, Eigen::VectorXd& shift, Eigen::VectorXd& extra) {
      response_at(reads, s, shift, extra);
    };
    signature.push_back(g);
    responses.push_back(reads);
    const double top = c.highest(), bottom = c.lowest();
    if (!(top > bottom)) throw InputError("diagnosis: candidate " + c.effect + " has an empty strength range");
    const int ns = bottom < 0 ? 240 : 120;
    const std::vector<double> s_grid = uniform_grid(bottom, top, ns);
    std::vector<double> s_weight(ns + 1, 0.0);
    s_grids.push_back(s_grid);
    // The strength's scatter over packings: the mode fitted with each of the base's seeds in turn as the
    // experiment (no effect in it) and the others as the base, its RMS about the true 0. A one-sided range is
    // mirrored below 0 for it (the response extended linearly): a mode pinned at 0 would hide the scatter.
    // k's scatter the same way, about the grid point each packing was run at.
    // A strength is measured there by the size of its response, as the strength that would give it were the
    // response as steep as over its first segment (`equivalent`): where the response flattens (rolling
    // resistance once it holds the contacts from rolling), a packing that pushes the fit onto the flat part
    // moves the fitted strength far and the prediction hardly at all, and the RMS of strengths would count
    // the first. The same as the strength where the response is linear.
    const Eigen::VectorXd weight = sigma0.diagonal().cwiseInverse();
    auto size_at = [&](double at) {
      Eigen::VectorXd shift, extra;
      response(at, shift, extra);
      return std::sqrt(shift.dot(weight.cwiseProduct(shift)));
    };
    auto equivalent = [&](double at) {
      double first = 0;  // the strength read nearest 0 on at's side (a one-sided range's below 0: its mirror)
      for (const Read& read : reads)
        if (read.s != 0 && (read.s > 0) == (at > 0 || c.lowest() >= 0) &&
            (first == 0 || std::abs(read.s) < std::abs(first)))
          first = read.s;
      const double unit = first != 0 ? size_at(first) / std::abs(first) : 0;
      if (!(unit > 0) || std::abs(at) <= std::abs(first)) return at;
      return std::copysign(size_at(at) / unit, at);
    };
    double packing_sd = 0, k_packing_sd = 0;
    if (!pseudo.experiments.empty()) {
      const std::vector<double> wide = mirrored_below_zero(s_grid);
      for (const auto& e : pseudo.experiments) {
        const Fit off = coarse_to_fine(*e.base, e.y, k_fine, wide, response);
        packing_sd += std::pow(equivalent(off.s), 2) / double(pseudo.experiments.size());
        k_packing_sd += std::pow(off.k - grid[e.grid_index], 2) / double(pseudo.experiments.size());
      }
      packing_sd = std::sqrt(packing_sd) * pseudo.to_full_base;
      k_packing_sd = std::sqrt(k_packing_sd) * pseudo.to_full_base;
    }
    // And at each strength read: each seed's run with the effect read as an experiment (its pseudo-experiment
    // at the candidate's grid point plus that seed's response there), against the other seeds' base and the
    // other seeds' response; the RMS of the fitted strength about the one read. A strong effect moves each
    // packing by its own amount, which the scatter under no effect does not hold.
    std::vector<std::pair<double, double>> sd_at{{0.0, packing_sd}};             // (strength, packing sd there)
    std::vector<std::vector<Read>>& without = responses_without.emplace_back();  // [seed left out]
    if (!pseudo.experiments.empty() && c.runs.size() >= 2) {
      for (size_t q = 0; q < c.runs.size(); ++q) without.push_back(reads_without(q));
      for (double at : c.strengths_read()) {
        const auto& runs = c.runs_at(at);
        double sum2 = 0;
        int n = 0;
        for (const auto& e : pseudo.experiments) {
          if (e.grid_index != c.grid_index || e.seed >= c.runs.size()) continue;
          const Eigen::VectorXd with = e.y + Eigen::Map<const Eigen::VectorXd>(runs[e.seed].data(), Eigen::Index(m)) -
                                       Eigen::Map<const Eigen::VectorXd>(paired[e.seed].data(), Eigen::Index(m));
          auto its = [&](double s, Eigen::VectorXd& shift, Eigen::VectorXd& extra) {
            response_at(without[e.seed], s, shift, extra);
          };
          sum2 += std::pow(coarse_to_fine(*e.base, with, k_fine, s_grid, its).s - at, 2), ++n;
        }
        if (n) sd_at.emplace_back(at, std::sqrt(sum2 / n) * pseudo.to_full_base);
      }
      std::sort(sd_at.begin(), sd_at.end());
    }
    // The packing sd at s: linear between the strengths read, held beyond the outermost (a fit far beyond it
    // is run again there: cohesim diagnose); never below the scatter under no effect.
    auto packing_sd_at = [&](double s) {
      double out = s <= sd_at.front().first ? sd_at.front().second : sd_at.back().second;
      for (size_t q = 1; q < sd_at.size(); ++q)
        if (s > sd_at[q - 1].first && s <= sd_at[q].first) {
          const double f = (s - sd_at[q - 1].first) / (sd_at[q].first - sd_at[q - 1].first);
          out = sd_at[q - 1].second + f * (sd_at[q].second - sd_at[q - 1].second);
        }
      return std::max(packing_sd, out);
    };
    Fit best;
    Eigen::VectorXd shift, extra;
    // The log-likelihood at every (k, s) of a strength grid, the response read once per s; the mode in `best`.
    auto log_likelihoods = [&](const std::vector<double>& grid) {
      std::vector<std::vector<double>> log_l(k_fine.size(), std::vector<double>(grid.size()));
      for (size_t q = 0; q < grid.size(); ++q) {
        response(grid[q], shift, extra);
        for (size_t i = 0; i < k_fine.size(); ++i) {
          const double l = log_l[i][q] = base.log_likelihood(k_fine[i], y, shift, extra);
          if (l > best.log_l) best = {k_fine[i], grid[q], l};
        }
      }
      return log_l;
    };
    // k's trapezoid weight at k_fine[i], twice over (its grid is not uniform).
    auto dk = [&](size_t i) {
      return (i ? k_fine[i] - k_fine[i - 1] : 0) + (i + 1 < k_fine.size() ? k_fine[i + 1] - k_fine[i] : 0);
    };
    const std::vector<std::vector<double>> log_l = log_likelihoods(s_grid);
    // The marginal posteriors of s and of k (flat priors on both), each integrated over the other by
    // trapezoids (the s grid is uniform).
    std::vector<double> k_weight(k_fine.size(), 0.0);
    for (size_t i = 0; i < k_fine.size(); ++i)
      for (int q = 0; q <= ns; ++q) {
        const double w = std::exp(log_l[i][size_t(q)] - best.log_l);
        s_weight[size_t(q)] += 0.5 * dk(i) * w, k_weight[i] += (q == 0 || q == ns ? 0.5 : 1.0) * w;
      }
    // A posterior only a few grid steps wide (read_again_window: a time origin's grid steps 0.00083 s over its
    // ±0.1 s, its interval ±0.0008 s) is read again there, 40 times finer.
    const double ds = (top - bottom) / ns;
    std::pair<double, double> s_interval = highest_density_90(s_grid, s_weight);
    if (const auto window = read_again_window(s_interval, ds, bottom, top)) {
      const int nf = int(std::ceil(40 * (window->second - window->first) / ds));
      const std::vector<double> fine = uniform_grid(window->first, window->second, nf);
      std::vector<double> fine_weight(fine.size(), 0.0);
      const std::vector<std::vector<double>> fine_log_l = log_likelihoods(fine);
      for (size_t i = 0; i < k_fine.size(); ++i)
        for (int q = 0; q <= nf; ++q)
          fine_weight[size_t(q)] += 0.5 * dk(i) * std::exp(fine_log_l[i][size_t(q)] - best.log_l);
      s_interval = highest_density_90(fine, fine_weight);
    }
    CandidateFit fit;
    fit.effect = c.effect, fit.strength = best.s, fit.k = best.k;
    fit.packing_sd = packing_sd, fit.k_packing_sd = k_packing_sd;
    fit.interval_sd = packing_sd_at(best.s);
    std::tie(fit.low, fit.high) = floored_at_packing_sd(s_interval, best.s, packing_sd_at, s_grid);
    std::tie(fit.k_low, fit.k_high) =
        floored_at_packing_sd(highest_density_90(k_fine, k_weight), best.k, k_packing_sd, k_fine);
    // A mode at the end of a two-sided range, or at the top of a one-sided one, is pinned there: the effect
    // would need more than the range allows, so it does not explain the gap, it only leans the same way.
    // Not at a top that is the effect's physical end (Beetstra's closure alone is a blend weight of 1).
    fit.at_range_end = (!c.top_is_physical && best.s >= top - 0.5 * ds) || (bottom < 0 && best.s <= bottom + 0.5 * ds);
    response(best.s, shift, extra);
    const Eigen::VectorXd z = base.whitened(best.k, y, shift, extra);
    fit.chi2 = z.squaredNorm();
    fit.p = p_value(best.k, z, 2);
    fit.p_release_frame = p_release_frame(best.k, z);
    fit.gap_reduction = gap_reduction(base, y, b.k, best.k, shift, extra);
    fit.criterion = (-2 * best.log_l + 4) - aic0;
    // Against k alone, two tests that must both pass (the larger p): the likelihood ratio, χ²₁ read at the
    // chi-square's scale, and the strength against its scatter over the packings, (ŝ / packing sd)², χ²₁ too.
    // The ratio is the more powerful when the observables scatter on their own, but counts observables that
    // follow one another as independent evidence, and by more than the chi-square's scale (a null read three
    // times over gave ratios of 20 to 70); the packings' scatter of the strength is measured, not modelled.
    fit.p_improvement = chi2_survival(std::max(0.0, 2 * (best.log_l - b.log_l)) / chi2_scale, 1);
    if (packing_sd > 0)
      fit.p_improvement = std::max(fit.p_improvement, chi2_survival(std::pow(equivalent(best.s) / packing_sd, 2), 1));
    const double bonferroni = d.alpha / double(d.candidates.size());
    // Named only when it shrinks the gap itself: a likelihood raised by a k whose seeds scatter less (the
    // predictive's variances), the residuals' chi-square no smaller, explains nothing; and when it leaves the
    // release frame as the experiment shows it.
    fit.explains = fit.p_improvement < bonferroni && fit.p >= d.alpha && fit.criterion < -2 &&
                   (fit.low > 0 || fit.high < 0) && !fit.at_range_end && fit.gap_reduction > 0 &&
                   fit.p_release_frame >= d.alpha;
    if (!fit.explains)
      fit.not_named_because =
          not_named_because(fit.p_improvement < bonferroni, fit.p_release_frame, fit.gap_reduction, d.alpha);
    if (fit.p_improvement < bonferroni) r.gap = true;
    predict(base, best.k, y, shift, extra, fit.mean, fit.sd, fit.residual);
    for (size_t j = 0; j < m; ++j)
      fit.signature.push_back(g[Eigen::Index(j)]), fit.signature_sd.push_back(sd_g[Eigen::Index(j)]);
    r.which.push_back(fit);
  }

  // k's own direction in the observables at the base's k (a central difference over 1% of the grid): the
  // detectable strengths and the alike test both take it out, since k is refitted with every candidate.
  const double dk = 0.01 * (grid.back() - grid.front());
  const double k_lo = std::max(grid.front(), b.k - dk), k_hi = std::min(grid.back(), b.k + dk);
  const Eigen::VectorXd dmu = (base.mean(k_hi) - base.mean(k_lo)) / (k_hi - k_lo);

  // Each candidate's detectable strength. For a signature linear in s (g per unit strength, sd_g the sd of its
  // seed mean) the fitted mode scatters about s by sigma_s = 1/|w⊥|, w = L⁻¹g whitened by the predictive at
  // s, its component along k's own direction removed since k is refitted (the Fisher information of s with k
  // profiled out) and widened by the chi-square's scale, or by the packing sd when that is larger. The effect
  // is named when both improvement tests pass, |ŝ| > z_c sigma_s and |ŝ| > z_c packing sd (z_c² the χ²₁
  // quantile at alpha/candidates), which also clears its interval of 0 (1.645 packing sd); with probability 0.8
  // when s is a further z = 0.8416 of the larger scatter beyond.
  if (!d.candidates.empty()) {
    const double tail = d.alpha / double(d.candidates.size());
    const double z_c = std::sqrt(
        boost::math::quantile(boost::math::complement(boost::math::chi_squared_distribution<double>(1), tail)));
    // The standard normal's 80% quantile, to the four digits the scoreboards were made with.
    const double z_power = 0.8416;
    for (size_t e = 0; e < r.which.size(); ++e) {
      CandidateFit& fit = r.which[e];
      const Eigen::VectorXd sd_g = Eigen::Map<const Eigen::VectorXd>(fit.signature_sd.data(), Eigen::Index(m));
      double s = 0;
      for (int it = 0; it < 50; ++it) {  // the signature's own variance grows with s: a fixed point
        Eigen::MatrixXd sigma = sigma0;
        sigma.diagonal() += (s * sd_g).cwiseAbs2();
        const Eigen::LLT<Eigen::MatrixXd> llt(sigma);
        Eigen::VectorXd wk = llt.matrixL().solve(dmu);
        if (wk.norm() > 0) wk.normalize();
        Eigen::VectorXd w = llt.matrixL().solve(signature[e]);
        w -= wk * wk.dot(w);
        if (!(w.norm() > 0)) {
          s = std::numeric_limits<double>::infinity();
          break;
        }
        const double sigma_s = std::sqrt(chi2_scale) / w.norm();
        const double next = (z_c + z_power) * std::max(sigma_s, fit.packing_sd);
        const bool settled = std::abs(next - s) <= 1e-6 * next;
        s = next;
        if (settled) break;
      }
      fit.detectable = s;
    }
  }

  // Candidates the data cannot tell apart: whitened signatures, with the direction of k projected out.
  auto observable_name = [&](size_t j) {
    char where[96];
    std::snprintf(where, sizeof where, "%s at %g s", d.metric[j].c_str(), d.time[j]);
    return std::string(where);
  };
  if (!d.candidates.empty()) {
    const Eigen::LLT<Eigen::MatrixXd> llt(sigma0);
    Eigen::VectorXd wk = llt.matrixL().solve(dmu);
    if (wk.norm() > 0) wk.normalize();
    std::vector<Eigen::VectorXd> w;
    for (const auto& g : signature) {
      Eigen::VectorXd v = llt.matrixL().solve(g);
      v -= wk * wk.dot(v);
      w.push_back(v.norm() > 0 ? Eigen::VectorXd(v.normalized()) : v);
    }
    // Where two candidates' (standardised) signatures differ most: the measurement that would separate them.
    auto separating = [&](size_t a, size_t c, double cosine) {
      Eigen::Index at = 0;
      const Eigen::VectorXd sd = sigma0.diagonal().cwiseSqrt();
      const Eigen::VectorXd ga = signature[a].cwiseQuotient(sd), gc = signature[c].cwiseQuotient(sd);
      const Eigen::VectorXd diff =
          ga / std::max(ga.norm(), 1e-300) - gc / std::max(gc.norm(), 1e-300) * (cosine < 0 ? -1.0 : 1.0);
      diff.cwiseAbs().maxCoeff(&at);
      return observable_name(size_t(at));
    };
    for (size_t a = 0; a < w.size(); ++a)
      for (size_t c = a + 1; c < w.size(); ++c) {
        const double cosine = w[a].dot(w[c]);
        if (std::abs(cosine) <= 0.95) continue;
        r.alike.push_back({d.candidates[a].effect, d.candidates[c].effect, separating(a, c, cosine), cosine,
                           std::abs(r.which[a].criterion - r.which[c].criterion), false});
      }
    // Two that both explain the gap, their criteria less than 2 apart, are as good an answer as each other
    // (Burnham & Anderson 2002, sec. 2.6: a model within 2 of the best's AIC has substantial support), whatever
    // their signatures' angle: a response curved in s, or each fit's k, can make unlike signatures fit alike.
    // They are separated where their fitted predictions differ most against the sd of that difference.
    for (size_t a = 0; a < w.size(); ++a)
      for (size_t c = a + 1; c < w.size(); ++c) {
        const CandidateFit &fa = r.which[a], &fc = r.which[c];
        const double cosine = w[a].dot(w[c]);
        if (std::abs(cosine) > 0.95) continue;  // flagged by their signatures above
        if (!fa.explains || !fc.explains || !(std::abs(fa.criterion - fc.criterion) < 2)) continue;
        size_t at = 0;
        double most = -1;
        for (size_t j = 0; j < m; ++j)
          if (const double z = std::abs(fa.mean[j] - fc.mean[j]) / std::hypot(fa.sd[j], fc.sd[j]); z > most)
            most = z, at = j;
        r.alike.push_back(
            {fa.effect, fc.effect, observable_name(at), cosine, std::abs(fa.criterion - fc.criterion), true});
      }
    // Two that act through a case key in common (a buoyancy deficit and a particle density error both change the
    // net weight) are alike by construction, whatever their signatures' angle on this experiment.
    auto flagged = [&](const std::string& a, const std::string& b) {
      for (const auto& x : r.alike)
        if ((x.a == a && x.b == b) || (x.a == b && x.b == a)) return true;
      return false;
    };
    for (size_t a = 0; a < w.size(); ++a)
      for (size_t c = a + 1; c < w.size(); ++c) {
        const auto& ka = d.candidates[a].acts_through;
        bool shared = false;
        for (const std::string& key : d.candidates[c].acts_through)
          shared = shared || std::find(ka.begin(), ka.end(), key) != ka.end();
        if (!shared || flagged(d.candidates[a].effect, d.candidates[c].effect)) continue;
        const double cosine = w[a].dot(w[c]);
        r.alike.push_back({d.candidates[a].effect, d.candidates[c].effect, separating(a, c, cosine), cosine,
                           std::abs(r.which[a].criterion - r.which[c].criterion), false, true});
      }
  }

  std::stable_sort(r.which.begin(), r.which.end(),
                   [](const CandidateFit& a, const CandidateFit& b) { return a.criterion < b.criterion; });
  if (r.gap && r.which.size() >= 2)
    r.mixture = fit_mixture(d, base, y, k_fine, pseudo, chi2_scale, r, responses, responses_without, s_grids, aic0,
                            p_value, p_release_frame);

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
