// The liquid alone: the pressure solver against a manufactured solution, the Taylor–Green vortex
// converging at second order, and the divergence after each projection down to the solver's tolerance.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/fluid_solver.hpp"
#include "engine/pressure_solver.hpp"

using namespace cohesim;
constexpr double kPi = std::numbers::pi;

namespace {

// ∇·(β∇p) = f with p = cos(πx/L) cos(πy/L) cos(πz/2H): no flux through the walls, p = 0 at the top.
double manufactured_error(int n, bool variable_beta, int* iterations = nullptr) {
  Grid g;
  g.nx = g.ny = n, g.nz = 2 * n;
  g.dx = g.dy = g.dz = 1.0 / n;  // L = 1, H = 2
  ScalarField bx(g.extent(0), 0), by(g.extent(1), 0), bz(g.extent(2), 0), f(g.extent(-1), 1), p(g.extent(-1), 1);
  const double kx = kPi, kz = kPi / 4.0;
  auto beta = [&](double x, double, double z) { return variable_beta ? 1.0 + 0.5 * std::sin(2 * kPi * x) * std::cos(kz * z) : 1.0; };
  auto exact = [&](double x, double y, double z) { return std::cos(kx * x) * std::cos(kx * y) * std::cos(kz * z); };
  for (int k = 0; k <= g.nz; ++k)
    for (int j = 0; j <= g.ny; ++j)
      for (int i = 0; i <= g.nx; ++i) {
        const double x = (i + 0.5) * g.dx, y = (j + 0.5) * g.dy, z = (k + 0.5) * g.dz;
        if (j < g.ny && k < g.nz) bx(i, j, k) = beta(i * g.dx, y, z);
        if (i < g.nx && k < g.nz) by(i, j, k) = beta(x, j * g.dy, z);
        if (i < g.nx && j < g.ny) bz(i, j, k) = beta(x, y, k * g.dz);
      }
  // f = ∇·(β∇p) analytically.
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        const double x = (i + 0.5) * g.dx, y = (j + 0.5) * g.dy, z = (k + 0.5) * g.dz;
        const double b = beta(x, y, z);
        const double dbx = variable_beta ? 0.5 * 2 * kPi * std::cos(2 * kPi * x) * std::cos(kz * z) : 0.0;
        const double dbz = variable_beta ? -0.5 * kz * std::sin(2 * kPi * x) * std::sin(kz * z) : 0.0;
        const double px = -kx * std::sin(kx * x) * std::cos(kx * y) * std::cos(kz * z);
        const double pz = -kz * std::cos(kx * x) * std::cos(kx * y) * std::sin(kz * z);
        const double lap = -(2 * kx * kx + kz * kz) * exact(x, y, z);
        f(i, j, k) = b * lap + dbx * px + dbz * pz;
      }
  PressureSolver solver;
  solver.set_coefficients(g, bx, by, bz, true);
  const auto st = solver.solve(p, f, 1e-10, 400);
  if (iterations) *iterations = st.iterations;
  EXPECT_LE(st.residual_rms, 1e-10);
  double err = 0.0;
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        const double e = p(i, j, k) - exact((i + 0.5) * g.dx, (j + 0.5) * g.dy, (k + 0.5) * g.dz);
        err += e * e;
      }
  return std::sqrt(err / double(g.cells()));
}

// The Taylor–Green vortex u = U sin(kx) cos(ky), v = −U cos(kx) sin(ky) in a box with free-slip walls
// decays as exp(−2νk²t). Returns the RMS velocity error relative to U at time T on an n × n × 1 grid.
// The error is the sum of the diffusion's (second order) and the advection's (third order, of opposite
// sign): at U = 0.01 m/s (Re = 100) the total converges faster than second order on these grids.
double taylor_green_error(int n, double U, double* max_divergence = nullptr) {
  const double L = 0.01, nu = 1e-6, k = kPi / L, T = 0.5;
  Grid g;
  g.nx = g.ny = n, g.nz = 1;
  g.dx = g.dy = L / n, g.dz = L / n;
  FluidSettings s;
  s.density = 1000.0, s.viscosity = nu * 1000.0, s.open_top = false, s.free_slip = true;
  s.divergence_tolerance = 1e-8;
  FluidSolver fluid(g, s);
  for (int kk = 0; kk < g.nz; ++kk)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i <= g.nx; ++i) {
        fluid.velocity(0)(i, j, kk) = U * std::sin(k * i * g.dx) * std::cos(k * (j + 0.5) * g.dy);
        if (i < g.nx) fluid.velocity(1)(i, j, kk) = -U * std::cos(k * (i + 0.5) * g.dx) * std::sin(k * j * g.dy);
      }
  // Advective CFL 0.2, and within Adams–Bashforth's diffusion limit ν Δt Σ 1/h² ≤ 1/4.
  const int steps = int(std::ceil(T / std::min(0.2 * g.dx / U, 0.1 * g.dx * g.dx / nu)));
  const double dt = T / steps;
  double worst = 0.0;
  for (int s_ = 0; s_ < steps; ++s_) {
    fluid.step(dt);
    worst = std::max(worst, fluid.measure_divergence().rms);  // recomputed from the velocity itself
  }
  if (max_divergence) *max_divergence = worst;
  const double decay = std::exp(-2.0 * nu * k * k * T);
  double err = 0.0;
  size_t count = 0;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 1; i < g.nx; ++i, ++count) {
      const double e = fluid.u()(i, j, 0) - U * decay * std::sin(k * i * g.dx) * std::cos(k * (j + 0.5) * g.dy);
      err += e * e;
    }
  return std::sqrt(err / double(count)) / U;
}

}  // namespace

TEST(PressureSolver, ManufacturedSolutionConvergesAtSecondOrder) {
  for (bool variable : {false, true}) {
    int it = 0;
    const double e8 = manufactured_error(8, variable), e16 = manufactured_error(16, variable, &it),
                 e32 = manufactured_error(32, variable);
    EXPECT_GT(std::log2(e8 / e16), 1.9) << "variable β " << variable;
    EXPECT_GT(std::log2(e16 / e32), 1.9) << "variable β " << variable;
    EXPECT_LT(it, 40);  // multigrid-preconditioned: a few dozen iterations to 1e-10 at most
  }
}

TEST(FluidSolver, TaylorGreenVortexConvergesAtSecondOrder) {
  double div = 0.0;
  // Re = 100: advection, pressure and diffusion together.
  const double e16 = taylor_green_error(16, 0.01), e32 = taylor_green_error(32, 0.01, &div),
               e64 = taylor_green_error(64, 0.01);
  EXPECT_GT(std::log2(e16 / e32), 1.8) << e16 << " " << e32;
  EXPECT_GT(std::log2(e32 / e64), 1.8) << e32 << " " << e64;
  EXPECT_LT(e64, 1e-5);
  EXPECT_LE(div, 1e-8);  // every projection reached the solver's tolerance
  // Viscous-dominated (Re = 0.001): the diffusion's second order alone.
  const double d16 = taylor_green_error(16, 1e-5), d32 = taylor_green_error(32, 1e-5), d64 = taylor_green_error(64, 1e-5);
  EXPECT_NEAR(std::log2(d16 / d32), 2.0, 0.15);
  EXPECT_NEAR(std::log2(d32 / d64), 2.0, 0.1);
}
