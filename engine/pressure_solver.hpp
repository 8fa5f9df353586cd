// The pressure equation of the projection: ∇·(β ∇p) = f on the cells of the grid, with β ≥ 0 on the faces,
// no flux through walls (β = 0 on wall faces) and, when the top is open, p = 0 on the top face (the liquid
// surface at atmospheric pressure; p is the dynamic pressure).
//
// Conjugate gradients preconditioned by one geometric multigrid V-cycle: cell-centred coarsening by two
// along every axis that allows it (spacings kept within a factor of two of each other), face-averaged
// coefficients, linear prolongation and its transpose as restriction, red-black Gauss-Seidel smoothing
// (symmetric, so the preconditioner is), a fixed number of sweeps on the coarsest grid. A closed box (no
// open top) is singular: the right-hand side's mean is removed and p is returned with zero mean.
//
// Threading: every kernel is an OpenMP loop over z-planes; call it from outside a parallel region.
#pragma once

#include <vector>

#include "engine/grid.hpp"

namespace cohesim {

struct PressureSolveStats {
  int iterations = 0;
  double residual_rms = 0.0;  // of f − ∇·(β∇p), in the units of f
  double initial_rms = 0.0;
};

class PressureSolver {
 public:
  // β on x-, y- and z-faces of `grid` (extents (nx+1)·ny·nz etc.). Wall faces must hold 0; when
  // `open_top`, the top faces' β couples p to the zero pressure of the surface.
  void set_coefficients(const Grid& grid, const ScalarField& beta_x, const ScalarField& beta_y,
                        const ScalarField& beta_z, bool open_top);

  // Solves to residual_rms ≤ tolerance (in the units of f), starting from p (a cell field with 1 ghost).
  PressureSolveStats solve(ScalarField& p, const ScalarField& f, double tolerance, int max_iterations = 200);

  // (∇·(β∇p))_c for the current coefficients, written into out (cell field).
  void apply_laplacian(const ScalarField& p, ScalarField& out) const;

  int levels() const { return int(levels_.size()); }

 private:
  struct Level {
    int nx = 0, ny = 0, nz = 0;
    double hx = 0, hy = 0, hz = 0;
    bool coarsened[3] = {false, false, false};  // relative to the finer level
    ScalarField wx, wy, wz;  // β/h² on faces (0 on boundary faces)
    ScalarField diag;        // Σ of the cell's face weights (+ 2 w on a Dirichlet top face)
    ScalarField inv_diag;    // 1/diag (0 where diag is 0)
    ScalarField x, b, r;
  };
  static bool worth_threads(const Level& l);
  void build_hierarchy(const Grid& grid);
  void restrict_coefficients(const Level& fine, Level& coarse) const;
  void smooth(Level& l, int sweeps, bool red_first) const;
  void residual(Level& l) const;
  void restrict_residual(const Level& fine, Level& coarse) const;
  void prolong_add(const Level& coarse, Level& fine) const;
  void vcycle(size_t level);
  void apply(const Level& l, const ScalarField& x, ScalarField& out) const;  // out = A x, A = −∇·β∇

  std::vector<Level> levels_;
  ScalarField cg_r_, cg_z_, cg_d_, cg_q_;  // conjugate-gradient work vectors, kept between solves
  bool open_top_ = true;
  std::array<int, 3> shape_{0, 0, 0};
  double spacing_[3] = {0, 0, 0};
};

}  // namespace cohesim
