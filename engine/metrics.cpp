#include "engine/metrics.hpp"

#include "engine/coupling.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace cohesim {

double quantile(std::vector<double>& v, double q) {
  if (v.empty()) return 0.0;
  const double pos = q * double(v.size() - 1);
  const auto lo = size_t(std::floor(pos));
  const auto hi = std::min(lo + 1, v.size() - 1);
  std::nth_element(v.begin(), v.begin() + ptrdiff_t(lo), v.end());
  const double a = v[lo];
  if (hi == lo) return a;
  const double b = *std::min_element(v.begin() + ptrdiff_t(lo) + 1, v.end());
  return a + (pos - double(lo)) * (b - a);
}

MetricsRow measure_metrics(const DemSolver& dem, double time_s, const MetricsRow* previous, const Coupling* liquid) {
  const Particles& p = dem.particles();
  MetricsRow row;
  row.time_s = time_s;
  row.step = dem.step();
  const size_t n = p.size();
  double m_sum = 0.0, mz = 0.0, mvz = 0.0, r_sum = 0.0, hydro = 0.0;
  std::vector<double> bottoms(n), xs(n), zs(n);
  for (size_t i = 0; i < n; ++i) {
    m_sum += p.mass[i];
    mz += p.mass[i] * p.position[i].z;
    mvz += p.mass[i] * p.velocity[i].z;
    r_sum += p.radius[i];
    hydro += p.fluid_force[i].z;
    bottoms[i] = p.position[i].z - p.radius[i];
    xs[i] = p.position[i].x;
    zs[i] = p.position[i].z;
  }
  if (n) {
    row.centroid_z = mz / m_sum;
    row.centroid_vz = mvz / m_sum;
    row.front_z = quantile(bottoms, 0.01);
    row.highest_bottom_z = *std::max_element(bottoms.begin(), bottoms.end());
    const double r_mean = r_sum / double(n);
    row.width = quantile(xs, 0.99) - quantile(xs, 0.01) + 2.0 * r_mean;
    row.height = quantile(zs, 0.99) - quantile(zs, 0.01) + 2.0 * r_mean;
    row.mean_hydro_force = hydro / double(n);
    // Without the buoyancy −ρ_f V_p g: drag, pressure gradient and viscous force (and any effect's force),
    // the hydrodynamic force of a model that has no buoyancy (CFDEMcoupling's model A without Archimedes).
    double buoyancy = 0.0;
    const double share = liquid ? liquid->archimedes_share() : 0.0;
    if (share != 0.0)
      for (size_t i = 0; i < n; ++i)
        buoyancy += -share * liquid->liquid().density * liquid->liquid().gravity.z * 4.0 / 3.0 * std::numbers::pi *
                    p.radius[i] * p.radius[i] * p.radius[i];
    row.mean_hydro_force_no_buoyancy = (hydro - buoyancy) / double(n);
  }
  if (previous && time_s > previous->time_s)
    row.front_vz = (row.front_z - previous->front_z) / (time_s - previous->time_s);
  const ContactStats st = dem.contact_stats();
  row.coordination = st.coordination;
  row.mean_overlap = st.mean_overlap;
  row.max_overlap = st.max_overlap;
  row.mean_cohesive_force = st.mean_cohesive_force;
  row.contacts = int64_t(st.contacts);
  row.kinetic_energy = dem.kinetic_energy();
  if (liquid) {
    const FluidSolver& f = liquid->fluid();
    row.fluid_kinetic_energy = f.kinetic_energy();
    row.max_fluid_speed = f.max_speed();
    row.divergence_norm = f.divergence_rms();
    row.cfl = liquid->last_cfl();
    row.pressure_iterations = liquid->last_step().pressure_iterations;
  }
  return row;
}

std::vector<std::pair<std::string, double>> metrics_columns(const MetricsRow& r) {
  return {
      {"time_s", r.time_s},
      {"centroid_z_m", r.centroid_z},
      {"centroid_vz_m_s", r.centroid_vz},
      {"front_z_m", r.front_z},
      {"front_vz_m_s", r.front_vz},
      {"highest_bottom_z_m", r.highest_bottom_z},
      {"width_m", r.width},
      {"height_m", r.height},
      {"coordination", r.coordination},
      {"mean_overlap_m", r.mean_overlap},
      {"max_overlap_m", r.max_overlap},
      {"mean_cohesive_force_N", r.mean_cohesive_force},
      {"mean_hydro_force_N", r.mean_hydro_force},
      {"mean_hydro_force_no_buoyancy_N", r.mean_hydro_force_no_buoyancy},
      {"kinetic_energy_J", r.kinetic_energy},
      {"fluid_kinetic_energy_J", r.fluid_kinetic_energy},
      {"max_fluid_speed_m_s", r.max_fluid_speed},
      {"divergence_norm", r.divergence_norm},
      {"cfl", r.cfl},
      {"pressure_iterations", double(r.pressure_iterations)},
      {"contacts", double(r.contacts)},
      {"step", double(r.step)},
  };
}

std::string metrics_csv_header() {
  std::string h;
  for (const auto& [name, value] : metrics_columns(MetricsRow{})) {
    if (!h.empty()) h += ',';
    h += name;
  }
  return h + "\n";
}

std::string metrics_csv_line(const MetricsRow& row) {
  std::string line;
  char buf[32];
  for (const auto& [name, value] : metrics_columns(row)) {
    if (name == "step" || name == "contacts")
      std::snprintf(buf, sizeof buf, "%lld", (long long)value);
    else
      std::snprintf(buf, sizeof buf, "%.10g", value);
    if (!line.empty()) line += ',';
    line += buf;
  }
  return line + "\n";
}

}  // namespace cohesim
