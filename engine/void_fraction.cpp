#include "engine/void_fraction.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <utility>

#include "engine/slab_scatter.hpp"

namespace cohesim {
namespace {

// The 29 points of the divided model, in units of the radius.
std::array<Vec3, 29> divided_points() {
  std::array<Vec3, 29> pts{};
  const double d = 1.0 / std::sqrt(3.0);
  const Vec3 dirs[14] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},   {0, -1, 0}, {0, 0, 1},   {0, 0, -1},  {d, d, d},
                         {d, d, -d}, {d, -d, d}, {d, -d, -d}, {-d, d, d}, {-d, d, -d}, {-d, -d, d}, {-d, -d, -d}};
  size_t n = 1;  // pts[0] is the centre
  for (double shell : {0.6239, 0.9179})
    for (const Vec3& u : dirs) pts[n++] = u * shell;
  return pts;
}

int clamp_cell(double x, double h, int n) { return std::clamp(int(std::floor(x / h)), 0, n - 1); }

// The ghost cells beyond the walls that box b touches take the value of the cell inside: no flux.
// Each ghost reads only cells inside the grid: the three faces' loops are independent. Call inside a
// parallel region.
void mirror_walls(ScalarField& f, const CellBox& b) {
  const auto n = f.extent();
#pragma omp for schedule(static) nowait
  for (int k = b.lo[2]; k < b.hi[2]; ++k) {
    for (int j = b.lo[1]; j < b.hi[1]; ++j) {
      if (b.lo[0] == 0) f(-1, j, k) = f(0, j, k);
      if (b.hi[0] == n[0]) f(n[0], j, k) = f(n[0] - 1, j, k);
    }
    for (int i = b.lo[0]; i < b.hi[0]; ++i) {
      if (b.lo[1] == 0) f(i, -1, k) = f(i, 0, k);
      if (b.hi[1] == n[1]) f(i, n[1], k) = f(i, n[1] - 1, k);
    }
  }
#pragma omp for schedule(static)
  for (int j = b.lo[1]; j < b.hi[1]; ++j)
    for (int i = b.lo[0]; i < b.hi[0]; ++i) {
      if (b.lo[2] == 0) f(i, j, -1) = f(i, j, 0);
      if (b.hi[2] == n[2]) f(i, j, n[2]) = f(i, j, n[2] - 1);
    }
}

}  // namespace

VoidFraction::VoidFraction(const Grid& g, double smoothing_length, bool own_cell)
    : g_(g),
      own_cell_(own_cell),
      solid_(g.extent(-1), 1, 0.0),
      next_(g.extent(-1), 1, 0.0),
      eps_(g.extent(-1), 1, 1.0) {
  // n explicit steps of φ += τ Σ_d (φ_{+d} − 2φ + φ_{−d})/h_d², τ n = L², τ Σ 2/h_d² ≤ 1/2 for stability.
  const double sum_inv_h2 = 1 / (g.dx * g.dx) + 1 / (g.dy * g.dy) + 1 / (g.dz * g.dz);
  const double l2 = smoothing_length * smoothing_length;
  steps_ = l2 > 0 ? int(std::ceil(l2 / (0.25 / sum_inv_h2))) : 0;
  tau_ = steps_ ? l2 / steps_ : 0.0;
}

CellBox VoidFraction::update(const Particles& p) {
  static const std::array<Vec3, 29> points = divided_points();
  const Grid& g = g_;
  // The cells the points fall in, grown by the smoothing's reach.
  CellBox box;
  if (p.size()) {
    int lo0 = g.nx, lo1 = g.ny, lo2 = g.nz, hi0 = 0, hi1 = 0, hi2 = 0;
#pragma omp parallel for schedule(static) reduction(min : lo0, lo1, lo2) reduction(max : hi0, hi1, hi2)
    for (size_t i = 0; i < p.size(); ++i) {
      const Vec3& x = p.position[i];
      const double r = p.radius[i];
      // (−1 and +2 cells: the linear weights reach the neighbouring cell centres)
      lo0 = std::min(lo0, clamp_cell(x.x - r, g.dx, g.nx) - 1),
      hi0 = std::max(hi0, clamp_cell(x.x + r, g.dx, g.nx) + 2);
      lo1 = std::min(lo1, clamp_cell(x.y - r, g.dy, g.ny) - 1),
      hi1 = std::max(hi1, clamp_cell(x.y + r, g.dy, g.ny) + 2);
      lo2 = std::min(lo2, clamp_cell(x.z - r, g.dz, g.nz) - 1),
      hi2 = std::max(hi2, clamp_cell(x.z + r, g.dz, g.nz) + 2);
    }
    box = CellBox{{lo0, lo1, lo2}, {hi0, hi1, hi2}}.grown(0, g);  // clips the −1 / +2 above to the grid
  }
  const CellBox deposit = box;  // the cells the points' shares reach
  box = box.grown(steps_ + 1, g);
  const CellBox work = box.united(last_);
  auto for_box = [&](const CellBox& b, auto&& op) {
#pragma omp parallel for schedule(static)
    for (int k = b.lo[2]; k < b.hi[2]; ++k)
      for (int j = b.lo[1]; j < b.hi[1]; ++j)
        for (int i = b.lo[0]; i < b.hi[0]; ++i) op(i, j, k);
  };
  for_box(work, [&](int i, int j, int k) { solid_(i, j, k) = 0.0, next_(i, j, k) = 0.0; });

  const double inv_cell = 1.0 / g.cell_volume();
  // Each point's share goes to the 8 cell centres around it with linear weights (held at the walls), so ε
  // changes continuously as particles move: a share jumping from cell to cell would make ∂ε/∂t, and with
  // it the pressure, flicker. Each cell sums its shares in particle order (slab_scatter.hpp): the same
  // bits whatever the thread count.
  auto axis = [](double x, double h, int n, int idx[2], double w[2]) {
    const double s = std::clamp(x / h - 0.5, 0.0, double(n - 1));
    const int i0 = std::min(int(s), std::max(0, n - 2));
    const double f = n > 1 ? s - i0 : 0.0;
    idx[0] = i0, idx[1] = std::min(i0 + 1, n - 1), w[0] = 1.0 - f, w[1] = f;
  };
  auto layer = [&](double z) { return std::clamp(int(std::floor(z / g.dz - 0.5)), 0, g.nz - 1); };
  scatter_in_z_slabs(
      g.nz, p.size(),
      [&](size_t i) {  // the points lie within 0.92 R of the centre; their weights reach one layer up
        return std::pair{layer(p.position[i].z - p.radius[i]),
                         std::min(g.nz - 1, layer(p.position[i].z + p.radius[i]) + 1)};
      },
      [&](size_t i, int k0, int k1) {
        const double r = p.radius[i];
        const double share = 4.0 / 3.0 * std::numbers::pi * r * r * r / 29.0 * inv_cell;
        if (own_cell_) {
          for (const Vec3& q : points) {
            const Vec3 x = p.position[i] + q * r;
            const int kz = clamp_cell(x.z, g.dz, g.nz);
            if (kz < k0 || kz >= k1) continue;
            solid_(clamp_cell(x.x, g.dx, g.nx), clamp_cell(x.y, g.dy, g.ny), kz) += share;
          }
          return;
        }
        for (const Vec3& q : points) {
          const Vec3 x = p.position[i] + q * r;
          int ix[2], iy[2], iz[2];
          double wx[2], wy[2], wz[2];
          axis(x.z, g.dz, g.nz, iz, wz);
          if (iz[1] < k0 || iz[0] >= k1) continue;
          axis(x.x, g.dx, g.nx, ix, wx), axis(x.y, g.dy, g.ny, iy, wy);
          for (int c = 0; c < 2; ++c) {
            if (iz[c] < k0 || iz[c] >= k1) continue;
            for (int b = 0; b < 2; ++b)
              for (int a = 0; a < 2; ++a) solid_(ix[a], iy[b], iz[c]) += share * wx[a] * wy[b] * wz[c];
          }
        }
      });
  // Smoothing, the wall faces carrying no flux: before each sweep the ghost cells beyond the walls the box
  // touches mirror their neighbour (zero gradient), so one branch-free stencil serves every cell. (Inside
  // the box nothing reaches its edge, where the cells beyond hold 0.)
  const double cx = tau_ / (g.dx * g.dx), cy = tau_ / (g.dy * g.dy), cz = tau_ / (g.dz * g.dz);
  const ptrdiff_t sy = solid_.stride_y(), sz = solid_.stride_z();
  // Sweep s can only reach s + 1 cells beyond the deposit: it runs there (the cells beyond stay 0 in both
  // buffers).
  for (int s = 0; s < steps_; ++s) {
    const CellBox r = deposit.grown(s + 1, g);
#pragma omp parallel
    {
      mirror_walls(solid_, box);  // (its last loop ends with a barrier)
#pragma omp for schedule(static) collapse(2)
      for (int k = r.lo[2]; k < r.hi[2]; ++k)
        for (int j = r.lo[1]; j < r.hi[1]; ++j) {
          const double* __restrict a = &solid_(r.lo[0], j, k);
          double* __restrict out = &next_(r.lo[0], j, k);
          const int len = r.hi[0] - r.lo[0];
          for (int i = 0; i < len; ++i) {
            const double c2 = 2.0 * a[i];
            out[i] = a[i] + cx * (a[i - 1] + a[i + 1] - c2) + cy * (a[i - sy] + a[i + sy] - c2) +
                     cz * (a[i - sz] + a[i + sz] - c2);
          }
        }
    }
    std::swap(solid_, next_);
  }
  for_box(work, [&](int i, int j, int k) { eps_(i, j, k) = 1.0 - solid_(i, j, k); });
  last_ = box;
  return work;
}

void compute_void_fraction(const Grid& g, const Particles& p, double smoothing_length, ScalarField& eps) {
  VoidFraction vf(g, smoothing_length);
  vf.update(p);
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) eps(i, j, k) = vf.field()(i, j, k);
}

double solid_volume(const Grid& g, const ScalarField& eps) {
  double s = 0.0;
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) s += 1.0 - eps(i, j, k);
  return s * g.cell_volume();
}

}  // namespace cohesim
