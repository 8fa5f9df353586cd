// The blob's metrics, one row per output.metrics_every: the columns of metrics.csv (the design's contract).
//
//   centroid_z_m, centroid_vz_m_s   mass-weighted mean z and z-velocity of all particles (the paper's u_p)
//   front_z_m, front_vz_m_s         1st percentile of particle bottoms z − R; its backward difference in time
//   highest_bottom_z_m              the highest particle's bottom z − R (all have settled when it nears the floor)
//   width_m, height_m               silhouette in the front (x–z) view: 1st–99th percentile extent + 2R̄
//   coordination                    particle–particle contacts per particle (each counted for both)
//   mean_overlap_m, mean_cohesive_force_N   over particle–particle contacts: δ and k·A
//   mean_hydro_force_N              mean upward component of the liquid force (or its stand-in) per particle
//   mean_hydro_force_no_buoyancy_N  the same without the buoyancy −ρ_f V_p g: drag, pressure gradient, viscous
//   kinetic_energy_J                particles, translation + rotation
//   fluid_kinetic_energy_J, max_fluid_speed_m_s   the liquid (0 while it is off): Σ ½ρε|u|²V, max |u|
//   divergence_norm                 1/s, RMS over cells of ∇·(εu) + ∂ε/∂t after the last projection
//   cfl                             max over cells of Δt_CFD Σ |u_d|/Δx_d
//   pressure_iterations             conjugate-gradient iterations of the last projection
// Velocities are signed, z up: falling is negative.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "engine/dem_solver.hpp"

namespace cohesim {

struct MetricsRow {
  double time_s = 0.0;
  int64_t step = 0;
  double centroid_z = 0.0, centroid_vz = 0.0;
  double front_z = 0.0, front_vz = 0.0, highest_bottom_z = 0.0;
  double width = 0.0, height = 0.0;
  double coordination = 0.0, mean_overlap = 0.0, max_overlap = 0.0, mean_cohesive_force = 0.0;
  double mean_hydro_force = 0.0, mean_hydro_force_no_buoyancy = 0.0;
  double kinetic_energy = 0.0;
  double fluid_kinetic_energy = 0.0, max_fluid_speed = 0.0, divergence_norm = 0.0, cfl = 0.0;
  int64_t pressure_iterations = 0;
  int64_t contacts = 0;
};

class Coupling;

// Measures the current state. `previous` (the last row, or nullptr) gives the front velocity; the liquid
// columns come from `liquid` when there is one.
MetricsRow measure_metrics(const DemSolver& dem, double time_s, const MetricsRow* previous,
                           const Coupling* liquid = nullptr);

// Column names (with units) and values, in file order.
std::vector<std::pair<std::string, double>> metrics_columns(const MetricsRow& row);
std::string metrics_csv_header();
std::string metrics_csv_line(const MetricsRow& row);

// q-quantile (0..1) of values, linear interpolation between order statistics; reorders `values`.
double quantile(std::vector<double>& values, double q);

}  // namespace cohesim
