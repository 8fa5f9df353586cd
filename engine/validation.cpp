#include "engine/validation.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "engine/fluid_solver.hpp"
#include "engine/metrics.hpp"
#include "engine/simulation.hpp"

namespace cohesim {
namespace {

constexpr double kPi = std::numbers::pi;

// Solves drag(v) = buoyant weight for v by bisection.
template <class Cd>
double terminal_velocity(double d, double rho_p, double rho_f, double mu, double g, Cd&& cd) {
  const double weight = (rho_p - rho_f) * g * kPi * d * d * d / 6.0;
  double lo = 1e-7, hi = 10.0;
  for (int i = 0; i < 200; ++i) {
    const double v = 0.5 * (lo + hi), re = rho_f * d * v / mu;
    (0.125 * cd(re) * rho_f * kPi * d * d * v * v < weight ? lo : hi) = v;
  }
  return lo;
}

}  // namespace

double difelice_terminal_velocity(double d, double rho_p, double rho_f, double mu, double g) {
  return terminal_velocity(d, rho_p, rho_f, mu, g, [](double re) { return std::pow(0.63 + 4.8 / std::sqrt(re), 2); });
}

double schiller_naumann_terminal_velocity(double d, double rho_p, double rho_f, double mu, double g) {
  return terminal_velocity(d, rho_p, rho_f, mu, g,
                           [](double re) { return 24.0 / re * (1.0 + 0.15 * std::pow(re, 0.687)); });
}

TaylorGreenResult taylor_green(int n, double U, TimeScheme time_scheme, Convection convection) {
  const double L = 0.01, nu = 1e-6, k = kPi / L, T = 0.5;
  Grid g;
  g.nx = g.ny = n, g.nz = 1;
  g.dx = g.dy = g.dz = L / n;
  FluidSettings s;
  s.density = 1000.0, s.viscosity = nu * 1000.0, s.open_top = false, s.free_slip = true;
  s.divergence_tolerance = 1e-8;
  s.time_scheme = time_scheme, s.convection = convection;
  FluidSolver fluid(g, s);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i <= g.nx; ++i) {
      fluid.velocity(0)(i, j, 0) = U * std::sin(k * i * g.dx) * std::cos(k * (j + 0.5) * g.dy);
      if (i < g.nx) fluid.velocity(1)(i, j, 0) = -U * std::cos(k * (i + 0.5) * g.dx) * std::sin(k * j * g.dy);
    }
  // Advective CFL 0.2, and within Adams–Bashforth's diffusion limit ν Δt Σ 1/h² ≤ 1/4.
  const int steps = int(std::ceil(T / std::min(0.2 * g.dx / U, 0.1 * g.dx * g.dx / nu)));
  const double dt = T / steps;
  TaylorGreenResult r{0.0, 0.0};
  for (int s_ = 0; s_ < steps; ++s_) {
    fluid.step(dt);
    r.max_divergence = std::max(r.max_divergence, fluid.measure_divergence().rms);  // from the velocity itself
  }
  const double decay = std::exp(-2.0 * nu * k * k * T);
  double err = 0.0;
  size_t count = 0;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 1; i < g.nx; ++i, ++count) {
      const double e = fluid.u()(i, j, 0) - U * decay * std::sin(k * i * g.dx) * std::cos(k * (j + 0.5) * g.dy);
      err += e * e;
    }
  r.error = std::sqrt(err / double(count)) / U;
  return r;
}

double lone_particle_speed(const Case& c, double time) {
  Particles p;
  // Off the grid's planes of symmetry, 30 mm below the surface.
  p.add({0.5 * c.domain.size[0] + 1e-3, 0.5 * c.domain.size[1] + 1e-3, c.domain.size[2] - 0.03},
        0.5 * c.particles.diameter, c.particles.density);
  Simulation sim(c, p);
  const int64_t interval = sim.coupling_interval();
  sim.advance(std::llround(time / (c.time.dem_dt * double(interval))) * interval);
  return -sim.dem().particles().velocity[0].z;
}

BatchSettlingResult batch_settling(const Case& base, double phi, double t_fit, double t_end, uint64_t seed) {
  Case c = base;
  c.domain.size = {0.01, 0.01, 0.04};
  const double h = c.domain.size[0] / double(c.grid.cells[0]);
  c.grid.cells = {c.grid.cells[0], c.grid.cells[1], std::llround(0.04 / h)};
  c.fluid.open_top = false;
  c.fluid.free_slip_walls = true;
  c.cohesion.model = "none";
  const double d = c.particles.diameter, r = 0.5 * d, fill = 0.03;
  // A cubic lattice of spacing a = d (π/(6φ))^(1/3), each site jittered within its cell.
  const double a = d * std::cbrt(kPi / (6.0 * phi));
  const int nx = int(std::floor(0.01 / a)), nz = int(std::floor(fill / a));
  const double ax = 0.01 / nx, az = fill / nz;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  Particles p;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < nx; ++j)
      for (int i = 0; i < nx; ++i) {
        const double room_x = 0.9 * (ax - d), room_z = 0.9 * (az - d);
        p.add({(i + 0.5) * ax + room_x * u(rng), (j + 0.5) * ax + room_x * u(rng), (k + 0.5) * az + room_z * u(rng)}, r,
              c.particles.density);
      }
  BatchSettlingResult out;
  out.particles = p.size();
  out.solid_fraction = double(p.size()) * kPi / 6.0 * d * d * d / (0.01 * 0.01 * fill);
  Simulation sim(c, std::move(p));
  const int64_t interval = sim.coupling_interval(),
                per_sample = std::llround(0.01 / (c.time.dem_dt * double(interval)));
  std::vector<double> t, z;
  double bulk = 0.0;
  size_t bulk_samples = 0;
  while (sim.time() < t_end - 1e-12) {
    sim.advance(per_sample * interval);
    if (sim.time() < t_fit - 1e-12) continue;
    const Particles& q = sim.dem().particles();
    std::vector<double> heights;
    for (size_t i = 0; i < q.size(); ++i) {
      heights.push_back(q.position[i].z);
      if (q.position[i].z > 0.008 && q.position[i].z < 0.02) bulk -= q.velocity[i].z, ++bulk_samples;
    }
    t.push_back(sim.time());
    z.push_back(quantile(heights, 0.99));
  }
  out.bulk_speed = bulk_samples ? bulk / double(bulk_samples) : 0.0;
  // Least-squares slope of z(t).
  double tm = 0, zm = 0;
  for (size_t i = 0; i < t.size(); ++i) tm += t[i], zm += z[i];
  tm /= double(t.size()), zm /= double(t.size());
  double num = 0, den = 0;
  for (size_t i = 0; i < t.size(); ++i) num += (t[i] - tm) * (z[i] - zm), den += (t[i] - tm) * (t[i] - tm);
  out.interface_speed = -num / den;
  return out;
}

double richardson_zaki_exponent(const std::vector<BatchSettlingResult>& runs, double vt) {
  double num = 0, den = 0;
  for (const auto& r : runs) {
    const double x = std::log(1.0 - r.solid_fraction), y = std::log(r.bulk_speed / vt);
    num += x * y, den += x * x;
  }
  return num / den;
}

}  // namespace cohesim
