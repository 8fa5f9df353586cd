// Deterministic parallel scatter of particle contributions to a grid. Each thread owns a contiguous range
// of z-layers [k0, k1) and visits every particle in storage order, adding only to the cells of its own
// layers; so every cell receives its contributions in the order a serial loop gives them, and the sums
// are the same bits whatever the thread count. The layers are split so that each thread sees about the
// same number of particles.
#pragma once

#include <omp.h>

#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

namespace cohesim {

// reach(i) → std::pair<int, int>: the first and last z-layer particle i touches (clipped to [0, nz));
// deposit(i, k0, k1): add particle i's contributions to the cells of the layers k0 ≤ k < k1.
// Call from outside a parallel region.
template <class Reach, class Deposit>
void scatter_in_z_slabs(int nz, size_t n, Reach&& reach, Deposit&& deposit) {
  if (omp_get_max_threads() == 1 || n < 512 || nz < 2) {
    for (size_t i = 0; i < n; ++i) deposit(i, 0, nz);
    return;
  }
  // Particles per layer (by their first layer), summed up: the split points.
  // (counted per thread and added up: integers, the same on any thread count)
  std::vector<size_t> below(size_t(nz) + 1, 0);
#pragma omp parallel
  {
    std::vector<size_t> mine(size_t(nz) + 1, 0);
#pragma omp for schedule(static) nowait
    for (size_t i = 0; i < n; ++i) ++mine[size_t(std::clamp(reach(i).first, 0, nz - 1)) + 1];
#pragma omp critical
    for (size_t k = 0; k < mine.size(); ++k) below[k] += mine[k];
#pragma omp barrier
#pragma omp single
    for (int k = 0; k < nz; ++k) below[size_t(k) + 1] += below[size_t(k)];
    const int threads = omp_get_num_threads(), t = omp_get_thread_num();
    // below[k]: the particles whose first layer is under k. Thread s starts at the first layer with
    // s/threads of them below it; the ranges tile [0, nz).
    auto split = [&](int s) {
      if (s >= threads) return nz;
      const size_t target = n * size_t(s) / size_t(threads);
      return std::min(nz, int(std::lower_bound(below.begin(), below.end(), target) - below.begin()));
    };
    const int k0 = split(t), k1 = split(t + 1);
    if (k0 < k1)
      for (size_t i = 0; i < n; ++i) {
        const auto [lo, hi] = reach(i);
        if (hi >= k0 && lo < k1) deposit(i, k0, k1);
      }
  }
}

}  // namespace cohesim
