// The distributions the diagnosis tests with (Boost.Math underneath): the chi-square's and F's upper tails,
// and the sum of squared Student t's each observable's own variance estimate gives.
#pragma once

namespace cohesim::app {

// P(χ² > chi2) with `dof` degrees of freedom.
double chi2_survival(double chi2, double dof);

namespace diag {

// P(F > x) for F with (d1, d2) degrees of freedom; d2 = ∞ is the chi-square of d1 over d1.
double f_survival(double x, double d1, double d2);

// P(Σ z_j² > x) for n independent Student t's with ν degrees of freedom each (each observable's variance is
// estimated on its own), and the x above which that sum lies with probability `tail`.
double t_squares_survival(double x, double n, double nu);
double t_squares_upper_quantile(double tail, double n, double nu);

}  // namespace diag
}  // namespace cohesim::app
