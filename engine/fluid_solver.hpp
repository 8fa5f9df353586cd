// The liquid: volume-averaged incompressible Navier–Stokes in CFDEMcoupling's "model A" form,
//   ∂(εu)/∂t + ∇·(εuu) = −ε∇p/ρ + ∇·(εν∇u) − K(u − u_s)/ρ,      ∂ε/∂t + ∇·(εu) = 0,
// p the dynamic pressure (the hydrostatic part is removed: the liquid has no gravity term, the particles
// get buoyancy explicitly), K the drag coefficient per unit volume of the particles in a cell and u_s
// their velocity, both handed in by the coupling.
//
// Discretisation: a uniform staggered (MAC) grid, u on x-faces, v on y-faces, w on z-faces, p and ε at cell
// centres. Divided by ε, the momentum equation is advanced in its advective form: advection by third-order
// upwind-biased differences, diffusion ν∇²u + ν∇ε·∇u/ε by central differences, both
// explicit with second-order Adams–Bashforth; the drag implicit (it sits on the diagonal); then a
// projection, ∇·(εΔt/(ρa) ∇p) = ∇·(ε û) + ∂ε/∂t with a = 1 + ΔtK/(ρε), solved by multigrid-preconditioned CG,
// and u = û − Δt/(ρa) ∇p. Walls are no-slip; the top is open (p = 0, zero-gradient velocity) unless closed.
//
// One step reads top to bottom like that list (step()). Threading: OpenMP loops over z-planes.
//
// The particles fill a small part of the tank. Outside the cells where ε ≠ 1 or ∂ε/∂t ≠ 0 and the faces where
// K ≠ 0 (both tracked as boxes), the terms of ε and K vanish: there the rows of faces and cells take a
// path that reads neither, with the same arithmetic (ε = 1, K = 0), and the projection's coefficients are
// refreshed only where ε or K changed.
#pragma once

#include <array>
#include <string>

#include "engine/grid.hpp"
#include "engine/pressure_solver.hpp"

namespace cohesim {

class BinaryReader;
class BinaryWriter;

// The momentum equation's time scheme and convection scheme (fluid_momentum_schemes.cpp).
enum class TimeScheme {
  AdamsBashforth2,  // explicit second order (the default)
  ImplicitEuler,    // first order, implicit in convection and diffusion: OpenFOAM's `ddt Euler`
};
enum class Convection {
  Upwind3,        // third-order upwind-biased differences (the default)
  LimitedLinear,  // the TVD limited-linear scheme, k = 1: OpenFOAM's `limitedLinear(V) 1`
};

struct FluidSettings {
  double density = 700.0;              // kg/m³
  double viscosity = 0.591e-3;         // Pa·s
  bool open_top = true;                // the liquid surface at atmospheric pressure; false: a closed lid
  bool free_slip = false;              // walls without friction (tests: the Taylor–Green vortex); false: no slip
  double divergence_tolerance = 1e-4;  // 1/s, RMS of ∇·(εu) + ∂ε/∂t after the projection
  Vec3 body_acceleration{};            // m/s², a uniform driving acceleration (tests: Poiseuille flow)
  bool dev2_stress = false;            // the stress's ∇·(εν dev2(∇uᵀ)) part (CFDEMcoupling; stress_dev2.hpp)
  TimeScheme time_scheme = TimeScheme::AdamsBashforth2;
  Convection convection = Convection::Upwind3;
  // The reference predictor for every scheme, also for the defaults, which otherwise take the fast one
  // (tests cross-check the two).
  bool reference_predictor = false;
};

struct FluidStepStats {
  int pressure_iterations = 0;
  double divergence_rms = 0.0;  // 1/s, after the projection
};

// Wall time spent in each part of the steps so far, s.
struct FluidStepTimes {
  double predict = 0;            // the explicit terms and the implicit drag: û
  double divergence = 0;         // the projection's right-hand side, ∇·(εû) + ∂ε/∂t
  double pressure_operator = 0;  // refreshing the pressure operator where ε or K changed
  double pressure_solve = 0;     // MG-preconditioned CG
  double correct = 0;            // u = û − Δt/(ρa) ∇p and the boundary ghosts
};

class FluidSolver {
 public:
  FluidSolver(const Grid& grid, const FluidSettings& settings);

  // One step of dt with the current void fraction (set_void_fraction) and drag fields (drag_*).
  FluidStepStats step(double dt);

  // The void fraction of the coming step; the previous one is kept for ∂ε/∂t (dt: time between them).
  // Only the cells in `changed` are read (ε is unchanged elsewhere).
  void set_void_fraction(const ScalarField& eps, double dt_since_previous, const CellBox& changed);
  void set_void_fraction(const ScalarField& eps, double dt_since_previous);

  const Grid& grid() const { return grid_; }
  const FluidSettings& settings() const { return settings_; }
  // Velocity components on their faces (2 ghost layers), pressure and void fraction on cells (1 ghost).
  const ScalarField& u() const { return vel_[0]; }
  const ScalarField& v() const { return vel_[1]; }
  const ScalarField& w() const { return vel_[2]; }
  const ScalarField& velocity(int axis) const { return vel_[axis]; }
  ScalarField& velocity(int axis) {  // a caller that writes the velocity leaves its ghosts to the next step
    ghosts_valid_ = false;
    return vel_[axis];
  }
  const ScalarField& pressure() const { return p_; }
  const ScalarField& void_fraction() const { return eps_; }
  // Drag coupling on the faces of each velocity component: K (kg/(m³·s)) and K·u_s (kg/(m²·s²)). A
  // writer names the box of faces it writes (face indices of that component), where the pressure
  // operator is then refreshed.
  ScalarField& drag_coefficient(int axis, const CellBox& written) {
    name_drag_faces(axis, written);
    return k_[axis];
  }
  ScalarField& drag_source(int axis, const CellBox& written) {
    name_drag_faces(axis, written);
    return ks_[axis];
  }
  const ScalarField& drag_coefficient(int axis) const { return k_[axis]; }
  const ScalarField& drag_source(int axis) const { return ks_[axis]; }
  const FluidStepTimes& times() const { return times_; }

  // Diagnostics.
  double kinetic_energy() const;  // J, Σ ½ ρ ε |u|² V over cells (cell-centred velocity)
  double max_speed() const;       // m/s, of the cell-centred velocity
  double divergence_rms() const { return last_divergence_; }  // 1/s, after the last projection
  // ∇·(εu) + ∂ε/∂t recomputed from the velocity: RMS and mean of the absolute value, 1/s.
  struct Divergence {
    double rms, mean_abs;
  };
  Divergence measure_divergence() const;
  double cfl(double dt) const { return survey(dt).cfl; }  // max over cells of Δt (|u|/Δx + |v|/Δy + |w|/Δz)
  Vec3 cell_velocity(int i, int j, int k) const;
  // One parallel pass over the cells (cell-centred velocity): the largest speed and where, the CFL number,
  // and the first cell (in storage order) whose velocity or pressure is not finite.
  struct Survey {
    double max_speed = 0.0, cfl = 0.0;
    std::array<int, 3> fastest{}, non_finite{-1, -1, -1};
  };
  Survey survey(double dt) const;
  // Checks for NaN or a runaway velocity; throws SimulationError naming the cell. Returns the survey.
  Survey check_health(double max_allowed_speed, double dt) const;

  void save(BinaryWriter& out) const;
  void load(BinaryReader& in);

 private:
  void apply_velocity_boundaries() { apply_velocity_boundaries(vel_); }
  void apply_velocity_boundaries(ScalarField (&f)[3]) const;  // the ghost faces of three face fields
  void mark_changed(const CellBox& cells) { changed_ = changed_.united(cells); }
  void name_drag_faces(int axis, const CellBox& written) {
    mark_changed(written.grown(1, grid_));
    drag_named_[axis] = drag_named_[axis].united(written);
  }
  // The faces of component c whose terms read a cell of eps_box_ (grown by `grow` across c: the ε-gradient
  // stencil) or a face of drag_box_[c], in face indices of c.
  CellBox faces_reached(int c, int grow) const;
  void find_drag_faces();  // drag_box_ from the faces named since the last step and the last box
  template <int C>
  void predict(double dt);
  // The predictor of any time and convection scheme, face by face (fluid_momentum_schemes.cpp).
  void predict_reference(double dt);
  CellBox cells_with_particle_faces() const;  // cells some of whose faces have ε ≠ 1 or K ≠ 0
  void divergence(const ScalarField* faces, ScalarField& out) const;
  double face_void_fraction(int axis, int i, int j, int k) const;

  Grid grid_;
  FluidSettings settings_;
  ScalarField vel_[3], explicit_prev_[3], k_[3], ks_[3], hat_[3], beta_[3];
  ScalarField dev2_[3];     // ν S_C of stress_dev2.hpp on the faces where ε varies (dev2_stress only)
  ScalarField iterate_[3];  // the implicit predictor's iterate, with ghosts (ImplicitEuler only)
  ScalarField epsf_[3];     // the void fraction on the faces of each component (mean of the two cells)
  ScalarField p_, eps_, deps_dt_, rhs_;
  bool has_prev_ = false;
  bool ghosts_valid_ = false;  // the velocity's ghost faces hold its boundary conditions
  CellBox changed_;            // cells whose faces' ε or K changed since the last step (pressure operator)
  CellBox eps_box_;            // holds every cell where ε ≠ 1 or ∂ε/∂t ≠ 0
  CellBox drag_box_[3];        // holds every face of each component where K ≠ 0 or K u_s ≠ 0
  CellBox drag_named_[3];      // the faces writers named since the last step
  double last_dt_ = -1.0;      // the step of the last pressure operator
  double last_divergence_ = 0.0;
  FluidStepTimes times_;

  PressureSolver pressure_;
};

}  // namespace cohesim
