// The same state on 1 and 2 threads, bit for bit: pair forces are summed per particle in a fixed order.
#include <gtest/gtest.h>
#include <omp.h>

#include <random>

#include "engine/balanced_rows.hpp"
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

// The rows of a box shared by cost: every row exactly once, each thread one contiguous run in storage
// order, and each share within one heavy row of an even split of the cost.
TEST(BalancedRows, EveryRowOnceInRunsOfEvenCost) {
  const int j0 = 1, j1 = 13, k0 = 2, k1 = 23, ny = j1 - j0, rows = ny * (k1 - k0);
  CellBox heavy;
  heavy.lo = {0, 4, 10}, heavy.hi = {5, 9, 17};
  const int heavy_cost = 3;
  auto cost_of = [&](int j, int k) { return heavy.meets_row(j, k) ? heavy_cost : 1; };
  int total = 0;
  for (int k = k0; k < k1; ++k)
    for (int j = j0; j < j1; ++j) total += cost_of(j, k);
  for (int nt : {1, 2, 3, 5}) {
    std::vector<int> owner(size_t(rows), -1), cost(size_t(nt), 0);
#pragma omp parallel num_threads(nt)
    {
      const int t = omp_get_thread_num();
      for_balanced_rows(j0, j1, k0, k1, heavy, heavy_cost, [&](int j, int k) {
        const size_t r = size_t((k - k0) * ny + (j - j0));
#pragma omp critical
        {
          EXPECT_EQ(owner[r], -1) << "row visited twice";
          owner[r] = t, cost[size_t(t)] += cost_of(j, k);
        }
      });
    }
    for (size_t r = 0; r < owner.size(); ++r) {
      ASSERT_GE(owner[r], 0) << "row " << r << " not visited on " << nt << " threads";
      if (r) {
        EXPECT_GE(owner[r], owner[r - 1]) << "runs not contiguous";
      }
    }
    for (int t = 0; t < nt; ++t) EXPECT_NEAR(cost[size_t(t)], double(total) / nt, heavy_cost) << nt << " threads";
  }
}

TEST(BalancedRows, PlanesCoverTheBoxInOrder) {
  const int ny = 10, nz = 40;
  CellBox heavy;
  heavy.lo = {0, 0, 0}, heavy.hi = {3, 10, 12};  // the first 12 planes weigh twice the others
  for (int nt : {1, 2, 3}) {
    std::vector<std::pair<int, int>> span(static_cast<size_t>(nt));
#pragma omp parallel num_threads(nt)
    span[size_t(omp_get_thread_num())] = balanced_planes(ny, nz, heavy, 2);
    EXPECT_EQ(span.front().first, 0);
    EXPECT_EQ(span.back().second, nz);
    for (size_t t = 1; t < span.size(); ++t) EXPECT_EQ(span[t].first, span[t - 1].second);
    if (nt == 2) {
      EXPECT_LT(span[0].second, nz / 2);  // the heavy planes make the first share shorter
    }
  }
}
