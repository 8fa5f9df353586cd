// CFD-DEM coupling: the void fraction conserves solid volume, a lone particle settles at the Di Felice
// terminal velocity, the drag the liquid receives is exactly what the particles receive, and a settled
// suspension rests on the floor with its buoyant weight.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "engine/case.hpp"
#include "engine/simulation.hpp"
#include "engine/validation.hpp"
#include "engine/void_fraction.hpp"

using namespace cohesim;

namespace {

// The paper's case with a smaller blob (`count` particles in a cylinder of diameter = height = size) on
// the quick grid (2 mm cells).
Case blob_case(int count, double size) {
  char text[160];
  std::snprintf(text, sizeof text,
                "[particles]\ncount = %d\nblob_diameter = %g\nblob_height = %g\n[grid]\ncells = [30, 30, 100]\n", count,
                size, size);
  return case_from_toml_text(text, "blob.toml");
}

}  // namespace

TEST(VoidFraction, ConservesSolidVolumeAndStaysInRange) {
  Grid g;
  g.nx = g.ny = 10, g.nz = 20, g.dx = g.dy = g.dz = 1e-3;
  Particles p;
  double volume = 0;
  for (int a = 0; a < 8; ++a)
    for (int b = 0; b < 8; ++b) {
      // Some in the middle, some pressed against the walls and in the corners.
      const double x = 0.27e-3 + a * 1.2e-3, y = 0.27e-3 + b * 1.2e-3;
      p.add({x, y, 5e-3 + 0.1e-3 * a}, 265e-6, 853.0);
      volume += 4.0 / 3.0 * std::numbers::pi * std::pow(265e-6, 3);
    }
  ScalarField eps(g.extent(-1), 1, 1.0);
  for (double length : {0.0, 1e-3, 3e-3}) {
    compute_void_fraction(g, p, length, eps);
    EXPECT_NEAR(solid_volume(g, eps), volume, 1e-14 * volume) << "smoothing " << length;
    for (int k = 0; k < g.nz; ++k)
      for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) {
          EXPECT_LE(eps(i, j, k), 1.0);
          EXPECT_GT(eps(i, j, k), 0.0);
        }
  }
}

TEST(Coupling, LoneParticleSettlesAtTheDiFeliceTerminalVelocity) {
  const double vt = difelice_terminal_velocity(530e-6, 853, 700, 0.591e-3, 9.81);
  EXPECT_NEAR(vt, 0.0194, 0.0001);  // docs/validation.md: 0.0194 m/s, Re = 12.2
  EXPECT_NEAR(schiller_naumann_terminal_velocity(530e-6, 853, 700, 0.591e-3, 9.81), 0.0210, 0.0001);
  // 2 mm cells: within 3%. The particle drags some liquid along, so it falls a little faster.
  const double v = lone_particle_speed(case_from_toml_text("[grid]\ncells = [30, 30, 100]\n", "lone.toml"), 0.25);
  EXPECT_NEAR(v, vt, 0.03 * vt) << "v = " << v;
  EXPECT_GT(v, vt);
}

TEST(Coupling, DragReEvaluatedEveryDemStepGivesTheSameTerminalVelocity) {
  const double vt = difelice_terminal_velocity(530e-6, 853, 700, 0.591e-3, 9.81);
  const double v = lone_particle_speed(
      case_from_toml_text("[grid]\ncells = [30, 30, 100]\n[coupling]\ndrag_every_dem_step = true\n", "lone.toml"),
      0.25);
  EXPECT_NEAR(v, vt, 0.03 * vt) << "v = " << v;
}

TEST(Coupling, DragExchangeIsEqualAndOppositeEveryStep) {
  Case c = blob_case(300, 0.004);
  Simulation sim(c, initial_particles(c));
  sim.advance(100);  // at rest, nothing to exchange yet
  for (int step = 0; step < 40; ++step) {
    sim.advance(100);
    const Coupling& cp = *sim.coupling();
    ASSERT_GT(norm(cp.drag_on_particles()), 0.0);
    EXPECT_LT(cp.momentum_exchange_error(), 1e-12) << "coupling step " << step;
  }
  EXPECT_LT(sim.dem().particles().velocity[0].z, 0.0);  // falling
}

TEST(Coupling, OneAndTwoThreadsGiveTheSameState) {
  // The liquid's sums run per z-plane and the particle-to-grid scatters per z-slab, each in a fixed order:
  // a falling cohesive blob reaches the same bits on 1 and 2 threads (particles and liquid).
  Case c = blob_case(1200, 0.006);
  const Particles start = initial_particles(c);
  auto run = [&](int threads) {
    c.run.threads = threads;
    const int before = omp_get_max_threads();
    omp_set_num_threads(threads);
    Simulation sim(c, start);
    sim.advance(100 * 30);
    omp_set_num_threads(before);
    EXPECT_GT(norm(sim.coupling()->drag_on_particles()), 0.0);
    return std::pair{sim.dem().state_hash(), sim.coupling()->fluid().kinetic_energy()};
  };
  const auto one = run(1), two = run(2);
  EXPECT_EQ(one.first, two.first);
  EXPECT_EQ(one.second, two.second);  // exactly
}

TEST(Coupling, SettledSuspensionRestsWithItsBuoyantWeight) {
  // 200 particles settling onto the floor of a closed 10 × 10 × 20 mm box of liquid.
  Case c = case_from_toml_text(R"(
[particles]
count = 200
blob_diameter = 0.006
blob_height = 0.004
blob_top_depth = 0.002
[domain]
size = [0.01, 0.01, 0.02]
[grid]
cells = [5, 5, 10]
[fluid]
open_top = false
[cohesion]
model = "none"
)",
                               "box.toml");
  Particles p = initial_particles(c);
  for (auto& x : p.position) x.z -= 0.009;  // start near the floor
  Simulation sim(c, p);
  sim.advance(100 * 4000);  // 2 s
  const Particles& q = sim.dem().particles();
  const double g = 9.81, rho_f = 700;
  double buoyant_weight = 0, total = 0, weight = 0, liquid = 0;
  for (size_t i = 0; i < q.size(); ++i) {
    const double v = 4.0 / 3.0 * std::numbers::pi * std::pow(q.radius[i], 3);
    buoyant_weight += (q.mass[i] - rho_f * v) * g;
    total += q.force[i].z;  // pair forces cancel: walls + gravity + liquid
    weight -= q.mass[i] * g;
    liquid += q.fluid_force[i].z;
    EXPECT_LT(norm(q.velocity[i]), 1e-3);
  }
  const double walls = total - weight - liquid;
  EXPECT_NEAR(walls, buoyant_weight, 0.01 * buoyant_weight);
}
