// The same state on 1 and 2 threads, bit for bit: pair forces are summed per particle in a fixed order.
#include <gtest/gtest.h>
#include <omp.h>

#include <random>

#include "engine/dem_fixture.hpp"
#include "engine/dem_solver.hpp"

using namespace cohesim;
using namespace cohesim::test;

namespace {

// A loose, cohesive, polydisperse cloud falling onto the floor of a box, with walls, friction and rolling.
uint64_t run(int threads, double rolling) {
  World world(law(0.5, 0.3, CohesionModel::sjkr2, 5000.0, rolling), 5e-6);
  world.settings.threads = threads;
  world.settings.walls = tank_walls({0.006, 0.006, 0.02});
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int a = 0; a < 10; ++a)
    for (int b = 0; b < 10; ++b)
      for (int c = 0; c < 12; ++c)
        world.add({0.0006 + 0.00054 * a, 0.0006 + 0.00054 * b, 0.0005 + 0.00054 * c},
                  {0.01 * (u(rng) - 0.5), 0.01 * (u(rng) - 0.5), -0.05 * u(rng)}, kRadius * (0.9 + 0.1 * u(rng)));
  world.forces.push_back(make_gravity({0, 0, -9.81}));
  world.forces.push_back(make_linear_drag(3e-6));
  DemSolver dem = world.build();
  dem.advance(3000);
  EXPECT_GT(dem.contact_stats().contacts, 500u);
  EXPECT_GT(dem.neighbors().builds(), 2u);
  return dem.state_hash();
}

}  // namespace

TEST(Determinism, OneAndTwoThreadsGiveTheSameState) {
  EXPECT_EQ(run(1, 0.0), run(2, 0.0));
  EXPECT_EQ(run(1, 0.1), run(2, 0.1));
  EXPECT_EQ(run(1, 0.0), run(3, 0.0));
}

TEST(Determinism, SameInputSameHash) { EXPECT_EQ(run(2, 0.0), run(2, 0.0)); }

TEST(Determinism, HashSeesTheState) { EXPECT_NE(run(1, 0.0), run(1, 0.1)); }
