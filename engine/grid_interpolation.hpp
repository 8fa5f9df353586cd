// Trilinear interpolation between particle positions and the grid, and its transpose (spreading a
// particle's quantity to the grid). The same stencil is used both ways, so what the particles give the
// liquid is exactly what they take from it.
//
// A stencil only touches the grid's degrees of freedom: cell centres for scalars; for a velocity
// component, the faces that are not walls. Within half a cell of a wall it holds the last sample
// (constant extrapolation), so its weights are never negative and always sum to one.
#pragma once

#include <cmath>
#include <cstdint>

#include "engine/grid.hpp"

namespace cohesim {

struct GridStencil {
  int i[2], j[2], k[2];
  double wi[2], wj[2], wk[2];  // weights along each axis

  template <class F>
  void for_each(F&& f) const {  // f(i, j, k, weight) for the 8 corners
    for (int c = 0; c < 2; ++c)
      for (int b = 0; b < 2; ++b)
        for (int a = 0; a < 2; ++a) f(i[a], j[b], k[c], wi[a] * wj[b] * wk[c]);
  }
  double sample(const ScalarField& f) const {
    double v = 0.0;
    for_each([&](int a, int b, int c, double w) { v += w * f(a, b, c); });
    return v;
  }
};

namespace detail {
// Samples at positions (index + offset) h for index in [first, last]; linear weights at coordinate x.
inline void axis_weights(double x, double h, double offset, int first, int last, int idx[2], double w[2]) {
  double s = x / h - offset;
  if (s <= first || first == last) {
    idx[0] = idx[1] = first, w[0] = 1.0, w[1] = 0.0;
    return;
  }
  if (s >= last) {
    idx[0] = idx[1] = last, w[0] = 1.0, w[1] = 0.0;
    return;
  }
  const int i0 = int(std::floor(s));
  const double f = s - i0;
  idx[0] = i0, idx[1] = i0 + 1, w[0] = 1.0 - f, w[1] = f;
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
  auto axis = [&](int a, double coord, double h, int idx[2], double w[2]) {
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
