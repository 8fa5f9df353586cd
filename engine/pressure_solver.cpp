#include "engine/pressure_solver.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "engine/balanced_rows.hpp"

namespace cohesim {
namespace {

// Sum over the interior cells, in a fixed order (per z-plane partial sums, each row summed in SIMD
// lanes): the same bits on any thread count. term(i, j, k) may also write the cell it visits, so one
// pass can update a vector and sum over it.
template <class F>
double reduce(int nx, int ny, int nz, F&& term) {
  std::vector<double> plane(size_t(nz), 0.0);
#pragma omp parallel for schedule(static)
  for (int k = 0; k < nz; ++k) {
    double s = 0.0;
    for (int j = 0; j < ny; ++j) {
      double row = 0.0;
#pragma omp simd reduction(+ : row)
      for (int i = 0; i < nx; ++i) row += term(i, j, k);
      s += row;
    }
    plane[size_t(k)] = s;
  }
  double s = 0.0;
  for (double v : plane) s += v;
  return s;
}

// Eight floats as one vector (GCC/Clang vector extensions: AVX registers on x86-64-v3), unaligned.
using Float8 = float __attribute__((vector_size(32)));
inline Float8 load8(const float* p) {
  Float8 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline void store8(float* p, Float8 v) { std::memcpy(p, &v, sizeof v); }

// op8(m) on [0, n) eight at a time, the last eight ending at n (overlapping the group before) when n is
// not a multiple of 8; op1(m) one at a time when n < 8. For loops that may compute a cell twice.
template <class Op8, class Op1>
inline void in_eights(int n, Op8&& op8, Op1&& op1) {
  if (n < 8) {
    for (int m = 0; m < n; ++m) op1(m);
    return;
  }
  int m = 0;
  for (; m + 8 <= n; m += 8) op8(m);
  if (m < n) op8(n - 8);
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
    if (nb < 0)
      s[size_t(i)] = {c, -1, 1.0, 0.0};  // Neumann: the ghost mirrors the cell
    else if (nb >= n_coarse)
      s[size_t(i)] = {c, -1, dirichlet_high ? 0.5 : 1.0, 0.0};  // Dirichlet: ghost = −e
    else
      s[size_t(i)] = {c, nb, 0.75, 0.25};
  }
  return s;
}

// out = A x = diag·x − Σ w x_neighbour, over the interior cells; rows(j, k) gives each row's coefficients.
template <class T, class RowsOf>
void stencil_apply(RowsOf&& rows, int nx, int ny, int nz, const Field<T>& x, Field<T>& out, bool parallel,
                   const CellBox& heavy) {
  const ptrdiff_t sy = x.stride_y(), sz = x.stride_z();
#pragma omp parallel if (parallel)
  for_balanced_rows(0, ny, 0, nz, heavy, 2, [&](int j, int k) {
    const auto w = rows(j, k);  // (its pointers copied: the row's address escaped to the call)
    const T* __restrict d = w.diag, * __restrict wx = w.wx, * __restrict wy0 = w.wy0, * __restrict wy1 = w.wy1;
    const T* __restrict wz0 = w.wz0, * __restrict wz1 = w.wz1;
    const T* xr = &x(0, j, k);
    T* __restrict o = &out(0, j, k);
#pragma GCC ivdep
    for (int i = 0; i < nx; ++i)
      o[i] = d[i] * xr[i] - wx[i] * xr[i - 1] - wx[i + 1] * xr[i + 1] - wy0[i] * xr[i - sy] - wy1[i] * xr[i + sy] -
             wz0[i] * xr[i - sz] - wz1[i] * xr[i + sz];
  });
}

// out = A x on the finest grid (double), returning x·out in the same pass, summed as reduce() does.
template <class RowsOf>
double stencil_apply_dot(RowsOf&& rows, int nx, int ny, int nz, const ScalarField& x, ScalarField& out,
                         const CellBox& heavy) {
  const ptrdiff_t sy = x.stride_y(), sz = x.stride_z();
  std::vector<double> plane(size_t(nz), 0.0);
#pragma omp parallel
  {
    const auto [k0, k1] = balanced_planes(ny, nz, heavy, 2);
    for (int k = k0; k < k1; ++k) {
      double s = 0.0;
      for (int j = 0; j < ny; ++j) {
        const auto w = rows(j, k);
        const double* __restrict d = w.diag, * __restrict wx = w.wx, * __restrict wy0 = w.wy0, * __restrict wy1 = w.wy1;
        const double* __restrict wz0 = w.wz0, * __restrict wz1 = w.wz1;
        const double* xr = &x(0, j, k);
        double* __restrict o = &out(0, j, k);
        double row = 0.0;
#pragma omp simd reduction(+ : row)
        for (int i = 0; i < nx; ++i) {
          o[i] = d[i] * xr[i] - wx[i] * xr[i - 1] - wx[i + 1] * xr[i + 1] - wy0[i] * xr[i - sy] - wy1[i] * xr[i + sy] -
                 wz0[i] * xr[i - sz] - wz1[i] * xr[i + sz];
          row += xr[i] * o[i];
        }
        s += row;
      }
      plane[size_t(k)] = s;
    }
  }
  double s = 0.0;
  for (double v : plane) s += v;
  return s;
}

// Runs op(i, j, k) over the cells (or faces) of [lo, hi), on z-planes in parallel when `parallel`.
template <class Op>
void over(const std::array<int, 3>& lo, const std::array<int, 3>& hi, bool parallel, Op&& op) {
#pragma omp parallel for schedule(static) collapse(2) if (parallel)
  for (int k = lo[2]; k < hi[2]; ++k)
    for (int j = lo[1]; j < hi[1]; ++j)
      for (int i = lo[0]; i < hi[0]; ++i) op(i, j, k);
}

// Runs op(j, k) over the rows of [j0, j1) × [k0, k1), in parallel when `parallel`.
template <class Op>
void over_rows(int j0, int j1, int k0, int k1, bool parallel, Op&& op) {
#pragma omp parallel for schedule(static) collapse(2) if (parallel)
  for (int k = k0; k < k1; ++k)
    for (int j = j0; j < j1; ++j) op(j, k);
}

// The entries [lo, hi) of a row in natural order, as floats into a split row (even entries first, the odd
// ones from `half` on), and a whole split row of n entries back into natural order.
template <class T>
void split_copy(const T* in, float* out, int lo, int hi, int half) {
  for (int m = (lo + 1) / 2; m < (hi + 1) / 2; ++m) out[m] = float(in[2 * m]);
  for (int m = lo / 2; m < hi / 2; ++m) out[half + m] = float(in[2 * m + 1]);
}
inline void merge_copy(const float* in, float* out, int n) {
  const int half = (n + 1) / 2;
  for (int m = 0; m < half; ++m) out[2 * m] = in[m];
  for (int m = 0; m < n / 2; ++m) out[2 * m + 1] = in[half + m];
}

// A level's cells that hold the faces of region's cells: the cells themselves and their neighbours, whose
// diagonals read those faces.
CellBox with_neighbours(const CellBox& r, int nx, int ny, int nz) {
  CellBox b;
  const int n[3] = {nx, ny, nz};
  for (size_t a = 0; a < 3; ++a) b.lo[a] = std::max(0, r.lo[a] - 1), b.hi[a] = std::min(n[a], r.hi[a] + 1);
  return b;
}

}  // namespace

// Levels below ~16k cells run on one thread: their loops are shorter than waking a team.
bool PressureSolver::worth_threads(const Level& l) { return size_t(l.nx) * size_t(l.ny) * size_t(l.nz) > 16384; }

void PressureSolver::cache_uniform_rows() {
  const Level& f = levels_[0];
  for (int kind = 0; kind < 16; ++kind) {
    UniformRows& u = uniform_[kind];
    if (u.ready) continue;
    for (int k = 0; k < f.nz && !u.ready; ++k)
      for (int j = 0; j < f.ny && !u.ready; ++j) {
        if (row_kind(j, k) != kind || variable_.meets_row(j, k)) continue;
        const size_t n = size_t(f.nx);
        const Row<float> r = row(f, j, k);  // not ready yet: the stored row
        u.wx.assign(r.wx, r.wx + n + 1), u.wy0.assign(r.wy0, r.wy0 + n), u.wy1.assign(r.wy1, r.wy1 + n);
        u.wz0.assign(r.wz0, r.wz0 + n), u.wz1.assign(r.wz1, r.wz1 + n), u.diag.assign(r.diag, r.diag + n);
        u.inv_diag.assign(r.inv_diag, r.inv_diag + n);
        const Row<double> d = fine_row(j, k);
        u.dwx.assign(d.wx, d.wx + n + 1), u.dwy0.assign(d.wy0, d.wy0 + n), u.dwy1.assign(d.wy1, d.wy1 + n);
        u.dwz0.assign(d.wz0, d.wz0 + n), u.dwz1.assign(d.wz1, d.wz1 + n), u.ddiag.assign(d.diag, d.diag + n);
        u.ready = true;
      }
  }
}

void PressureSolver::set_coefficients(const Grid& grid, const ScalarField& bx, const ScalarField& by,
                                      const ScalarField& bz, bool open_top, const CellBox& changed, double uniform_beta,
                                      const CellBox& variable) {
  const std::array<int, 3> shape{grid.nx, grid.ny, grid.nz};
  CellBox region = changed;
  if (levels_.empty() || shape != shape_ || open_top != open_top_ || grid.dx != spacing_[0] || grid.dy != spacing_[1] ||
      grid.dz != spacing_[2]) {
    shape_ = shape;
    spacing_[0] = grid.dx, spacing_[1] = grid.dy, spacing_[2] = grid.dz;
    open_top_ = open_top;
    build_hierarchy(grid);
    region = CellBox::everything(grid);
  }
  if (uniform_beta != uniform_beta_) {  // (a new Δt: the caller refreshes everything)
    uniform_beta_ = uniform_beta;
    for (UniformRows& u : uniform_) u.ready = false;
  }
  variable_ = variable;
  if (region.empty()) {
    if (uniform_beta_ > 0.0) cache_uniform_rows();
    return;
  }
  // The finest operator on the faces of the region's cells, in double for the CG iteration and in float
  // for the V-cycle.
  Level& f = levels_[0];
  const double ix = 1.0 / (f.hx * f.hx), iy = 1.0 / (f.hy * f.hy), iz = 1.0 / (f.hz * f.hz);
  const CellBox& r = region;
  // Row by row: the double weights in natural order, then their float copies into the split rows.
  const int i0 = r.lo[0], i1 = r.hi[0], cells_half = (f.nx + 1) / 2, faces_half = f.nx / 2 + 1;
  over_rows(r.lo[1], r.hi[1], r.lo[2], r.hi[2], true, [&](int j, int k) {
    const double* in = &bx(0, j, k);
    double* w = &fine_.wx(0, j, k);
    for (int i = i0; i <= i1; ++i) w[i] = (i == 0 || i == f.nx) ? 0.0 : in[i] * ix;
    split_copy(w, &f.op.wx(0, j, k), i0, i1 + 1, faces_half);
  });
  over_rows(r.lo[1], r.hi[1] + 1, r.lo[2], r.hi[2], true, [&](int j, int k) {
    const double* in = &by(0, j, k);
    double* w = &fine_.wy(0, j, k);
    const bool wall = j == 0 || j == f.ny;
    for (int i = i0; i < i1; ++i) w[i] = wall ? 0.0 : in[i] * iy;
    split_copy(w, &f.op.wy(0, j, k), i0, i1, cells_half);
  });
  over_rows(r.lo[1], r.hi[1], r.lo[2], r.hi[2] + 1, true, [&](int j, int k) {
    const double* in = &bz(0, j, k);
    double* w = &fine_.wz(0, j, k);
    const bool wall = k == 0 || k == f.nz;
    for (int i = i0; i < i1; ++i) w[i] = wall ? 0.0 : in[i] * iz;
    split_copy(w, &f.op.wz(0, j, k), i0, i1, cells_half);
  });
  if (r.hi[2] == f.nz)
    for (int j = r.lo[1]; j < r.hi[1]; ++j)
      for (int i = r.lo[0]; i < r.hi[0]; ++i)
        f.top[size_t(j) * size_t(f.nx) + size_t(i)] = open_top ? float(bz(i, j, f.nz) * iz) : 0.0f;
  const CellBox fd = with_neighbours(r, f.nx, f.ny, f.nz);
  over(fd.lo, fd.hi, true, [&](int i, int j, int k) {
    double d = fine_.wx(i, j, k) + fine_.wx(i + 1, j, k) + fine_.wy(i, j, k) + fine_.wy(i, j + 1, k) +
               fine_.wz(i, j, k) + fine_.wz(i, j, k + 1);
    if (k == f.nz - 1 && open_top) d += 2.0 * bz(i, j, f.nz) * iz;
    fine_.diag(i, j, k) = d;
  });
  finish_level(f, fd);
  if (uniform_beta_ > 0.0) cache_uniform_rows();  // from rows refreshed by now
  // Coarser levels: a coarse face averages fine faces, so the coarse cells over the region change.
  for (size_t l = 1; l < levels_.size(); ++l) {
    Level& c = levels_[l];
    CellBox rc;
    const int n[3] = {c.nx, c.ny, c.nz};
    for (size_t a = 0; a < 3; ++a) {
      rc.lo[a] = c.coarsened[a] ? region.lo[a] / 2 : region.lo[a];
      rc.hi[a] = std::min(n[a], c.coarsened[a] ? (region.hi[a] + 1) / 2 : region.hi[a]);
    }
    restrict_coefficients(levels_[l - 1], c, rc);
    finish_level(c, with_neighbours(rc, c.nx, c.ny, c.nz));
    region = rc;
  }
}

void PressureSolver::finish_level(Level& L, const CellBox& region) const {
  if (L.split) {  // row by row, each half contiguous; the same sums cell by cell as below
    const int ne = (L.nx + 1) / 2, nfe = L.nx / 2 + 1, i0 = region.lo[0], i1 = region.hi[0];
    over_rows(region.lo[1], region.hi[1], region.lo[2], region.hi[2], worth_threads(L), [&](int j, int k) {
      const float *fe = &L.op.wx(0, j, k), *fo = fe + nfe, *wy0 = &L.op.wy(0, j, k), *wy1 = &L.op.wy(0, j + 1, k);
      const float *wz0 = &L.op.wz(0, j, k), *wz1 = &L.op.wz(0, j, k + 1);
      const float* top = k == L.nz - 1 ? &L.top[size_t(j) * size_t(L.nx)] : nullptr;
      float *diag = &L.op.diag(0, j, k), *inv = &L.inv_diag(0, j, k);
      auto cell = [&](int i, int c, float left, float right) {
        float d = left + right + wy0[c] + wy1[c] + wz0[c] + wz1[c];
        if (top) d += 2.0f * top[i];
        diag[c] = d;
        inv[c] = d > 0.0f ? 1.0f / d : 0.0f;
      };
      for (int m = (i0 + 1) / 2; m < (i1 + 1) / 2; ++m) cell(2 * m, m, fe[m], fo[m]);
      for (int m = i0 / 2; m < i1 / 2; ++m) cell(2 * m + 1, ne + m, fo[m], fe[m + 1]);
    });
    return;
  }
  over(region.lo, region.hi, worth_threads(L), [&](int i, int j, int k) {
    float d = L.op.wx(i, j, k) + L.op.wx(i + 1, j, k) + L.op.wy(i, j, k) + L.op.wy(i, j + 1, k) + L.op.wz(i, j, k) +
              L.op.wz(i, j, k + 1);
    if (k == L.nz - 1) d += 2.0f * L.top[size_t(j) * size_t(L.nx) + size_t(i)];
    L.op.diag(i, j, k) = d;
    L.inv_diag(i, j, k) = d > 0.0f ? 1.0f / d : 0.0f;
  });
}

void PressureSolver::build_hierarchy(const Grid& grid) {
  levels_.clear();
  Level l0;
  l0.nx = grid.nx, l0.ny = grid.ny, l0.nz = grid.nz;
  l0.hx = grid.dx, l0.hy = grid.dy, l0.hz = grid.dz;
  l0.split = true;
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
    l.op.wx = FloatField({l.nx + 1, l.ny, l.nz}, 0);
    l.op.wy = FloatField({l.nx, l.ny + 1, l.nz}, 0);
    l.op.wz = FloatField({l.nx, l.ny, l.nz + 1}, 0);
    l.op.diag = FloatField({l.nx, l.ny, l.nz}, 0);
    l.inv_diag = FloatField({l.nx, l.ny, l.nz}, 0);
    l.x = FloatField({l.nx, l.ny, l.nz}, 1);
    l.b = FloatField({l.nx, l.ny, l.nz}, 0);
    l.r = FloatField({l.nx, l.ny, l.nz}, 0);
    l.top.assign(size_t(l.nx) * size_t(l.ny), 0.0f);
  }
  // The restriction's taps: the prolongation's stencils turned round.
  for (auto& t : taps_) t.clear();
  for (size_t l = 1; l < levels_.size(); ++l) {
    const Level &fine = levels_[l - 1], &coarse = levels_[l];
    const int nf[3] = {fine.nx, fine.ny, fine.nz}, nc[3] = {coarse.nx, coarse.ny, coarse.nz};
    for (int a = 0; a < 3; ++a) {
      std::vector<Taps> taps(size_t(nc[a]));
      const auto stencils = prolongation_1d(nf[a], coarse.coarsened[a], a == 2 && open_top_);
      for (int i = 0; i < nf[a]; ++i) {
        const Stencil1D& st = stencils[size_t(i)];
        auto add = [&](int c, double w) {
          Taps& t = taps[size_t(c)];
          t.fine[t.count] = i, t.weight[t.count] = w, ++t.count;
        };
        add(st.i0, st.w0);
        if (st.i1 >= 0) add(st.i1, st.w1);
      }
      taps_[a].push_back(std::move(taps));
    }
  }
  const Level& f = levels_[0];
  fine_.wx = ScalarField({f.nx + 1, f.ny, f.nz}, 0);
  fine_.wy = ScalarField({f.nx, f.ny + 1, f.nz}, 0);
  fine_.wz = ScalarField({f.nx, f.ny, f.nz + 1}, 0);
  fine_.diag = ScalarField({f.nx, f.ny, f.nz}, 0);
}

// Coarse face weight: the mean of the fine faces it is made of, times (h_fine/h_coarse)² along its normal.
// Boundary faces stay 0 (walls; an open top enters through the diagonal, `top`).
void PressureSolver::restrict_coefficients(const Level& f, Level& c, const CellBox& region) const {
  const int fx = c.coarsened[0] ? 2 : 1, fy = c.coarsened[1] ? 2 : 1, fz = c.coarsened[2] ? 2 : 1;
  const float sx = float((f.hx * f.hx) / (c.hx * c.hx)), sy = float((f.hy * f.hy) / (c.hy * c.hy)),
              sz = float((f.hz * f.hz) / (c.hz * c.hz));
  // The mean of fine faces (normal index fixed) over the children along the two other axes.
  // (pos: a fine x-index's position in its row)
  auto mean = [](const FloatField& w, auto&& pos, int i0, int ni, int fi, int j0, int nj, int fj, int k0, int nk,
                 int fk) {
    float s = 0;
    int count = 0;
    for (int k = k0; k < k0 + fk && k < nk; ++k)
      for (int j = j0; j < j0 + fj && j < nj; ++j)
        for (int i = i0; i < i0 + fi && i < ni; ++i, ++count) s += w(pos(i), j, k);
    return count ? s / float(count) : 0.0f;
  };
  auto face = [&f](int i) { return f.face(i); };
  auto cell = [&f](int i) { return f.cell(i); };
  const CellBox& r = region;
  const bool threads = worth_threads(c);
  over(r.lo, {r.hi[0] + 1, r.hi[1], r.hi[2]}, threads, [&](int i, int j, int k) {
    c.op.wx(i, j, k) =
        (i == 0 || i == c.nx) ? 0.0f : sx * mean(f.op.wx, face, i * fx, f.nx, 1, j * fy, f.ny, fy, k * fz, f.nz, fz);
  });
  over(r.lo, {r.hi[0], r.hi[1] + 1, r.hi[2]}, threads, [&](int i, int j, int k) {
    c.op.wy(i, j, k) =
        (j == 0 || j == c.ny) ? 0.0f : sy * mean(f.op.wy, cell, i * fx, f.nx, fx, j * fy, f.ny, 1, k * fz, f.nz, fz);
  });
  over(r.lo, {r.hi[0], r.hi[1], r.hi[2] + 1}, threads, [&](int i, int j, int k) {
    c.op.wz(i, j, k) =
        (k == 0 || k == c.nz) ? 0.0f : sz * mean(f.op.wz, cell, i * fx, f.nx, fx, j * fy, f.ny, fy, k * fz, f.nz, 1);
  });
  if (r.hi[2] < c.nz) return;  // the top faces lie outside the region
  for (int j = r.lo[1]; j < r.hi[1]; ++j)
    for (int i = r.lo[0]; i < r.hi[0]; ++i) {
      float s = 0.0f;
      int count = 0;
      for (int b = 0; b < fy && j * fy + b < f.ny; ++b)
        for (int a = 0; a < fx && i * fx + a < f.nx; ++a, ++count)
          s += f.top[size_t(j * fy + b) * size_t(f.nx) + size_t(i * fx + a)];
      c.top[size_t(j) * size_t(c.nx) + size_t(i)] = s / float(count) * sz;
    }
}

void PressureSolver::apply_fine(const ScalarField& x, ScalarField& out) const {
  const Level& l = levels_[0];
  stencil_apply([this](int j, int k) { return fine_row(j, k); }, l.nx, l.ny, l.nz, x, out, true, heavy_rows(l));
}

void PressureSolver::apply_laplacian(const ScalarField& p, ScalarField& out) const {
  apply_fine(p, out);
  for (auto& v : out.storage()) v = -v;
}

// Red-black Gauss–Seidel, both colours in one pass over memory: along z, the red cells of plane k are
// updated, then the black cells of plane k − 1 (whose red neighbours, in planes k − 2 … k, are all new by
// then). Each thread takes a slab of planes; the black cells of its slab's first and last planes wait for
// the neighbouring slab's red ones, after a barrier. Rows are updated whole (so the loop vectorises):
// the new values of every cell go to a scratch row and only the cells of the colour being swept take
// theirs; the cells of one colour only read cells of the other, so this is the point-wise sweep.
void PressureSolver::smooth(Level& l, int sweeps, bool red_first) const {
  if (l.split) return smooth_split(l, sweeps, red_first);
  const ptrdiff_t sy = l.x.stride_y(), sz = l.x.stride_z();
  const int nx = l.nx, ny = l.ny, nz = l.nz;
  auto sweep_plane = [&](int k, int color, float* __restrict t) {
    for (int j = 0; j < ny; ++j) {
      const Row<float> w = row(l, j, k);
      const float* __restrict id = w.inv_diag, * __restrict wx = w.wx, * __restrict wy0 = w.wy0;
      const float* __restrict wy1 = w.wy1, * __restrict wz0 = w.wz0, * __restrict wz1 = w.wz1;
      const float* __restrict b = &l.b(0, j, k);
      float* x = &l.x(0, j, k);
      for (int i = 0; i < nx; ++i)
        t[i] = (b[i] + wx[i] * x[i - 1] + wx[i + 1] * x[i + 1] + wy0[i] * x[i - sy] + wy1[i] * x[i + sy] +
                wz0[i] * x[i - sz] + wz1[i] * x[i + sz]) *
               id[i];
      const int parity = (j + k + color) & 1;
      for (int i = 0; i < nx; ++i) x[i] = (i & 1) == parity ? t[i] : x[i];
    }
  };
  for (int s = 0; s < sweeps; ++s) {
    const int first = red_first ? 0 : 1, second = 1 - first;
#pragma omp parallel if (worth_threads(l))
    {
      std::vector<float> scratch(static_cast<size_t>(nx));
      const int nt = omp_get_num_threads(), t = omp_get_thread_num();
      const int k0 = int(int64_t(nz) * t / nt), k1 = int(int64_t(nz) * (t + 1) / nt);
      // The first colour on the whole slab, the second one plane behind, inside the slab.
      for (int k = k0; k < k1; ++k) {
        sweep_plane(k, first, scratch.data());
        if (k - 1 > k0) sweep_plane(k - 1, second, scratch.data());
      }
#pragma omp barrier
      // The slab's edge planes (and a one-plane slab), once the neighbours' first colour is done.
      if (k1 > k0) sweep_plane(k0, second, scratch.data());
      if (k1 - 1 > k0) sweep_plane(k1 - 1, second, scratch.data());
    }
  }
}

// The same sweep on a split level: each row updates its half of the colour swept, in place (its x-neighbours
// lie in the other half), the same arithmetic cell by cell.
void PressureSolver::smooth_split(Level& l, int sweeps, bool red_first) const {
  const ptrdiff_t sy = l.x.stride_y(), sz = l.x.stride_z();
  const int ny = l.ny, nz = l.nz, ne = (l.nx + 1) / 2, no = l.nx / 2, nfe = l.nx / 2 + 1;
  const CellBox heavy = heavy_rows(l);
  auto sweep_plane = [&](int k, int color) {
    for (int j = 0; j < ny; ++j) {
      const Row<float> w = row(l, j, k);
      const float* __restrict id = w.inv_diag, * __restrict fe = w.wx, * __restrict fo = w.wx + nfe;
      const float* __restrict wy0 = w.wy0, * __restrict wy1 = w.wy1, * __restrict wz0 = w.wz0, * __restrict wz1 = w.wz1;
      const float* __restrict b = &l.b(0, j, k);
      float* x = &l.x(0, j, k);
      // (in_eights: a cell computed twice gets the same value, as its inputs are of the other colour)
      if (((j + k + color) & 1) == 0) {  // even cells 2m: x-neighbours odd m − 1 and m
        auto even = [&](int m) {
          store8(x + m, (load8(b + m) + load8(fe + m) * load8(x + ne + m - 1) + load8(fo + m) * load8(x + ne + m) +
                         load8(wy0 + m) * load8(x + m - sy) + load8(wy1 + m) * load8(x + m + sy) +
                         load8(wz0 + m) * load8(x + m - sz) + load8(wz1 + m) * load8(x + m + sz)) *
                            load8(id + m));
        };
        in_eights(ne, even, [&](int m) {
          x[m] = (b[m] + fe[m] * x[ne + m - 1] + fo[m] * x[ne + m] + wy0[m] * x[m - sy] + wy1[m] * x[m + sy] +
                  wz0[m] * x[m - sz] + wz1[m] * x[m + sz]) *
                 id[m];
        });
      } else {  // odd cells 2m + 1: x-neighbours even m and m + 1
        float* __restrict xo = x + ne;
        const float* __restrict bo = b + ne, * __restrict ido = id + ne, * __restrict y0 = wy0 + ne, * __restrict y1 = wy1 + ne, * __restrict z0 = wz0 + ne, * __restrict z1 = wz1 + ne;
        auto odd = [&](int m) {
          store8(xo + m, (load8(bo + m) + load8(fo + m) * load8(x + m) + load8(fe + m + 1) * load8(x + m + 1) +
                          load8(y0 + m) * load8(xo + m - sy) + load8(y1 + m) * load8(xo + m + sy) +
                          load8(z0 + m) * load8(xo + m - sz) + load8(z1 + m) * load8(xo + m + sz)) *
                             load8(ido + m));
        };
        in_eights(no, odd, [&](int m) {
          xo[m] = (bo[m] + fo[m] * x[m] + fe[m + 1] * x[m + 1] + y0[m] * xo[m - sy] + y1[m] * xo[m + sy] +
                   z0[m] * xo[m - sz] + z1[m] * xo[m + sz]) *
                  ido[m];
        });
      }
    }
  };
  for (int s = 0; s < sweeps; ++s) {
    const int first = red_first ? 0 : 1, second = 1 - first;
#pragma omp parallel if (worth_threads(l))
    {
      const auto [k0, k1] = balanced_planes(ny, nz, heavy, 2);
      for (int k = k0; k < k1; ++k) {
        sweep_plane(k, first);
        if (k - 1 > k0) sweep_plane(k - 1, second);
      }
#pragma omp barrier
      if (k1 > k0) sweep_plane(k0, second);
      if (k1 - 1 > k0) sweep_plane(k1 - 1, second);
    }
  }
}

// r = b − A x in one pass (A x rounded to float first, as a stored product would be).
void PressureSolver::residual(Level& l) const {
  const ptrdiff_t sy = l.x.stride_y(), sz = l.x.stride_z();
  const CellBox heavy = heavy_rows(l);
#pragma omp parallel if (worth_threads(l))
  for_balanced_rows(0, l.ny, 0, l.nz, heavy, 2, [&](int j, int k) {
    const Row<float> w = row(l, j, k);
    const float* __restrict d = w.diag, * __restrict wx = w.wx, * __restrict wy0 = w.wy0, * __restrict wy1 = w.wy1;
    const float* __restrict wz0 = w.wz0, * __restrict wz1 = w.wz1;
    const float* xr = &l.x(0, j, k);
    const float* __restrict b = &l.b(0, j, k);
    float* __restrict o = &l.r(0, j, k);
    const int nx = l.nx;
    if (l.split) {
      const int ne = (nx + 1) / 2, no = nx / 2;
      const float* __restrict fe = wx, * __restrict fo = wx + nx / 2 + 1;
      in_eights(
          ne,
          [&](int m) {
            store8(o + m, load8(b + m) - (load8(d + m) * load8(xr + m) - load8(fe + m) * load8(xr + ne + m - 1) -
                                          load8(fo + m) * load8(xr + ne + m) - load8(wy0 + m) * load8(xr + m - sy) -
                                          load8(wy1 + m) * load8(xr + m + sy) - load8(wz0 + m) * load8(xr + m - sz) -
                                          load8(wz1 + m) * load8(xr + m + sz)));
          },
          [&](int m) {
            o[m] = b[m] - (d[m] * xr[m] - fe[m] * xr[ne + m - 1] - fo[m] * xr[ne + m] - wy0[m] * xr[m - sy] -
                           wy1[m] * xr[m + sy] - wz0[m] * xr[m - sz] - wz1[m] * xr[m + sz]);
          });
      in_eights(
          no,
          [&](int m) {
            const int c = ne + m;
            store8(o + c, load8(b + c) - (load8(d + c) * load8(xr + c) - load8(fo + m) * load8(xr + m) -
                                          load8(fe + m + 1) * load8(xr + m + 1) - load8(wy0 + c) * load8(xr + c - sy) -
                                          load8(wy1 + c) * load8(xr + c + sy) - load8(wz0 + c) * load8(xr + c - sz) -
                                          load8(wz1 + c) * load8(xr + c + sz)));
          },
          [&](int m) {
            const int c = ne + m;
            o[c] = b[c] - (d[c] * xr[c] - fo[m] * xr[m] - fe[m + 1] * xr[m + 1] - wy0[c] * xr[c - sy] -
                           wy1[c] * xr[c + sy] - wz0[c] * xr[c - sz] - wz1[c] * xr[c + sz]);
          });
      return;
    }
#pragma GCC ivdep
    for (int i = 0; i < nx; ++i) {
      const float ax = d[i] * xr[i] - wx[i] * xr[i - 1] - wx[i + 1] * xr[i + 1] - wy0[i] * xr[i - sy] -
                       wy1[i] * xr[i + sy] - wz0[i] * xr[i - sz] - wz1[i] * xr[i + sz];
      o[i] = b[i] - ax;
    }
  });
}

// Restriction: the transpose of the linear prolongation, over the number of children. Separable: each fine
// row that feeds a coarse plane is first restricted along x, then the coarse rows combine those along y and z.
void PressureSolver::restrict_residual(const Level& f, Level& c, size_t coarse) const {
  const auto& tx = taps_[0][coarse - 1];
  const auto& ty = taps_[1][coarse - 1];
  const auto& tz = taps_[2][coarse - 1];
  const float inv_children =
      1.0f / float((c.coarsened[0] ? 2 : 1) * (c.coarsened[1] ? 2 : 1) * (c.coarsened[2] ? 2 : 1));
  const int ncx = c.nx, nfy = f.ny, ne = (f.nx + 1) / 2;
  // The coarse x-indices whose taps are the interior's (2i − 1, 2i, 2i + 1, 2i + 2; ¼, ¾, ¾, ¼).
  int in_lo = ncx, in_hi = ncx;
  if (c.coarsened[0]) {
    auto interior = [&](int ci) {
      const Taps& t = tx[size_t(ci)];
      return t.count == 4 && t.fine[0] == 2 * ci - 1 && t.fine[3] == 2 * ci + 2 && t.weight[0] == 0.25 &&
             t.weight[1] == 0.75 && t.weight[2] == 0.75 && t.weight[3] == 0.25;
    };
    in_lo = 1;
    while (in_lo < ncx && !interior(in_lo)) ++in_lo;
    in_hi = in_lo;
    while (in_hi < ncx && interior(in_hi)) ++in_hi;
  }
#pragma omp parallel if (worth_threads(c))
  {
    // rx[(a · nfy + j) · ncx + ci]: fine row j of the plane's a-th z-tap, restricted along x.
    std::vector<float> rx(size_t(4) * size_t(nfy) * size_t(ncx));
#pragma omp for schedule(static)
    for (int kc = 0; kc < c.nz; ++kc) {
      const Taps& zt = tz[size_t(kc)];
      for (int a = 0; a < zt.count; ++a)
        for (int j = 0; j < nfy; ++j) {
          const float* fr = &f.r(0, j, zt.fine[a]);
          float* __restrict out = &rx[(size_t(a) * size_t(nfy) + size_t(j)) * size_t(ncx)];
          auto taps_of = [&](int ci) {
            const Taps& t = tx[size_t(ci)];
            float v = 0.0f;
            for (int q = 0; q < t.count; ++q) v += float(t.weight[q]) * fr[f.cell(t.fine[q])];
            out[ci] = v;
          };
          for (int ci = 0; ci < in_lo; ++ci) taps_of(ci);
          if (f.split)  // fine cells 2ci − 1 … 2ci + 2 at odd ci − 1, even ci, odd ci, even ci + 1
            for (int ci = in_lo; ci < in_hi; ++ci)
              out[ci] = 0.25f * fr[ne + ci - 1] + 0.75f * fr[ci] + 0.75f * fr[ne + ci] + 0.25f * fr[ci + 1];
          else
            for (int ci = in_lo; ci < in_hi; ++ci)
              out[ci] = 0.25f * fr[2 * ci - 1] + 0.75f * fr[2 * ci] + 0.75f * fr[2 * ci + 1] + 0.25f * fr[2 * ci + 2];
          for (int ci = in_hi; ci < ncx; ++ci) taps_of(ci);
        }
      for (int cj = 0; cj < c.ny; ++cj) {
        const Taps& yt = ty[size_t(cj)];
        float* __restrict out = &c.b(0, cj, kc);
        for (int ci = 0; ci < ncx; ++ci) out[ci] = 0.0f;
        for (int a = 0; a < zt.count; ++a)
          for (int q = 0; q < yt.count; ++q) {
            const float w = float(zt.weight[a] * yt.weight[q]) * inv_children;
            const float* __restrict in = &rx[(size_t(a) * size_t(nfy) + size_t(yt.fine[q])) * size_t(ncx)];
            for (int ci = 0; ci < ncx; ++ci) out[ci] += w * in[ci];
          }
      }
    }
  }
}

// Prolongation: the coarse correction interpolated linearly and added. Separable: the coarse rows under a
// fine row are combined along y and z first, then interpolated along x.
void PressureSolver::prolong_add(const Level& c, Level& f) const {
  const auto px = prolongation_1d(f.nx, c.coarsened[0], false);
  const auto py = prolongation_1d(f.ny, c.coarsened[1], false);
  const auto pz = prolongation_1d(f.nz, c.coarsened[2], open_top_);
  const int ncx = c.nx, nfx = f.nx;
#pragma omp parallel if (worth_threads(f))
  {
    std::vector<float> q(static_cast<size_t>(ncx));
#pragma omp for schedule(static) collapse(2)
    for (int k = 0; k < f.nz; ++k)
      for (int j = 0; j < f.ny; ++j) {
        const Stencil1D sz = pz[size_t(k)], sy = py[size_t(j)];
        const float z0y0 = float(sz.w0 * sy.w0), z0y1 = float(sz.w0 * sy.w1);
        const float z1y0 = float(sz.w1 * sy.w0), z1y1 = float(sz.w1 * sy.w1);
        const float* r00 = &c.x(0, sy.i0, sz.i0);
        const float* r10 = &c.x(0, sy.i1 >= 0 ? sy.i1 : sy.i0, sz.i0);  // weight 0 when missing
        const float* r01 = &c.x(0, sy.i0, sz.i1 >= 0 ? sz.i1 : sz.i0);
        const float* r11 = &c.x(0, sy.i1 >= 0 ? sy.i1 : sy.i0, sz.i1 >= 0 ? sz.i1 : sz.i0);
        float* __restrict qr = q.data();
        for (int m = 0; m < ncx; ++m) qr[m] = z0y0 * r00[m] + z0y1 * r10[m] + z1y0 * r01[m] + z1y1 * r11[m];
        float* __restrict out = &f.x(0, j, k);
        auto add = [&](int i, int at) {
          const Stencil1D& sx = px[size_t(i)];
          out[at] += std::fma(float(sx.w1), qr[sx.i1 >= 0 ? sx.i1 : sx.i0], float(sx.w0) * qr[sx.i0]);
        };
        if (f.split && c.coarsened[0]) {
          // Fine cell 2m takes ¾ of coarse m and ¼ of m − 1, 2m + 1 ¾ of m and ¼ of m + 1, away from the walls
          // (the fused multiply-add written out, as in add(), so that both give the same bits).
          const int ne = (nfx + 1) / 2, no = nfx / 2, odd_inside = std::min(no, ne - 1);
          add(0, 0);
          for (int m = 1; m < ne; ++m) out[m] += std::fma(0.25f, qr[m - 1], 0.75f * qr[m]);
          for (int m = 0; m < odd_inside; ++m) out[ne + m] += std::fma(0.25f, qr[m + 1], 0.75f * qr[m]);
          for (int m = odd_inside; m < no; ++m) add(2 * m + 1, ne + m);
        } else if (f.split) {
          const int ne = (nfx + 1) / 2;
          for (int m = 0; m < ne; ++m) add(2 * m, m);
          for (int m = 0; m < nfx / 2; ++m) add(2 * m + 1, ne + m);
        } else {
          for (int i = 0; i < nfx; ++i) add(i, i);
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
  smooth(L, 3, true);
  residual(L);
  Level& C = levels_[l + 1];
  restrict_residual(L, C, l + 1);
  C.x.fill(0.0f);
  vcycle(l + 1);
  prolong_add(C, L);
  smooth(L, 3, false);
}

// The finest level's rows are split (even cells, then odd): the right-hand side is split on the way in, the
// answer merged on the way out. Its start, x = 0, is written with the split (the ghosts stay 0 throughout:
// no kernel writes them).
void PressureSolver::precondition_fine() {
  Level& L = levels_[0];
  const int nx = L.nx;
  over_rows(0, L.ny, 0, L.nz, worth_threads(L), [&](int j, int k) {
    split_copy(&cg_b_(0, j, k), &L.b(0, j, k), 0, nx, (nx + 1) / 2);
    std::fill_n(&L.x(0, j, k), nx, 0.0f);
  });
  vcycle(0);
  over_rows(0, L.ny, 0, L.nz, worth_threads(L), [&](int j, int k) { merge_copy(&L.x(0, j, k), &cg_x_(0, j, k), nx); });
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

  // A = −∇·β∇ is positive (semi-)definite: solve A p = −f. The vector updates are fused with the sums
  // over them (one pass over memory each): r with |r|² and the preconditioner's float copy of r; A d with
  // d·A d. The preconditioned residual z = M⁻¹ r is the V-cycle's float solution itself, read where it is
  // needed (r·z, the new direction), unless its mean must be removed (a closed box).
  if (cg_r_.extent() != std::array<int, 3>{nx, ny, nz})
    for (ScalarField* v : {&cg_r_, &cg_d_, &cg_q_}) *v = ScalarField({nx, ny, nz}, 1);
  if (singular && cg_z_.extent() != std::array<int, 3>{nx, ny, nz}) cg_z_ = ScalarField({nx, ny, nz}, 1);
  if (cg_b_.extent() != std::array<int, 3>{nx, ny, nz})
    for (FloatField* v : {&cg_b_, &cg_x_}) *v = FloatField({nx, ny, nz}, 0);
  ScalarField &r = cg_r_, &z = cg_z_, &d = cg_d_, &q = cg_q_;
  apply_fine(p, q);
  double rr = reduce(nx, ny, nz, [&](int i, int j, int k) {
    const double v = -f(i, j, k) - q(i, j, k);
    r(i, j, k) = v, cg_b_(i, j, k) = float(v);
    return v * v;
  });
  if (singular) {
    remove_mean(r);
    rr = reduce(nx, ny, nz, [&](int i, int j, int k) {
      cg_b_(i, j, k) = float(r(i, j, k));
      return r(i, j, k) * r(i, j, k);
    });
  }
  PressureSolveStats st;
  st.initial_rms = std::sqrt(rr / n_cells);
  st.residual_rms = st.initial_rms;
  auto precondition = [&] {  // z = M⁻¹ r (M⁻¹: one V-cycle on cg_b_ = r); returns r·z
    precondition_fine();
    if (!singular) return reduce(nx, ny, nz, [&](int i, int j, int k) { return r(i, j, k) * double(cg_x_(i, j, k)); });
    interior([&](int i, int j, int k) { z(i, j, k) = double(cg_x_(i, j, k)); });
    remove_mean(z);
    return dot(r, z);
  };
  auto z_at = [&](int i, int j, int k) { return singular ? z(i, j, k) : double(cg_x_(i, j, k)); };
  if (st.residual_rms > tolerance) {
    // The first direction is z itself, copied in the pass that sums r·z.
    precondition_fine();
    double rz;
    if (!singular) {
      rz = reduce(nx, ny, nz, [&](int i, int j, int k) {
        const double zv = double(cg_x_(i, j, k));
        d(i, j, k) = zv;
        return r(i, j, k) * zv;
      });
    } else {
      interior([&](int i, int j, int k) { z(i, j, k) = double(cg_x_(i, j, k)); });
      remove_mean(z);
      rz = dot(r, z);
      interior([&](int i, int j, int k) { d(i, j, k) = z(i, j, k); });
    }
    while (st.iterations < max_iterations) {
      const double alpha =
          rz / stencil_apply_dot([this](int j, int k) { return fine_row(j, k); }, nx, ny, nz, d, q, heavy_rows(L));
      rr = reduce(nx, ny, nz, [&](int i, int j, int k) {
        p(i, j, k) += alpha * d(i, j, k);
        const double v = r(i, j, k) - alpha * q(i, j, k);
        r(i, j, k) = v, cg_b_(i, j, k) = float(v);
        return v * v;
      });
      ++st.iterations;
      st.residual_rms = std::sqrt(rr / n_cells);
      if (st.residual_rms <= tolerance) break;
      const double rz_new = precondition();
      const double beta = rz_new / rz;
      rz = rz_new;
      interior([&](int i, int j, int k) { d(i, j, k) = z_at(i, j, k) + beta * d(i, j, k); });
    }
  }
  if (singular) remove_mean(p);
  return st;
}

}  // namespace cohesim
