#include "engine/clusters.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <unordered_map>

namespace cohesim {
namespace {

struct UnionFind {
  std::vector<size_t> parent;
  explicit UnionFind(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), size_t(0)); }
  size_t find(size_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  }
  void unite(size_t a, size_t b) {
    a = find(a), b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

}  // namespace

std::vector<int> cluster_labels(const std::vector<Vec3>& x, const std::vector<double>& r, double gap) {
  const size_t n = x.size();
  if (n == 0) return {};
  // Cells of the largest contact distance: touching pairs lie in neighbouring cells.
  const double h = 2.0 * *std::max_element(r.begin(), r.end()) + gap;
  auto cell = [&](const Vec3& p) {
    return std::array<long, 3>{long(std::floor(p.x / h)), long(std::floor(p.y / h)), long(std::floor(p.z / h))};
  };
  auto key = [](long a, long b, long c) { return (a * 73856093L) ^ (b * 19349663L) ^ (c * 83492791L); };
  std::unordered_map<long, std::vector<size_t>> cells;
  for (size_t i = 0; i < n; ++i) {
    const auto c = cell(x[i]);
    cells[key(c[0], c[1], c[2])].push_back(i);
  }
  UnionFind uf(n);
  for (size_t i = 0; i < n; ++i) {
    const auto c = cell(x[i]);
    for (long a = -1; a <= 1; ++a)
      for (long b = -1; b <= 1; ++b)
        for (long d = -1; d <= 1; ++d) {
          const auto it = cells.find(key(c[0] + a, c[1] + b, c[2] + d));
          if (it == cells.end()) continue;
          for (size_t j : it->second) {
            if (j <= i) continue;
            const double reach = r[i] + r[j] + gap;
            const Vec3 dx = x[i] - x[j];
            if (dot(dx, dx) < reach * reach) uf.unite(i, j);
          }
        }
  }
  // Rank the clusters by size (largest first; ties by their lowest particle index, the root).
  std::vector<size_t> size(n, 0);
  for (size_t i = 0; i < n; ++i) ++size[uf.find(i)];
  std::vector<size_t> roots;
  for (size_t i = 0; i < n; ++i)
    if (uf.find(i) == i) roots.push_back(i);
  std::stable_sort(roots.begin(), roots.end(), [&](size_t a, size_t b) { return size[a] > size[b]; });
  std::vector<int> rank(n, -1), labels(n);
  for (size_t k = 0; k < roots.size(); ++k) rank[roots[k]] = int(k);
  for (size_t i = 0; i < n; ++i) labels[i] = rank[uf.find(i)];
  return labels;
}

}  // namespace cohesim
