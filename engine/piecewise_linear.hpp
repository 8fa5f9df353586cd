// Piecewise-linear curves through points of increasing abscissa: where a point falls among them (bracket), the
// value between two neighbours (blend), and the curve's value (piecewise_linear). Outside the abscissae the
// curve is held at its end values.
#pragma once

#include <cstddef>
#include <vector>

namespace cohesim {

// `at` lies between abscissae lo and hi (hi = lo + 1, or lo itself for a single point), the fraction f of the
// way from lo to hi; f is 0 at or before the first abscissa and 1 at or beyond the last.
struct Bracket {
  size_t lo = 0, hi = 0;
  double f = 0;
};

// On the increasing abscissae x(0) < ... < x(n − 1) (n ≥ 1, x a callable from index to abscissa): the first
// index ≥ 1 whose abscissa is at least `at`, by bisection, and the fraction of its interval below `at`.
template <class X>
Bracket bracket(size_t n, const X& x, double at) {
  if (n < 2) return {0, 0, 0.0};
  size_t a = 1, b = n;
  while (a < b) {
    const size_t mid = a + (b - a) / 2;
    if (x(mid) < at)
      a = mid + 1;
    else
      b = mid;
  }
  if (a == n) return {n - 2, n - 1, 1.0};
  const double x0 = x(a - 1);
  return {a - 1, a, at <= x0 ? 0.0 : (at - x0) / (x(a) - x0)};
}

inline Bracket bracket(const std::vector<double>& x, double at) {
  return bracket(
      x.size(), [&](size_t i) { return x[i]; }, at);
}

// (1 − f) lo + f hi: exactly lo at f = 0 and exactly hi at f = 1. Any type with a scalar product and a sum
// (double, Eigen vectors and matrices).
template <class T>
T blend(const T& lo, const T& hi, double f) {
  return (1 - f) * lo + f * hi;
}

// The curve through (x[i], y[i]) at `at`.
inline double piecewise_linear(const std::vector<double>& x, const std::vector<double>& y, double at) {
  const Bracket b = bracket(x, at);
  return blend(y[b.lo], y[b.hi], b.f);
}

}  // namespace cohesim
