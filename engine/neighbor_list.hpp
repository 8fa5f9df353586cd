// Verlet neighbour list with a skin, built by linked cells.
//
// A half list in CSR form: the partners of particle i are partner[offset[i] .. offset[i+1]), each j > i
// in storage order, and every pair with |x_i − x_j| < R_i + R_j + skin is listed. The list stays valid
// until some particle has moved more than skin/2 since the build (then no pair can have come closer than
// R_i + R_j unseen), or (skin − reach)/2 where near-pair forces act up to a gap `reach` (DemSolver::advance).
// Particles are sorted by cell before each build, so neighbours are close in memory.
//
// Each slot carries the pair's contact history (tangential spring, rolling torque), carried over from
// the previous list by particle identity, and the force/torque the pair put on the partner j in the last
// evaluation. Reverse lists (the slots where j is the partner) let each particle sum those in a fixed
// order, which makes results independent of the thread count.
//
// Threading: build() and spatial_order() are called from inside an OpenMP parallel region by all threads.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/particles.hpp"
#include "engine/vec3.hpp"

namespace cohesim {

class NeighborList {
 public:
  explicit NeighborList(double skin = 0.0) : skin_(skin) {}

  double skin() const { return skin_; }
  size_t pair_count() const { return partner.size(); }
  size_t builds() const { return builds_; }

  // Positions at the last build; the list must be rebuilt once some particle has moved more than skin/2
  // from its reference position, less half the near-pair forces' reach (valid() is false before the first build).
  const std::vector<Vec3>& reference_position() const { return reference_position_; }
  bool valid(size_t particle_count) const { return builds_ > 0 && reference_position_.size() == particle_count; }

  // The storage order that sorts particles by linked cell: new[i] = old[order[i]]. Team call.
  const std::vector<uint32_t>& spatial_order(const Particles& p);

  // Rebuilds the list for particles that were reordered with `order` (new[i] = old[order[i]]) since the
  // last build, carrying contact histories over. `rolling` keeps a rolling-torque history, `wet_damping` the
  // contacts' damping from their impact speeds (wet restitution). Team call.
  void build(const Particles& p, const std::vector<uint32_t>& order, bool rolling, bool wet_damping = false);

  // Checkpoints: the list and its reference positions, exactly (reverse lists and scratch are derived).
  void save(class BinaryWriter& out) const;
  void load(class BinaryReader& in, size_t particle_count, bool wet_damping = false);

  // CSR half list and per-slot data.
  std::vector<uint32_t> offset, partner;
  std::vector<Vec3> shear;          // m, tangential spring elongation ξ of the pair (i, j)
  std::vector<Vec3> rolling;        // N·m, EPSD2 rolling torque of the pair; empty when rolling is off
  std::vector<double> wet_damping;  // the contact's damping factor from its impact speed; empty unless wet
  std::vector<uint8_t> touching;    // the pair touched at the last evaluation; histories count only then
  std::vector<Vec3> partner_force, partner_torque;  // on j, from the last force evaluation
  std::vector<Vec3> near_force;  // on j, from the near-pair forces (near_pair.hpp) of the last evaluation
  std::vector<uint8_t> near;     // the pair was within their reach then (near_force holds its force)
  std::vector<uint32_t> reverse_offset, reverse_slot;

 private:
  struct CellGrid {
    Vec3 origin;
    double size = 0.0;
    int64_t nx = 1, ny = 1, nz = 1;
    int64_t cell_of(const Vec3& x) const;
  };
  void make_grid(const Particles& p);         // single thread
  void index_reverse(size_t particle_count);  // single thread

  double skin_;
  size_t builds_ = 0;
  CellGrid grid_;
  std::vector<int64_t> cell_;         // cell of each particle
  std::vector<uint32_t> cell_start_;  // first particle of each cell after sorting (size cells + 1)
  std::vector<uint32_t> order_;
  std::vector<Vec3> reference_position_;
  std::vector<uint32_t> old_offset_, old_partner_;  // the previous list, in the previous storage order
  std::vector<Vec3> old_shear_, old_rolling_;
  std::vector<double> old_wet_damping_;
  std::vector<uint8_t> old_touching_;
  std::vector<uint32_t> count_;
};

}  // namespace cohesim
