// Interpolation between particle positions and the grid (quadratic B-splines, 3 × 3 × 3 samples), and its
// transpose (spreading a particle's quantity to the grid). The same stencil is used both ways, so what
// the particles give the liquid is exactly what they take from it.
//
// A stencil only touches the grid's degrees of freedom: cell centres for scalars; for a velocity
// component, the faces that are not walls. Near a wall the weights of samples beyond it go to the last
// sample inside, so they are never negative and always sum to one. The quadratic spline spreads a
// particle's drag over about three cells each way, which keeps the liquid a particle drags along at its
// own position small (a point force on a grid accelerates the liquid of the cells it lands in).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "engine/grid.hpp"

namespace cohesim {

// A separable stencil of up to 3 samples per axis (27 corners).
struct GridStencil {
  int i[3], j[3], k[3];
  double wi[3], wj[3], wk[3];  // weights along each axis (unused entries 0)

  template <class F>
  void for_each(F&& f) const {  // f(i, j, k, weight) for the corners with a non-zero weight
    for (int c = 0; c < 3; ++c) {
      if (wk[c] == 0.0) continue;
      for (int b = 0; b < 3; ++b) {
        if (wj[b] == 0.0) continue;
        const double wjk = wj[b] * wk[c];
        for (int a = 0; a < 3; ++a)
          if (wi[a] != 0.0) f(i[a], j[b], k[c], wi[a] * wjk);
      }
    }
  }
  // Σ w f over the corners, summed axis by axis (x, then y, then z). Every index is a valid sample, the
  // unused ones with weight 0, so the sum needs no branch.
  double sample(const ScalarField& f) const {
    const ptrdiff_t sy = f.stride_y(), sz = f.stride_z();
    const double* base = f.data() + f.index(0, 0, 0);
    double v = 0.0;
    for (int c = 0; c < 3; ++c) {
      double plane = 0.0;
      for (int b = 0; b < 3; ++b) {
        const double* row = base + j[b] * sy + k[c] * sz;
        plane += wj[b] * (wi[0] * row[i[0]] + wi[1] * row[i[1]] + wi[2] * row[i[2]]);
      }
      v += wk[c] * plane;
    }
    return v;
  }
};

namespace detail {
// Quadratic B-spline weights at coordinate x for samples at (index + offset) h, index in [first, last]:
// with t the offset from the nearest sample, ½(½ − t)², ¾ − t², ½(½ + t)². Samples beyond the range
// pass their weight to the last one inside, so the weights stay positive and sum to one.
inline void spline_weights(double x, double h, double offset, int first, int last, int idx[3], double w[3]) {
  const double s = std::clamp(x / h - offset, double(first), double(last));
  const int c = std::clamp(int(std::lround(s)), first, last);
  const double t = s - c;
  const double raw[3] = {0.5 * (0.5 - t) * (0.5 - t), 0.75 - t * t, 0.5 * (0.5 + t) * (0.5 + t)};
  for (int m = 0; m < 3; ++m) idx[m] = c - 1 + m, w[m] = raw[m];
  if (idx[0] < first) w[1] += w[0], w[0] = 0.0, idx[0] = c;
  if (idx[2] > last) w[1] += w[2], w[2] = 0.0, idx[2] = c;
}

// Linear weights (2 samples per axis), held constant beyond the end samples.
inline void linear_weights(double x, double h, double offset, int first, int last, int idx[3], double w[3]) {
  const double s = std::clamp(x / h - offset, double(first), double(last));
  const int i0 = std::min(int(std::floor(s)), std::max(first, last - 1));
  const double f = last > first ? s - i0 : 0.0;
  idx[0] = i0, idx[1] = std::min(i0 + 1, last), idx[2] = i0;
  w[0] = 1.0 - f, w[1] = f, w[2] = 0.0;
}

// The one sample of the cell holding x (CFDEMcoupling's `interpolation off`: a particle sees the values of
// the cell its centre is in). Cell-centred samples (offset ½): weight 1 on that cell. Face samples (offset
// 0): ½ on each of the cell's two faces, a wall face passing its half to the other, so the weights still sum
// to one (the cell-centre velocity of finite volumes, u_c = (u_i + u_{i+1})/2).
inline void own_cell_weights(double x, double h, double offset, int first, int last, int idx[3], double w[3]) {
  const int cell = int(std::floor(x / h));
  if (offset > 0.0) {
    idx[0] = idx[1] = idx[2] = std::clamp(cell, first, last);
    w[0] = 1.0, w[1] = 0.0, w[2] = 0.0;
    return;
  }
  idx[0] = cell, idx[1] = cell + 1, w[0] = 0.5, w[1] = 0.5;
  if (idx[0] < first) w[1] += w[0], w[0] = 0.0, idx[0] = idx[1];
  if (idx[1] > last) w[0] += w[1], w[1] = 0.0, idx[1] = idx[0];
  idx[0] = std::clamp(idx[0], first, last), idx[1] = std::clamp(idx[1], first, last);
  idx[2] = idx[1], w[2] = 0.0;  // (the last index is the highest: the scatters take [idx[0], idx[2]] as reach)
}

using Weights = void (*)(double, double, double, int, int, int*, double*);

// Samples of a velocity component c along axis a sit on faces (a == c; walls are no degree of freedom,
// an open top is) or at cell centres.
inline GridStencil make_stencil(const Grid& g, const Vec3& x, int c, bool open_top, Weights weights) {
  GridStencil s;
  const int n[3] = {g.nx, g.ny, g.nz};
  const double coord[3] = {x.x, x.y, x.z}, h[3] = {g.dx, g.dy, g.dz};
  int* idx[3] = {s.i, s.j, s.k};
  double* w[3] = {s.wi, s.wj, s.wk};
  for (int a = 0; a < 3; ++a) {
    if (a == c) {
      const int last = (a == 2 && open_top) ? n[a] : n[a] - 1;
      weights(coord[a], h[a], 0.0, std::min(1, last), last, idx[a], w[a]);
    } else {
      weights(coord[a], h[a], 0.5, 0, n[a] - 1, idx[a], w[a]);
    }
  }
  return s;
}
}  // namespace detail

// Cell-centred scalar (void fraction).
inline GridStencil cell_stencil(const Grid& g, const Vec3& x) {
  return detail::make_stencil(g, x, -1, false, detail::spline_weights);
}

// Velocity component `c` on its faces: drag (interpolation and spreading).
inline GridStencil face_stencil(const Grid& g, const Vec3& x, int c, bool open_top) {
  return detail::make_stencil(g, x, c, open_top, detail::spline_weights);
}

// The same, from the cell holding x only (own_cell_weights).
inline GridStencil own_cell_stencil(const Grid& g, const Vec3& x) {
  return detail::make_stencil(g, x, -1, false, detail::own_cell_weights);
}
inline GridStencil own_cell_face_stencil(const Grid& g, const Vec3& x, int c, bool open_top) {
  return detail::make_stencil(g, x, c, open_top, detail::own_cell_weights);
}

// Velocity component `c`, linear weights: for the pressure-gradient and viscous forces, which are small and
// need not mirror anything on the grid.
inline GridStencil linear_face_stencil(const Grid& g, const Vec3& x, int c, bool open_top) {
  return detail::make_stencil(g, x, c, open_top, detail::linear_weights);
}

}  // namespace cohesim
