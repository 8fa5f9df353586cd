#include "engine/void_fraction.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace cohesim {
namespace {

// The 29 points of the divided model, in units of the radius.
std::array<Vec3, 29> divided_points() {
  std::array<Vec3, 29> pts{};
  const double d = 1.0 / std::sqrt(3.0);
  const Vec3 dirs[14] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}, {d, d, d},
                         {d, d, -d}, {d, -d, d}, {d, -d, -d}, {-d, d, d}, {-d, d, -d}, {-d, -d, d}, {-d, -d, -d}};
  size_t n = 1;  // pts[0] is the centre
  for (double shell : {0.6239, 0.9179})
    for (const Vec3& u : dirs) pts[n++] = u * shell;
  return pts;
}

int clamp_cell(double x, double h, int n) { return std::clamp(int(std::floor(x / h)), 0, n - 1); }

}  // namespace

void compute_void_fraction(const Grid& g, const Particles& p, double smoothing_length, ScalarField& eps) {
  static const std::array<Vec3, 29> points = divided_points();
  ScalarField solid(g.extent(-1), 0, 0.0);
  const double inv_cell = 1.0 / g.cell_volume();
  // Serial scatter, in particle order: the same sums whatever the thread count.
  for (size_t i = 0; i < p.size(); ++i) {
    const double r = p.radius[i];
    const double share = 4.0 / 3.0 * std::numbers::pi * r * r * r / 29.0 * inv_cell;
    for (const Vec3& q : points) {
      const Vec3 x = p.position[i] + q * r;
      solid(clamp_cell(x.x, g.dx, g.nx), clamp_cell(x.y, g.dy, g.ny), clamp_cell(x.z, g.dz, g.nz)) += share;
    }
  }
  // Smoothing: n explicit steps of φ += τ Σ_d (φ_{+d} − 2φ + φ_{−d})/h_d², the wall faces carrying no
  // flux; τ n = L² and τ Σ 2/h_d² ≤ 1/2 for stability.
  const double sum_inv_h2 = 1 / (g.dx * g.dx) + 1 / (g.dy * g.dy) + 1 / (g.dz * g.dz);
  const double tau_max = 0.25 / sum_inv_h2;
  const double l2 = smoothing_length * smoothing_length;
  const int steps = l2 > 0 ? int(std::ceil(l2 / tau_max)) : 0;
  const double tau = steps ? l2 / steps : 0.0;
  ScalarField next(g.extent(-1), 0, 0.0);
  const double cx = tau / (g.dx * g.dx), cy = tau / (g.dy * g.dy), cz = tau / (g.dz * g.dz);
  for (int s = 0; s < steps; ++s) {
#pragma omp parallel for schedule(static)
    for (int k = 0; k < g.nz; ++k)
      for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) {
          const double c = solid(i, j, k);
          double flux = 0.0;
          if (i > 0) flux += cx * (solid(i - 1, j, k) - c);
          if (i < g.nx - 1) flux += cx * (solid(i + 1, j, k) - c);
          if (j > 0) flux += cy * (solid(i, j - 1, k) - c);
          if (j < g.ny - 1) flux += cy * (solid(i, j + 1, k) - c);
          if (k > 0) flux += cz * (solid(i, j, k - 1) - c);
          if (k < g.nz - 1) flux += cz * (solid(i, j, k + 1) - c);
          next(i, j, k) = c + flux;
        }
    std::swap(solid, next);
  }
#pragma omp parallel for schedule(static)
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) eps(i, j, k) = 1.0 - solid(i, j, k);
}

double solid_volume(const Grid& g, const ScalarField& eps) {
  double s = 0.0;
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) s += 1.0 - eps(i, j, k);
  return s * g.cell_volume();
}

}  // namespace cohesim
