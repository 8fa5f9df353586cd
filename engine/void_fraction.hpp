// The void fraction ε = 1 − (solid volume in a cell) / (cell volume).
//
// CFDEMcoupling's "divided" model: each particle's volume is split over 29 points, its centre and two
// shells of 14 points (the 6 axis and 8 diagonal directions) at 0.6239 R and 0.9179 R, each carrying V/29
// (by default to the 8 nearest cell centres with linear weights, where CFDEMcoupling puts it in the one cell
// that holds it, so that ε, and the pressure through ∂ε/∂t, vary smoothly in time; own_cell gives
// CFDEMcoupling's deposit). A 0.53 mm particle is 7% of
// a 1 mm cell, so the field is then smoothed:
// explicit diffusion with no flux through the walls, to a smoothing length L (diffusivity × time = L²),
// which leaves the total solid volume unchanged to round-off.
//
// The particles fill a small part of the tank: only the box around them is touched. n explicit steps
// spread a field by at most n cells, so working in the particles' box grown by n + 1 cells gives exactly
// the values of the whole grid.
#pragma once

#include "engine/grid.hpp"
#include "engine/particles.hpp"

namespace cohesim {

class VoidFraction {
 public:
  // own_cell: each point's share into the one cell holding it (CFDEMcoupling's dividedVoidFraction,
  // setWeightedSource.H), not spread linearly to the 8 nearest cell centres.
  VoidFraction(const Grid& g, double smoothing_length, bool own_cell = false);

  // Recomputes ε from the particles. Returns the cells that can have changed since the last call (those
  // of this box and the previous one); ε is 1 everywhere else.
  CellBox update(const Particles& p);
  const ScalarField& field() const { return eps_; }  // cells, 1 ghost layer (not filled)

 private:
  Grid g_;
  bool own_cell_ = false;
  int steps_ = 0;
  double tau_ = 0.0;
  ScalarField solid_, next_, eps_;
  CellBox last_;
};

// The whole-grid convenience form: writes ε on the cells of g (a cell field with 1 ghost layer).
void compute_void_fraction(const Grid& g, const Particles& p, double smoothing_length, ScalarField& eps);

// Total solid volume in the field, Σ (1 − ε) V_cell (m³): equals Σ V_p.
double solid_volume(const Grid& g, const ScalarField& eps);

}  // namespace cohesim
