#include "engine/coupling.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

#include "engine/binary_io.hpp"
#include "engine/errors.hpp"
#include "engine/slab_scatter.hpp"
#include "engine/void_fraction.hpp"

namespace cohesim {

// The liquid's forces as the DEM solver sees them: the forces of the last coupling step, by particle id,
// plus (when asked) the drag re-evaluated at the particle's current position and velocity.
class LiquidForcesOnParticles final : public ForceModel {
 public:
  explicit LiquidForcesOnParticles(const Coupling& c) : c_(c) {}
  std::string name() const override { return "liquid"; }
  bool fluid() const override { return true; }
  void add(const Particles& p, size_t begin, size_t end, std::vector<Vec3>& force, std::vector<Vec3>&) const override {
    const auto& held = c_.held_by_id_;
    if (held.size() != p.size()) return;  // before the first coupling step
    if (p.permutations == c_.held_order_)
      for (size_t i = begin; i < end; ++i) force[i] += c_.held_in_order_[i];
    else
      for (size_t i = begin; i < end; ++i) force[i] += held[p.id[i]];
    if (!c_.settings_.drag_every_dem_step || !c_.drag_) return;
    for (size_t i = begin; i < end; ++i) {
      const GridStencil s[3] = {c_.face_stencil_at(p.position[i], 0), c_.face_stencil_at(p.position[i], 1),
                                c_.face_stencil_at(p.position[i], 2)};
      const ParticleFlow f = c_.flow_at(p.position[i], s, c_.cell_stencil_at(p.position[i]), false);
      const ParticleState st{p.radius[i], p.mass[i], p.velocity[i]};
      force[i] += (f.velocity - p.velocity[i]) * c_.drag_->coefficient(st, f, c_.liquid_);
    }
  }

 private:
  const Coupling& c_;
};

Coupling::Coupling(const Grid& grid, const FluidSettings& fluid, const CouplingSettings& settings,
                   const LiquidProperties& liquid, std::unique_ptr<DragModel> drag,
                   std::vector<std::unique_ptr<FluidForce>> forces)
    : fluid_(grid, fluid),
      settings_(settings),
      liquid_(liquid),
      drag_(std::move(drag)),
      forces_(std::move(forces)),
      void_fraction_(grid, settings.smoothing_length, settings.cell_deposit) {
  for (const auto& f : forces_) adds_mass_ = adds_mass_ || f->adds_mass();
}

std::unique_ptr<ForceModel> Coupling::make_particle_forces() const {
  return std::make_unique<LiquidForcesOnParticles>(*this);
}

double Coupling::archimedes_share() const {
  double share = 0.0;
  for (const auto& f : forces_) share += f->archimedes_share();
  return share;
}

GridStencil Coupling::face_stencil_at(const Vec3& x, int c) const {
  const bool open = fluid_.settings().open_top;
  return settings_.cell_sampling ? own_cell_face_stencil(grid(), x, c, open) : face_stencil(grid(), x, c, open);
}

GridStencil Coupling::cell_stencil_at(const Vec3& x) const {
  return settings_.cell_sampling ? own_cell_stencil(grid(), x) : cell_stencil(grid(), x);
}

ParticleFlow Coupling::flow_at(const Vec3& x, const GridStencil s[3], const GridStencil& cell, bool gradients) const {
  ParticleFlow f;
  f.velocity = {s[0].sample(fluid_.u()), s[1].sample(fluid_.v()), s[2].sample(fluid_.w())};
  f.void_fraction = cell.sample(fluid_.void_fraction());
  if (!gradients) return f;
  // The pressure gradient and ∇²u on the faces, linearly interpolated (these forces are small and need not
  // mirror anything on the grid).
  const Grid& g = grid();
  const ScalarField& p = fluid_.pressure();
  const bool open = fluid_.settings().open_top;
  double grad[3] = {0, 0, 0}, lap[3] = {0, 0, 0};
  const double h[3] = {g.dx, g.dy, g.dz};
  const double ix2 = 1 / (g.dx * g.dx), iy2 = 1 / (g.dy * g.dy), iz2 = 1 / (g.dz * g.dz);
  for (int c = 0; c < 3; ++c) {
    const int dc[3] = {c == 0, c == 1, c == 2};
    const ScalarField& u = fluid_.velocity(c);
    auto face_gradient = [&](int i, int j, int k, double w) {  // w ∂p/∂x_c on face (i, j, k)
      return w * (p(i, j, k) - p(i - dc[0], j - dc[1], k - dc[2])) / h[c];
    };
    // (CFDEMcoupling's gradPForce without interpolation takes the cell's Gauss-linear gradient, the mean of
    // its two faces'; its viscForce in the model-A tutorial interpolates, as here.)
    const GridStencil linear = linear_face_stencil(g, x, c, open);
    linear.for_each([&](int i, int j, int k, double w) {
      if (!settings_.cell_sampling) grad[c] += face_gradient(i, j, k, w);
      const double u0 = u(i, j, k);
      lap[c] +=
          w * ((u(i + 1, j, k) - 2 * u0 + u(i - 1, j, k)) * ix2 + (u(i, j + 1, k) - 2 * u0 + u(i, j - 1, k)) * iy2 +
               (u(i, j, k + 1) - 2 * u0 + u(i, j, k - 1)) * iz2);
    });
    if (settings_.cell_sampling)
      s[c].for_each([&](int i, int j, int k, double w) { grad[c] += face_gradient(i, j, k, w); });
  }
  f.pressure_gradient = {grad[0], grad[1], grad[2]};
  f.velocity_laplacian = {lap[0], lap[1], lap[2]};
  return f;
}

void Coupling::advance(DemSolver& dem) {
  const Particles& p = dem.particles();
  const Grid& g = grid();
  const size_t n = p.size();
  const double dt = cfd_dt();
  check_particle_health(p, settings_.max_speed, dem.step(), settings_.dem_dt);
  using Clock = std::chrono::steady_clock;
  auto lap = [last = Clock::now()](double& into) mutable {
    const auto now = Clock::now();
    into += std::chrono::duration<double>(now - last).count();
    last = now;
  };

  // 1. Void fraction; the first cell (in storage order) below the floor stops the run.
  const CellBox changed = void_fraction_.update(p);
  const ScalarField& eps = void_fraction_.field();
  long long first_low = std::numeric_limits<long long>::max();
#pragma omp parallel for schedule(static) reduction(min : first_low)
  for (int k = changed.lo[2]; k < changed.hi[2]; ++k)
    for (int j = changed.lo[1]; j < changed.hi[1]; ++j)
      for (int i = changed.lo[0]; i < changed.hi[0]; ++i)
        if (eps(i, j, k) < settings_.min_void_fraction)
          first_low = std::min(first_low, (static_cast<long long>(k) * g.ny + j) * g.nx + i);
  if (first_low != std::numeric_limits<long long>::max()) {
    const int i = int(first_low % g.nx), j = int(first_low / g.nx % g.ny), k = int(first_low / (g.nx * g.ny));
    char msg[240];
    std::snprintf(msg, sizeof msg,
                  "void fraction %.3f in cell (%d, %d, %d) after %lld coupling steps is below "
                  "fluid.min_void_fraction = %.3g: particles are packed beyond what the drag model holds",
                  eps(i, j, k), i, j, k, (long long)interval_, settings_.min_void_fraction);
    throw SimulationError(msg);
  }
  // (without the rate, ∂ε/∂t = 0 and the projection enforces ∇·(εu) = 0, CFDEMcoupling's default)
  fluid_.set_void_fraction(eps, has_previous_void_fraction_ && settings_.void_fraction_rate ? dt : 0.0, changed);
  has_previous_void_fraction_ = true;
  lap(times_.void_fraction);

  // 2. Drag coefficients from the liquid as it is, spread to the faces. The faces the particles' stencils
  // reach (this step and the last: those are the faces to clear) are found in the same pass.
  faces_.resize(n), cells_.resize(n), beta_.assign(n, 0.0), drag_force_.resize(n);
  auto& faces = faces_;
  auto& cells = cells_;
  auto& beta = beta_;
  int r_lo0 = g.nx + 1, r_lo1 = g.ny + 1, r_lo2 = g.nz + 1, r_hi0 = 0, r_hi1 = 0, r_hi2 = 0;
#pragma omp parallel for schedule(static) reduction(min : r_lo0, r_lo1, r_lo2) reduction(max : r_hi0, r_hi1, r_hi2)
  for (size_t i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c) {
      const GridStencil s = face_stencil_at(p.position[i], c);
      faces[i][size_t(c)] = s;
      r_lo0 = std::min(r_lo0, s.i[0]), r_lo1 = std::min(r_lo1, s.j[0]), r_lo2 = std::min(r_lo2, s.k[0]);
      r_hi0 = std::max(r_hi0, s.i[2] + 1), r_hi1 = std::max(r_hi1, s.j[2] + 1), r_hi2 = std::max(r_hi2, s.k[2] + 1);
    }
    cells[i] = cell_stencil_at(p.position[i]);
    if (drag_) {
      const ParticleFlow f = flow_at(p.position[i], faces[i].data(), cells[i], false);
      beta[i] = drag_->coefficient({p.radius[i], p.mass[i], p.velocity[i]}, f, liquid_);
    }
  }
  const double inv_v = 1.0 / g.cell_volume();
  CellBox reach;
  if (n) reach = {{r_lo0, r_lo1, r_lo2}, {r_hi0, r_hi1, r_hi2}};
  const CellBox clear = reach.united(drag_reach_);
  drag_reach_ = reach;
  for (int c = 0; c < 3; ++c) {
    ScalarField& kf = fluid_.drag_coefficient(c, clear);
    ScalarField& ks = fluid_.drag_source(c, clear);
    const auto e = kf.extent();
#pragma omp parallel for schedule(static)
    for (int k = clear.lo[2]; k < std::min(clear.hi[2], e[2]); ++k)
      for (int j = clear.lo[1]; j < std::min(clear.hi[1], e[1]); ++j)
        for (int i = clear.lo[0]; i < std::min(clear.hi[0], e[0]); ++i) kf(i, j, k) = 0.0, ks(i, j, k) = 0.0;
    // Each face sums its particles in storage order (slab_scatter.hpp): the same bits on any thread count.
    scatter_in_z_slabs(
        e[2], n,
        [&](size_t i) {
          const GridStencil& s = faces[i][size_t(c)];
          return std::pair{std::max(0, s.k[0]), std::min(e[2] - 1, s.k[2])};
        },
        [&](size_t i, int k0, int k1) {
          const double b = beta[i] * inv_v;
          const double vc = c == 0 ? p.velocity[i].x : c == 1 ? p.velocity[i].y : p.velocity[i].z;
          faces[i][size_t(c)].for_each([&](int a, int bb, int cc, double w) {
            if (cc < k0 || cc >= k1) return;
            kf(a, bb, cc) += w * b;
            ks(a, bb, cc) += w * b * vc;
          });
        });
  }

  lap(times_.drag);

  // 3. The liquid, and 4. the forces on the particles from it and the mass it adds to them: from the liquid
  // just computed, or (lagged_forces) from the liquid before its step, as CFDEMcoupling's cfdemCloud::evolve
  // sets the forces before the solver advances U.
  if (settings_.lagged_forces) forces_on_particles(dem), lap(times_.forces);
  last_step_ = fluid_.step(dt);
  last_cfl_ = fluid_.check_health(settings_.max_speed, dt).cfl;
  if (last_cfl_ > settings_.max_cfl) {
    char msg[200];
    std::snprintf(msg, sizeof msg, "CFL number %.3g exceeds %.2g after %lld coupling steps: lower time.cfd_dt",
                  last_cfl_, settings_.max_cfl, (long long)interval_);
    throw SimulationError(msg);
  }
  lap(times_.fluid);

  if (!settings_.lagged_forces) forces_on_particles(dem), lap(times_.forces);

  // 5. The particles.
  if (adds_mass_) dem.set_added_mass(added_mass_by_id_);
  dem.advance(settings_.dem_steps);
  check_particle_health(dem.particles(), settings_.max_speed, dem.step(), settings_.dem_dt);
  lap(times_.dem);
  ++interval_;
}

void Coupling::forces_on_particles(const DemSolver& dem) {
  const Particles& p = dem.particles();
  const size_t n = p.size();
  const double dt = cfd_dt();
  auto& faces = faces_;
  auto& cells = cells_;
  auto& beta = beta_;
  held_by_id_.assign(n, Vec3{});
  held_in_order_.resize(n);
  held_order_ = p.permutations;
  auto& drag = drag_force_;
  bool vorticity = false;
  for (const auto& model : forces_) {
    model->begin_step(n, double(dem.step()) * settings_.dem_dt + dt, dt);
    vorticity = vorticity || model->needs_vorticity();
  }
  const bool adds_mass = adds_mass_;
  if (adds_mass) added_mass_by_id_.assign(n, 0.0), added_in_order_.resize(n);
#pragma omp parallel for schedule(static)
  for (size_t i = 0; i < n; ++i) {
    ParticleFlow f = flow_at(p.position[i], faces[i].data(), cells[i], true);
    if (vorticity) f.vorticity = vorticity_at(p.position[i]);
    const ParticleState st{p.radius[i], p.mass[i], p.velocity[i], p.id[i]};
    Vec3 total{};
    double added = 0.0;
    for (const auto& model : forces_) {
      total += model->force(st, f, liquid_);
      if (adds_mass) added += model->added_mass(st, f, liquid_);
    }
    if (adds_mass) added_in_order_[i] = added;
    drag[i] = (f.velocity - p.velocity[i]) * beta[i];
    if (!settings_.drag_every_dem_step) total += drag[i];
    held_in_order_[i] = total;
  }
  // By id, on one thread: written from both, the scattered entries would share cache lines between cores.
  for (size_t i = 0; i < n; ++i) held_by_id_[p.id[i]] = held_in_order_[i];
  if (adds_mass)
    for (size_t i = 0; i < n; ++i) added_mass_by_id_[p.id[i]] = added_in_order_[i];
  drag_sum_ = {};
  for (const Vec3& d : drag) drag_sum_ += d;
}

Vec3 Coupling::vorticity_at(const Vec3& x) const {
  // ∇×u by central differences of the interpolated velocity one cell either side (exact for a linear field).
  const Grid& g = grid();
  const bool open = fluid_.settings().open_top;
  const double h[3] = {g.dx, g.dy, g.dz};
  auto sample = [&](int c, Vec3 at) { return face_stencil(g, at, c, open).sample(fluid_.velocity(c)); };
  auto derivative = [&](int c, int a) {  // ∂u_c/∂x_a
    Vec3 up = x, down = x;
    (a == 0 ? up.x : a == 1 ? up.y : up.z) += h[a];
    (a == 0 ? down.x : a == 1 ? down.y : down.z) -= h[a];
    return (sample(c, up) - sample(c, down)) / (2.0 * h[a]);
  };
  return {derivative(2, 1) - derivative(1, 2), derivative(0, 2) - derivative(2, 0),
          derivative(1, 0) - derivative(0, 1)};
}

Vec3 Coupling::drag_on_liquid() const {
  // What the liquid received through its implicit drag: Σ_faces V (K u_s − K u), with the liquid velocity
  // of the last step (the DEM steps since have not changed it).
  const Grid& g = grid();
  double sums[3] = {0, 0, 0};
  for (int c = 0; c < 3; ++c) {
    const ScalarField& kf = fluid_.drag_coefficient(c);
    const ScalarField& ks = fluid_.drag_source(c);
    const ScalarField& u = fluid_.velocity(c);
    const auto e = kf.extent();
    for (int k = 0; k < e[2]; ++k)
      for (int j = 0; j < e[1]; ++j)
        for (int i = 0; i < e[0]; ++i) sums[c] += g.cell_volume() * (ks(i, j, k) - kf(i, j, k) * u(i, j, k));
  }
  return {sums[0], sums[1], sums[2]};
}

double Coupling::momentum_exchange_error() const {
  const double scale = norm(drag_sum_);
  return scale > 0 ? norm(drag_sum_ + drag_on_liquid()) / scale : 0.0;
}

void Coupling::save(BinaryWriter& out) const {
  fluid_.save(out);
  out.scalar<uint8_t>(has_previous_void_fraction_);
  out.scalar(interval_);
  out.array(held_by_id_);
  for (const auto& f : forces_) f->save(out);
}

void Coupling::load(BinaryReader& in) {
  fluid_.load(in);
  has_previous_void_fraction_ = in.scalar<uint8_t>() != 0;
  interval_ = in.scalar<int64_t>();
  in.array(held_by_id_);
  if (interval_ < 0) throw InputError("checkpoint: coupling interval " + std::to_string(interval_));
  for (const Vec3& f : held_by_id_)
    if (!std::isfinite(f.x) || !std::isfinite(f.y) || !std::isfinite(f.z))
      throw InputError("checkpoint: a held liquid force is not finite");
  held_order_ = std::numeric_limits<uint64_t>::max();  // the storage order is not saved: read by id
  for (const auto& f : forces_) f->load(in);
}

}  // namespace cohesim
