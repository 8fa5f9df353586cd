// The pressure equation of the projection: ∇·(β ∇p) = f on the cells of the grid, with β ≥ 0 on the faces,
// no flux through walls (β = 0 on wall faces) and, when the top is open, p = 0 on the top face (the liquid
// surface at atmospheric pressure; p is the dynamic pressure).
//
// Conjugate gradients in double precision, preconditioned by one geometric multigrid V-cycle in single
// precision (the V-cycle is memory-bound: floats halve its traffic, and a preconditioner need not be exact):
// cell-centred coarsening by two along every axis of three cells or more (an odd count leaves the last
// coarse cell one child; spacings kept within a factor of two of each other), face-averaged coefficients,
// linear prolongation and its transpose as restriction (both separable, axis by axis), three red-black
// Gauss–Seidel sweeps before and after (the post-sweeps in reverse colour order, so the preconditioner is
// symmetric), many sweeps on the coarsest grid. Three rather than two: in the paper's case a V-cycle then
// cuts the residual about 12-fold instead of 6-fold, enough for the tolerance in one CG iteration rather
// than two, which outweighs the extra sweeps. A closed box (no open top) is singular: the right-hand side's mean is
// removed and p is returned with zero mean.
//
// Threading: every kernel is an OpenMP loop over z-planes (one thread on small levels); call it from
// outside a parallel region.
//
// Given the value β takes away from the particles (uniform_beta), the rows of finest cells whose faces all
// hold it read their coefficients from one cached row per kind of row (at a wall, under the surface, ...),
// copied from such a row of the stored operator: the same numbers, without the traffic of the
// coefficient arrays.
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
  // `open_top`, the top faces' β couples p to the zero pressure of the surface. `changed`: the cells
  // whose faces' β can differ from the last call (the operator is refreshed there only; everything on
  // the first call or a new grid).
  // `uniform_beta` > 0: every face of a cell outside `variable` (and the surface's face above it) holds
  // this β, and those cells' rows are applied from cached rows.
  void set_coefficients(const Grid& grid, const ScalarField& beta_x, const ScalarField& beta_y,
                        const ScalarField& beta_z, bool open_top, const CellBox& changed, double uniform_beta = 0.0,
                        const CellBox& variable = {});
  void set_coefficients(const Grid& grid, const ScalarField& beta_x, const ScalarField& beta_y,
                        const ScalarField& beta_z, bool open_top) {
    set_coefficients(grid, beta_x, beta_y, beta_z, open_top, CellBox::everything(grid));
  }

  // Solves to residual_rms ≤ tolerance (in the units of f), starting from p (a cell field with 1 ghost).
  PressureSolveStats solve(ScalarField& p, const ScalarField& f, double tolerance, int max_iterations = 200);

  // (∇·(β∇p))_c for the current coefficients, written into out (cell field).
  void apply_laplacian(const ScalarField& p, ScalarField& out) const;

  int levels() const { return int(levels_.size()); }

 private:
  using FloatField = Field<float>;
  // The operator A = −∇·β∇ on one grid: face weights β/h² (0 on boundary faces) and the diagonal (their
  // sum, + 2 w on a Dirichlet top face).
  template <class T>
  struct Operator {
    Field<T> wx, wy, wz, diag;
  };
  // One row of cells (·, j, k) of an operator: the weights of its x-faces (nx + 1), of its low and high y-
  // and z-faces, its diagonal and (float operators) the diagonal's inverse.
  template <class T>
  struct Row {
    const T *wx, *wy0, *wy1, *wz0, *wz1, *diag, *inv_diag;
  };
  // The rows of one kind of uniform row: a wall at j = 0 and/or j = ny − 1, at k = 0 and/or k = nz − 1.
  struct UniformRows {
    bool ready = false;
    std::vector<float> wx, wy0, wy1, wz0, wz1, diag, inv_diag;
    std::vector<double> dwx, dwy0, dwy1, dwz0, dwz1, ddiag;
  };
  // A level's arrays hold rows along x. On a split level (the finest) each row of cells stores its even-i
  // cells first, then its odd-i cells: a row's cells of one colour of the red-black ordering lie together,
  // so a half-sweep computes only the cells it updates. A row of x-faces stores its even faces, then its
  // odd ones (even cell 2m: faces 2m and 2m + 1, neighbours 2m − 1 and 2m + 1, all of the other half).
  struct Level {
    int nx = 0, ny = 0, nz = 0;
    double hx = 0, hy = 0, hz = 0;
    bool coarsened[3] = {false, false, false};  // relative to the finer level
    bool split = false;
    int cell(int i) const { return split ? ((i & 1) ? (nx + 1) / 2 + (i >> 1) : i >> 1) : i; }  // position in row
    int face(int i) const { return split ? ((i & 1) ? nx / 2 + 1 + (i >> 1) : i >> 1) : i; }    // x-face i's
    Operator<float> op;
    FloatField inv_diag, x, b, r;
    std::vector<float> top;  // β/h² of the top faces, nx·ny (0 when closed)
  };
  static bool worth_threads(const Level& l);
  int row_kind(int j, int k) const {
    return int(j == 0) | int(j == levels_[0].ny - 1) << 1 | int(k == 0) << 2 | int(k == levels_[0].nz - 1) << 3;
  }
  bool uniform_row(int j, int k) const {
    return uniform_beta_ > 0.0 && !variable_.meets_row(j, k) && uniform_[row_kind(j, k)].ready;
  }
  // The rows whose coefficients are read from the stored operator rather than a cached row: they cost the
  // kernels about twice the traffic (empty: every row alike).
  CellBox heavy_rows(const Level& l) const {
    return (&l == &levels_[0] && uniform_beta_ > 0.0) ? variable_ : CellBox{};
  }
  // A float operator's row (the cached one if uniform).
  Row<float> row(const Level& l, int j, int k) const {
    if (&l == &levels_[0] && uniform_row(j, k)) {
      const UniformRows& u = uniform_[row_kind(j, k)];
      return {u.wx.data(), u.wy0.data(), u.wy1.data(), u.wz0.data(), u.wz1.data(), u.diag.data(), u.inv_diag.data()};
    }
    return {&l.op.wx(0, j, k),     &l.op.wy(0, j, k),   &l.op.wy(0, j + 1, k), &l.op.wz(0, j, k),
            &l.op.wz(0, j, k + 1), &l.op.diag(0, j, k), &l.inv_diag(0, j, k)};
  }
  // The finest double operator's row.
  Row<double> fine_row(int j, int k) const {
    if (uniform_row(j, k)) {
      const UniformRows& u = uniform_[row_kind(j, k)];
      return {u.dwx.data(), u.dwy0.data(), u.dwy1.data(), u.dwz0.data(), u.dwz1.data(), u.ddiag.data(), nullptr};
    }
    return {&fine_.wx(0, j, k),
            &fine_.wy(0, j, k),
            &fine_.wy(0, j + 1, k),
            &fine_.wz(0, j, k),
            &fine_.wz(0, j, k + 1),
            &fine_.diag(0, j, k),
            nullptr};
  }
  void cache_uniform_rows();  // the cached rows of the kinds that lack them
  void build_hierarchy(const Grid& grid);
  // The faces of the cells of `region` (coarse cells) from the finer level's.
  void restrict_coefficients(const Level& fine, Level& coarse, const CellBox& region) const;
  // Diagonal and its inverse from the weights and the top, on the cells of `region`.
  void finish_level(Level& l, const CellBox& region) const;
  void smooth(Level& l, int sweeps, bool red_first) const;
  void smooth_split(Level& l, int sweeps, bool red_first) const;
  void residual(Level& l) const;  // r = b − A x
  void restrict_residual(const Level& fine, Level& coarse, size_t coarse_level) const;
  void prolong_add(const Level& coarse, Level& fine) const;
  void vcycle(size_t level);
  void apply_fine(const ScalarField& x, ScalarField& out) const;  // out = A x on the finest grid, in double

  std::vector<Level> levels_;
  Operator<double> fine_;  // the finest operator in double precision, for the CG iteration itself
  bool open_top_ = true;
  std::array<int, 3> shape_{0, 0, 0};
  double spacing_[3] = {0, 0, 0};
  double uniform_beta_ = 0.0;  // 0: no uniform rows
  CellBox variable_;           // the finest cells whose rows are not uniform
  UniformRows uniform_[16];    // by row_kind()
  // Restriction taps: for each coarse index along an axis, the fine indices that feed it and their weights.
  struct Taps {
    int count = 0, fine[4] = {0, 0, 0, 0};
    double weight[4] = {0, 0, 0, 0};
  };
  std::vector<std::vector<Taps>> taps_[3];  // [axis][coarse level − 1][coarse index]
  ScalarField cg_r_, cg_z_, cg_d_,
      cg_q_;                 // conjugate-gradient work vectors, kept between solves (z: closed boxes only)
  FloatField cg_b_, cg_x_;   // the V-cycle's right-hand side and answer on the finest grid, in natural order
  void precondition_fine();  // cg_x_ = M⁻¹ cg_b_: one V-cycle
};

}  // namespace cohesim
