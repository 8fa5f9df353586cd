// The liquid alone on the paper's grid (60 × 60 × 200 cells of 1 mm, Δt = 5e-4 s): a Gaussian downward jet
// (the wake of a falling blob, 0.1 m/s at its centre, σ = 5 mm, 50 mm below the surface) evolving for
// STEPS steps from the same initial field as bench/peers/openfoam/icofoam_step.sh gives icoFoam.
// Prints ms per step (mean over all but the first 2), pressure iterations and the continuity error per
// step as OpenFOAM reports it, Δt · mean |∇·u| ("sum local").
// Usage: bench_fluid_step [STEPS=20] [THREADS=all] [TOLERANCE=1e-4 (1/s, RMS divergence)]
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "engine/fluid_solver.hpp"

using namespace cohesim;

int main(int argc, char** argv) {
  const int steps = argc > 1 ? std::atoi(argv[1]) : 20;
  if (argc > 2) omp_set_num_threads(std::atoi(argv[2]));
  Grid g;
  g.nx = g.ny = 60, g.nz = 200, g.dx = g.dy = g.dz = 1e-3;
  FluidSettings s;
  s.density = 700.0, s.viscosity = 0.591e-3;
  s.divergence_tolerance = argc > 3 ? std::atof(argv[3]) : 1e-4;
  FluidSolver fluid(g, s);
  const double sigma = 0.005, dt = 5e-4;
  for (int k = 0; k <= g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        const double x = (i + 0.5) * g.dx - 0.03, y = (j + 0.5) * g.dy - 0.03, z = k * g.dz - 0.15;
        fluid.velocity(2)(i, j, k) = -0.1 * std::exp(-(x * x + y * y + z * z) / (2 * sigma * sigma));
      }
  double total_ms = 0.0, timed = 0;
  int iterations = 0;
  FluidStepTimes before{};  // the parts' times after the first two steps
  for (int n = 0; n < steps; ++n) {
    if (n == 2) before = fluid.times();
    const auto t0 = std::chrono::steady_clock::now();
    const FluidStepStats st = fluid.step(dt);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (n >= 2) total_ms += ms, ++timed, iterations += st.pressure_iterations;
  }
  // Δt · mean |∇·u| over the cells (OpenFOAM's "sum local"); the RMS is what cohesim's tolerance bounds.
  const FluidSolver::Divergence div = fluid.measure_divergence();
  std::printf(
      "cohesim fluid step: %.2f ms per step (%d threads), %.1f pressure iterations per step, "
      "continuity error (sum local) %.3g, RMS divergence %.3g 1/s (tolerance %.3g)\n",
      total_ms / timed, omp_get_max_threads(), double(iterations) / timed, dt * div.mean_abs, div.rms,
      s.divergence_tolerance);
  const FluidStepTimes& t = fluid.times();
  auto ms = [&](double total, double first) { return 1e3 * (total - first) / timed; };
  std::printf(
      "  ms per step: predict %.2f, divergence %.2f, pressure operator %.2f, pressure solve %.2f, correct %.2f\n",
      ms(t.predict, before.predict), ms(t.divergence, before.divergence),
      ms(t.pressure_operator, before.pressure_operator), ms(t.pressure_solve, before.pressure_solve),
      ms(t.correct, before.correct));
}
