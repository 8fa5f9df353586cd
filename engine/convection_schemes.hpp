// Convection schemes of the momentum equation on a line of values φ(−2 … 2) around a face, for the advective
// term a ∂φ/∂s = (a/h) Σₘ cₘ φ(m − 2). Both are linear in φ once their coefficients are fixed, so that an
// implicit step can hold the coefficients of the old velocity and solve for the new one (as OpenFOAM builds
// its matrix with the limiter of the old field).
#pragma once

#include <algorithm>
#include <array>

namespace cohesim {

using LineCoefficients = std::array<double, 5>;  // cₘ for φ(−2), φ(−1), φ(0), φ(1), φ(2)
using LineValues = std::array<double, 5>;        // φ(−2) … φ(2)

// Third-order upwind-biased differences (fluid_solver.cpp's advect()):
//   a ≥ 0: (2φ₁ + 3φ₀ − 6φ₋₁ + φ₋₂) / 6,    a < 0: (−φ₂ + 6φ₁ − 3φ₀ − 2φ₋₁) / 6.
inline LineCoefficients upwind3_coefficients(double a) {
  if (a >= 0.0) return {1.0 / 6.0, -1.0, 0.5, 1.0 / 3.0, 0.0};
  return {0.0, -1.0 / 3.0, -0.5, 1.0, -1.0 / 6.0};
}

// OpenFOAM's limitedLinear limiter with k = 1 (limitedLinear.H on NVDTVD.H): r = 2 d·(∇φ)_C / (φ_D − φ_C) − 1,
// which with the central cell gradient on a uniform line is r = (φ_C − φ_U)/(φ_D − φ_C); ψ = max(min(2r/k, 1), 0).
// U, C, D: the far-upwind, upwind and downwind values of the face. Where φ_D = φ_C the face value is φ_C
// whatever ψ is; 0 is returned.
inline double limited_linear_limiter(double up, double c, double down) {
  const double d = down - c;
  if (d == 0.0) return 0.0;
  return std::clamp(2.0 * (c - up) / d, 0.0, 1.0);
}

// The face value φ_C + ψ (φ_D − φ_C)/2: the limiter blends upwind (ψ = 0) and linear interpolation (ψ = 1).
inline double limited_linear_face(double up, double c, double down) {
  return c + 0.5 * limited_linear_limiter(up, c, down) * (down - c);
}

// The advective difference (φ_{+½} − φ_{−½}) with limited-linear face values, upwind by the sign of a, as
// coefficients on the line: each face value is (1 − ψ/2) φ_C + (ψ/2) φ_D with ψ from the line φ itself.
inline LineCoefficients limited_linear_coefficients(const LineValues& phi, double a) {
  LineCoefficients c{};
  const double* p = phi.data() + 2;  // p[m] = φ(m)
  if (a >= 0.0) {
    const double hi = limited_linear_limiter(p[-1], p[0], p[1]);   // face +½: U = −1, C = 0, D = 1
    const double lo = limited_linear_limiter(p[-2], p[-1], p[0]);  // face −½: U = −2, C = −1, D = 0
    c[2] += 1.0 - 0.5 * hi, c[3] += 0.5 * hi;
    c[1] -= 1.0 - 0.5 * lo, c[2] -= 0.5 * lo;
  } else {
    const double hi = limited_linear_limiter(p[2], p[1], p[0]);   // face +½: U = 2, C = 1, D = 0
    const double lo = limited_linear_limiter(p[1], p[0], p[-1]);  // face −½: U = 1, C = 0, D = −1
    c[3] += 1.0 - 0.5 * hi, c[2] += 0.5 * hi;
    c[2] -= 1.0 - 0.5 * lo, c[1] -= 0.5 * lo;
  }
  return c;
}

}  // namespace cohesim
