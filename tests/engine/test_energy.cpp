// Without damping (e = 1) and without friction the contact forces are conservative: the kinetic energy
// plus the elastic energy (8/15)Y*√R* δ^(5/2) (and the cohesive −2πkR*δ² of sjkr2) is conserved.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "engine/dem_fixture.hpp"
#include "engine/dem_solver.hpp"

using namespace cohesim;
using namespace cohesim::test;

namespace {

double elastic_energy(const DemSolver& dem, const std::vector<Wall>& walls, double k_cohesion) {
  const Particles& p = dem.particles();
  const double y_eff = dem.settings().contact.y_eff;
  double e = 0.0;
  for (size_t i = 0; i < p.size(); ++i) {
    for (size_t j = i + 1; j < p.size(); ++j) {
      const double delta = p.radius[i] + p.radius[j] - norm(p.position[i] - p.position[j]);
      if (delta <= 0) continue;
      const double r_eff = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);
      e += 8.0 / 15.0 * y_eff * std::sqrt(r_eff) * std::pow(delta, 2.5) -
           2.0 * M_PI * k_cohesion * r_eff * delta * delta;
    }
    for (const Wall& w : walls) {
      const WallGap g = wall_gap(std::get<PlaneWall>(w.shape), p.position[i]);
      const double delta = p.radius[i] - g.distance;
      if (delta > 0) e += 8.0 / 15.0 * y_eff * std::sqrt(p.radius[i]) * std::pow(delta, 2.5);
    }
  }
  return e;
}

double energy_drift(double k_cohesion) {
  const double box = 12 * kRadius;
  World world(law(1.0, 0.0, k_cohesion > 0 ? CohesionModel::sjkr2 : CohesionModel::none, k_cohesion), 1e-6);
  world.settings.walls = tank_walls({box, box, box});
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      for (int c = 0; c < 3; ++c)
        world.add({(2 + 4 * a) * kRadius, (2 + 4 * b) * kRadius, (2 + 4 * c) * kRadius},
                  {0.05 * u(rng), 0.05 * u(rng), 0.05 * u(rng)}, kRadius * (0.8 + 0.4 * (u(rng) + 1) / 2));
  const auto walls = world.settings.walls;
  DemSolver dem = world.build();
  dem.advance(0);
  const double e0 = dem.kinetic_energy() + elastic_energy(dem, walls, k_cohesion);
  double worst = 0.0;
  for (int chunk = 0; chunk < 100; ++chunk) {
    dem.advance(1000);
    const double e = dem.kinetic_energy() + elastic_energy(dem, walls, k_cohesion);
    worst = std::max(worst, std::fabs(e - e0) / e0);
  }
  EXPECT_GT(dem.neighbors().builds(), 1u);  // particles moved and collided
  return worst;
}

}  // namespace

TEST(EnergyConservation, HertzWithoutDampingOver1e5Steps) { EXPECT_LT(energy_drift(0.0), 1e-4); }

TEST(EnergyConservation, CohesiveHertzWithoutDampingOver1e5Steps) { EXPECT_LT(energy_drift(4000.0), 1e-4); }
