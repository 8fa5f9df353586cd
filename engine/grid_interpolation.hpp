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
  double sample(const ScalarField& f) const {
    double v = 0.0;
    for_each([&](int a, int b, int c, double w) { v += w * f(a, b, c); });
    return v;
  }
};

namespace detail {
// Quadratic B-spline weights at coordinate x for samples at (index + offset) h, index in [first, last]:
// with t the offset from the nearest sample, ½(½ − t)², ¾ − t², ½(½ + t)². Samples beyond the range
// pass their weight to the last one inside, so the weights stay positive and sum to one.
inline void axis_weights(double x, double h, double offset, int first, int last, int idx[3], double w[3]) {
  const double s = std::clamp(x / h - offset, double(first), double(last));
  const int c = std::clamp(int(std::lround(s)), first, last);
  const double t = s - c;
  const double raw[3] = {0.5 * (0.5 - t) * (0.5 - t), 0.75 - t * t, 0.5 * (0.5 + t) * (0.5 + t)};
  for (int m = 0; m < 3; ++m) idx[m] = c - 1 + m, w[m] = raw[m];
  if (idx[0] < first) w[1] += w[0], w[0] = 0.0, idx[0] = c;
  if (idx[2] > last) w[1] += w[2], w[2] = 0.0, idx[2] = c;
}
}  // namespace detail

// Cell-centred scalar (void fraction, pressure).
inline GridStencil cell_stencil(const Grid& g, const Vec3& x) {
  GridStencil s;
  detail::axis_weights(x.x, g.dx, 0.5, 0, g.nx - 1, s.i, s.wi);
  detail::axis_weights(x.y, g.dy, 0.5, 0, g.ny - 1, s.j, s.wj);
  detail::axis_weights(x.z, g.dz, 0.5, 0, g.nz - 1, s.k, s.wk);
  return s;
}

// Velocity component `c` on its faces; with an open top the top z-face is a degree of freedom.
inline GridStencil face_stencil(const Grid& g, const Vec3& x, int c, bool open_top) {
  GridStencil s;
  const int n[3] = {g.nx, g.ny, g.nz};
  auto axis = [&](int a, double coord, double h, int idx[3], double w[3]) {
    if (a == c) {
      const int last = (a == 2 && open_top) ? n[a] : n[a] - 1;
      detail::axis_weights(coord, h, 0.0, std::min(1, last), last, idx, w);
    } else {
      detail::axis_weights(coord, h, 0.5, 0, n[a] - 1, idx, w);
    }
  };
  axis(0, x.x, g.dx, s.i, s.wi);
  axis(1, x.y, g.dy, s.j, s.wj);
  axis(2, x.z, g.dz, s.k, s.wk);
  return s;
}

}  // namespace cohesim
