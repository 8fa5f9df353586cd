// The coupling options that reproduce CFDEMcoupling's defaults (the as-published cases): a particle sampling
// its own cell, each volume point deposited in its own cell, continuity without ∂ε/∂t, and forces from the
// liquid before its step. Each is checked against what it must compute, and against the default it replaces.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "engine/case.hpp"
#include "engine/grid_interpolation.hpp"
#include "engine/metrics.hpp"
#include "engine/simulation.hpp"
#include "engine/void_fraction.hpp"

using namespace cohesim;

namespace {

Grid small_grid() {
  Grid g;
  g.nx = 6, g.ny = 5, g.nz = 8, g.dx = 1e-3, g.dy = 1.2e-3, g.dz = 0.8e-3;
  return g;
}

// A small closed box of liquid with a falling blob of 120 particles: gravity, drag only.
Case falling_blob(const char* extra) {
  std::string text = R"(
[particles]
count = 120
blob_diameter = 0.004
blob_height = 0.004
blob_top_depth = 0.003
[domain]
size = [0.012, 0.012, 0.02]
[grid]
cells = [12, 12, 20]
[fluid]
open_top = false
[coupling]
pressure_gradient = false
viscous = false
buoyancy = false
)";
  return case_from_toml_text(text + extra, "blob.toml");
}

}  // namespace

TEST(GridInterpolation, OwnCellStencilTakesTheValuesOfTheCellHoldingThePoint) {
  const Grid g = small_grid();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> value(-1.0, 1.0), frac(0.01, 0.99);
  ScalarField u(g.extent(0), 2), eps(g.extent(-1), 1);
  for (double& x : u.storage()) x = value(rng);
  for (double& x : eps.storage()) x = value(rng);
  for (int trial = 0; trial < 200; ++trial) {
    const int i = trial % g.nx, j = (trial / 3) % g.ny, k = (trial / 7) % g.nz;
    const Vec3 x{(i + frac(rng)) * g.dx, (j + frac(rng)) * g.dy, (k + frac(rng)) * g.dz};
    EXPECT_EQ(own_cell_stencil(g, x).sample(eps), eps(i, j, k));
    // The cell-centre velocity: the mean of the cell's two faces; a wall face gives its half to the other.
    const double expected = i == 0 ? u(1, j, k) : i == g.nx - 1 ? u(i, j, k) : 0.5 * (u(i, j, k) + u(i + 1, j, k));
    EXPECT_DOUBLE_EQ(own_cell_face_stencil(g, x, 0, false).sample(u), expected) << i << " " << j << " " << k;
    double total = 0.0;
    own_cell_face_stencil(g, x, 0, false).for_each([&](int, int, int, double w) { total += w; });
    EXPECT_DOUBLE_EQ(total, 1.0);
  }
}

TEST(VoidFraction, OwnCellDepositPutsEachPointInTheCellHoldingIt) {
  Grid g;
  g.nx = g.ny = g.nz = 6, g.dx = g.dy = g.dz = 1e-3;
  Particles p;
  const double r = 0.3e-3;  // all 29 points (within 0.92 r) inside the cell of the centre
  p.add({2.5e-3, 3.5e-3, 1.5e-3}, r, 853.0);
  const double solid = 4.0 / 3.0 * std::numbers::pi * r * r * r / g.cell_volume();
  VoidFraction own(g, 0.0, true), linear(g, 0.0, false);
  own.update(p), linear.update(p);
  EXPECT_NEAR(own.field()(2, 3, 1), 1.0 - solid, 1e-15);
  EXPECT_EQ(own.field()(3, 3, 1), 1.0);
  EXPECT_EQ(own.field()(2, 2, 1), 1.0);
  // The linear deposit of a particle at a cell centre spreads its outer points' shares to the neighbours.
  EXPECT_GT(linear.field()(2, 3, 1), 1.0 - solid + 0.1 * solid);
  EXPECT_LT(linear.field()(3, 3, 1), 1.0);
  // A particle across a cell face: its points split between the two cells, the volume kept.
  Particles q;
  q.add({3.0e-3 + 0.1e-3, 2.5e-3, 2.5e-3}, 0.45e-3, 853.0);
  VoidFraction split(g, 0.0, true);
  split.update(q);
  const double total = 4.0 / 3.0 * std::numbers::pi * std::pow(0.45e-3, 3);
  EXPECT_NEAR(solid_volume(g, split.field()), total, 1e-14 * total);
  EXPECT_LT(split.field()(2, 2, 2), 1.0);
  EXPECT_LT(split.field()(3, 2, 2), split.field()(2, 2, 2));  // the centre and most points sit in cell 3
}

TEST(Coupling, CellSamplingReturnsExactlyTheDragTheParticlesReceive) {
  Case c = falling_blob("sampling = \"cell\"\nvoid_fraction_deposit = \"cell\"\nsmoothing_length = 0.0\n");
  Simulation sim(c, initial_particles(c));
  sim.advance(100);
  for (int step = 0; step < 20; ++step) {
    sim.advance(100);
    ASSERT_GT(norm(sim.coupling()->drag_on_particles()), 0.0);
    EXPECT_LT(sim.coupling()->momentum_exchange_error(), 1e-12) << "coupling step " << step;
  }
}

TEST(Coupling, WithoutTheVoidFractionRateTheParticlesDisplaceNoLiquid) {
  // No drag and no liquid forces: the only thing that moves the liquid is the volume the falling particles
  // leave and take (∂ε/∂t in the continuity equation). Without it, ∇·(εu) = 0 holds at u = 0.
  auto fluid_speed = [](bool rate) {
    Case c = falling_blob("drag = \"none\"\n");
    c.fluid.void_fraction_rate = rate;
    Simulation sim(c, initial_particles(c));
    sim.advance(100 * 20);
    EXPECT_LT(sim.dem().particles().velocity[0].z, -0.05);  // falling freely
    return sim.coupling()->fluid().max_speed();
  };
  EXPECT_GT(fluid_speed(true), 1e-3);
  EXPECT_EQ(fluid_speed(false), 0.0);
}

TEST(Coupling, LaggedForcesComeFromTheLiquidBeforeItsStep) {
  // Released at rest, the first interval leaves the liquid at rest (no drag source, no ∂ε/∂t yet). In the
  // second, forces from that liquid are the drag −βu_p, parallel to each particle's velocity; from the
  // liquid just stepped (dragged along) they are not, and only they balance what the liquid received.
  auto second_interval = [](bool lagged) {
    Case c = falling_blob(lagged ? "lagged_forces = true\n" : "");
    Simulation sim(c, initial_particles(c));
    sim.advance(100);
    const Particles& p = sim.dem().particles();
    std::vector<Vec3> at_coupling(p.size());  // by id: the velocities the second interval's forces see
    for (size_t i = 0; i < p.size(); ++i) at_coupling[p.id[i]] = p.velocity[i];
    sim.advance(100);
    std::vector<Vec3> force(p.size()), torque(p.size());
    sim.coupling()->make_particle_forces()->add(p, 0, p.size(), force, torque);
    double worst = 0.0;  // |F × u_p| / (|F| |u_p|), the sine of the angle between them
    for (size_t i = 0; i < p.size(); ++i) {
      const Vec3 f = force[i], v = at_coupling[p.id[i]];
      worst = std::max(worst, norm(cross(f, v)) / (norm(f) * norm(v)));
    }
    return std::pair{worst, sim.coupling()->momentum_exchange_error()};
  };
  const auto lagged = second_interval(true), fresh = second_interval(false);
  EXPECT_LT(lagged.first, 1e-12);
  EXPECT_GT(fresh.first, 1e-6);
  EXPECT_LT(fresh.second, 1e-12);
  EXPECT_GT(lagged.second, 1e-6);
}

TEST(Metrics, HydrodynamicForceWithoutBuoyancyTakesAwayExactlyTheArchimedesForce) {
  for (bool buoyancy : {true, false}) {
    Case c = falling_blob("");
    c.coupling.pressure_gradient = c.coupling.viscous = true, c.coupling.buoyancy = buoyancy;
    Simulation sim(c, initial_particles(c));
    sim.advance(100 * 10);
    const MetricsRow row = measure_metrics(sim.dem(), 0.005, nullptr, sim.coupling());
    const double r = sim.dem().particles().radius[0];
    const double archimedes = c.fluid.density * 9.81 * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    ASSERT_GT(row.mean_hydro_force_no_buoyancy, 0.0);  // the drag holds the falling particles back
    EXPECT_NEAR(row.mean_hydro_force - row.mean_hydro_force_no_buoyancy, buoyancy ? archimedes : 0.0,
                1e-12 * archimedes);
  }
}
