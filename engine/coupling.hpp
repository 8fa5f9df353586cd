// CFD-DEM coupling, CFDEMcoupling's scheme: one liquid step per `dem_steps` DEM steps (the paper: 100).
// One interval, as advance() reads:
//   1. the void fraction from the particles (divided model, smoothed); ∂ε/∂t over the last interval;
//   2. each particle's drag coefficient β (F = β(u_f − u_p)) from the liquid at it, spread to the faces
//      as K = Σ wβ/V and K u_s = Σ wβ u_p/V for the liquid's implicit drag;
//   3. the liquid step;
//   4. the forces on the particles from the new liquid: β(u_f − u_p), and the explicit forces of the
//      registry (pressure gradient, viscous, buoyancy, ...); with lagged_forces, before 3, from the liquid
//      of the last step (CFDEMcoupling's order; the liquid's implicit drag then sees the new u, so the
//      exchange balances only as u settles);
//   5. `dem_steps` DEM steps with these forces held (or the drag re-evaluated each step against the
//      frozen liquid, coupling.drag_every_dem_step).
// The spreading in 2 is the transpose of the interpolation in 4 (grid_interpolation.hpp), so with held
// forces the liquid receives exactly −Σ F_drag, to round-off: momentum_exchange_error() checks it.
//
// Threading: particle loops that write the grid split the grid into z-slabs, one per thread, each cell
// summing its particles in storage order (slab_scatter.hpp: deterministic); the liquid and the DEM thread
// themselves.
#pragma once

#include <array>
#include <memory>
#include <vector>

#include "engine/dem_solver.hpp"
#include "engine/fluid_force.hpp"
#include "engine/fluid_solver.hpp"
#include "engine/grid_interpolation.hpp"
#include "engine/void_fraction.hpp"

namespace cohesim {

struct CouplingSettings {
  int64_t dem_steps = 100;         // DEM steps per liquid step
  double dem_dt = 5e-6;            // s
  double smoothing_length = 1e-3;  // m
  double min_void_fraction = 0.25;
  bool drag_every_dem_step = false;
  bool void_fraction_rate = true;  // ∂ε/∂t in the continuity equation
  bool cell_sampling = false;      // the liquid at a particle from its own cell, not the B-spline
  bool cell_deposit = false;       // each volume point into its own cell, not the 8 nearest
  bool lagged_forces = false;      // forces from the liquid before its step
  double max_speed = 10.0;         // m/s, beyond which the run is stopped as a blow-up
  double max_cfl = 0.8;
};

// Wall time spent in each part of the coupling intervals so far, s.
struct CouplingTimes {
  double void_fraction = 0, drag = 0, fluid = 0, forces = 0, dem = 0;
};

class Coupling {
 public:
  Coupling(const Grid& grid, const FluidSettings& fluid, const CouplingSettings& settings,
           const LiquidProperties& liquid, std::unique_ptr<DragModel> drag,
           std::vector<std::unique_ptr<FluidForce>> forces);

  // The force model the DEM solver applies every step (the liquid's forces on the particles). The DEM
  // solver owns it; it reads the forces this coupling computes.
  std::unique_ptr<ForceModel> make_particle_forces() const;

  // One coupling interval (see above). Throws SimulationError on a void fraction below the floor, a CFL
  // number above the limit, or a blow-up, naming the cell or particle.
  void advance(DemSolver& dem);

  const FluidSolver& fluid() const { return fluid_; }
  FluidSolver& fluid() { return fluid_; }
  const Grid& grid() const { return fluid_.grid(); }
  int64_t dem_steps() const { return settings_.dem_steps; }
  double cfd_dt() const { return double(settings_.dem_steps) * settings_.dem_dt; }
  const FluidStepStats& last_step() const { return last_step_; }
  const CouplingTimes& times() const { return times_; }
  double last_cfl() const { return last_cfl_; }
  const LiquidProperties& liquid() const { return liquid_; }
  // The multiple of the Archimedes force −ρ_f V_p g in the particles' liquid forces (1 with buoyancy).
  double archimedes_share() const;
  // The drag of the last step: Σ F_drag on the particles, what the liquid received (a sum over the
  // grid's faces), and |sum of both| / |Σ F_drag|.
  Vec3 drag_on_particles() const { return drag_sum_; }
  Vec3 drag_on_liquid() const;
  double momentum_exchange_error() const;

  void save(class BinaryWriter& out) const;
  void load(class BinaryReader& in);

 private:
  friend class LiquidForcesOnParticles;
  // The stencils of the liquid at a particle (coupling sampling: B-spline or the particle's own cell).
  GridStencil face_stencil_at(const Vec3& x, int c) const;
  GridStencil cell_stencil_at(const Vec3& x) const;
  // Step 4 of the interval: the forces held over the DEM steps, from the liquid as it is now.
  void forces_on_particles(const DemSolver& dem);
  ParticleFlow flow_at(const Vec3& x, const GridStencil stencils[3], const GridStencil& cell, bool gradients) const;
  Vec3 vorticity_at(const Vec3& x) const;

  FluidSolver fluid_;
  CouplingSettings settings_;
  LiquidProperties liquid_;
  std::unique_ptr<DragModel> drag_;
  std::vector<std::unique_ptr<FluidForce>> forces_;
  VoidFraction void_fraction_;
  CellBox drag_reach_;  // the faces the drag was spread to at the last step
  bool has_previous_void_fraction_ = false;
  int64_t interval_ = 0;
  // The liquid's forces on each particle, by particle id: all of them, or all but the drag when the drag
  // is re-evaluated every DEM step. The same in storage order, valid while the DEM keeps the order it had
  // at the coupling step (held_order_: its Particles::permutations then).
  std::vector<Vec3> held_by_id_, held_in_order_;
  uint64_t held_order_ = 0;
  // Per particle, this step: its face and cell stencils, drag coefficient β and drag force.
  std::vector<std::array<GridStencil, 3>> faces_;
  std::vector<GridStencil> cells_;
  std::vector<double> beta_;
  std::vector<Vec3> drag_force_;
  bool adds_mass_ = false;                                 // some force adds mass (added_mass effect)
  std::vector<double> added_mass_by_id_, added_in_order_;  // kg
  FluidStepStats last_step_;
  CouplingTimes times_;
  double last_cfl_ = 0.0;
  Vec3 drag_sum_;
};

}  // namespace cohesim
