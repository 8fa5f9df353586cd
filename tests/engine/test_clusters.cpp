// Clusters of touching particles: known arrangements, and the same partition as a brute-force search.
#include <gtest/gtest.h>

#include <map>
#include <random>

#include "engine/clusters.hpp"

using namespace cohesim;

TEST(Clusters, ChainsGroupsAndLoneParticlesAreRankedBySize) {
  const double r = 2.65e-4;
  std::vector<Vec3> x;
  for (int i = 0; i < 10; ++i) x.push_back({0.01 + 1.9 * r * i, 0.02, 0.05});  // a chain of 10
  x.push_back({0.03, 0.03, 0.03});                                             // one alone
  for (int i = 0; i < 3; ++i) x.push_back({0.04, 0.04 + 1.95 * r * i, 0.1});   // a group of 3
  const std::vector<double> radius(x.size(), r);
  const std::vector<int> l = cluster_labels(x, radius);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(l[size_t(i)], 0);
  EXPECT_EQ(l[10], 2);
  for (int i = 11; i < 14; ++i) EXPECT_EQ(l[size_t(i)], 1);
  // Just apart: two clusters; a gap bridges them.
  const std::vector<Vec3> pair = {{0.0, 0.0, 0.0}, {2.01 * r, 0.0, 0.0}};
  EXPECT_NE(cluster_labels(pair, {r, r})[0], cluster_labels(pair, {r, r})[1]);
  EXPECT_EQ(cluster_labels(pair, {r, r}, 0.02 * r)[1], 0);
}

TEST(Clusters, SamePartitionAsBruteForce) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 0.004), s(0.8, 1.2);
  std::vector<Vec3> x;
  std::vector<double> r;
  for (int i = 0; i < 600; ++i) x.push_back({u(rng), u(rng), u(rng)}), r.push_back(1.2e-4 * s(rng));
  const std::vector<int> l = cluster_labels(x, r);
  // Brute force: flood fill over all pairs.
  std::vector<int> b(x.size(), -1);
  int next = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    if (b[i] >= 0) continue;
    std::vector<size_t> stack = {i};
    b[i] = next;
    while (!stack.empty()) {
      const size_t a = stack.back();
      stack.pop_back();
      for (size_t c = 0; c < x.size(); ++c)
        if (b[c] < 0 && norm(x[a] - x[c]) < r[a] + r[c]) b[c] = next, stack.push_back(c);
    }
    ++next;
  }
  // Same partition: the labels map one to one.
  std::map<int, int> map;
  for (size_t i = 0; i < x.size(); ++i) {
    const auto [it, fresh] = map.emplace(l[i], b[i]);
    EXPECT_EQ(it->second, b[i]) << i;
  }
  EXPECT_EQ(int(map.size()), next);
  EXPECT_GT(next, 20);  // a real mix of clusters
  EXPECT_LT(next, 590);
}
