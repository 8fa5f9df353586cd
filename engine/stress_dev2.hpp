// The part of the liquid's viscous stress that cohesim leaves out by default and CFDEMcoupling keeps
// (cfdemCloud::divVoidfractionTau: −∇·(εν∇U) − ∇·(εν dev2((∇U)ᵀ)), dev2(A) = A − ⅔ tr(A) I), per unit ε:
//   S_C = (1/ε) [ Σ_i ∂_i(ε ∂_C u_i) − ⅔ ∂_C(ε ∇·u) ],
// so that the momentum equation gains ν S_C. Where ε is uniform it is ⅓ ∂_C(∇·u), zero for an
// incompressible liquid; it acts only where the void fraction varies.
//
// On the staggered grid, at the face of component C between cells c− and c+ (face index = c+): ε ∂_C u_C
// and ε ∇·u at the two cells, ε ∂_C u_D on the four edges of the face (ε the mean of the edge's four cells),
// centred differences across: second order for smooth fields.
#pragma once

#include "engine/grid.hpp"

namespace cohesim {

// S_C at face (i, j, k) of component C. u: the three components with at least one ghost layer (boundary
// values applied); eps: cells with one ghost layer; eps_face: ε on that face.
inline double dev2_stress(const Grid& g, const ScalarField u[3], const ScalarField& eps, double eps_face, int C, int i,
                          int j, int k) {
  const double h[3] = {g.dx, g.dy, g.dz};
  auto shifted = [](int i, int j, int k, int axis, int by, int out[3]) {
    out[0] = i + (axis == 0) * by, out[1] = j + (axis == 1) * by, out[2] = k + (axis == 2) * by;
  };
  auto at = [](const ScalarField& f, const int x[3]) { return f(x[0], x[1], x[2]); };
  // The cells either side of the face along C.
  int cp[3] = {i, j, k}, cm[3];
  shifted(i, j, k, C, -1, cm);
  // ∇·u of a cell: its six faces.
  auto divergence = [&](const int c[3]) {
    double d = 0.0;
    for (int a = 0; a < 3; ++a) {
      int up[3];
      shifted(c[0], c[1], c[2], a, 1, up);
      d += (at(u[a], up) - at(u[a], c)) / h[a];
    }
    return d;
  };
  // ∂_C(ε ∂_C u_C): ∂_C u_C at the cells from their two C-faces.
  int fp[3], fm[3];
  shifted(i, j, k, C, 1, fp);
  shifted(i, j, k, C, -1, fm);
  const double f0 = u[C](i, j, k);
  double sum = (at(eps, cp) * (at(u[C], fp) - f0) - at(eps, cm) * (f0 - at(u[C], fm))) / (h[C] * h[C]);
  // ∂_D(ε ∂_C u_D) for the two other axes, from the face's edges at ±½ along D.
  for (int D = 0; D < 3; ++D) {
    if (D == C) continue;
    double edge[2];
    for (int side = 0; side < 2; ++side) {
      // The D-faces on this side of cells c+ and c−: index c (side 0, the face below) or c + e_D (side 1).
      int up_p[3], up_m[3], nb_p[3], nb_m[3];
      shifted(cp[0], cp[1], cp[2], D, side, up_p);
      shifted(cm[0], cm[1], cm[2], D, side, up_m);
      shifted(cp[0], cp[1], cp[2], D, side ? 1 : -1, nb_p);
      shifted(cm[0], cm[1], cm[2], D, side ? 1 : -1, nb_m);
      const double e = 0.25 * (at(eps, cp) + at(eps, cm) + at(eps, nb_p) + at(eps, nb_m));
      edge[side] = e * (at(u[D], up_p) - at(u[D], up_m)) / h[C];
    }
    sum += (edge[1] - edge[0]) / h[D];
  }
  sum -= 2.0 / 3.0 * (at(eps, cp) * divergence(cp) - at(eps, cm) * divergence(cm)) / h[C];
  return sum / eps_face;
}

}  // namespace cohesim
