#include "app/study/diagnosis_alike.hpp"

#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <string>

#include "app/study/diagnosis_grids.hpp"

namespace cohesim::app::diag {
namespace {

// A signature g whitened by the covariance llt factors, with its part along k's own direction dmu (whitened
// the same way) taken out: k is refitted with every candidate.
Eigen::VectorXd whitened_without_k(const Eigen::LLT<Eigen::MatrixXd>& llt, const Eigen::VectorXd& dmu,
                                   const Eigen::VectorXd& g) {
  Eigen::VectorXd wk = llt.matrixL().solve(dmu);
  if (wk.norm() > 0) wk.normalize();
  Eigen::VectorXd w = llt.matrixL().solve(g);
  return w - wk * wk.dot(w);
}

}  // namespace

void set_detectable_strengths(std::vector<CandidateFit>& which, const std::vector<DiagnosisData::Candidate>& candidates,
                              const std::vector<Eigen::VectorXd>& signature, const Eigen::MatrixXd& sigma0,
                              const Eigen::VectorXd& dmu, double chi2_scale, double tail) {
  const size_t n = which.size();
  if (n == 0) return;
  const Eigen::Index m = sigma0.rows();
  const double z_c =
      std::sqrt(boost::math::quantile(boost::math::complement(boost::math::chi_squared_distribution<double>(1), tail)));
  // The geometry of the competition: each candidate's signature whitened by the base's covariance with k's
  // own direction taken out (k is refitted with every candidate), as a unit vector u and its length.
  const Eigen::LLT<Eigen::MatrixXd> llt0(sigma0);
  Eigen::MatrixXd u = Eigen::MatrixXd::Zero(m, Eigen::Index(n));
  std::vector<double> length(n, 0.0);
  for (size_t a = 0; a < n; ++a) {
    const Eigen::VectorXd w = whitened_without_k(llt0, dmu, signature[a]);
    length[a] = w.norm();
    if (length[a] > 0) u.col(Eigen::Index(a)) = w / length[a];
  }
  const Eigen::MatrixXd gram = u.transpose() * u;
  // The experiment's noise in that space, drawn once and shared by every candidate and strength (common random
  // numbers: the share named is then a step function of s that bisection can follow): each draw's projection
  // on every u.
  constexpr int kDraws = 4000;
  std::mt19937_64 rng(20261224);
  std::normal_distribution<double> unit(0.0, 1.0);
  Eigen::MatrixXd draws(m, kDraws);
  for (Eigen::Index q = 0; q < kDraws; ++q)
    for (Eigen::Index j = 0; j < m; ++j) draws(j, q) = unit(rng);
  const Eigen::MatrixXd noise = u.transpose() * draws;  // [candidate, draw]
  std::vector<uint8_t> one_sided(n);
  for (size_t a = 0; a < n; ++a) one_sided[a] = !(candidates[a].lowest() < 0);
  const double gain_floor = std::max(4.0, z_c * z_c * chi2_scale);  // the criterion's −2, the likelihood ratio
  // Each rival's gain scatters as its own fit does over the packings (its packing sd under no effect, times
  // |w|: the noise along its u as measured), at least as the chi-square's scale has it.
  std::vector<double> rival_sd(n);
  for (size_t a = 0; a < n; ++a) rival_sd[a] = std::max(std::sqrt(chi2_scale), which[a].packing_sd * length[a]);

  for (size_t c = 0; c < n; ++c) {
    CandidateFit& fit = which[c];
    const Eigen::VectorXd sd_g = Eigen::Map<const Eigen::VectorXd>(fit.signature_sd.data(), m);
    // The share of experiments made at strength s that name c: the linear model's fit of every candidate
    // (t_a = u_a·y, ŝ_a = t_a / |w_a|, its χ² gain t_a², 0 for a one-sided candidate whose fit would go
    // below 0), c named when its gain is the largest (every single fit has the same two parameters, so
    // this is the lowest criterion), beats the criterion's −2 and both improvement tests (the likelihood
    // ratio at the chi-square's scale, |ŝ| > z_c packing sd) and clears its interval's floor. c's mode
    // scatters by the larger of its likelihood width at s (the signature's own variance added to the base's)
    // and the packings' sd at s; each rival's gain by its own (rival_sd).
    auto named_share = [&](double s) {
      if (!(length[c] > 0)) return 0.0;
      Eigen::MatrixXd sigma = sigma0;
      sigma.diagonal() += (s * sd_g).cwiseAbs2();
      const Eigen::LLT<Eigen::MatrixXd> llt(sigma);
      const double w_s = whitened_without_k(llt, dmu, signature[c]).norm();
      if (!(w_s > 0)) return 0.0;
      const double sigma_s = std::sqrt(chi2_scale) / w_s;
      const double sd_s = held_between(fit.sd_at, fit.packing_sd, s);
      const double tau = std::max(sigma_s, sd_s) * length[c];
      int named = 0;
      for (Eigen::Index q = 0; q < kDraws; ++q) {
        const double t_c = s * length[c] + tau * noise(Eigen::Index(c), q);
        const double s_hat = t_c / length[c];
        if (s_hat * s <= 0 || t_c * t_c <= gain_floor) continue;
        const double floor = std::max(z_c * fit.packing_sd, held_between(fit.reach_at, 1.645 * fit.packing_sd, s_hat));
        if (std::abs(s_hat) <= floor) continue;
        bool best = true;
        for (size_t a = 0; a < n && best; ++a) {
          if (a == c) continue;
          const double t_a =
              s * length[c] * gram(Eigen::Index(a), Eigen::Index(c)) + rival_sd[a] * noise(Eigen::Index(a), q);
          best = (one_sided[a] && t_a <= 0) || t_a * t_a < t_c * t_c;
        }
        named += best;
      }
      return double(named) / kDraws;
    };
    // The smallest |s| named 80% of the time, of either sign the effect takes (the larger of the two):
    // stepped up from nothing by 10% a step to the range's end, then bisected. Not beyond the strongest
    // strength the signature was read at: the response there is an extrapolation, and where it bends (a
    // restitution that saturates, a rolling resistance k takes up) the fit lands far from the truth, which
    // the linear model above cannot see (docs/diagnosis.md, "never").
    auto smallest = [&](double sign, double top) {
      const double start = 1e-3 * top;
      double below = 0.0;
      for (double s = start; s <= top * (1 + 1e-12); s *= 1.1) {
        if (named_share(sign * s) >= 0.8) {
          double lo = below, hi = s;
          for (int it = 0; it < 30 && hi - lo > 1e-6 * hi; ++it) {
            const double mid = 0.5 * (lo + hi);
            (named_share(sign * mid) >= 0.8 ? hi : lo) = mid;
          }
          return hi;
        }
        below = s;
      }
      return std::numeric_limits<double>::infinity();
    };
    const DiagnosisData::Candidate& cand = candidates[c];
    double read = 0;
    for (double r : cand.strengths_read()) read = std::max(read, std::abs(r));
    double detectable = smallest(1.0, std::min(cand.highest(), read));
    if (cand.lowest() < 0) detectable = std::max(detectable, smallest(-1.0, std::min(-cand.lowest(), read)));
    fit.detectable = detectable;
  }
}

std::vector<DiagnosisResult::Alike> alike_candidates(const DiagnosisData& d, const std::vector<CandidateFit>& which,
                                                     const std::vector<Eigen::VectorXd>& signature,
                                                     const Eigen::MatrixXd& sigma0, const Eigen::VectorXd& dmu) {
  std::vector<DiagnosisResult::Alike> alike;
  if (d.candidates.empty()) return alike;
  const size_t m = size_t(sigma0.rows());
  auto observable_name = [&](size_t j) {
    char where[96];
    std::snprintf(where, sizeof where, "%s at %g s", d.metric[j].c_str(), d.time[j]);
    return std::string(where);
  };
  const Eigen::LLT<Eigen::MatrixXd> llt(sigma0);
  std::vector<Eigen::VectorXd> w;
  for (const auto& g : signature) {
    const Eigen::VectorXd v = whitened_without_k(llt, dmu, g);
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
      alike.push_back({d.candidates[a].effect, d.candidates[c].effect, separating(a, c, cosine), cosine,
                       std::abs(which[a].criterion - which[c].criterion), false});
    }
  // Two that both explain the gap, their criteria less than 2 apart, are as good an answer as each other
  // (Burnham & Anderson 2002, sec. 2.6: a model within 2 of the best's AIC has substantial support), whatever
  // their signatures' angle: a response curved in s, or each fit's k, can make unlike signatures fit alike.
  // They are separated where their fitted predictions differ most against the sd of that difference.
  for (size_t a = 0; a < w.size(); ++a)
    for (size_t c = a + 1; c < w.size(); ++c) {
      const CandidateFit &fa = which[a], &fc = which[c];
      const double cosine = w[a].dot(w[c]);
      if (std::abs(cosine) > 0.95) continue;  // flagged by their signatures above
      if (!fa.explains || !fc.explains || !(std::abs(fa.criterion - fc.criterion) < 2)) continue;
      size_t at = 0;
      double most = -1;
      for (size_t j = 0; j < m; ++j)
        if (const double z = std::abs(fa.mean[j] - fc.mean[j]) / std::hypot(fa.sd[j], fc.sd[j]); z > most)
          most = z, at = j;
      alike.push_back({fa.effect, fc.effect, observable_name(at), cosine, std::abs(fa.criterion - fc.criterion), true});
    }
  // Two that act through a case key in common (a buoyancy deficit and a particle density error both change the
  // net weight) are alike by construction, whatever their signatures' angle on this experiment.
  auto flagged = [&](const std::string& a, const std::string& b) {
    for (const auto& x : alike)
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
      alike.push_back({d.candidates[a].effect, d.candidates[c].effect, separating(a, c, cosine), cosine,
                       std::abs(which[a].criterion - which[c].criterion), false, true});
    }
  return alike;
}

}  // namespace cohesim::app::diag
