// Range and consistency checks of a case, each failing with a one-line message naming the key.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <sstream>

#include "engine/case.hpp"
#include "engine/errors.hpp"
#include "engine/fluid_force.hpp"
#include "engine/material.hpp"
#include "engine/packing.hpp"

namespace cohesim {
namespace {

std::string num(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

void require(bool ok, const std::string& key, double value, const std::string& what) {
  if (!ok) throw InputError("key '" + key + "' = " + num(value) + ": " + what);
}

void positive(const std::string& key, double v) { require(std::isfinite(v) && v > 0, key, v, "must be > 0"); }
void non_negative(const std::string& key, double v) { require(std::isfinite(v) && v >= 0, key, v, "must be >= 0"); }

// The name becomes a directory under runs/: one path component, printable.
void check_name(const std::string& name) {
  auto refuse = [&](const std::string& why) { throw InputError("key 'name' = \"" + name + "\": " + why); };
  if (name.empty()) refuse("must not be empty");
  if (name == "." || name == "..") refuse("must not be '.' or '..' (it names a directory under runs/)");
  if (name.size() > kMaxNameLength)
    refuse("longer than " + std::to_string(kMaxNameLength) + " characters (it names a directory under runs/)");
  for (const char ch : name) {
    if (ch == '/' || ch == '\\') refuse("must not contain '/' or '\\' (it names a directory under runs/)");
    if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) refuse("must not contain control characters");
  }
}

// The DEM steps an interval spans, at most `max_steps`.
void bounded_steps(const std::string& key, double interval, double dt, double max_steps) {
  const double steps = interval / dt;
  if (!(steps <= max_steps))
    throw InputError("key '" + key + "' = " + num(interval) + " s spans " + num(steps) + " DEM steps (" + key +
                     " / time.dem_dt): at most " + num(max_steps));
}

}  // namespace

void check_dem_time_step(double dt, double min_radius, double density, double youngs, double poisson) {
  const double t_r = rayleigh_time(min_radius, density, youngs, poisson);
  if (dt > kMaxRayleighFraction * t_r)
    throw InputError("key 'time.dem_dt' = " + num(dt) + " s exceeds 20% of the Rayleigh time (t_R = " + num(t_r) +
                     " s for R = " + num(min_radius) + " m, Y = " + num(youngs) + " Pa): the limit is " +
                     num(kMaxRayleighFraction * t_r) + " s");
}

void validate_case(const Case& c) {
  const auto& p = c.particles;
  check_name(c.name);
  check_effects(c);
  if (c.init_from_csv()) {
    for (const char* k : {"particles.count", "particles.diameter"})
      if (c.explicit_keys.count(k))
        throw InputError(std::string("key '") + k +
                         "' cannot be set with particles.init = a CSV file: the file "
                         "defines the particles");
  } else {
    require(p.count >= 1, "particles.count", double(p.count), "need at least one particle");
    require(p.count <= kMaxParticles, "particles.count", double(p.count),
            "at most " + std::to_string(kMaxParticles) + " (particle ids are 32-bit)");
    positive("particles.diameter", p.diameter);
  }
  positive("particles.density", p.density);
  positive("particles.blob_diameter", p.blob_diameter);
  positive("particles.blob_height", p.blob_height);
  non_negative("particles.blob_top_depth", p.blob_top_depth);

  const auto& ct = c.contact;
  positive("contact.youngs_modulus", ct.youngs_modulus);
  require(std::isfinite(ct.poisson) && ct.poisson > -1.0 && ct.poisson < 0.5, "contact.poisson", ct.poisson,
          "must lie in (-1, 0.5)");
  require(std::isfinite(ct.restitution) && ct.restitution > 0.0 && ct.restitution <= 1.0, "contact.restitution",
          ct.restitution, "must lie in (0, 1]");
  non_negative("contact.friction", ct.friction);
  non_negative("contact.rolling_friction", ct.rolling_friction);

  if (c.cohesion.model != "none" && c.cohesion.model != "sjkr" && c.cohesion.model != "sjkr2")
    throw InputError("key 'cohesion.model' = \"" + c.cohesion.model + "\": expected none, sjkr or sjkr2");
  non_negative("cohesion.k", c.cohesion.k);

  positive("fluid.density", c.fluid.density);
  positive("fluid.viscosity", c.fluid.viscosity);
  positive("fluid.divergence_tolerance", c.fluid.divergence_tolerance);
  require(c.fluid.min_void_fraction > 0 && c.fluid.min_void_fraction < 1, "fluid.min_void_fraction",
          c.fluid.min_void_fraction, "must lie in (0, 1)");
  non_negative("coupling.smoothing_length", c.coupling.smoothing_length);
  if (c.coupling.sampling != "spline" && c.coupling.sampling != "cell")
    throw InputError("key 'coupling.sampling' = \"" + printable(c.coupling.sampling) + "\": expected spline or cell");
  if (c.coupling.void_fraction_deposit != "linear" && c.coupling.void_fraction_deposit != "cell")
    throw InputError("key 'coupling.void_fraction_deposit' = \"" + printable(c.coupling.void_fraction_deposit) +
                     "\": expected linear or cell");
  if (c.fluid.time_scheme != "adams-bashforth" && c.fluid.time_scheme != "euler")
    throw InputError("key 'fluid.time_scheme' = \"" + printable(c.fluid.time_scheme) +
                     "\": expected adams-bashforth or euler");
  if (c.fluid.convection != "upwind3" && c.fluid.convection != "limited-linear")
    throw InputError("key 'fluid.convection' = \"" + printable(c.fluid.convection) +
                     "\": expected upwind3 or limited-linear");
  make_drag_model(c.coupling.drag);  // throws for an unknown closure
  double cells = 1.0;
  for (int a = 0; a < 3; ++a) {
    require(c.grid.cells[a] >= 1, "grid.cells", double(c.grid.cells[a]), "every count must be >= 1");
    cells *= double(c.grid.cells[a]);
    positive("domain.size", c.domain.size[a]);
    require(std::isfinite(c.gravity[a]), "gravity", c.gravity[a], "must be finite");
  }
  require(cells <= double(kMaxCells), "grid.cells", cells,
          "cells in all (nx ny nz): at most " + std::to_string(kMaxCells) + " (cells are indexed by int)");
  non_negative("dem.linear_drag", c.dem.linear_drag);
  positive("dem.neighbor_skin", c.dem.neighbor_skin);
  positive("time.dem_dt", c.time.dem_dt);
  positive("time.cfd_dt", c.time.cfd_dt);
  positive("run.duration", c.run.duration);
  bounded_steps("run.duration", c.run.duration, c.time.dem_dt, kMaxSteps);
  require(c.run.duration >= c.time.dem_dt * (1 - 1e-12), "run.duration", c.run.duration,
          "must be at least one DEM step (time.dem_dt)");
  require(c.run.seed >= 0, "run.seed", double(c.run.seed), "must be >= 0");
  require(c.run.threads >= 0, "run.threads", double(c.run.threads), "must be >= 0 (0: all cores)");
  const std::pair<const char*, double> intervals[] = {{"output.metrics_every", c.output.metrics_every},
                                                      {"output.snapshot_every", c.output.snapshot_every},
                                                      {"output.slice_every", c.output.slice_every},
                                                      {"output.field_every", c.output.field_every},
                                                      {"output.checkpoint_every", c.output.checkpoint_every}};
  for (auto [k, v] : intervals) {
    positive(k, v);
    require(v >= c.time.dem_dt * (1 - 1e-12), k, v, "must be at least one DEM step (time.dem_dt)");
    bounded_steps(k, v, c.time.dem_dt, kMaxIntervalSteps);
  }

  if (c.fluid.enabled) {
    const double h[3] = {c.domain.size[0] / double(c.grid.cells[0]), c.domain.size[1] / double(c.grid.cells[1]),
                         c.domain.size[2] / double(c.grid.cells[2])};
    // The coupling interval is a whole number of DEM steps (the paper: 100).
    bounded_steps("time.cfd_dt", c.time.cfd_dt, c.time.dem_dt, kMaxSteps);
    const double ratio = c.time.cfd_dt / c.time.dem_dt;
    if (std::fabs(ratio - std::round(ratio)) > 1e-9 * ratio)
      throw InputError("key 'time.cfd_dt' = " + num(c.time.cfd_dt) + " s is not a whole number of DEM steps (" +
                       num(c.time.dem_dt) + " s)");
    // Adams–Bashforth diffusion limit: ν Δt Σ 1/h² ≤ 1/4.
    const double nu = c.fluid.viscosity / c.fluid.density;
    const double sum = 1 / (h[0] * h[0]) + 1 / (h[1] * h[1]) + 1 / (h[2] * h[2]);
    if (nu * c.time.cfd_dt * sum > 0.25)
      throw InputError("key 'time.cfd_dt' = " + num(c.time.cfd_dt) +
                       " s violates the diffusion limit of the liquid "
                       "(nu dt sum 1/h^2 <= 1/4): at most " +
                       num(0.25 / (nu * sum)) + " s on this grid");
    const double intervals[] = {c.output.metrics_every, c.output.snapshot_every, c.output.slice_every,
                                c.output.field_every, c.output.checkpoint_every};
    for (double v : intervals)
      if (v < c.time.cfd_dt * (1 - 1e-12))
        throw InputError("output intervals must be at least one CFD step (time.cfd_dt = " + num(c.time.cfd_dt) + " s)");
    require(c.run.duration >= c.time.cfd_dt * (1 - 1e-12), "run.duration", c.run.duration,
            "must be at least one CFD step (time.cfd_dt) with the liquid on");
    if (!c.init_from_csv() && std::min({h[0], h[1], h[2]}) < p.diameter)
      throw InputError("grid cells of " + num(std::min({h[0], h[1], h[2]})) +
                       " m are smaller than a particle diameter (" + num(p.diameter) +
                       " m): the void fraction model needs cells of at least one diameter");
  }

  if (c.init_from_csv()) {
    if (!std::filesystem::is_regular_file(c.init_csv_path()))
      throw InputError("key 'particles.init': particle file '" + c.init_csv_path() + "' not found");
    return;  // radii, fit and time step are checked when the file is read
  }
  const double lx = c.domain.size[0], ly = c.domain.size[1], lz = c.domain.size[2];
  require(p.blob_diameter < std::min(lx, ly), "particles.blob_diameter", p.blob_diameter,
          "the blob cylinder must fit inside the tank (domain.size)");
  require(p.blob_top_depth + p.blob_height < lz, "particles.blob_top_depth", p.blob_top_depth,
          "the blob cylinder must lie inside the tank (blob_top_depth + blob_height < Lz)");
  require(p.diameter < 0.5 * p.blob_diameter && p.diameter < p.blob_height, "particles.diameter", p.diameter,
          "particles must be smaller than half the blob cylinder");
  check_dem_time_step(c.time.dem_dt, 0.5 * p.diameter, p.density, ct.youngs_modulus, ct.poisson);
  check_blob_fits(p.count, p.diameter, p.blob_diameter, p.blob_height);
}

}  // namespace cohesim
