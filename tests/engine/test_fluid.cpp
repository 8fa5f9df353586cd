// The liquid alone: the pressure solver against a manufactured solution, the Taylor–Green vortex
// converging at second order, and the divergence after each projection down to the solver's tolerance.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/fluid_solver.hpp"
#include "engine/pressure_solver.hpp"
#include "engine/validation.hpp"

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
  auto beta = [&](double x, double, double z) {
    return variable_beta ? 1.0 + 0.5 * std::sin(2 * kPi * x) * std::cos(kz * z) : 1.0;
  };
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

TEST(PressureSolver, RefreshingTheChangedCellsEqualsARebuild) {
  // An odd-sized grid (ragged coarsening) with an open top; β changes in a box that touches the top and
  // a wall. The operator refreshed on that box solves to the same bits as one built from scratch.
  Grid g;
  g.nx = 13, g.ny = 10, g.nz = 27, g.dx = g.dy = g.dz = 1e-3;
  ScalarField bx(g.extent(0), 0, 1.0), by(g.extent(1), 0, 1.0), bz(g.extent(2), 0, 1.0), f(g.extent(-1), 1);
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) f(i, j, k) = std::sin(0.3 * i + 0.2 * j * j - 0.1 * k);
  PressureSolver incremental;
  incremental.set_coefficients(g, bx, by, bz, true);
  CellBox box{{0, 3, 20}, {5, 8, 27}};
  auto touch = [&](ScalarField& b, int c) {
    const auto n = b.extent();
    for (int k = box.lo[2]; k < std::min(n[2], box.hi[2] + (c == 2)); ++k)
      for (int j = box.lo[1]; j < std::min(n[1], box.hi[1] + (c == 1)); ++j)
        for (int i = box.lo[0]; i < std::min(n[0], box.hi[0] + (c == 0)); ++i)
          b(i, j, k) = 0.3 + 0.01 * (i + 2 * j + 3 * k + c);
  };
  touch(bx, 0), touch(by, 1), touch(bz, 2);
  incremental.set_coefficients(g, bx, by, bz, true, box);
  PressureSolver fresh;
  fresh.set_coefficients(g, bx, by, bz, true);
  ScalarField p1(g.extent(-1), 1), p2(g.extent(-1), 1);
  const auto s1 = incremental.solve(p1, f, 1e-9), s2 = fresh.solve(p2, f, 1e-9);
  EXPECT_EQ(s1.iterations, s2.iterations);
  EXPECT_GT(s1.iterations, 3);
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) ASSERT_EQ(p1(i, j, k), p2(i, j, k)) << i << " " << j << " " << k;
}

TEST(FluidSolver, TaylorGreenVortexConvergesAtSecondOrder) {
  // The Taylor–Green vortex u = U sin(kx) cos(ky), v = −U cos(kx) sin(ky) in a free-slip box decays as
  // exp(−2νk²t). The error is the sum of the diffusion's (second order) and the advection's (third order,
  // of opposite sign): at U = 0.01 m/s (Re = 100) the total converges faster than second order here.
  const TaylorGreenResult r32 = taylor_green(32, 0.01);
  const double e16 = taylor_green(16, 0.01).error, e32 = r32.error, e64 = taylor_green(64, 0.01).error,
               div = r32.max_divergence;
  EXPECT_GT(std::log2(e16 / e32), 1.8) << e16 << " " << e32;
  EXPECT_GT(std::log2(e32 / e64), 1.8) << e32 << " " << e64;
  EXPECT_LT(e64, 1e-5);
  EXPECT_LE(div, 1e-8);  // every projection reached the solver's tolerance
  // Viscous-dominated (Re = 0.001): the diffusion's second order alone.
  const double d16 = taylor_green(16, 1e-5).error, d32 = taylor_green(32, 1e-5).error,
               d64 = taylor_green(64, 1e-5).error;
  EXPECT_NEAR(std::log2(d16 / d32), 2.0, 0.15);
  EXPECT_NEAR(std::log2(d32 / d64), 2.0, 0.1);
}
