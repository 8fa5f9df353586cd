#include "app/study/diagnosis_mixture.hpp"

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

}  // namespace cohesim::app::diag
