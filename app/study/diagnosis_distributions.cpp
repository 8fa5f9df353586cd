#include "app/study/diagnosis_distributions.hpp"

#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/special_functions/beta.hpp>
#include <boost/math/special_functions/gamma.hpp>
#include <cmath>

namespace cohesim::app {

double chi2_survival(double chi2, double dof) {
  // Q(dof/2, chi2/2), the regularised upper incomplete gamma function; no degrees of freedom, no evidence.
  if (!(chi2 > 0) || !(dof > 0)) return 1;
  return boost::math::gamma_q(0.5 * dof, 0.5 * chi2);
}

namespace diag {
namespace {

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

}  // namespace

// P(F > x) for F with (d1, d2) degrees of freedom: I_{d2/(d2 + d1 x)}(d2/2, d1/2); d2 = ∞ is the chi-square of
// d1 over d1.
double f_survival(double x, double d1, double d2) {
  if (!std::isfinite(d2) || d2 > 1e6) return chi2_survival(x * d1, d1);
  if (!(x > 0)) return 1;
  return boost::math::ibeta(0.5 * d2, 0.5 * d1, d2 / (d2 + d1 * x));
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

}  // namespace diag
}  // namespace cohesim::app
