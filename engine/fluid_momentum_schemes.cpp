// The momentum predictor of any time scheme and convection scheme, face by face (FluidSolver::predict is the
// fast one of the defaults). On the interior faces of each component C,
//   L(φ) = −Σ_d a_d ∂φ/∂x_d + ν∇²φ + ν(∇ε·∇φ)/ε + body acceleration + ν S_C (dev2_stress),
// the advecting velocities a_d and the convection scheme's coefficients taken from the velocity at time n, so
// that L is linear in φ. With the drag K implicit (drag factor Δt/(ρε)):
//   Adams–Bashforth 2:  û = (φⁿ + Δt(3L(φⁿ) − L_prev)/2 + ΔtK u_s/(ρε)) / a,        a = 1 + ΔtK/(ρε);
//   implicit Euler:     a û − Δt L(û) = φⁿ + ΔtK u_s/(ρε)   (OpenFOAM's Euler ddt with fvm::div and
//                       fvm::laplacian, the convection's weights from the old velocity as in its matrix),
//                       solved by Jacobi sweeps: the system's diagonal 1 + ΔtK/(ρε) + Δt(|a|/h + 2ν/h²)
//                       outweighs the rest by about 1/CFL.
// The projection then uses β = εΔt/(ρa) in both. (PISO's 1/A also holds the diagonal of convection and
// diffusion; the difference is of order Δt(|a|/h + ν/h²), the CFL number, and is not reproduced.)
#include <algorithm>
#include <cmath>
#include <string>

#include "engine/convection_schemes.hpp"
#include "engine/errors.hpp"
#include "engine/fluid_solver.hpp"

namespace cohesim {

void FluidSolver::predict_reference(double dt) {
  const Grid& g = grid_;
  const double rho = settings_.density, nu = settings_.viscosity / settings_.density;
  const double inv_h[3] = {1 / g.dx, 1 / g.dy, 1 / g.dz};
  const double body[3] = {settings_.body_acceleration.x, settings_.body_acceleration.y, settings_.body_acceleration.z};
  const bool euler = settings_.time_scheme == TimeScheme::ImplicitEuler;
  const bool limited = settings_.convection == Convection::LimitedLinear;
  const double ab_new = has_prev_ ? 1.5 : 1.0, ab_old = has_prev_ ? 0.5 : 0.0;

  struct Range {
    int lo[3], hi[3];
  };
  auto interior = [&](int c) {
    const auto n = vel_[c].extent();
    Range r{{0, 0, 0}, {n[0], n[1], n[2]}};
    r.lo[c] = 1;
    r.hi[c] = n[c] - ((c == 2 && settings_.open_top) ? 0 : 1);
    return r;
  };
  auto step_of = [](int d) { return std::array<int, 3>{d == 0, d == 1, d == 2}; };

  // L(φ) at face (i, j, k) of component c, with φ read from `phi` and the coefficients from vel_ (time n);
  // `diag` receives L's coefficient of φ at the face itself.
  auto op = [&](const ScalarField& phi, int c, int i, int j, int k, double& diag) {
    const int d1 = (c + 1) % 3, d2 = (c + 2) % 3;
    const auto ec = step_of(c), e1 = step_of(d1), e2 = step_of(d2);
    auto mean4 = [&](int d, const std::array<int, 3>& ed) {  // component d at this face: its four nearest faces
      const ScalarField& q = vel_[d];
      return 0.25 * (q(i - ec[0], j - ec[1], k - ec[2]) + q(i, j, k) +
                     q(i - ec[0] + ed[0], j - ec[1] + ed[1], k - ec[2] + ed[2]) + q(i + ed[0], j + ed[1], k + ed[2]));
    };
    const double a[3] = {vel_[c](i, j, k), mean4(d1, e1), mean4(d2, e2)};
    const int axis[3] = {c, d1, d2};
    const double eps_f = epsf_[c](i, j, k);
    double adv = 0.0, lap = 0.0, grad = 0.0, adv_diag = 0.0, lap_diag = 0.0;
    for (int m = 0; m < 3; ++m) {
      const int d = axis[m];
      const auto e = step_of(d);
      auto at = [&](const ScalarField& f, int o) { return f(i + o * e[0], j + o * e[1], k + o * e[2]); };
      LineValues old{}, now{};
      for (int o = -2; o <= 2; ++o) old[size_t(o + 2)] = at(vel_[c], o), now[size_t(o + 2)] = at(phi, o);
      const LineCoefficients w = limited ? limited_linear_coefficients(old, a[m]) : upwind3_coefficients(a[m]);
      double sum = 0.0;
      for (size_t o = 0; o < 5; ++o) sum += w[o] * now[o];
      adv += a[m] * sum * inv_h[d];
      adv_diag += a[m] * w[2] * inv_h[d];
      const double h2 = inv_h[d] * inv_h[d];
      lap += (now[3] - 2.0 * now[2] + now[1]) * h2;
      lap_diag -= 2.0 * h2;
      // ∂ε/∂x_d at the face: across the two cells of the face along c, or the mean of their central differences.
      const double e0 = eps_(i, j, k), e1c = eps_(i - ec[0], j - ec[1], k - ec[2]);
      const double de = d == c ? (e0 - e1c) * inv_h[d]
                               : 0.25 * inv_h[d] *
                                     (eps_(i + e[0], j + e[1], k + e[2]) - eps_(i - e[0], j - e[1], k - e[2]) +
                                      eps_(i - ec[0] + e[0], j - ec[1] + e[1], k - ec[2] + e[2]) -
                                      eps_(i - ec[0] - e[0], j - ec[1] - e[1], k - ec[2] - e[2]));
      grad += de * (now[3] - now[1]) * (0.5 * inv_h[d]);
    }
    diag = -adv_diag + nu * lap_diag;
    double l = -adv + nu * (lap + grad / eps_f) + body[c];
    if (settings_.dev2_stress) l += dev2_[c](i, j, k);
    return l;
  };

  auto for_faces = [&](int c, auto&& fn) {
    const Range r = interior(c);
#pragma omp parallel for schedule(static) collapse(2)
    for (int k = r.lo[2]; k < r.hi[2]; ++k)
      for (int j = r.lo[1]; j < r.hi[1]; ++j)
        for (int i = r.lo[0]; i < r.hi[0]; ++i) fn(i, j, k);
  };

  // The implicit drag's factor Δt/(ρε) and gain 1/a at a face, and β = εΔt/(ρa), written on every interior face
  // (where ε = 1 and K = 0 they are the fast path's numbers).
  auto drag_factor = [&](int c, int i, int j, int k) { return dt / (rho * epsf_[c](i, j, k)); };
  auto gain_and_beta = [&](int c, int i, int j, int k) {
    const double gain = 1.0 / (1.0 + drag_factor(c, i, j, k) * k_[c](i, j, k));
    beta_[c](i, j, k) = epsf_[c](i, j, k) * dt / rho * gain;
    return gain;
  };

  if (!euler) {
    for (int c = 0; c < 3; ++c)
      for_faces(c, [&](int i, int j, int k) {
        double diag = 0.0;
        const double e_now = op(vel_[c], c, i, j, k, diag);
        const double combined = ab_new * e_now - ab_old * explicit_prev_[c](i, j, k);
        explicit_prev_[c](i, j, k) = e_now;
        const double gain = gain_and_beta(c, i, j, k);
        hat_[c](i, j, k) = (vel_[c](i, j, k) + dt * combined + drag_factor(c, i, j, k) * ks_[c](i, j, k)) * gain;
      });
    return;
  }
  for (int c = 0; c < 3; ++c) for_faces(c, [&](int i, int j, int k) { gain_and_beta(c, i, j, k); });

  // Implicit Euler: Jacobi sweeps from φⁿ until the largest change is 1e-9 of the largest velocity (the
  // projection leaves a divergence of about 1e-6 of the velocity gradients: fluid.divergence_tolerance).
  for (int c = 0; c < 3; ++c) iterate_[c].storage() = vel_[c].storage();
  constexpr int kMaxSweeps = 200;
  double scale = 0.0;
  for (int c = 0; c < 3; ++c)
    for (double v : vel_[c].storage()) scale = std::max(scale, std::fabs(v));
  for (int sweep = 0;; ++sweep) {
    double change = 0.0, biggest = 0.0;
    for (int c = 0; c < 3; ++c) {
      const Range r = interior(c);
#pragma omp parallel for schedule(static) collapse(2) reduction(max : change, biggest)
      for (int k = r.lo[2]; k < r.hi[2]; ++k)
        for (int j = r.lo[1]; j < r.hi[1]; ++j)
          for (int i = r.lo[0]; i < r.hi[0]; ++i) {
            double diag = 0.0;
            const double l = op(iterate_[c], c, i, j, k, diag);
            const double old = iterate_[c](i, j, k);
            const double drag = drag_factor(c, i, j, k);
            const double next = (vel_[c](i, j, k) + drag * ks_[c](i, j, k) + dt * (l - diag * old)) /
                                (1.0 + drag * k_[c](i, j, k) - dt * diag);
            hat_[c](i, j, k) = next;
            change = std::max(change, std::fabs(next - old));
            biggest = std::max(biggest, std::fabs(next));
          }
    }
    for (int c = 0; c < 3; ++c) for_faces(c, [&](int i, int j, int k) { iterate_[c](i, j, k) = hat_[c](i, j, k); });
    apply_velocity_boundaries(iterate_);
    scale = std::max(scale, biggest);
    if (!(change > 1e-9 * scale)) {
      if (!std::isfinite(change)) throw SimulationError("implicit momentum step: the velocity is not finite");
      return;
    }
    if (sweep + 1 == kMaxSweeps)
      throw SimulationError("implicit momentum step did not converge in " + std::to_string(kMaxSweeps) +
                            " sweeps (largest change " + std::to_string(change) + " m/s): lower cfd_dt");
  }
}

}  // namespace cohesim
