// The void fraction ε = 1 − (solid volume in a cell) / (cell volume).
//
// CFDEMcoupling's "divided" model: each particle's volume is split over 29 points, its centre and two
// shells of 14 points (the 6 axis and 8 diagonal directions) at 0.6239 R and 0.9179 R, each carrying V/29
// into the cell that holds it. A 0.53 mm particle is 7% of a 1 mm cell, so the field is then smoothed:
// explicit diffusion with no flux through the walls, to a smoothing length L (diffusivity × time = L²),
// which leaves the total solid volume unchanged to round-off.
#pragma once

#include "engine/grid.hpp"
#include "engine/particles.hpp"

namespace cohesim {

// Writes ε on the cells of g (a cell field with 1 ghost layer; ghosts untouched).
void compute_void_fraction(const Grid& g, const Particles& p, double smoothing_length, ScalarField& eps);

// Total solid volume in the field, Σ (1 − ε) V_cell (m³): equals Σ V_p.
double solid_volume(const Grid& g, const ScalarField& eps);

}  // namespace cohesim
