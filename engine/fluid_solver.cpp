#include "engine/fluid_solver.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <vector>

#include "engine/balanced_rows.hpp"
#include "engine/binary_io.hpp"
#include "engine/errors.hpp"
#include "engine/stress_dev2.hpp"

namespace cohesim {
namespace {

constexpr int kGhost = 2;  // velocity ghost layers: the MUSCL stencil reaches two faces out

// a ∂φ/∂s at point 0 of a line of values φ(−2 … 2): third-order upwind-biased differences,
//   a ≥ 0: (2φ₁ + 3φ₀ − 6φ₋₁ + φ₋₂) / 6h,    a < 0: (−φ₂ + 6φ₁ − 3φ₀ − 2φ₋₁) / 6h,
// whose leading error is a fourth-derivative dissipation: stable with Adams–Bashforth at the small CFL
// numbers of these flows, and no limiter to clip smooth extrema.
inline double advect(double m2, double m1, double c0, double p1, double p2, double a, double inv_h) {
  const double up = 2.0 * p1 + 3.0 * c0 - 6.0 * m1 + m2;
  const double down = -p2 + 6.0 * p1 - 3.0 * c0 - 2.0 * m1;
  return a * (a >= 0.0 ? up : down) * inv_h * (1.0 / 6.0);
}

// Runs op(i, j, k) over a box of indices, z-planes in parallel.
template <class Op>
void for_box(int i0, int i1, int j0, int j1, int k0, int k1, Op&& op) {
#pragma omp parallel for schedule(static)
  for (int k = k0; k < k1; ++k)
    for (int j = j0; j < j1; ++j)
      for (int i = i0; i < i1; ++i) op(i, j, k);
}

// The smallest box holding the cells (or faces) of `region` where hit(i, j, k) holds; each row is read from
// both ends up to its first and last hit, the planes in parallel (min and max do not depend on the order).
template <class Pred>
CellBox bounding_box(const CellBox& region, Pred&& hit) {
  CellBox found;
  if (region.empty()) return found;
  std::vector<CellBox> per_plane(static_cast<size_t>(region.hi[2] - region.lo[2]));
#pragma omp parallel for schedule(static)
  for (int k = region.lo[2]; k < region.hi[2]; ++k) {
    CellBox b;
    for (int j = region.lo[1]; j < region.hi[1]; ++j) {
      int lo = region.lo[0], hi = region.hi[0] - 1;
      while (lo <= hi && !hit(lo, j, k)) ++lo;
      if (lo > hi) continue;
      while (!hit(hi, j, k)) --hi;
      b = b.united({{lo, j, k}, {hi + 1, j + 1, k + 1}});
    }
    per_plane[size_t(k - region.lo[2])] = b;
  }
  for (const CellBox& b : per_plane) found = found.united(b);
  return found;
}

bool holds(const CellBox& outer, const CellBox& inner) {
  if (inner.empty()) return true;
  for (size_t a = 0; a < 3; ++a)
    if (inner.lo[a] < outer.lo[a] || inner.hi[a] > outer.hi[a]) return false;
  return !outer.empty();
}

// The part of a box inside the index range [0, n).
CellBox clipped(const CellBox& b, const std::array<int, 3>& n) {
  CellBox c;
  for (size_t a = 0; a < 3; ++a) c.lo[a] = std::max(0, b.lo[a]), c.hi[a] = std::min(n[a], b.hi[a]);
  return c;
}

}  // namespace

FluidSolver::FluidSolver(const Grid& grid, const FluidSettings& settings) : grid_(grid), settings_(settings) {
  for (int c = 0; c < 3; ++c) {
    vel_[c] = ScalarField(grid.extent(c), kGhost);
    explicit_prev_[c] = ScalarField(grid.extent(c), 0);
    k_[c] = ScalarField(grid.extent(c), 0);
    ks_[c] = ScalarField(grid.extent(c), 0);
    hat_[c] = ScalarField(grid.extent(c), 0);
    if (settings.dev2_stress) dev2_[c] = ScalarField(grid.extent(c), 0);
    if (settings.time_scheme == TimeScheme::ImplicitEuler) iterate_[c] = ScalarField(grid.extent(c), kGhost);
    beta_[c] = ScalarField(grid.extent(c), 0);
    epsf_[c] = ScalarField(grid.extent(c), 0, 1.0);
  }
  p_ = ScalarField(grid.extent(-1), 1);
  eps_ = ScalarField(grid.extent(-1), 1, 1.0);
  deps_dt_ = ScalarField(grid.extent(-1), 0);
  rhs_ = ScalarField(grid.extent(-1), 0);
  changed_ = CellBox::everything(grid);
}

void FluidSolver::set_void_fraction(const ScalarField& eps, double dt_since_previous, const CellBox& changed) {
  const Grid& g = grid_;
  const CellBox& b = changed;
  if (b.empty()) return;
  mark_changed(b);
  // The update, and the box of its cells where ε ≠ 1 or ∂ε/∂t ≠ 0 (each row's first and last such cell).
  std::vector<CellBox> per_plane(static_cast<size_t>(b.hi[2] - b.lo[2]));
#pragma omp parallel for schedule(static)
  for (int k = b.lo[2]; k < b.hi[2]; ++k) {
    CellBox found;
    for (int j = b.lo[1]; j < b.hi[1]; ++j) {
      const double* in = &eps(0, j, k);
      double* e = &eps_(0, j, k);
      double* de = &deps_dt_(0, j, k);
      int first = b.hi[0], last = b.lo[0] - 1;
      for (int i = b.lo[0]; i < b.hi[0]; ++i) {
        de[i] = dt_since_previous > 0.0 ? (in[i] - e[i]) / dt_since_previous : 0.0;
        e[i] = in[i];
        const bool hit = e[i] != 1.0 || de[i] != 0.0;
        first = hit ? std::min(first, i) : first;
        last = hit ? i : last;
      }
      if (first <= last) found = found.united({{first, j, k}, {last + 1, j + 1, k + 1}});
    }
    per_plane[size_t(k - b.lo[2])] = found;
  }
  CellBox box;
  for (const CellBox& f : per_plane) box = box.united(f);
    // Zero-gradient ghosts (the x ghosts first: the y and z ones copy them at the edges).
#pragma omp parallel
  {
#pragma omp for schedule(static)
    for (int k = 0; k < g.nz; ++k) {
      for (int j = 0; j < g.ny; ++j) eps_(-1, j, k) = eps_(0, j, k), eps_(g.nx, j, k) = eps_(g.nx - 1, j, k);
      for (int i = -1; i <= g.nx; ++i) eps_(i, -1, k) = eps_(i, 0, k), eps_(i, g.ny, k) = eps_(i, g.ny - 1, k);
    }
#pragma omp for schedule(static)
    for (int j = -1; j <= g.ny; ++j)
      for (int i = -1; i <= g.nx; ++i) eps_(i, j, -1) = eps_(i, j, 0), eps_(i, j, g.nz) = eps_(i, j, g.nz - 1);
  }
  // Cells outside b kept their ε and ∂ε/∂t, which were uniform outside the last box: read that box again
  // only where it reaches beyond b.
  if (!holds(b, eps_box_))
    box = box.united(bounding_box(eps_box_, [&](int i, int j, int k) {
      return !b.contains(i, j, k) && (eps_(i, j, k) != 1.0 || deps_dt_(i, j, k) != 0.0);
    }));
  eps_box_ = box;
  // The faces of the changed cells (one more along each face's normal).
  for (int c = 0; c < 3; ++c) {
    const auto n = epsf_[c].extent();
    int hi[3] = {b.hi[0], b.hi[1], b.hi[2]};
    hi[c] = std::min(n[c], hi[c] + 1);
    for_box(b.lo[0], hi[0], b.lo[1], hi[1], b.lo[2], hi[2],
            [&](int i, int j, int k) { epsf_[c](i, j, k) = face_void_fraction(c, i, j, k); });
  }
}

void FluidSolver::set_void_fraction(const ScalarField& eps, double dt_since_previous) {
  set_void_fraction(eps, dt_since_previous, CellBox::everything(grid_));
}

// Ghost faces of each velocity component. Normal to a wall the component vanishes on the wall and is
// mirrored oddly; tangential to a wall it is mirrored oddly about the wall (no slip) or evenly (free slip).
// At an open top the velocity has zero gradient.
void FluidSolver::apply_velocity_boundaries(ScalarField (&fields)[3]) const {
  const bool open = settings_.open_top;
  const double tangential = settings_.free_slip ? 1.0 : -1.0;
  for (int c = 0; c < 3; ++c) {
    ScalarField& f = fields[c];
    const auto n = f.extent();
    for (int a = 0; a < 3; ++a) {
      const bool normal = a == c;
      const int na = n[a];
      const int b = (a + 1) % 3, d = (a + 2) % 3;
#pragma omp parallel for schedule(static) collapse(2)
      for (int kb = 0; kb < n[b]; ++kb)
        for (int kd = 0; kd < n[d]; ++kd) {
          auto at = [&](int ia) -> double& {
            int idx[3];
            idx[a] = ia, idx[b] = kb, idx[d] = kd;
            return f(idx[0], idx[1], idx[2]);
          };
          const bool open_high = open && a == 2;
          if (normal) {
            at(0) = 0.0;
            if (!open_high) at(na - 1) = 0.0;
            for (int m = 1; m <= kGhost; ++m) {
              at(-m) = -at(m);
              at(na - 1 + m) = open_high ? at(na - 1) : -at(na - 1 - m);
            }
          } else {
            for (int m = 1; m <= kGhost; ++m) {
              at(-m) = tangential * at(m - 1);
              at(na - 1 + m) = open_high ? at(na - 1) : tangential * at(na - m);
            }
          }
        }
    }
  }
}

double FluidSolver::face_void_fraction(int c, int i, int j, int k) const {
  const int di = c == 0, dj = c == 1, dk = c == 2;
  return 0.5 * (eps_(i, j, k) + eps_(i - di, j - dj, k - dk));
}

CellBox FluidSolver::faces_reached(int c, int grow) const {
  const auto n = grid_.extent(c);
  CellBox r;
  if (!eps_box_.empty()) {
    for (size_t a = 0; a < 3; ++a) {
      const bool along = int(a) == c;  // face f of c lies between cells f − 1 and f
      r.lo[a] = eps_box_.lo[a] - (along ? 0 : grow);
      r.hi[a] = eps_box_.hi[a] + (along ? 1 : grow);
    }
    r = clipped(r, n);
  }
  return r.united(drag_box_[c]);
}

CellBox FluidSolver::cells_with_particle_faces() const {
  CellBox cells = eps_box_.grown(1, grid_);
  for (int c = 0; c < 3; ++c) {
    if (drag_box_[c].empty()) continue;
    CellBox b = drag_box_[c];  // face f of c lies between cells f − 1 and f
    b.lo[size_t(c)] -= 1;
    cells = cells.united(clipped(b, grid_.extent(-1)));
  }
  return cells;
}

void FluidSolver::find_drag_faces() {
  for (int c = 0; c < 3; ++c) {
    const CellBox region = clipped(drag_named_[c].united(drag_box_[c]), grid_.extent(c));
    const ScalarField &kf = k_[c], &ks = ks_[c];
    drag_box_[c] = bounding_box(region, [&](int i, int j, int k) { return kf(i, j, k) != 0.0 || ks(i, j, k) != 0.0; });
    drag_named_[c] = CellBox{};
  }
}

// The predictor for component C on its interior faces, in one pass:
//   E = −(u·∇)φ + ν∇²φ + ν(∇ε·∇φ)/ε + body acceleration       (the explicit terms at time n)
//   û = (φ + Δt(3E − E_prev)/2 + ΔtK u_s/(ρε)) / a,  a = 1 + ΔtK/(ρε),   β = εΔt/(ρa)
// Rows along x are contiguous in every field, so the inner loop runs on raw pointers with constant strides.
template <int C>
void FluidSolver::predict(double dt) {
  constexpr int D1 = (C + 1) % 3, D2 = (C + 2) % 3;
  const Grid& g = grid_;
  const ScalarField& phi = vel_[C];
  const ScalarField& q1 = vel_[D1];
  const ScalarField& q2 = vel_[D2];
  const auto n = phi.extent();
  const double rho = settings_.density, nu = settings_.viscosity / settings_.density;
  const double inv_h[3] = {1 / g.dx, 1 / g.dy, 1 / g.dz};
  const double body = C == 0   ? settings_.body_acceleration.x
                      : C == 1 ? settings_.body_acceleration.y
                               : settings_.body_acceleration.z;
  const double ab_new = has_prev_ ? 1.5 : 1.0, ab_old = has_prev_ ? 0.5 : 0.0;
  auto strides = [](const ScalarField& f) { return std::array<ptrdiff_t, 3>{1, f.stride_y(), f.stride_z()}; };
  const auto sp = strides(phi), s1 = strides(q1), s2 = strides(q2), se = strides(eps_);
  int lo[3] = {0, 0, 0}, hi[3] = {n[0], n[1], n[2]};
  lo[C] = 1;
  hi[C] = n[C] - ((C == 2 && settings_.open_top) ? 0 : 1);

  // Rows of faces whose terms read no cell with ε ≠ 1 and no face with K ≠ 0 take the path with ε = 1 and
  // K = 0 (no ε gradient, a = 1): the same numbers, without reading ε, K or K u_s. β changes only on the
  // faces of the cells where ε or K changed (changed_): only there is it written on such rows.
  const CellBox reached = faces_reached(C, 1);
  CellBox refresh = changed_;
  if (!refresh.empty()) refresh.hi[C] += 1;
  const double uniform_beta = 1.0 * dt / rho * 1.0;  // β = εΔt/(ρa) at ε = 1, a = 1

  // (rows that meet the particles read about twice the bytes)
#pragma omp parallel
  for_balanced_rows(lo[1], hi[1], lo[2], hi[2], reached, 2, [&](int j, int k) {
    const double* p = &phi(lo[0], j, k);
    const double* r1 = &q1(lo[0], j, k);  // this face's index in the other components' index spaces
    const double* r2 = &q2(lo[0], j, k);
    const double* e = &eps_(lo[0], j, k);
    const size_t f0 = hat_[C].index(lo[0], j, k);  // ghost-free face arrays share one layout
    double* __restrict hat = hat_[C].data() + f0;
    double* __restrict prev = explicit_prev_[C].data() + f0;
    double* __restrict beta = beta_[C].data() + f0;
    const bool fresh_beta = refresh.meets_row(j, k);
    const double* kd = k_[C].data() + f0;
    const double* ks = ks_[C].data() + f0;
    const double* ef = epsf_[C].data() + f0;
    const double* dv = settings_.dev2_stress ? dev2_[C].data() + f0 : nullptr;
    const int len = hi[0] - lo[0];
    auto row = [&]<bool Uniform, bool Dev2 = false>() {
#pragma GCC ivdep
      for (int i = 0; i < len; ++i) {
        const double* u = p + i;
        const double* v1 = r1 + i;
        const double* v2 = r2 + i;
        // The advecting velocity: this component, and the mean of the four faces of each other one.
        const double a[3] = {u[0], 0.25 * (v1[-s1[C]] + v1[0] + v1[-s1[C] + s1[D1]] + v1[s1[D1]]),
                             0.25 * (v2[-s2[C]] + v2[0] + v2[-s2[C] + s2[D2]] + v2[s2[D2]])};
        const int axis[3] = {C, D1, D2};
        double adv = 0.0, lap = 0.0, grad = 0.0;
        for (int m = 0; m < 3; ++m) {
          const int d = axis[m];
          const ptrdiff_t s = sp[d];
          adv += advect(u[-2 * s], u[-s], u[0], u[s], u[2 * s], a[m], inv_h[d]);
          lap += (u[s] - 2.0 * u[0] + u[-s]) * (inv_h[d] * inv_h[d]);
          if constexpr (!Uniform) {
            const double* e0 = e + i;       // the cell above this face along C
            const double* e1 = e0 - se[C];  // and the one below
            const double de = d == C ? (e0[0] - e1[0]) * inv_h[d]
                                     : 0.25 * inv_h[d] * (e0[se[d]] - e0[-se[d]] + e1[se[d]] - e1[-se[d]]);
            grad += de * (u[s] - u[-s]) * (0.5 * inv_h[d]);
          }
        }
        if constexpr (Uniform) {
          const double explicit_now = -adv + nu * lap + body;
          const double combined = ab_new * explicit_now - ab_old * prev[i];
          prev[i] = explicit_now;
          hat[i] = u[0] + dt * combined;
        } else {
          const double eps_f = ef[i];
          double explicit_now = -adv + nu * (lap + grad / eps_f) + body;
          if constexpr (Dev2) explicit_now += dv[i];
          const double combined = ab_new * explicit_now - ab_old * prev[i];
          prev[i] = explicit_now;
          const double drag = dt / (rho * eps_f);
          const double gain = 1.0 / (1.0 + drag * kd[i]);
          hat[i] = (u[0] + dt * combined + drag * ks[i]) * gain;
          beta[i] = eps_f * dt / rho * gain;
        }
      }
    };
    if (reached.meets_row(j, k)) {
      if (dv)
        row.template operator()<false, true>();
      else
        row.template operator()<false>();
    } else {
      row.template operator()<true>();
      if (fresh_beta) std::fill(beta, beta + len, uniform_beta);
    }
  });
}

FluidStepStats FluidSolver::step(double dt) {
  const Grid& g = grid_;
  using Clock = std::chrono::steady_clock;
  auto lap = [last = Clock::now()](double& into) mutable {
    const auto now = Clock::now();
    into += std::chrono::duration<double>(now - last).count();
    last = now;
  };
  if (!ghosts_valid_) apply_velocity_boundaries();
  find_drag_faces();
  // β = εΔt/(ρa) changes where ε or K did (or everywhere with a new Δt).
  if (dt != last_dt_) changed_ = CellBox::everything(g);
  if (settings_.dev2_stress) {
    // ν S_C on the faces whose stencils read a cell where ε ≠ 1 (elsewhere it is ⅓ν∂(∇·u), zero to the
    // projection's tolerance), from the velocity at the start of the step.
    const double nu = settings_.viscosity / settings_.density;
    for (int c = 0; c < 3; ++c) {
      const CellBox r = faces_reached(c, 1);
      ScalarField& out = dev2_[c];
      std::fill(out.storage().begin(), out.storage().end(), 0.0);
      const auto n = out.extent();
      const int lo_c = 1, hi_c = n[c] - ((c == 2 && settings_.open_top) ? 0 : 1);
#pragma omp parallel for schedule(static) collapse(2)
      for (int k = std::max(r.lo[2], 0); k < std::min(r.hi[2], n[2]); ++k)
        for (int j = std::max(r.lo[1], 0); j < std::min(r.hi[1], n[1]); ++j)
          for (int i = std::max(r.lo[0], 0); i < std::min(r.hi[0], n[0]); ++i) {
            const int idx[3] = {i, j, k};
            if (idx[c] < lo_c || idx[c] >= hi_c) continue;
            out(i, j, k) = nu * dev2_stress(g, vel_, eps_, epsf_[c](i, j, k), c, i, j, k);
          }
    }
  }
  if (settings_.reference_predictor || settings_.time_scheme != TimeScheme::AdamsBashforth2 ||
      settings_.convection != Convection::Upwind3) {
    predict_reference(dt);
  } else {
    predict<0>(dt);
    predict<1>(dt);
    predict<2>(dt);
  }
  has_prev_ = true;
  lap(times_.predict);

  // The projection: ∇·(β∇p) = ∇·(ε û) + ∂ε/∂t.
  divergence(hat_, rhs_);
  lap(times_.divergence);
  const double uniform_beta = 1.0 * dt / settings_.density * 1.0;  // β at ε = 1, K = 0 (predict())
  pressure_.set_coefficients(g, beta_[0], beta_[1], beta_[2], settings_.open_top, changed_, uniform_beta,
                             cells_with_particle_faces());
  changed_ = CellBox{}, last_dt_ = dt;
  lap(times_.pressure_operator);
  // Start from the last pressure. (Extrapolating it in time, 2pⁿ − pⁿ⁻¹, lets errors below the tolerance
  // grow step after step when no iteration is needed: the last solution is the stable guess.)
  const PressureSolveStats ps = pressure_.solve(p_, rhs_, settings_.divergence_tolerance);
  lap(times_.pressure_solve);

  // Corrector: u = û − (β/ε) ∂p/∂x (= Δt/(ρa) ∂p/∂x). Above an open top p = 0: the ghost is −p.
  if (settings_.open_top)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) p_(i, j, g.nz) = -p_(i, j, g.nz - 1);
  // Where ε = 1 and K = 0, β/ε is Δt/ρ (as β = εΔt/(ρa) computes it: a = 1).
  const double uniform_gain = 1.0 * dt / settings_.density * 1.0 / 1.0;
  for (int c = 0; c < 3; ++c) {
    const auto n = vel_[c].extent();
    const double inv_h = 1.0 / g.spacing(c);
    const ptrdiff_t sc = c == 0 ? 1 : c == 1 ? p_.stride_y() : p_.stride_z();
    const CellBox reached = faces_reached(c, 0);
#pragma omp parallel for schedule(static) collapse(2)
    for (int k = 0; k < n[2]; ++k)
      for (int j = 0; j < n[1]; ++j) {
        const size_t f0 = hat_[c].index(0, j, k);
        const double* __restrict hat = hat_[c].data() + f0;
        const double* __restrict beta = beta_[c].data() + f0;
        const double* __restrict ef = epsf_[c].data() + f0;
        const double* pp = &p_(0, j, k);
        double* u = &vel_[c](0, j, k);
        if (reached.meets_row(j, k))
          for (int i = 0; i < n[0]; ++i) u[i] = hat[i] - beta[i] / ef[i] * (pp[i] - pp[i - sc]) * inv_h;
        else
          for (int i = 0; i < n[0]; ++i) u[i] = hat[i] - uniform_gain * (pp[i] - pp[i - sc]) * inv_h;
      }
  }
  apply_velocity_boundaries();
  ghosts_valid_ = true;
  lap(times_.correct);
  // ∇·(εu) + ∂ε/∂t of the corrected velocity is the pressure equation's residual, to round-off.
  last_divergence_ = ps.residual_rms;
  return {ps.iterations, last_divergence_};
}

// (∇·(ε f))_c + ∂ε/∂t on cells, for face fields f[0..2] (velocities or predictors). Rows of cells whose faces
// all have ε = 1 and whose ∂ε/∂t is 0 read neither.
void FluidSolver::divergence(const ScalarField* f, ScalarField& out) const {
  const Grid& g = grid_;
  const double ix = 1 / g.dx, iy = 1 / g.dy, iz = 1 / g.dz;
  const CellBox reached = eps_box_.grown(1, g);
#pragma omp parallel
  for_balanced_rows(0, g.ny, 0, g.nz, reached, 2, [&](int j, int k) {
    const double *u = &f[0](0, j, k), *v0 = &f[1](0, j, k), *v1 = &f[1](0, j + 1, k);
    const double *w0 = &f[2](0, j, k), *w1 = &f[2](0, j, k + 1);
    double* o = &out(0, j, k);
    if (reached.meets_row(j, k)) {
      const double *eu = &epsf_[0](0, j, k), *ev0 = &epsf_[1](0, j, k), *ev1 = &epsf_[1](0, j + 1, k);
      const double *ew0 = &epsf_[2](0, j, k), *ew1 = &epsf_[2](0, j, k + 1), *de = &deps_dt_(0, j, k);
      for (int i = 0; i < g.nx; ++i)
        o[i] = (eu[i + 1] * u[i + 1] - eu[i] * u[i]) * ix + (ev1[i] * v1[i] - ev0[i] * v0[i]) * iy +
               (ew1[i] * w1[i] - ew0[i] * w0[i]) * iz + de[i];
    } else {
      for (int i = 0; i < g.nx; ++i) o[i] = (u[i + 1] - u[i]) * ix + (v1[i] - v0[i]) * iy + (w1[i] - w0[i]) * iz;
    }
  });
}

FluidSolver::Divergence FluidSolver::measure_divergence() const {
  ScalarField r(grid_.extent(-1), 0);
  divergence(vel_, r);
  double s = 0.0, a = 0.0;
  for (int k = 0; k < grid_.nz; ++k)
    for (int j = 0; j < grid_.ny; ++j)
      for (int i = 0; i < grid_.nx; ++i) s += r(i, j, k) * r(i, j, k), a += std::fabs(r(i, j, k));
  return {std::sqrt(s / double(grid_.cells())), a / double(grid_.cells())};
}

Vec3 FluidSolver::cell_velocity(int i, int j, int k) const {
  return {0.5 * (vel_[0](i, j, k) + vel_[0](i + 1, j, k)), 0.5 * (vel_[1](i, j, k) + vel_[1](i, j + 1, k)),
          0.5 * (vel_[2](i, j, k) + vel_[2](i, j, k + 1))};
}

double FluidSolver::kinetic_energy() const {
  double e = 0.0;
  for (int k = 0; k < grid_.nz; ++k)
    for (int j = 0; j < grid_.ny; ++j)
      for (int i = 0; i < grid_.nx; ++i) {
        const Vec3 u = cell_velocity(i, j, k);
        e += 0.5 * settings_.density * eps_(i, j, k) * dot(u, u);
      }
  return e * grid_.cell_volume();
}

double FluidSolver::max_speed() const { return survey(0.0).max_speed; }

// Row by row: the row's largest |u|², CFL sum and whether any cell is not finite, in loops that vectorise;
// the cell itself is looked for only in the row that holds the answer (the first such row in storage order).
FluidSolver::Survey FluidSolver::survey(double dt) const {
  const Grid& g = grid_;
  const double ix = 1.0 / g.dx, iy = 1.0 / g.dy, iz = 1.0 / g.dz;
  struct Best {
    double s2 = 0.0, cfl = 0.0;
    long long fast_row = -1, bad_row = std::numeric_limits<long long>::max();
  };
  Best all;
#pragma omp parallel
  {
    Best mine;
#pragma omp for schedule(static) collapse(2) nowait
    for (int k = 0; k < g.nz; ++k)
      for (int j = 0; j < g.ny; ++j) {
        const double *u = &vel_[0](0, j, k), *v0 = &vel_[1](0, j, k), *v1 = &vel_[1](0, j + 1, k);
        const double *w0 = &vel_[2](0, j, k), *w1 = &vel_[2](0, j, k + 1), *p = &p_(0, j, k);
        double s2_max = 0.0, c_max = 0.0;
        bool bad = false;
        for (int i = 0; i < g.nx; ++i) {
          const double ux = 0.5 * (u[i] + u[i + 1]), uy = 0.5 * (v0[i] + v1[i]), uz = 0.5 * (w0[i] + w1[i]);
          const double s2 = ux * ux + uy * uy + uz * uz, t = s2 + p[i];
          bad |= !(t - t == 0.0);  // NaN or ±inf
          s2_max = std::max(s2_max, s2);
          c_max = std::max(c_max, std::fabs(ux) * ix + std::fabs(uy) * iy + std::fabs(uz) * iz);
        }
        const long long row = static_cast<long long>(k) * g.ny + j;
        if (bad) {
          mine.bad_row = std::min(mine.bad_row, row);
          continue;
        }
        if (s2_max > mine.s2) mine.s2 = s2_max, mine.fast_row = row;
        mine.cfl = std::max(mine.cfl, c_max);
      }
#pragma omp critical
    {
      if (mine.s2 > all.s2 || (mine.s2 == all.s2 && mine.fast_row >= 0 && mine.fast_row < all.fast_row))
        all.s2 = mine.s2, all.fast_row = mine.fast_row;
      all.cfl = std::max(all.cfl, mine.cfl);
      all.bad_row = std::min(all.bad_row, mine.bad_row);
    }
  }
  Survey out;
  out.max_speed = std::sqrt(all.s2);
  out.cfl = all.cfl * dt;
  auto cell_of = [&](long long row, auto&& is_it) {  // the first cell of the row that is_it
    const int j = int(row % g.ny), k = int(row / g.ny);
    for (int i = 0; i < g.nx; ++i)
      if (is_it(i, j, k)) return std::array<int, 3>{i, j, k};
    return std::array<int, 3>{0, j, k};
  };
  if (all.fast_row >= 0)
    out.fastest = cell_of(all.fast_row, [&](int i, int j, int k) {
      const Vec3 u = cell_velocity(i, j, k);
      return dot(u, u) == all.s2;
    });
  if (all.bad_row != std::numeric_limits<long long>::max())
    out.non_finite = cell_of(all.bad_row, [&](int i, int j, int k) {
      const Vec3 u = cell_velocity(i, j, k);
      return !std::isfinite(dot(u, u) + p_(i, j, k));
    });
  return out;
}

FluidSolver::Survey FluidSolver::check_health(double max_allowed_speed, double dt) const {
  const Survey s = survey(dt);
  const bool finite = s.non_finite[0] < 0;
  if (finite && s.max_speed <= max_allowed_speed) return s;
  const auto [i, j, k] = finite ? s.fastest : s.non_finite;
  const Vec3 u = cell_velocity(i, j, k);
  char msg[200];
  std::snprintf(msg, sizeof msg, "liquid blow-up in cell (%d, %d, %d): |u| = %.3g m/s, p = %.3g Pa", i, j, k, norm(u),
                p_(i, j, k));
  throw SimulationError(msg);
}

void FluidSolver::save(BinaryWriter& out) const {
  for (int c = 0; c < 3; ++c) out.array(vel_[c].storage()), out.array(explicit_prev_[c].storage());
  out.array(p_.storage()), out.array(eps_.storage()), out.array(deps_dt_.storage());
  out.scalar<uint8_t>(has_prev_);
}

void FluidSolver::load(BinaryReader& in) {
  auto read = [&](ScalarField& f) {
    const size_t n = f.storage().size();
    in.array(f.storage());
    if (f.storage().size() != n) throw InputError("checkpoint: liquid fields do not match the case's grid");
  };
  for (int c = 0; c < 3; ++c) read(vel_[c]), read(explicit_prev_[c]);
  read(p_), read(eps_), read(deps_dt_);
  for (const ScalarField* f :
       {&vel_[0], &vel_[1], &vel_[2], &explicit_prev_[0], &explicit_prev_[1], &explicit_prev_[2], &p_, &deps_dt_})
    for (double v : f->storage())
      if (!std::isfinite(v)) throw InputError("checkpoint: the liquid's fields are not finite");
  for (double e : eps_.storage())
    if (!(e > 0.0 && e <= 1.0)) throw InputError("checkpoint: a void fraction outside (0, 1]");
  has_prev_ = in.scalar<uint8_t>() != 0;
  changed_ = CellBox::everything(grid_);
  ghosts_valid_ = false;
  eps_box_ = bounding_box(CellBox::everything(grid_),
                          [&](int i, int j, int k) { return eps_(i, j, k) != 1.0 || deps_dt_(i, j, k) != 0.0; });
}

}  // namespace cohesim
