// Two effects at once: the pair's likelihood on its two strength tables, its mode and its polish, and the
// fit of the best pair of candidates (fit_mixture).
#pragma once

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <vector>

#include "app/study/diagnosis.hpp"
#include "app/study/diagnosis_context.hpp"
#include "app/study/diagnosis_response.hpp"

namespace cohesim::app::diag {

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
                   const Tabulated& ta, const Tabulated& tb, const Cross* cross, size_t step = 4);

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
                   size_t left = kNoSeedLeft);

// Two effects at once: every pair of candidates, (k, s_a, s_b) fitted together, the two responses added (their
// variances too, and their cross term where the two were read together: cross_term). The best pair is kept when it
// passes the screen: the likelihood ratio against the better of its two alone below alpha / (pairs tried) at the
// chi-square's scale, and its criterion 2 below the leading single candidate's; then its strengths' marginal
// posteriors, their packing sds and the tests a single candidate's naming passes. `a` is the one of the two that fits
// better alone.
std::optional<MixtureFit> fit_mixture(const FitContext& context, const DiagnosisResult& r, const Responses& responses);
}  // namespace cohesim::app::diag
