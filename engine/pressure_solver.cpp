#include "engine/pressure_solver.hpp"

#include <algorithm>
#include <cmath>

namespace cohesim {
namespace {

// Sum over the interior cells of a cell field pair, in a fixed order (per z-plane partial sums).
template <class F>
double reduce(int nx, int ny, int nz, F&& term) {
  std::vector<double> plane(size_t(nz), 0.0);
#pragma omp parallel for schedule(static)
  for (int k = 0; k < nz; ++k) {
    double s = 0.0;
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) s += term(i, j, k);
    plane[size_t(k)] = s;
  }
  double s = 0.0;
  for (double v : plane) s += v;
  return s;
}

// Linear interpolation from coarse to fine along one axis: fine index i takes w0·e[i0] + w1·e[i1];
// i1 = -1 when a boundary condition folded the outside neighbour into w0.
struct Stencil1D {
  int i0 = 0, i1 = -1;
  double w0 = 1.0, w1 = 0.0;
};

std::vector<Stencil1D> prolongation_1d(int n_fine, bool coarsened, bool dirichlet_high) {
  std::vector<Stencil1D> s(static_cast<size_t>(n_fine));
  if (!coarsened) {
    for (int i = 0; i < n_fine; ++i) s[size_t(i)] = {i, -1, 1.0, 0.0};
    return s;
  }
  const int n_coarse = (n_fine + 1) / 2;
  for (int i = 0; i < n_fine; ++i) {
    const int c = i / 2, nb = (i % 2 == 0) ? c - 1 : c + 1;
    if (nb < 0) s[size_t(i)] = {c, -1, 1.0, 0.0};  // Neumann: the ghost mirrors the cell
    else if (nb >= n_coarse) s[size_t(i)] = {c, -1, dirichlet_high ? 0.5 : 1.0, 0.0};  // Dirichlet: ghost = −e
    else s[size_t(i)] = {c, nb, 0.75, 0.25};
  }
  return s;
}

}  // namespace

// Levels below ~16k cells run on one thread: their loops are shorter than waking a team.
bool PressureSolver::worth_threads(const Level& l) { return size_t(l.nx) * size_t(l.ny) * size_t(l.nz) > 16384; }

void PressureSolver::set_coefficients(const Grid& grid, const ScalarField& bx, const ScalarField& by,
                                      const ScalarField& bz, bool open_top) {
  const std::array<int, 3> shape{grid.nx, grid.ny, grid.nz};
  if (levels_.empty() || shape != shape_ || open_top != open_top_ || grid.dx != spacing_[0] ||
      grid.dy != spacing_[1] || grid.dz != spacing_[2]) {
    shape_ = shape;
    spacing_[0] = grid.dx, spacing_[1] = grid.dy, spacing_[2] = grid.dz;
    open_top_ = open_top;
    build_hierarchy(grid);
  }
  Level& f = levels_[0];
  const double ix = 1.0 / (f.hx * f.hx), iy = 1.0 / (f.hy * f.hy), iz = 1.0 / (f.hz * f.hz);
#pragma omp parallel for schedule(static)
  for (int k = 0; k < f.nz; ++k)
    for (int j = 0; j < f.ny; ++j) {
      for (int i = 0; i <= f.nx; ++i) f.wx(i, j, k) = (i == 0 || i == f.nx) ? 0.0 : bx(i, j, k) * ix;
      for (int i = 0; i < f.nx; ++i) {
        f.wy(i, j, k) = j == 0 ? 0.0 : by(i, j, k) * iy;
        if (j == f.ny - 1) f.wy(i, j + 1, k) = 0.0;
        f.wz(i, j, k) = k == 0 ? 0.0 : bz(i, j, k) * iz;
      }
    }
  // Top faces: no neighbour term; with an open top their weight goes into the diagonal (ghost = −p).
  std::vector<double> top(size_t(f.nx) * size_t(f.ny), 0.0);
  for (int j = 0; j < f.ny; ++j)
    for (int i = 0; i < f.nx; ++i) {
      f.wz(i, j, f.nz) = 0.0;
      if (open_top) top[size_t(j) * size_t(f.nx) + size_t(i)] = bz(i, j, f.nz) * iz;
    }
  for (size_t l = 0; l < levels_.size(); ++l) {
    Level& L = levels_[l];
    if (l > 0) {
      restrict_coefficients(levels_[l - 1], L);
      // The coarse top weight: the mean of its children's, rescaled to the coarse spacing.
      const Level& F = levels_[l - 1];
      const int fy = L.coarsened[1] ? 2 : 1, fx = L.coarsened[0] ? 2 : 1;
      const double scale = (F.hz * F.hz) / (L.hz * L.hz);
      std::vector<double> coarse(size_t(L.nx) * size_t(L.ny), 0.0);
      for (int j = 0; j < L.ny; ++j)
        for (int i = 0; i < L.nx; ++i) {
          double s = 0.0;
          int count = 0;
          for (int b = 0; b < fy && j * fy + b < F.ny; ++b)
            for (int a = 0; a < fx && i * fx + a < F.nx; ++a, ++count)
              s += top[size_t(j * fy + b) * size_t(F.nx) + size_t(i * fx + a)];
          coarse[size_t(j) * size_t(L.nx) + size_t(i)] = s / double(count) * scale;
        }
      top.swap(coarse);
    }
#pragma omp parallel for schedule(static) if (worth_threads(L))
    for (int k = 0; k < L.nz; ++k)
      for (int j = 0; j < L.ny; ++j)
        for (int i = 0; i < L.nx; ++i) {
          double d = L.wx(i, j, k) + L.wx(i + 1, j, k) + L.wy(i, j, k) + L.wy(i, j + 1, k) + L.wz(i, j, k) +
                     L.wz(i, j, k + 1);
          if (k == L.nz - 1) d += 2.0 * top[size_t(j) * size_t(L.nx) + size_t(i)];
          L.diag(i, j, k) = d;
          L.inv_diag(i, j, k) = d > 0.0 ? 1.0 / d : 0.0;
        }
  }
}

void PressureSolver::build_hierarchy(const Grid& grid) {
  levels_.clear();
  Level l0;
  l0.nx = grid.nx, l0.ny = grid.ny, l0.nz = grid.nz;
  l0.hx = grid.dx, l0.hy = grid.dy, l0.hz = grid.dz;
  levels_.push_back(std::move(l0));
  while (true) {
    const Level& f = levels_.back();
    const int n[3] = {f.nx, f.ny, f.nz};
    const double h[3] = {f.hx, f.hy, f.hz};
    const double h_min = std::min({h[0], h[1], h[2]});
    // Coarsen every axis of at least 3 cells whose spacing is not already the largest by far; an odd
    // count leaves the last coarse cell with one child.
    bool coarsen[3];
    bool any = false;
    for (int a = 0; a < 3; ++a) {
      coarsen[a] = n[a] >= 3 && h[a] <= 1.5 * h_min;
      any |= coarsen[a];
    }
    if (!any || size_t(n[0]) * size_t(n[1]) * size_t(n[2]) <= 64) break;
    Level c;
    auto half = [](int v) { return (v + 1) / 2; };
    c.nx = coarsen[0] ? half(n[0]) : n[0], c.ny = coarsen[1] ? half(n[1]) : n[1], c.nz = coarsen[2] ? half(n[2]) : n[2];
    c.hx = coarsen[0] ? 2 * h[0] : h[0], c.hy = coarsen[1] ? 2 * h[1] : h[1], c.hz = coarsen[2] ? 2 * h[2] : h[2];
    for (int a = 0; a < 3; ++a) c.coarsened[a] = coarsen[a];
    levels_.push_back(std::move(c));
  }
  for (Level& l : levels_) {
    l.wx = ScalarField({l.nx + 1, l.ny, l.nz}, 0);
    l.wy = ScalarField({l.nx, l.ny + 1, l.nz}, 0);
    l.wz = ScalarField({l.nx, l.ny, l.nz + 1}, 0);
    l.diag = ScalarField({l.nx, l.ny, l.nz}, 0);
    l.inv_diag = ScalarField({l.nx, l.ny, l.nz}, 0);
    l.x = ScalarField({l.nx, l.ny, l.nz}, 1);
    l.b = ScalarField({l.nx, l.ny, l.nz}, 0);
    l.r = ScalarField({l.nx, l.ny, l.nz}, 0);
  }
}

// Coarse face weight: the mean of the fine faces it is made of, times (h_fine/h_coarse)² along its normal.
// Boundary faces stay 0 (walls; an open top enters through the diagonal).
void PressureSolver::restrict_coefficients(const Level& f, Level& c) const {
  const int fx = c.coarsened[0] ? 2 : 1, fy = c.coarsened[1] ? 2 : 1, fz = c.coarsened[2] ? 2 : 1;
  const double sx = (f.hx * f.hx) / (c.hx * c.hx), sy = (f.hy * f.hy) / (c.hy * c.hy),
               sz = (f.hz * f.hz) / (c.hz * c.hz);
  // The mean of fine faces (normal index fixed) over the children along the two other axes.
  auto mean = [](const ScalarField& w, int i0, int ni, int fi, int j0, int nj, int fj, int k0, int nk, int fk) {
    double s = 0;
    int count = 0;
    for (int k = k0; k < k0 + fk && k < nk; ++k)
      for (int j = j0; j < j0 + fj && j < nj; ++j)
        for (int i = i0; i < i0 + fi && i < ni; ++i, ++count) s += w(i, j, k);
    return count ? s / count : 0.0;
  };
#pragma omp parallel for schedule(static) if (worth_threads(c))
  for (int k = 0; k <= c.nz; ++k)
    for (int j = 0; j <= c.ny; ++j)
      for (int i = 0; i <= c.nx; ++i) {
        if (j < c.ny && k < c.nz)
          c.wx(i, j, k) = (i == 0 || i == c.nx) ? 0.0 : sx * mean(f.wx, i * fx, f.nx, 1, j * fy, f.ny, fy, k * fz, f.nz, fz);
        if (i < c.nx && k < c.nz)
          c.wy(i, j, k) = (j == 0 || j == c.ny) ? 0.0 : sy * mean(f.wy, i * fx, f.nx, fx, j * fy, f.ny, 1, k * fz, f.nz, fz);
        if (i < c.nx && j < c.ny)
          c.wz(i, j, k) = (k == 0 || k == c.nz) ? 0.0 : sz * mean(f.wz, i * fx, f.nx, fx, j * fy, f.ny, fy, k * fz, f.nz, 1);
      }
}

// The 7-point stencil on raw rows: w0/w1 are the low/high faces of a cell along each axis.
struct Rows {
  const double *wx, *wy0, *wy1, *wz0, *wz1;
};

void PressureSolver::apply(const Level& l, const ScalarField& x, ScalarField& out) const {
  const ptrdiff_t sy = x.stride_y(), sz = x.stride_z();
#pragma omp parallel for schedule(static) collapse(2) if (worth_threads(l))
  for (int k = 0; k < l.nz; ++k)
    for (int j = 0; j < l.ny; ++j) {
      const Rows w{&l.wx(0, j, k), &l.wy(0, j, k), &l.wy(0, j + 1, k), &l.wz(0, j, k), &l.wz(0, j, k + 1)};
      const double* __restrict d = &l.diag(0, j, k);
      const double* xr = &x(0, j, k);
      double* __restrict o = &out(0, j, k);
      for (int i = 0; i < l.nx; ++i)
        o[i] = d[i] * xr[i] - w.wx[i] * xr[i - 1] - w.wx[i + 1] * xr[i + 1] - w.wy0[i] * xr[i - sy] -
               w.wy1[i] * xr[i + sy] - w.wz0[i] * xr[i - sz] - w.wz1[i] * xr[i + sz];
    }
}

void PressureSolver::apply_laplacian(const ScalarField& p, ScalarField& out) const {
  apply(levels_[0], p, out);
  for (auto& v : out.storage()) v = -v;
}

void PressureSolver::smooth(Level& l, int sweeps, bool red_first) const {
  const ptrdiff_t sy = l.x.stride_y(), sz = l.x.stride_z();
  for (int s = 0; s < sweeps; ++s)
    for (int half = 0; half < 2; ++half) {
      const int color = (half == 0) == red_first ? 0 : 1;
#pragma omp parallel for schedule(static) collapse(2) if (worth_threads(l))
      for (int k = 0; k < l.nz; ++k)
        for (int j = 0; j < l.ny; ++j) {
          const Rows w{&l.wx(0, j, k), &l.wy(0, j, k), &l.wy(0, j + 1, k), &l.wz(0, j, k), &l.wz(0, j, k + 1)};
          const double* __restrict id = &l.inv_diag(0, j, k);
          const double* __restrict b = &l.b(0, j, k);
          double* x = &l.x(0, j, k);
          for (int i = (j + k + color) & 1; i < l.nx; i += 2)
            x[i] = (b[i] + w.wx[i] * x[i - 1] + w.wx[i + 1] * x[i + 1] + w.wy0[i] * x[i - sy] + w.wy1[i] * x[i + sy] +
                    w.wz0[i] * x[i - sz] + w.wz1[i] * x[i + sz]) *
                   id[i];
        }
    }
}

void PressureSolver::residual(Level& l) const {
  apply(l, l.x, l.r);
#pragma omp parallel for schedule(static) if (worth_threads(l))
  for (int k = 0; k < l.nz; ++k)
    for (int j = 0; j < l.ny; ++j)
      for (int i = 0; i < l.nx; ++i) l.r(i, j, k) = l.b(i, j, k) - l.r(i, j, k);
}

// Restriction: the transpose of the linear prolongation, over the number of children.
void PressureSolver::restrict_residual(const Level& f, Level& c) const {
  const auto px = prolongation_1d(f.nx, c.coarsened[0], false);
  const auto py = prolongation_1d(f.ny, c.coarsened[1], false);
  const auto pz = prolongation_1d(f.nz, c.coarsened[2], open_top_);
  const double children = double((c.coarsened[0] ? 2 : 1) * (c.coarsened[1] ? 2 : 1) * (c.coarsened[2] ? 2 : 1));
  c.b.fill(0.0);
  // Scatter each fine residual to its coarse stencil; planes of the coarse grid are written by one thread
  // each (fine planes k map to coarse planes within one of k/2 − 1 … k/2 + 1), so go by coarse plane.
#pragma omp parallel for schedule(static) if (worth_threads(c))
  for (int kc = 0; kc < c.nz; ++kc) {
    const int k_lo = c.coarsened[2] ? std::max(0, 2 * kc - 1) : kc;
    const int k_hi = c.coarsened[2] ? std::min(f.nz - 1, 2 * kc + 2) : kc;
    for (int k = k_lo; k <= k_hi; ++k) {
      const Stencil1D sz = pz[size_t(k)];
      const double wz = sz.i0 == kc ? sz.w0 : (sz.i1 == kc ? sz.w1 : 0.0);
      if (wz == 0.0) continue;
      for (int j = 0; j < f.ny; ++j) {
        const Stencil1D sy = py[size_t(j)];
        for (int i = 0; i < f.nx; ++i) {
          const Stencil1D sx = px[size_t(i)];
          const double r = f.r(i, j, k) * wz / children;
          c.b(sx.i0, sy.i0, kc) += sx.w0 * sy.w0 * r;
          if (sx.i1 >= 0) c.b(sx.i1, sy.i0, kc) += sx.w1 * sy.w0 * r;
          if (sy.i1 >= 0) {
            c.b(sx.i0, sy.i1, kc) += sx.w0 * sy.w1 * r;
            if (sx.i1 >= 0) c.b(sx.i1, sy.i1, kc) += sx.w1 * sy.w1 * r;
          }
        }
      }
    }
  }
}

void PressureSolver::prolong_add(const Level& c, Level& f) const {
  const auto px = prolongation_1d(f.nx, c.coarsened[0], false);
  const auto py = prolongation_1d(f.ny, c.coarsened[1], false);
  const auto pz = prolongation_1d(f.nz, c.coarsened[2], open_top_);
#pragma omp parallel for schedule(static) if (worth_threads(f))
  for (int k = 0; k < f.nz; ++k) {
    const Stencil1D sz = pz[size_t(k)];
    for (int j = 0; j < f.ny; ++j) {
      const Stencil1D sy = py[size_t(j)];
      for (int i = 0; i < f.nx; ++i) {
        const Stencil1D sx = px[size_t(i)];
        auto at = [&](const Stencil1D& a, const Stencil1D& b, int kk) {  // x- and y-interpolated plane value
          double v = a.w0 * b.w0 * c.x(a.i0, b.i0, kk);
          if (a.i1 >= 0) v += a.w1 * b.w0 * c.x(a.i1, b.i0, kk);
          if (b.i1 >= 0) {
            v += a.w0 * b.w1 * c.x(a.i0, b.i1, kk);
            if (a.i1 >= 0) v += a.w1 * b.w1 * c.x(a.i1, b.i1, kk);
          }
          return v;
        };
        double e = sz.w0 * at(sx, sy, sz.i0);
        if (sz.i1 >= 0) e += sz.w1 * at(sx, sy, sz.i1);
        f.x(i, j, k) += e;
      }
    }
  }
}

void PressureSolver::vcycle(size_t l) {
  Level& L = levels_[l];
  if (l + 1 == levels_.size()) {
    smooth(L, 20, true);
    smooth(L, 20, false);
    return;
  }
  smooth(L, 2, true);
  residual(L);
  Level& C = levels_[l + 1];
  restrict_residual(L, C);
  C.x.fill(0.0);
  vcycle(l + 1);
  prolong_add(C, L);
  smooth(L, 2, false);
}

PressureSolveStats PressureSolver::solve(ScalarField& p, const ScalarField& f, double tolerance, int max_iterations) {
  Level& L = levels_[0];
  const int nx = L.nx, ny = L.ny, nz = L.nz;
  const double n_cells = double(nx) * double(ny) * double(nz);
  const bool singular = !open_top_;
  auto interior = [&](auto&& op) {
#pragma omp parallel for schedule(static)
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) op(i, j, k);
  };
  auto remove_mean = [&](ScalarField& v) {
    const double mean = reduce(nx, ny, nz, [&](int i, int j, int k) { return v(i, j, k); }) / n_cells;
    interior([&](int i, int j, int k) { v(i, j, k) -= mean; });
  };
  auto dot = [&](const ScalarField& a, const ScalarField& b) {
    return reduce(nx, ny, nz, [&](int i, int j, int k) { return a(i, j, k) * b(i, j, k); });
  };

  // A = −∇·β∇ is positive (semi-)definite: solve A p = −f.
  if (cg_r_.extent() != std::array<int, 3>{nx, ny, nz})
    for (ScalarField* f : {&cg_r_, &cg_z_, &cg_d_, &cg_q_}) *f = ScalarField({nx, ny, nz}, 1);
  ScalarField &r = cg_r_, &z = cg_z_, &d = cg_d_, &q = cg_q_;
  apply(L, p, q);
  interior([&](int i, int j, int k) { r(i, j, k) = -f(i, j, k) - q(i, j, k); });
  if (singular) remove_mean(r);
  PressureSolveStats st;
  double rr = dot(r, r);
  st.initial_rms = std::sqrt(rr / n_cells);
  st.residual_rms = st.initial_rms;
  auto precondition = [&] {
    interior([&](int i, int j, int k) { L.b(i, j, k) = r(i, j, k); });
    L.x.fill(0.0);
    vcycle(0);
    interior([&](int i, int j, int k) { z(i, j, k) = L.x(i, j, k); });
    if (singular) remove_mean(z);
  };
  if (st.residual_rms > tolerance) {
    precondition();
    interior([&](int i, int j, int k) { d(i, j, k) = z(i, j, k); });
    double rz = dot(r, z);
    while (st.iterations < max_iterations) {
      apply(L, d, q);
      const double alpha = rz / dot(d, q);
      interior([&](int i, int j, int k) {
        p(i, j, k) += alpha * d(i, j, k);
        r(i, j, k) -= alpha * q(i, j, k);
      });
      ++st.iterations;
      rr = dot(r, r);
      st.residual_rms = std::sqrt(rr / n_cells);
      if (st.residual_rms <= tolerance) break;
      precondition();
      const double rz_new = dot(r, z);
      const double beta = rz_new / rz;
      rz = rz_new;
      interior([&](int i, int j, int k) { d(i, j, k) = z(i, j, k) + beta * d(i, j, k); });
    }
  }
  if (singular) remove_mean(p);
  return st;
}

}  // namespace cohesim
