#include "app/study/diagnosis_alike.hpp"

#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "app/study/diagnosis_grids.hpp"

namespace cohesim::app::diag {

void set_detectable_strengths(std::vector<CandidateFit>& which, const std::vector<Eigen::VectorXd>& signature,
                              const Eigen::MatrixXd& sigma0, const Eigen::VectorXd& dmu, double chi2_scale,
                              double tail) {
  if (which.empty()) return;
  const double z_c =
      std::sqrt(boost::math::quantile(boost::math::complement(boost::math::chi_squared_distribution<double>(1), tail)));
  // The standard normal's 80% quantile, to the four digits the scoreboards were made with.
  const double z_power = 0.8416;
  for (size_t e = 0; e < which.size(); ++e) {
    CandidateFit& fit = which[e];
    const Eigen::VectorXd sd_g = Eigen::Map<const Eigen::VectorXd>(fit.signature_sd.data(), sigma0.rows());
    double s = 0;
    bool settled = false;
    // The signature's own variance grows with s: a fixed point. None when the signature's scatter grows
    // faster than its mean (the iteration grows without end): no strength is detectable.
    for (int it = 0; it < 50 && !settled; ++it) {
      Eigen::MatrixXd sigma = sigma0;
      sigma.diagonal() += (s * sd_g).cwiseAbs2();
      const Eigen::LLT<Eigen::MatrixXd> llt(sigma);
      Eigen::VectorXd wk = llt.matrixL().solve(dmu);
      if (wk.norm() > 0) wk.normalize();
      Eigen::VectorXd w = llt.matrixL().solve(signature[e]);
      w -= wk * wk.dot(w);
      if (!(w.norm() > 0)) {
        s = std::numeric_limits<double>::infinity();
        settled = true;
        break;
      }
      const double sigma_s = std::sqrt(chi2_scale) / w.norm();
      // The packing sd of the fit at ±s (the larger of the two signs where the effect takes both).
      const double sd_s =
          std::max(held_between(fit.sd_at, fit.packing_sd, s), held_between(fit.sd_at, fit.packing_sd, -s));
      const double reach_s = std::max(held_between(fit.reach_at, 1.645 * fit.packing_sd, s),
                                      held_between(fit.reach_at, 1.645 * fit.packing_sd, -s));
      const double threshold = std::max(z_c * std::max(sigma_s, fit.packing_sd), reach_s);
      const double next = threshold + z_power * std::max(sigma_s, sd_s);
      settled = std::abs(next - s) <= 1e-6 * next;
      s = next;
    }
    fit.detectable = settled ? s : std::numeric_limits<double>::infinity();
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
