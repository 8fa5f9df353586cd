// The rows of a box of cells shared among an OpenMP team by their cost: rows that meet a "heavy" box (where
// the particles are, and a pass reads ε, K, ...) cost more than the rest, so an even split of the rows
// leaves the thread with the particles' planes behind. Each thread takes one contiguous run of rows
// (storage order: y fastest, then z), the runs of about equal cost. Which thread computes a row changes no
// result.
#pragma once

#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <utility>

#include "engine/grid.hpp"

namespace cohesim {

// The cost of the first r rows of [j0, j1) × [k0, k1) (row r = (j0 + r % ny, k0 + r / ny)), where a row
// meeting `heavy` costs heavy_cost plain rows.
class RowCost {
 public:
  RowCost(int j0, int j1, int k0, int k1, const CellBox& heavy, int heavy_cost)
      : ny_(std::max(0, j1 - j0)), nz_(std::max(0, k1 - k0)), extra_(heavy_cost - 1) {
    hj0_ = std::clamp<int64_t>(heavy.lo[1] - j0, 0, ny_), hj1_ = std::clamp<int64_t>(heavy.hi[1] - j0, 0, ny_);
    hk0_ = std::clamp<int64_t>(heavy.lo[2] - k0, 0, nz_), hk1_ = std::clamp<int64_t>(heavy.hi[2] - k0, 0, nz_);
    if (heavy.empty() || hj1_ <= hj0_ || hk1_ <= hk0_) extra_ = 0;
  }
  int64_t rows() const { return ny_ * nz_; }
  int64_t planes() const { return nz_; }
  int64_t before(int64_t r) const {
    if (extra_ == 0) return r;
    const int64_t k = r / ny_, j = r % ny_;
    const int64_t full = std::clamp<int64_t>(k, hk0_, hk1_) - hk0_;  // whole heavy planes below plane k
    const int64_t partial = (k >= hk0_ && k < hk1_) ? std::clamp<int64_t>(j, hj0_, hj1_) - hj0_ : 0;
    return r + extra_ * (full * (hj1_ - hj0_) + partial);
  }
  // Thread t's share of n units (rows, or planes with step = ny): the first unit whose cost before reaches
  // t/nt of the whole.
  int64_t start(int t, int nt, int64_t n, int64_t step) const {
    const int64_t target = before(n * step) * t / nt;
    int64_t lo = 0, hi = n;
    while (lo < hi) {
      const int64_t mid = (lo + hi) / 2;
      if (before(mid * step) < target)
        lo = mid + 1;
      else
        hi = mid;
    }
    return lo;
  }
  int64_t ny() const { return ny_; }

 private:
  int64_t ny_, nz_, extra_, hj0_ = 0, hj1_ = 0, hk0_ = 0, hk1_ = 0;
};

// Calls op(j, k) for this thread's rows of [j0, j1) × [k0, k1); a row meeting `heavy` costs heavy_cost
// plain rows. Call inside a parallel region (every thread of the team).
template <class Op>
void for_balanced_rows(int j0, int j1, int k0, int k1, const CellBox& heavy, int heavy_cost, Op&& op) {
  const RowCost cost(j0, j1, k0, k1, heavy, heavy_cost);
  const int64_t rows = cost.rows();
  if (rows == 0) return;
  const int nt = omp_get_num_threads(), t = omp_get_thread_num();
  const int64_t begin = cost.start(t, nt, rows, 1), end = t + 1 == nt ? rows : cost.start(t + 1, nt, rows, 1);
  for (int64_t r = begin; r < end; ++r) op(j0 + int(r % cost.ny()), k0 + int(r / cost.ny()));
}

// This thread's planes [first, last) of [0, nz) with rows [0, ny), whole planes of about equal cost.
inline std::pair<int, int> balanced_planes(int ny, int nz, const CellBox& heavy, int heavy_cost) {
  const RowCost cost(0, ny, 0, nz, heavy, heavy_cost);
  const int nt = omp_get_num_threads(), t = omp_get_thread_num();
  const int64_t n = cost.planes(), step = cost.ny();
  if (n == 0 || step == 0) return {0, 0};
  return {int(cost.start(t, nt, n, step)), int(t + 1 == nt ? n : cost.start(t + 1, nt, n, step))};
}

}  // namespace cohesim
