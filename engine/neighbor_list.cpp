#include "engine/neighbor_list.hpp"

#include <algorithm>
#include <cmath>

#include "engine/binary_io.hpp"

namespace cohesim {

int64_t NeighborList::CellGrid::cell_of(const Vec3& x) const {
  auto index = [&](double v, double o, int64_t n) {  // clamped into the grid; a NaN to its first cell
    const double q = std::floor((v - o) / size);
    if (!(q >= 0.0)) return int64_t(0);
    return q >= double(n - 1) ? n - 1 : int64_t(q);
  };
  return (index(x.z, origin.z, nz) * ny + index(x.y, origin.y, ny)) * nx + index(x.x, origin.x, nx);
}

void NeighborList::make_grid(const Particles& p) {
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  double r_max = 0.0;
  for (size_t i = 0; i < p.size(); ++i) {
    const Vec3& x = p.position[i];
    if (!std::isfinite(x.x + x.y + x.z)) continue;  // a blown-up particle: the health checks stop the run
    lo = {std::min(lo.x, x.x), std::min(lo.y, x.y), std::min(lo.z, x.z)};
    hi = {std::max(hi.x, x.x), std::max(hi.y, x.y), std::max(hi.z, x.z)};
    r_max = std::max(r_max, p.radius[i]);
  }
  if (!(lo.x <= hi.x) || !std::isfinite((hi - lo).x + (hi - lo).y + (hi - lo).z)) {
    // No finite position, or positions too far apart to difference: one cell holds them all.
    grid_.origin = {}, grid_.size = 1.0, grid_.nx = grid_.ny = grid_.nz = 1;
    return;
  }
  // Cells at least one cutoff wide, so the 27 cells around a particle hold all its neighbours; widened
  // when the particles are spread thin, so the grid never has many more cells than particles.
  const Vec3 extent = hi - lo;
  double size = std::max(2.0 * r_max + skin_, 1e-12);
  const double max_cells = 4.0 * double(p.size()) + 64.0;
  auto cells = [&](double h) {
    return (std::floor(extent.x / h) + 1) * (std::floor(extent.y / h) + 1) * (std::floor(extent.z / h) + 1);
  };
  while (cells(size) > max_cells) size *= 1.25;
  grid_.origin = lo;
  grid_.size = size;
  grid_.nx = int64_t(std::floor(extent.x / size)) + 1;
  grid_.ny = int64_t(std::floor(extent.y / size)) + 1;
  grid_.nz = int64_t(std::floor(extent.z / size)) + 1;
}

const std::vector<uint32_t>& NeighborList::spatial_order(const Particles& p) {
  const auto n = int64_t(p.size());
#pragma omp single
  {
    make_grid(p);
    cell_.resize(size_t(n));
  }
#pragma omp for schedule(static)
  for (int64_t i = 0; i < n; ++i) cell_[size_t(i)] = grid_.cell_of(p.position[size_t(i)]);
#pragma omp single
  {
    // Stable counting sort by cell: deterministic, and it leaves cell_start_ for build().
    const auto cells = size_t(grid_.nx * grid_.ny * grid_.nz);
    cell_start_.assign(cells + 1, 0);
    for (int64_t c : cell_) ++cell_start_[size_t(c) + 1];
    for (size_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
    std::vector<uint32_t> next(cell_start_.begin(), cell_start_.end() - 1);
    order_.resize(size_t(n));
    for (size_t i = 0; i < size_t(n); ++i) order_[next[size_t(cell_[i])]++] = uint32_t(i);
    std::vector<int64_t> sorted(static_cast<size_t>(n));
    for (size_t i = 0; i < size_t(n); ++i) sorted[i] = cell_[order_[i]];
    cell_.swap(sorted);
  }
  return order_;
}

void NeighborList::build(const Particles& p, const std::vector<uint32_t>& order, bool with_rolling,
                         bool with_wet_damping) {
  const auto n = int64_t(p.size());
  const double skin = skin_;
#pragma omp single
  {
    old_offset_.swap(offset);
    old_partner_.swap(partner);
    old_shear_.swap(shear);
    old_rolling_.swap(rolling);
    old_wet_damping_.swap(wet_damping);
    old_touching_.swap(touching);
    count_.assign(size_t(n), 0);
  }

  // Visits the listed partners j > i of particle i (cells are sorted, so j ascends).
  auto for_each_neighbor = [&](int64_t i, auto&& visit) {
    const int64_t c = cell_[size_t(i)];
    const int64_t cx = c % grid_.nx, cy = (c / grid_.nx) % grid_.ny, cz = c / (grid_.nx * grid_.ny);
    const Vec3 xi = p.position[size_t(i)];
    const double ri = p.radius[size_t(i)];
    for (int64_t z = std::max<int64_t>(cz - 1, 0); z <= std::min(cz + 1, grid_.nz - 1); ++z)
      for (int64_t y = std::max<int64_t>(cy - 1, 0); y <= std::min(cy + 1, grid_.ny - 1); ++y)
        for (int64_t x = std::max<int64_t>(cx - 1, 0); x <= std::min(cx + 1, grid_.nx - 1); ++x) {
          const int64_t c2 = (z * grid_.ny + y) * grid_.nx + x;
          if (c2 < c) continue;
          for (uint32_t j = std::max(cell_start_[size_t(c2)], uint32_t(i + 1)); j < cell_start_[size_t(c2) + 1]; ++j) {
            const Vec3 d = xi - p.position[j];
            const double cut = ri + p.radius[j] + skin;
            if (dot(d, d) < cut * cut) visit(j, d);
          }
        }
  };

#pragma omp for schedule(static)
  for (int64_t i = 0; i < n; ++i) {
    uint32_t k = 0;
    for_each_neighbor(i, [&](uint32_t, const Vec3&) { ++k; });
    count_[size_t(i)] = k;
  }
#pragma omp single
  {
    offset.assign(size_t(n) + 1, 0);
    for (size_t i = 0; i < size_t(n); ++i) offset[i + 1] = offset[i] + count_[i];
    const size_t slots = offset[size_t(n)];
    partner.resize(slots);
    shear.assign(slots, Vec3{});
    rolling.assign(with_rolling ? slots : 0, Vec3{});
    wet_damping.assign(with_wet_damping ? slots : 0, 0.0);
    touching.assign(slots, 0);
    partner_force.assign(slots, Vec3{});
    partner_torque.assign(slots, Vec3{});
    near_force.assign(slots, Vec3{});
    near.assign(slots, 0);
  }

  const bool carry = old_offset_.size() == size_t(n) + 1;
  // The history of pair (a, b) in the previous list, whichever particle it was stored under; swapping
  // the roles of i and j reverses both the spring elongation and the rolling torque.
  auto carry_over = [&](size_t slot, uint32_t oi, uint32_t oj) {
    for (uint32_t s = old_offset_[oi]; s < old_offset_[oi + 1]; ++s)
      if (old_partner_[s] == oj) {
        touching[slot] = old_touching_[s];
        shear[slot] = old_shear_[s];
        if (!rolling.empty() && !old_rolling_.empty()) rolling[slot] = old_rolling_[s];
        if (!wet_damping.empty() && !old_wet_damping_.empty()) wet_damping[slot] = old_wet_damping_[s];
        return;
      }
    for (uint32_t s = old_offset_[oj]; s < old_offset_[oj + 1]; ++s)
      if (old_partner_[s] == oi) {
        touching[slot] = old_touching_[s];
        shear[slot] = -old_shear_[s];
        if (!rolling.empty() && !old_rolling_.empty()) rolling[slot] = -old_rolling_[s];
        if (!wet_damping.empty() && !old_wet_damping_.empty()) wet_damping[slot] = old_wet_damping_[s];
        return;
      }
  };

#pragma omp for schedule(static)
  for (int64_t i = 0; i < n; ++i) {
    size_t slot = offset[size_t(i)];
    const double ri = p.radius[size_t(i)];
    for_each_neighbor(i, [&](uint32_t j, const Vec3& d) {
      partner[slot] = j;
      const double touch = ri + p.radius[j];
      // Only touching pairs have a history; the others are reset at their next evaluation anyway.
      if (carry && dot(d, d) < touch * touch) carry_over(slot, order[size_t(i)], order[j]);
      ++slot;
    });
  }
#pragma omp single
  {
    index_reverse(size_t(n));
    reference_position_ = p.position;
    ++builds_;
  }
}

void NeighborList::index_reverse(size_t n) {
  reverse_offset.assign(n + 1, 0);
  for (uint32_t j : partner) ++reverse_offset[j + 1];
  for (size_t j = 0; j < n; ++j) reverse_offset[j + 1] += reverse_offset[j];
  reverse_slot.resize(partner.size());
  std::vector<uint32_t> next(reverse_offset.begin(), reverse_offset.end() - 1);
  for (size_t s = 0; s < partner.size(); ++s) reverse_slot[next[partner[s]]++] = uint32_t(s);
}

void NeighborList::save(BinaryWriter& out) const {
  out.scalar(skin_);
  out.scalar<uint64_t>(builds_);
  out.array(offset);
  out.array(partner);
  out.array(shear);
  out.array(rolling);
  out.array(touching);
  if (!wet_damping.empty()) out.array(wet_damping);
  out.array(reference_position_);
}

void NeighborList::load(BinaryReader& in, size_t n, bool with_wet_damping) {
  skin_ = in.scalar<double>();
  builds_ = in.scalar<uint64_t>();
  in.array(offset);
  in.array(partner);
  in.array(shear);
  in.array(rolling);
  in.array(touching);
  wet_damping.clear();
  if (with_wet_damping) in.array(wet_damping);
  in.array(reference_position_);
  if (offset.size() != n + 1 || offset.back() != partner.size() || shear.size() != partner.size() ||
      touching.size() != partner.size() || (!rolling.empty() && rolling.size() != partner.size()) ||
      (with_wet_damping && wet_damping.size() != partner.size()) || reference_position_.size() != n)
    throw InputError("checkpoint: neighbour list does not match the particles");
  for (uint32_t j : partner)
    if (j >= n) throw InputError("checkpoint: neighbour list does not match the particles");
  for (size_t i = 0; i < n; ++i)
    if (offset[i] > offset[i + 1]) throw InputError("checkpoint: neighbour list does not match the particles");
  if (offset[0] != 0 || !(skin_ >= 0.0 && skin_ < 1.0)) throw InputError("checkpoint: neighbour list damaged");
  for (const Vec3& x : reference_position_)
    if (!std::isfinite(x.x) || !std::isfinite(x.y) || !std::isfinite(x.z))
      throw InputError("checkpoint: neighbour list damaged");
  partner_force.assign(partner.size(), Vec3{});
  partner_torque.assign(partner.size(), Vec3{});
  near_force.assign(partner.size(), Vec3{});
  near.assign(partner.size(), 0);
  index_reverse(n);
}

}  // namespace cohesim
