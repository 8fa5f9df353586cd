#include "engine/simulation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <unordered_map>
#include <vector>

#include "engine/binary_io.hpp"
#include "engine/cores.hpp"
#include "engine/effect.hpp"
#include "engine/errors.hpp"
#include "engine/particle_csv.hpp"
#include "engine/release_state.hpp"

namespace cohesim {
namespace {

// A particle file's deepest allowed overlap, as a fraction of the smaller radius of the pair. The blob
// preparation accepts overlaps up to 2% of a diameter (4% of the radius, 6% of the smallest radius the
// polydispersity effect draws) and its packings end near 0.5% (the paper's blob: 1.2e-6 m); a resting
// cohesive pair overlaps by 0.24%, a pair colliding at 0.1 m/s by 2%. At 25% a pair of the paper's particles
// stores the elastic energy to throw both apart at about 1 m/s, ten times the blob's fall: a duplicated row,
// a wrong unit or a radius for a diameter, not a packing.
constexpr double kMaxStartOverlap = 0.25;

// Refuses the first pair (lowest id, then its lowest partner) that overlaps by more than kMaxStartOverlap
// of its smaller radius. Linked cells of the largest diameter, hashed: the tank may hold many empty ones.
void check_start_overlaps(const Particles& p, const std::string& path) {
  const size_t n = p.size();
  double r_max = 0.0;
  for (double r : p.radius) r_max = std::max(r_max, r);
  const double cell = 2.0 * r_max;
  auto cell_of = [&](const Vec3& x) {
    return std::array<int64_t, 3>{int64_t(std::floor(x.x / cell)), int64_t(std::floor(x.y / cell)),
                                  int64_t(std::floor(x.z / cell))};
  };
  auto key = [](int64_t i, int64_t j, int64_t k) {
    return uint64_t(i) * 73856093u ^ uint64_t(j) * 19349663u ^ uint64_t(k) * 83492791u;
  };
  std::unordered_map<uint64_t, std::vector<uint32_t>> cells;
  cells.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    const auto c = cell_of(p.position[i]);
    cells[key(c[0], c[1], c[2])].push_back(uint32_t(i));
  }
  for (size_t i = 0; i < n; ++i) {  // storage order is id order: the file's
    const auto c = cell_of(p.position[i]);
    size_t worst = n;
    double depth = 0.0;
    for (int64_t dz = -1; dz <= 1; ++dz)
      for (int64_t dy = -1; dy <= 1; ++dy)
        for (int64_t dx = -1; dx <= 1; ++dx) {
          const auto it = cells.find(key(c[0] + dx, c[1] + dy, c[2] + dz));
          if (it == cells.end()) continue;
          for (uint32_t j : it->second) {
            if (j <= i || j >= worst) continue;
            const double overlap = p.radius[i] + p.radius[j] - norm(p.position[i] - p.position[j]);
            if (overlap > kMaxStartOverlap * std::min(p.radius[i], p.radius[j])) worst = j, depth = overlap;
          }
        }
    if (worst == n) continue;
    char msg[400];
    std::snprintf(msg, sizeof msg,
                  "%s: particles %zu and %zu overlap by %.4g m, %.0f%% of the smaller radius (at most %.0f%%: "
                  "a duplicated row or a wrong unit?)",
                  path.c_str(), i, worst, depth, 100.0 * depth / std::min(p.radius[i], p.radius[worst]),
                  100.0 * kMaxStartOverlap);
    throw InputError(msg);
  }
}

}  // namespace

double max_particle_speed(const Case& c) {
  const double g = std::sqrt(c.gravity[0] * c.gravity[0] + c.gravity[1] * c.gravity[1] + c.gravity[2] * c.gravity[2]);
  const auto& L = c.domain.size;
  return std::max(kMinBlowUpSpeed, 2.0 * std::sqrt(2.0 * g * std::sqrt(L[0] * L[0] + L[1] * L[1] + L[2] * L[2])));
}

DemSettings dem_settings_from_case(const Case& c) {
  DemSettings s;
  CohesionModel model = CohesionModel::none;
  if (c.cohesion.model == "sjkr") model = CohesionModel::sjkr;
  if (c.cohesion.model == "sjkr2") model = CohesionModel::sjkr2;
  const auto& ct = c.contact;
  s.contact = ContactLaw::from_material(ct.youngs_modulus, ct.poisson, ct.restitution, ct.friction, ct.rolling_friction,
                                        model, c.cohesion.k, c.cohesion.walls);
  apply_contact_effects(c, s.contact);  // rolling resistance, lubrication, wet restitution, ...
  s.walls = tank_walls({c.domain.size[0], c.domain.size[1], c.domain.size[2]});
  s.dt = c.time.dem_dt;
  s.neighbor_skin = c.dem.neighbor_skin;
  check_thread_count("key 'run.threads'", c.run.threads);
  s.threads = int(c.run.threads);
  return s;
}

BlobSpec blob_spec_from_case(const Case& c) {
  BlobSpec b;
  const auto& p = c.particles;
  b.count = p.count;
  b.diameter = p.diameter;
  b.density = p.density;
  b.center_x = 0.5 * c.domain.size[0];
  b.center_y = 0.5 * c.domain.size[1];
  b.bottom_z = c.domain.size[2] - p.blob_top_depth - p.blob_height;
  b.cylinder_diameter = p.blob_diameter;
  b.cylinder_height = p.blob_height;
  b.youngs_modulus = c.contact.youngs_modulus;
  b.poisson = c.contact.poisson;
  // The blob rests on the sampler's floor under its weight in the liquid: g(1 − ρ_f/ρ_p) when the liquid
  // is simulated; with it off the case's gravity is already the reduced one.
  const double g = std::sqrt(c.gravity[0] * c.gravity[0] + c.gravity[1] * c.gravity[1] + c.gravity[2] * c.gravity[2]);
  b.settle_gravity = c.fluid.enabled ? g * std::max(0.0, 1.0 - c.fluid.density / p.density) : g;
  b.seed = uint64_t(c.run.seed);
  check_thread_count("key 'run.threads'", c.run.threads);
  b.threads = int(c.run.threads);
  apply_blob_effects(c, b);  // polydispersity
  return b;
}

void check_start_particles(const Case& c, const Particles& p, const std::string& path) {
  double r_min = 1e300, rho_at_min = c.particles.density;
  for (size_t i = 0; i < p.size(); ++i) {
    const Vec3& x = p.position[i];
    const double r = p.radius[i];
    for (int a = 0; a < 3; ++a) {
      const double v = a == 0 ? x.x : a == 1 ? x.y : x.z;
      if (v - r < 0.0 || v + r > c.domain.size[size_t(a)]) {
        char msg[300];
        std::snprintf(msg, sizeof msg, "%s: particle %zu at (%.6g, %.6g, %.6g) m, radius %.4g m, lies outside the tank",
                      path.c_str(), i, x.x, x.y, x.z, r);
        throw InputError(msg);
      }
    }
    if (r < r_min) r_min = r, rho_at_min = p.density[i];
  }
  check_dem_time_step(c.time.dem_dt, r_min, rho_at_min, c.contact.youngs_modulus, c.contact.poisson);
  check_start_overlaps(p, path);
}

Particles initial_particles(const Case& c, PackingReport* report, const StopToken& stop) {
  if (!c.init_from_csv()) return prepare_blob(blob_spec_from_case(c), report, true, stop);
  const std::string path = c.init_csv_path();
  Particles p = read_particle_csv(path, c.particles.density);
  check_start_particles(c, p, path);
  if (report) *report = PackingReport{};
  return p;
}

Grid grid_from_case(const Case& c) {
  Grid g;
  g.nx = int(c.grid.cells[0]), g.ny = int(c.grid.cells[1]), g.nz = int(c.grid.cells[2]);
  g.dx = c.domain.size[0] / g.nx, g.dy = c.domain.size[1] / g.ny, g.dz = c.domain.size[2] / g.nz;
  return g;
}

std::unique_ptr<Coupling> Simulation::make_coupling(const Case& c) {
  if (!c.fluid.enabled) return nullptr;
  FluidSettings fluid;
  fluid.density = c.fluid.density;
  fluid.viscosity = c.fluid.viscosity;
  fluid.open_top = c.fluid.open_top;
  fluid.free_slip = c.fluid.free_slip_walls;
  fluid.divergence_tolerance = c.fluid.divergence_tolerance;
  fluid.dev2_stress = c.fluid.dev2_stress;
  fluid.time_scheme = c.fluid.time_scheme == "euler" ? TimeScheme::ImplicitEuler : TimeScheme::AdamsBashforth2;
  fluid.convection = c.fluid.convection == "limited-linear" ? Convection::LimitedLinear : Convection::Upwind3;
  CouplingSettings cs;
  cs.dem_dt = c.time.dem_dt;
  cs.dem_steps = std::llround(c.time.cfd_dt / c.time.dem_dt);
  cs.smoothing_length = c.coupling.smoothing_length;
  cs.min_void_fraction = c.fluid.min_void_fraction;
  cs.drag_every_dem_step = c.coupling.drag_every_dem_step;
  cs.void_fraction_rate = c.fluid.void_fraction_rate;
  cs.cell_sampling = c.coupling.sampling == "cell";
  cs.cell_deposit = c.coupling.void_fraction_deposit == "cell";
  cs.lagged_forces = c.coupling.lagged_forces;
  cs.max_speed = max_particle_speed(c);
  LiquidProperties liquid{c.fluid.density, c.fluid.viscosity, {c.gravity[0], c.gravity[1], c.gravity[2]}};
  return std::make_unique<Coupling>(grid_from_case(c), fluid, cs, liquid,
                                    apply_drag_effects(c, make_drag_model(c.coupling.drag)), make_fluid_forces(c));
}

std::vector<std::unique_ptr<ForceModel>> Simulation::force_models(const Case& c, Coupling* coupling) {
  auto forces = make_force_models(c);
  if (coupling) forces.push_back(coupling->make_particle_forces());
  return forces;
}

Simulation::Simulation(const Case& c, std::unique_ptr<Coupling> coupling, DemSolver dem)
    : case_(c), coupling_(std::move(coupling)), dem_(std::move(dem)) {}

Simulation::Simulation(const Case& c, Particles initial)
    : case_(c),
      coupling_(make_coupling(c)),
      dem_(dem_settings_from_case(c), std::move(initial), force_models(c, coupling_.get())) {
  // Effects on the state at the release (the sampler's withdrawal), before the forces of that state.
  std::vector<Vec3> velocity = dem_.particles().velocity;
  const BlobSpec blob = blob_spec_from_case(c);
  ReleaseState release(dem_.particles().position, velocity, coupling_ ? &coupling_->fluid() : nullptr, blob);
  apply_release_effects(c, release);
  if (velocity != dem_.particles().velocity) dem_.set_velocities(velocity);
  dem_.advance(0);  // the forces at t = 0 (LIGGGHTS's setup), so the state at the release is complete
}

Simulation::Simulation(const Case& c, BinaryReader& in)
    : case_(c),
      coupling_(make_coupling(c)),
      dem_(DemSolver::load(in, dem_settings_from_case(c), force_models(c, coupling_.get()))) {
  // A restored particle lies in the tank, give or take the overlap a wall contact allows.
  const Particles& p = dem_.particles();
  for (size_t i = 0; i < p.size(); ++i)
    for (int a = 0; a < 3; ++a) {
      const double v = a == 0 ? p.position[i].x : a == 1 ? p.position[i].y : p.position[i].z;
      if (v < -p.radius[i] || v > c.domain.size[size_t(a)] + p.radius[i])
        throw InputError("checkpoint: particle " + std::to_string(p.id[i]) + " lies outside the tank");
    }
  const bool had_liquid = in.scalar<uint8_t>() != 0;
  if (had_liquid != bool(coupling_))
    throw InputError("checkpoint: written with fluid.enabled = " + std::string(had_liquid ? "true" : "false") +
                     ", the case says otherwise");
  if (coupling_) coupling_->load(in);
}

void Simulation::advance(int64_t steps) {
  if (!coupling_) {  // the coupled run's health check, at the same interval
    const double max_speed = max_particle_speed(case_);
    for (int64_t done = 0; done < steps;) {
      const int64_t n = std::min(kHealthCheckSteps, steps - done);
      dem_.advance(n);
      done += n;
      check_particle_health(dem_.particles(), max_speed, dem_.step(), dem_.dt());
    }
    return;
  }
  for (int64_t done = 0; done < steps; done += coupling_->dem_steps()) coupling_->advance(dem_);
}

void Simulation::save(BinaryWriter& out) const {
  dem_.save(out);
  out.scalar<uint8_t>(coupling_ != nullptr);
  if (coupling_) coupling_->save(out);
}

}  // namespace cohesim
