#include "app/study/diagnosis_mixture.hpp"

#include <algorithm>

#include "app/study/diagnosis_checks.hpp"
#include "app/study/diagnosis_distributions.hpp"
#include "app/study/diagnosis_grids.hpp"

namespace cohesim::app::diag {

PairMode pair_mode(const Predictive& base, const Eigen::VectorXd& y, const std::vector<double>& k_grid,
                   const Tabulated& ta, const Tabulated& tb, const Cross* cross, size_t step) {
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

PairPoint polished(const DiagnosisData& d, size_t ia, size_t ib, bool crossed, const Predictive& base,
                   const Eigen::VectorXd& y, const std::vector<double>& k_fine, const Tabulated& ta,
                   const Tabulated& tb, const std::vector<Read>& ra, const std::vector<Read>& rb, PairPoint mode,
                   size_t left) {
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

std::optional<MixtureFit> fit_mixture(const FitContext& context, const DiagnosisResult& r, const Responses& responses) {
  const DiagnosisData& d = context.d;
  const Predictive& base = context.base;
  const Eigen::VectorXd& y = context.y;
  const std::vector<double>& k_fine = context.k_fine;
  const LeaveOneSeedOut& pseudo = context.pseudo;
  const double chi2_scale = context.chi2_scale, aic0 = context.aic0;
  const auto& p_value = context.p_value;
  const auto& p_release_frame = context.p_release_frame;
  const std::vector<std::vector<Read>>& as_given = responses.as_given;
  const std::vector<std::vector<std::vector<Read>>>& responses_without = responses.without;
  const std::vector<std::vector<double>>& s_grids = responses.s_grids;
  const size_t n = d.candidates.size();
  std::vector<const CandidateFit*> alone(n);
  for (const CandidateFit& f : r.which)
    for (size_t e = 0; e < n; ++e)
      if (d.candidates[e].effect == f.effect) alone[e] = &f;
  std::vector<Tabulated> table;
  for (size_t e = 0; e < n; ++e) table.push_back(tabulate(as_given[e], s_grids[e]));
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
  const Tabulated fa = finer(ta, coarse.a, interval_a, as_given[ia], narrow_a),
                  fb = finer(tb, coarse.b, interval_b, as_given[ib], narrow_b);
  if (narrow_a || narrow_b) {
    const std::optional<Cross> xf = x ? cross_term(d, ia, ib, fa.s, fb.s) : std::nullopt;
    const Marginals g = marginals(fa, 1, fb, 1, xf ? &*xf : nullptr);
    if (narrow_a) interval_a = highest_density_90(g.a, g.weight_a);
    if (narrow_b) interval_b = highest_density_90(g.b, g.weight_b);
  }
  mode = polished(d, ia, ib, x != nullptr, base, y, k_fine, ta, tb, as_given[ia], as_given[ib], mode);
  mix.k = mode.k, mix.strength_a = mode.a, mix.strength_b = mode.b;
  mix.criterion = (-2 * mode.log_l + 6) - aic0;
  mix.p_improvement = chi2_survival(std::max(0.0, 2 * (mode.log_l - alone_log_l)) / chi2_scale, 1);

  // Each strength's scatter over the packings, as a single candidate's: each of the base's seeds read as an
  // experiment, the pair fitted on ranges mirrored below 0 where they are one-sided.
  PackingScatter a_scatter, b_scatter, k_scatter;  // their floors' reach: packing_scatter
  if (!pseudo.experiments.empty()) {
    const Tabulated wa = tabulate(as_given[ia], mirrored_below_zero(s_grids[ia])),
                    wb = tabulate(as_given[ib], mirrored_below_zero(s_grids[ib]));
    const std::optional<Cross> wide = cross_term(d, ia, ib, wa.s, wb.s);
    PackingErrors a_errors, b_errors, k_errors;
    for (const auto& e : pseudo.experiments) {
      const PairMode coarse_mode = pair_mode(*e.base, e.y, k_fine, wa, wb, wide ? &*wide : nullptr, 8);
      const PairPoint m =
          polished(d, ia, ib, wide.has_value(), *e.base, e.y, k_fine, wa, wb, as_given[ia], as_given[ib],
                   {coarse_mode.k, wa.s[coarse_mode.a], wb.s[coarse_mode.b], coarse_mode.log_l});
      a_errors.add(m.a, e.seed), b_errors.add(m.b, e.seed);
      k_errors.add_k(m.k, e.grid_index, e.seed, base.grid());
    }
    a_scatter = packing_scatter(a_errors, pseudo.to_full_base);
    b_scatter = packing_scatter(b_errors, pseudo.to_full_base);
    k_scatter = k_scatter_at(mix.k, base.grid(), k_errors, pseudo.to_full_base);
    mix.packing_sd_a = a_scatter.sd, mix.packing_sd_b = b_scatter.sd, mix.k_packing_sd = k_scatter.sd;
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
    PackingErrors a_errors, b_errors;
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
      a_errors.add(fit.a - read_a, e.seed), b_errors.add(fit.b - read_b, e.seed);
    }
    if (!a_errors.errors.empty()) {
      const PackingScatter at_a = packing_scatter(a_errors, pseudo.to_full_base),
                           at_b = packing_scatter(b_errors, pseudo.to_full_base);
      if (at_a.sd > a_scatter.sd) a_scatter = at_a;
      if (at_b.sd > b_scatter.sd) b_scatter = at_b;
      mix.interval_sd_a = a_scatter.sd, mix.interval_sd_b = b_scatter.sd;
    }
  }
  std::tie(mix.k_low, mix.k_high) =
      floored_at_packing_sd(highest_density_90(coarse.k, coarse.weight_k), mix.k, k_scatter.sd, k_scatter.z, k_fine);
  std::tie(mix.low_a, mix.high_a) = floored_at_packing_sd(interval_a, mix.strength_a, a_scatter.sd, a_scatter.z, ta.s);
  std::tie(mix.low_b, mix.high_b) = floored_at_packing_sd(interval_b, mix.strength_b, b_scatter.sd, b_scatter.z, tb.s);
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
  const Tabulated at_a = tabulate(as_given[ia], {mix.strength_a}), at_b = tabulate(as_given[ib], {mix.strength_b});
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

}  // namespace cohesim::app::diag
