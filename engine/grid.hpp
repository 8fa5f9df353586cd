// The fluid grid: a uniform box of nx × ny × nz cells, and fields on it.
//
// Index space and geometry (Grid) are apart from the data (Field). A Field owns a 3-D array with `ghost`
// layers on every side; its extent is that of the cells (scalars: pressure, void fraction) or of the faces
// normal to one axis (the staggered velocity components: u on x-faces, (nx+1) × ny × nz, and so on).
// Index (i, j, k) runs from −ghost to n + ghost − 1; i is the fastest in memory.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/vec3.hpp"

namespace cohesim {

struct Grid {
  int nx = 1, ny = 1, nz = 1;
  double dx = 1.0, dy = 1.0, dz = 1.0;  // m
  // The domain is [0, nx dx] × [0, ny dy] × [0, nz dz]; the liquid surface is the top, z = nz dz.

  size_t cells() const { return size_t(nx) * size_t(ny) * size_t(nz); }
  double cell_volume() const { return dx * dy * dz; }
  Vec3 size() const { return {nx * dx, ny * dy, nz * dz}; }
  double spacing(int axis) const { return axis == 0 ? dx : axis == 1 ? dy : dz; }
  int count(int axis) const { return axis == 0 ? nx : axis == 1 ? ny : nz; }
  // Extent of a field on cells (axis = -1) or on the faces normal to `axis`.
  std::array<int, 3> extent(int axis) const { return {nx + (axis == 0), ny + (axis == 1), nz + (axis == 2)}; }
};

// A box of cell indices [lo, hi) (empty when some hi ≤ lo).
struct CellBox {
  std::array<int, 3> lo{0, 0, 0}, hi{0, 0, 0};
  bool empty() const { return hi[0] <= lo[0] || hi[1] <= lo[1] || hi[2] <= lo[2]; }
  static CellBox everything(const Grid& g) { return {{0, 0, 0}, {g.nx, g.ny, g.nz}}; }
  // The smallest box holding both (an empty box adds nothing).
  CellBox united(const CellBox& b) const {
    if (empty()) return b;
    if (b.empty()) return *this;
    CellBox u;
    for (int a = 0; a < 3; ++a)
      u.lo[size_t(a)] = std::min(lo[size_t(a)], b.lo[size_t(a)]),
      u.hi[size_t(a)] = std::max(hi[size_t(a)], b.hi[size_t(a)]);
    return u;
  }
  bool contains(int i, int j, int k) const {
    return i >= lo[0] && i < hi[0] && j >= lo[1] && j < hi[1] && k >= lo[2] && k < hi[2];
  }
  // Whether the row of cells (·, j, k) along x meets the box.
  bool meets_row(int j, int k) const { return !empty() && j >= lo[1] && j < hi[1] && k >= lo[2] && k < hi[2]; }
  // Grown by m cells each way and clipped to the grid.
  CellBox grown(int m, const Grid& g) const {
    if (empty()) return *this;
    const int n[3] = {g.nx, g.ny, g.nz};
    CellBox b;
    for (int a = 0; a < 3; ++a)
      b.lo[size_t(a)] = std::max(0, lo[size_t(a)] - m), b.hi[size_t(a)] = std::min(n[a], hi[size_t(a)] + m);
    return b;
  }
};

template <class T>
class Field {
 public:
  Field() = default;
  Field(std::array<int, 3> n, int ghost, T value = T{}) : n_(n), g_(ghost) {
    sx_ = n[0] + 2 * ghost;
    sy_ = size_t(sx_) * size_t(n[1] + 2 * ghost);
    data_.assign(sy_ * size_t(n[2] + 2 * ghost), value);
  }

  int nx() const { return n_[0]; }
  int ny() const { return n_[1]; }
  int nz() const { return n_[2]; }
  int ghost() const { return g_; }
  std::array<int, 3> extent() const { return n_; }

  size_t index(int i, int j, int k) const {
    return size_t(i + g_) + size_t(j + g_) * size_t(sx_) + size_t(k + g_) * sy_;
  }
  T& operator()(int i, int j, int k) { return data_[index(i, j, k)]; }
  const T& operator()(int i, int j, int k) const { return data_[index(i, j, k)]; }
  // Strides of the linear index along y and z (x is 1).
  ptrdiff_t stride_y() const { return ptrdiff_t(sx_); }
  ptrdiff_t stride_z() const { return ptrdiff_t(sy_); }

  T* data() { return data_.data(); }
  const T* data() const { return data_.data(); }
  std::vector<T>& storage() { return data_; }
  const std::vector<T>& storage() const { return data_; }
  void fill(T v) { std::fill(data_.begin(), data_.end(), v); }

 private:
  std::array<int, 3> n_{0, 0, 0};
  int g_ = 0;
  int sx_ = 0;
  size_t sy_ = 0;
  std::vector<T> data_;
};

using ScalarField = Field<double>;

}  // namespace cohesim
