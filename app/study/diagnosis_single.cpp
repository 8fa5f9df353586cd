#include "app/study/diagnosis_single.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <tuple>
#include <utility>

#include "app/study/diagnosis_checks.hpp"
#include "app/study/diagnosis_distributions.hpp"
#include "app/study/diagnosis_grids.hpp"
#include "engine/errors.hpp"
#include "engine/piecewise_linear.hpp"

namespace cohesim::app::diag {

SingleFit fit_single(const FitContext& x, const DiagnosisData::Candidate& c) {
  const DiagnosisData& d = x.d;
  const Predictive& base = x.base;
  const Eigen::VectorXd& y = x.y;
  const std::vector<double>&grid = base.grid(), &k_fine = x.k_fine;
  const LeaveOneSeedOut& pseudo = x.pseudo;
  const Eigen::MatrixXd& sigma0 = x.sigma0;
  const Fit& b = x.alone;
  const double chi2_scale = x.chi2_scale, aic0 = x.aic0;
  const auto& p_value = x.p_value;
  const auto& p_release_frame = x.p_release_frame;
  const size_t m = size_t(y.size());
  const Eigen::VectorXd none = Eigen::VectorXd::Zero(y.size());
  SingleFit out;
  if (c.grid_index >= grid.size())
    throw InputError("diagnosis: candidate " + c.effect + " names a grid point beyond the grid");
  if (!(c.strength != 0)) throw InputError("diagnosis: candidate " + c.effect + " has no strength");
  const auto& paired = d.base.runs[c.grid_index];
  // Paired with the first seeds of its grid point: a signature may come from fewer packings than the base.
  if (c.runs.empty() || c.runs.size() > paired.size())
    throw InputError("diagnosis: candidate " + c.effect + " has " + std::to_string(c.runs.size()) + " runs, not 1 to " +
                     std::to_string(paired.size()) + " (the seeds of its grid point)");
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
    return paired_read(strength, sum, sum2, n);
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
  out.signature = g, out.reads = reads;
  const double top = c.highest(), bottom = c.lowest();
  if (!(top > bottom)) throw InputError("diagnosis: candidate " + c.effect + " has an empty strength range");
  const int ns = bottom < 0 ? 240 : 120;
  const std::vector<double> s_grid = uniform_grid(bottom, top, ns);
  std::vector<double> s_weight(ns + 1, 0.0);
  out.s_grid = s_grid;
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
  // The strength's and k's scatter over the base's packings read as experiments (packing_scatter: k's
  // fits pinned at the grid's end censored there; the floors' reach on the degrees of freedom they carry).
  PackingScatter s_scatter;
  PackingErrors k_errors_under_none;  // k's scatter is taken where k is fitted (k_scatter_at)
  if (!pseudo.experiments.empty()) {
    const std::vector<double> wide = mirrored_below_zero(s_grid);
    PackingErrors s_errors;
    for (const auto& e : pseudo.experiments) {
      const Fit off = coarse_to_fine(*e.base, e.y, k_fine, wide, response);
      s_errors.add(equivalent(off.s), e.seed);
      k_errors_under_none.add_k(off.k, e.grid_index, e.seed, grid);
    }
    s_scatter = packing_scatter(s_errors, pseudo.to_full_base);
  }
  const double packing_sd = s_scatter.sd;
  // And at each strength read: each seed's run with the effect read as an experiment (its pseudo-experiment
  // at the candidate's grid point plus that seed's response there), against the other seeds' base and the
  // other seeds' response; the RMS of the fitted strength about the one read. A strong effect moves each
  // packing by its own amount, which the scatter under no effect does not hold.
  // k's the same way: a packing whose own response to the effect is stronger than the signature's mean is fitted
  // with a k that makes up the difference, which the scatter under no effect does not show.
  // Each table holds (strength, sd) and (strength, the floor's reach z sd) there.
  std::vector<std::pair<double, double>> sd_at{{0.0, packing_sd}}, reach_at{{0.0, s_scatter.reach()}};
  std::vector<std::pair<double, double>> k_reach_at;      // at the strengths read; under no effect, at the fit's k
  std::vector<std::vector<Read>>& without = out.without;  // [seed left out]
  if (!pseudo.experiments.empty() && c.runs.size() >= 2) {
    for (size_t q = 0; q < c.runs.size(); ++q) without.push_back(reads_without(q));
    for (double at : c.strengths_read()) {
      const auto& runs = c.runs_at(at);
      PackingErrors s_errors, k_errors;
      for (const auto& e : pseudo.experiments) {
        if (e.grid_index != c.grid_index || e.seed >= c.runs.size()) continue;
        const Eigen::VectorXd with = e.y + Eigen::Map<const Eigen::VectorXd>(runs[e.seed].data(), Eigen::Index(m)) -
                                     Eigen::Map<const Eigen::VectorXd>(paired[e.seed].data(), Eigen::Index(m));
        auto its = [&](double s, Eigen::VectorXd& shift, Eigen::VectorXd& extra) {
          response_at(without[e.seed], s, shift, extra);
        };
        const Fit one = coarse_to_fine(*e.base, with, k_fine, s_grid, its);
        s_errors.add(one.s - at, e.seed);
        k_errors.add_k(one.k, e.grid_index, e.seed, grid);
      }
      if (!s_errors.errors.empty()) {
        const PackingScatter here = packing_scatter(s_errors, pseudo.to_full_base);
        sd_at.emplace_back(at, here.sd), reach_at.emplace_back(at, here.reach());
        k_reach_at.emplace_back(at, k_scatter_at(grid[c.grid_index], grid, k_errors, pseudo.to_full_base).reach());
      }
    }
    std::sort(sd_at.begin(), sd_at.end());
    std::sort(reach_at.begin(), reach_at.end());
    std::sort(k_reach_at.begin(), k_reach_at.end());
  }
  auto packing_sd_at = [&](double s) { return held_between(sd_at, packing_sd, s); };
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
  CandidateFit& fit = out.fit;
  fit.effect = c.effect, fit.strength = best.s, fit.k = best.k;
  const PackingScatter k_scatter = pseudo.experiments.empty()
                                       ? PackingScatter{}
                                       : k_scatter_at(best.k, grid, k_errors_under_none, pseudo.to_full_base);
  k_reach_at.emplace_back(0.0, k_scatter.reach());
  std::sort(k_reach_at.begin(), k_reach_at.end());
  fit.packing_sd = packing_sd, fit.k_packing_sd = k_scatter.sd;
  fit.interval_sd = packing_sd_at(best.s);
  fit.sd_at = sd_at, fit.reach_at = reach_at;
  auto reach = [&](double s) { return held_between(reach_at, s_scatter.reach(), s); };
  std::tie(fit.low, fit.high) = floored_at_packing_sd(s_interval, best.s, reach, 1.0, s_grid);
  std::tie(fit.k_low, fit.k_high) = floored_at_packing_sd(
      highest_density_90(k_fine, k_weight), best.k, held_between(k_reach_at, k_scatter.reach(), best.s), 1.0, k_fine);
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
  const double bonferroni = x.bonferroni();
  // Named only when it shrinks the gap itself: a likelihood raised by a k whose seeds scatter less (the
  // predictive's variances), the residuals' chi-square no smaller, explains nothing; and when it leaves the
  // release frame as the experiment shows it.
  fit.explains = fit.p_improvement < bonferroni && fit.p >= d.alpha && fit.criterion < -2 &&
                 (fit.low > 0 || fit.high < 0) && !fit.at_range_end && fit.gap_reduction > 0 &&
                 fit.p_release_frame >= d.alpha;
  if (!fit.explains)
    fit.not_named_because =
        not_named_because(fit.p_improvement < bonferroni, fit.p_release_frame, fit.gap_reduction, d.alpha);
  predict(base, best.k, y, shift, extra, fit.mean, fit.sd, fit.residual);
  for (size_t j = 0; j < m; ++j)
    fit.signature.push_back(g[Eigen::Index(j)]), fit.signature_sd.push_back(sd_g[Eigen::Index(j)]);
  return out;
}

}  // namespace cohesim::app::diag
