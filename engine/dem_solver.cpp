#include "engine/dem_solver.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "engine/binary_io.hpp"
#include "engine/contact_batch.hpp"
#include "engine/cores.hpp"
#include "engine/errors.hpp"
#include "engine/near_pair.hpp"

namespace cohesim {
namespace {

// This thread's share [begin, end) of n particles, in blocks of 8, the same in every call of a step.
std::pair<size_t, size_t> thread_range(size_t n) {
  const auto t = size_t(omp_get_thread_num()), nt = size_t(omp_get_num_threads());
  const size_t blocks = (n + 7) / 8;
  return {std::min(n, blocks * t / nt * 8), std::min(n, blocks * (t + 1) / nt * 8)};
}

// The end of the piece of a block's slots that starts at slot s0 and fills at most one contact batch; ia and
// ib become the particles holding its first and last slot (a half list in CSR form: off[i] ≤ s < off[i + 1]).
uint32_t next_piece(const uint32_t* off, size_t i1, uint32_t s0, size_t& ia, size_t& ib) {
  const uint32_t s1 = std::min<uint32_t>(off[i1], s0 + uint32_t(ContactBatch::kCapacity));
  while (off[ia + 1] <= s0) ++ia;
  ib = ia;
  while (off[ib + 1] < s1) ++ib;
  return s1;
}

// 0 asks for all cores, but a small system gets one thread per 2000 particles at most: its steps are too
// short for a second thread to pay for the barriers. Results do not depend on the choice.
int resolve_threads(int requested, size_t particles) {
  if (requested > 0) return requested;
  return int(std::clamp<size_t>(particles / 2000, 1, size_t(available_cores())));
}

}  // namespace

void check_particle_health(const Particles& p, double max_speed, int64_t step, double dt) {
  size_t bad = p.size();
  for (size_t i = 0; i < p.size(); ++i) {
    const Vec3& x = p.position[i];
    const double v = norm(p.velocity[i]);
    const bool blown = !std::isfinite(v) || v > max_speed || !std::isfinite(x.x + x.y + x.z);
    if (blown && (bad == p.size() || p.id[i] < p.id[bad])) bad = i;
  }
  if (bad == p.size()) return;
  const Vec3& x = p.position[bad];
  char msg[300];
  std::snprintf(msg, sizeof msg,
                "particle blow-up: particle %u at (%.4g, %.4g, %.4g) m moves at %.3g m/s at step %lld (t = %.6g s); "
                "the limit is %.3g m/s",
                p.id[bad], x.x, x.y, x.z, norm(p.velocity[bad]), (long long)step, double(step) * dt, max_speed);
  throw SimulationError(msg);
}

DemSolver::DemSolver(DemSettings settings, Particles particles, std::vector<std::unique_ptr<ForceModel>> forces)
    : settings_(std::move(settings)),
      particles_(std::move(particles)),
      forces_(std::move(forces)),
      neighbors_(settings_.neighbor_skin),
      threads_(resolve_threads(settings_.threads, particles_.size())) {
  batches_.resize(size_t(threads_));
  resize_wall_history();
}

void DemSolver::resize_wall_history() {
  const size_t cells = particles_.size() * settings_.walls.size();
  wall_shear_.assign(cells, Vec3{});
  wall_rolling_.assign(settings_.contact.rolling() ? cells : 0, Vec3{});
}

void DemSolver::set_walls(std::vector<Wall> walls) {
  const size_t n = particles_.size(), old_w = settings_.walls.size(), new_w = walls.size();
  std::vector<Vec3> shear(n * new_w), rolling(wall_rolling_.empty() ? 0 : n * new_w);
  for (size_t w = 0; w < new_w; ++w)
    for (size_t o = 0; o < old_w; ++o)
      if (settings_.walls[o].name == walls[w].name)
        for (size_t i = 0; i < n; ++i) {
          shear[i * new_w + w] = wall_shear_[i * old_w + o];
          if (!rolling.empty()) rolling[i * new_w + w] = wall_rolling_[i * old_w + o];
        }
  settings_.walls = std::move(walls);
  wall_shear_.swap(shear);
  wall_rolling_.swap(rolling);
  forces_valid_ = false;
  walls_listed_ = false;
}

void DemSolver::set_contact_law(const ContactLaw& law) {
  const bool rolling = law.rolling();
  settings_.contact = law;
  if (rolling && neighbors_.rolling.size() != neighbors_.pair_count())
    neighbors_.rolling.assign(neighbors_.pair_count(), Vec3{});
  if (!rolling) neighbors_.rolling.clear();
  wall_rolling_.assign(rolling ? particles_.size() * settings_.walls.size() : 0, Vec3{});
  forces_valid_ = false;
  walls_listed_ = false;
}

void DemSolver::set_force_models(std::vector<std::unique_ptr<ForceModel>> forces) {
  forces_ = std::move(forces);
  forces_valid_ = false;
}

void DemSolver::stop_motion() {
  std::fill(particles_.velocity.begin(), particles_.velocity.end(), Vec3{});
  std::fill(particles_.angular_velocity.begin(), particles_.angular_velocity.end(), Vec3{});
  forces_valid_ = false;
}

// ---------------------------------------------------------------------------------------------------------
// Particle pairs, in blocks of kBlock particles: find the touching slots, gather them into a batch
// (contact_batch.hpp), resolve, scatter. A block whose slots do not fit one batch is taken in pieces of
// consecutive slots; each contact's arithmetic, and the order in which a particle sums its pairs (slot
// order), do not depend on the cut. A pair that stops touching loses its history (LIGGGHTS's
// surfacesClose): its `touching` flag drops, and a flag that is down means "no history".

template <class Cohesion, bool Rolling, bool Wet>
void DemSolver::pair_forces(bool update_history) {
  constexpr size_t kBlock = 64;
  const ContactLaw law = settings_.contact;
  const double dt = settings_.dt;
  const Vec3* __restrict x = particles_.position.data();
  const Vec3* __restrict v = particles_.velocity.data();
  const Vec3* __restrict w = particles_.angular_velocity.data();
  const double* __restrict rad = particles_.radius.data();
  const double* __restrict m = particles_.mass.data();
  const uint32_t* __restrict off = neighbors_.offset.data();
  const uint32_t* __restrict partner = neighbors_.partner.data();
  Vec3* __restrict shear = neighbors_.shear.data();
  Vec3* __restrict rolling = neighbors_.rolling.data();
  uint8_t* __restrict touching = neighbors_.touching.data();
  double* __restrict wet_damping = neighbors_.wet_damping.data();
  Vec3* __restrict near_force = neighbors_.near_force.data();
  uint8_t* __restrict near_flag = neighbors_.near.data();
  const bool near = law.near_forces();
  const double near_reach = law.near_reach();
  Vec3* __restrict pf = neighbors_.partner_force.data();
  Vec3* __restrict pt = neighbors_.partner_torque.data();
  const size_t n = particles_.size();
  const auto blocks = int64_t((n + kBlock - 1) / kBlock);
  ContactBatch& b = batches_[size_t(omp_get_thread_num())];

  // This thread's blocks: a share of the slots rather than of the particles, since a block's cost is its
  // slots' (the blob is denser in some places than in others). Which thread takes a block changes no bit.
  const int nt = omp_get_num_threads(), t = omp_get_thread_num();
  auto first_block = [&](int thread) {
    if (thread >= nt) return blocks;
    const uint64_t target = uint64_t(off[n]) * uint64_t(thread) / uint64_t(nt);
    int64_t lo = 0, hi = blocks;  // the first block that starts at or beyond the target slot
    while (lo < hi) {
      const int64_t mid = (lo + hi) / 2;
      if (off[size_t(mid) * kBlock] < target)
        lo = mid + 1;
      else
        hi = mid;
    }
    return lo;
  };
  const int64_t my_first = first_block(t), my_end = first_block(t + 1);
  for (int64_t block = my_first; block < my_end; ++block) {
    const size_t i0 = size_t(block) * kBlock, i1 = std::min(n, i0 + kBlock);
    Vec3 fi[kBlock] = {}, ti[kBlock] = {};
    // Pieces of at most a batch's capacity of consecutive slots: slots [s0, s1) of particles [ia, ib] (the
    // first and last possibly in part), in slot order. (Loops, not a lambda: the flag stores, bytes, may
    // alias anything, and would make a lambda reload every pointer it captured after each one.)
    size_t ia = i0, ib = i0;
    for (uint32_t s0 = off[i0], s1; s0 < off[i1]; s0 = s1) {
      s1 = next_piece(off, i1, s0, ia, ib);
      // Touching pairs keep their history only if they touched at the last evaluation as well. The pairs within
      // the near-pair forces' reach, touching or not, are listed too.
      size_t count = 0, near_count = 0;
      for (size_t i = ia; i <= ib; ++i) {
        const Vec3 xi = x[i];
        const double ri = rad[i];
        const uint32_t lo = std::max(off[i], s0), hi = std::min(off[i + 1], s1);
        for (uint32_t s = lo; s < hi; ++s) {
          const Vec3 d = xi - x[partner[s]];
          const double radsum = ri + rad[partner[s]], d2 = dot(d, d);
          const bool touch = d2 < radsum * radsum;
          b.was[count] = touching[s];
          touching[s] = touch;
          b.slot[count] = s;
          b.owner[count] = uint32_t(i);
          b.dx[count] = d.x, b.dy[count] = d.y, b.dz[count] = d.z;
          count += touch;
          if (near) {
            const double reach = radsum + near_reach;
            const bool close = d2 < reach * reach;
            near_flag[s] = close;
            b.near_slot[near_count] = s, b.near_owner[near_count] = uint32_t(i);
            b.near_dx[near_count] = d.x, b.near_dy[near_count] = d.y, b.near_dz[near_count] = d.z;
            near_count += close;
          }
        }
      }
      b.count = count;
      for (size_t c = 0; c < count; ++c) {
        const uint32_t s = b.slot[c], i = b.owner[c], j = partner[s];
        const Vec3 dv = v[i] - v[j];
        b.dvx[c] = dv.x, b.dvy[c] = dv.y, b.dvz[c] = dv.z;
        b.wix[c] = w[i].x, b.wiy[c] = w[i].y, b.wiz[c] = w[i].z;
        b.wjx[c] = w[j].x, b.wjy[c] = w[j].y, b.wjz[c] = w[j].z;
        b.ri[c] = rad[i], b.rj[c] = rad[j], b.mi[c] = m[i], b.mj[c] = m[j];
        const Vec3 xi = b.was[c] ? shear[s] : Vec3{};
        b.sx[c] = xi.x, b.sy[c] = xi.y, b.sz[c] = xi.z;
        if constexpr (Rolling) {
          const Vec3 q = b.was[c] ? rolling[s] : Vec3{};
          b.qx[c] = q.x, b.qy[c] = q.y, b.qz[c] = q.z;
        }
        if constexpr (Wet) {
          // A new contact takes the damping of its impact speed now (contact_hertz.hpp) and keeps it.
          if (b.was[c]) {
            b.wet_gamma[c] = wet_damping[s];
          } else {
            const double r = std::sqrt(b.dx[c] * b.dx[c] + b.dy[c] * b.dy[c] + b.dz[c] * b.dz[c]);
            const double vn = (dv.x * b.dx[c] + dv.y * b.dy[c] + dv.z * b.dz[c]) / r;
            b.wet_gamma[c] = wet_gamma_factor(law, std::max(-vn, 0.0), rad[i] * rad[j] / (rad[i] + rad[j]),
                                              m[i] * m[j] / (m[i] + m[j]));
          }
        }
      }
      if (update_history)
        resolve_contacts<Cohesion, Rolling, true, Wet>(law, b, dt);
      else
        resolve_contacts<Cohesion, Rolling, false, Wet>(law, b, dt);
      for (size_t c = 0; c < count; ++c) {
        const uint32_t s = b.slot[c];
        const size_t local = b.owner[c] - i0;
        fi[local] += Vec3{b.fx[c], b.fy[c], b.fz[c]};
        ti[local] += Vec3{b.tix[c], b.tiy[c], b.tiz[c]};
        pf[s] = {-b.fx[c], -b.fy[c], -b.fz[c]};
        pt[s] = {b.tjx[c], b.tjy[c], b.tjz[c]};
        shear[s] = {b.sx[c], b.sy[c], b.sz[c]};
        if constexpr (Rolling) rolling[s] = {b.qx[c], b.qy[c], b.qz[c]};
        if constexpr (Wet) wet_damping[s] = b.wet_gamma[c];
      }
      if (near) {
        for (size_t c = 0; c < near_count; ++c) {
          const uint32_t i = b.near_owner[c], j = partner[b.near_slot[c]];
          const Vec3 dv = v[i] - v[j];
          b.near_dvx[c] = dv.x, b.near_dvy[c] = dv.y, b.near_dvz[c] = dv.z;
          b.near_ri[c] = rad[i], b.near_rj[c] = rad[j];
        }
        resolve_near_pairs(law, b, near_count);
        for (size_t c = 0; c < near_count; ++c)  // the force on the partner, −f
          near_force[b.near_slot[c]] = {-b.near_fx[c], -b.near_fy[c], -b.near_fz[c]};
      }
    }
    // Near-pair forces (near_pair.hpp) on the pairs within reach, added after the block's contacts, in slot
    // order: i takes minus its partner's force, exactly f (a slot not within reach takes its stale value times
    // 0). The list holds every pair within reach (advance() rebuilds it before one could come that near
    // unlisted; the effects' checks keep the reach at most skin/2).
    for (size_t i = i0; near && i < i1; ++i)
      for (uint32_t s = off[i]; s < off[i + 1]; ++s) {
        const double close = double(near_flag[s]);
        fi[i - i0].x -= near_force[s].x * close, fi[i - i0].y -= near_force[s].y * close,
            fi[i - i0].z -= near_force[s].z * close;
      }
    for (size_t i = i0; i < i1; ++i) {
      particles_.force[i] = fi[i - i0];
      particles_.torque[i] = ti[i - i0];
    }
  }
#pragma omp barrier
}

// Walls as LIGGGHTS fix wall/gran: R* = R_i, m* = m_i, the wall at rest. Only the (particle, wall) pairs
// listed at the last neighbour build can touch before the next one.
template <class Cohesion, bool Rolling, bool UpdateHistory>
void DemSolver::wall_forces(size_t begin, size_t end) {
  const ContactLaw& law = settings_.contact;
  const double dt = settings_.dt, k = law.wall_cohesion ? law.cohesion_k : 0.0;
  const size_t nw = settings_.walls.size();
  auto& p = particles_;
  for (size_t i = begin; i < end; ++i) {
    const double ri = p.radius[i];
    for (uint32_t c = wall_offset_[i]; c < wall_offset_[i + 1]; ++c) {
      const uint32_t wall = wall_candidate_[c];
      const size_t h_index = i * nw + wall;
      const WallGap gap =
          std::visit([&](const auto& shape) { return wall_gap(shape, p.position[i]); }, settings_.walls[wall].shape);
      if (gap.distance >= ri) {
        wall_shear_[h_index] = {};
        if constexpr (Rolling) wall_rolling_[h_index] = {};
        continue;
      }
      const Vec3 en = gap.normal;
      const double delta = ri - gap.distance;
      const Vec3 vr = p.velocity[i];
      const double vn = dot(vr, en);
      const double cr = ri - 0.5 * delta;
      const Vec3 vt = vr - en * vn - cross(p.angular_velocity[i] * cr, en);

      const HertzResult h = hertz_normal(law, delta, ri, p.mass[i], vn);
      const double f_coh = -k * Cohesion::wall_area(ri, gap.distance, delta);
      const Vec3 ft =
          tangential_history<UpdateHistory>(wall_shear_[h_index], vt, en, h.kt, h.gamma_t, h.fn, law.wall_mu(), dt);
      Vec3 tor = cross(en, ft) * -cr;
      if constexpr (Rolling) {
        // LIGGGHTS passes the wall contact the angular velocity scaled by c_i / r.
        const Vec3 w_rel = p.angular_velocity[i] * (cr / gap.distance);
        tor -=
            rolling_epsd2<UpdateHistory>(wall_rolling_[h_index], w_rel, en, h.kt, ri, h.fn, law.rolling_friction, dt);
      }
      p.force[i] += en * (h.fn + f_coh) + ft;
      p.torque[i] += tor;
    }
  }
}

// Lists, for each particle, the walls within R + skin (team call); clears the histories of the others,
// which cannot be touching. Until the next neighbour build no particle moves farther than the skin from
// where it is now (skin/2 from its reference position), so no contact is missed whenever this runs.
void DemSolver::list_wall_candidates() {
  const size_t n = particles_.size(), nw = settings_.walls.size();
  const double reach = settings_.neighbor_skin;
#pragma omp single
  {
    wall_offset_.assign(n + 1, 0);
    wall_candidate_.clear();
    for (size_t i = 0; i < n; ++i) {
      for (size_t wall = 0; wall < nw; ++wall) {
        const WallGap gap = std::visit([&](const auto& shape) { return wall_gap(shape, particles_.position[i]); },
                                       settings_.walls[wall].shape);
        if (gap.distance < particles_.radius[i] + reach) {
          wall_candidate_.push_back(uint32_t(wall));
        } else {
          wall_shear_[i * nw + wall] = {};
          if (!wall_rolling_.empty()) wall_rolling_[i * nw + wall] = {};
        }
      }
      wall_offset_[i + 1] = uint32_t(wall_candidate_.size());
    }
    walls_listed_ = true;
  }
}

void DemSolver::pair_forces_dispatch(bool update) {
  const bool rolling = settings_.contact.rolling(), wet = settings_.contact.wet();
  auto run = [&]<class Cohesion>() {
    if (wet)
      rolling ? pair_forces<Cohesion, true, true>(update) : pair_forces<Cohesion, false, true>(update);
    else
      rolling ? pair_forces<Cohesion, true, false>(update) : pair_forces<Cohesion, false, false>(update);
  };
  switch (settings_.contact.cohesion) {
    case CohesionModel::none:
      return run.template operator()<CohesionNone>();
    case CohesionModel::sjkr:
      return run.template operator()<CohesionSjkr>();
    case CohesionModel::sjkr2:
      return run.template operator()<CohesionSjkr2>();
  }
}

void DemSolver::wall_forces_dispatch(size_t b, size_t e, bool update) {
  const bool rolling = settings_.contact.rolling();
  auto run = [&]<class Cohesion>() {
    if (rolling)
      update ? wall_forces<Cohesion, true, true>(b, e) : wall_forces<Cohesion, true, false>(b, e);
    else
      update ? wall_forces<Cohesion, false, true>(b, e) : wall_forces<Cohesion, false, false>(b, e);
  };
  switch (settings_.contact.cohesion) {
    case CohesionModel::none:
      return run.template operator()<CohesionNone>();
    case CohesionModel::sjkr:
      return run.template operator()<CohesionSjkr>();
    case CohesionModel::sjkr2:
      return run.template operator()<CohesionSjkr2>();
  }
}

// Team call. Each particle's force is summed in a fixed order: its own pairs, the pairs where it is the
// partner, walls, body forces.
void DemSolver::compute_forces(bool update_history) {
  pair_forces_dispatch(update_history);  // ends with a barrier
  auto& p = particles_;
  const bool near = settings_.contact.near_forces();
  const auto [begin, end] = thread_range(p.size());
  const auto& nl = neighbors_;
  const uint32_t* __restrict rev_off = nl.reverse_offset.data();
  const uint32_t* __restrict rev_slot = nl.reverse_slot.data();
  const uint8_t* __restrict touching = nl.touching.data();
  const uint8_t* __restrict near_flag = nl.near.data();
  const Vec3* __restrict pf = nl.partner_force.data();
  const Vec3* __restrict pt = nl.partner_torque.data();
  const Vec3* __restrict nf = nl.near_force.data();
  // Summed in registers and without a branch: a slot that does not touch (or is not near) adds its stale
  // force times 0, ±0. That leaves the sum's bits as they were, since a sum that starts from +0 is never −0
  // (x + ±0 = x for x ≠ −0).
  auto partner_sums = [&]<bool Near>() {
    for (size_t j = begin; j < end; ++j) {
      Vec3 f = p.force[j], t = p.torque[j];
      for (uint32_t r = rev_off[j]; r < rev_off[j + 1]; ++r) {
        const uint32_t s = rev_slot[r];
        if constexpr (Near) {
          const double close = double(near_flag[s]);
          f.x += nf[s].x * close, f.y += nf[s].y * close, f.z += nf[s].z * close;
        }
        const double on = double(touching[s]);
        f.x += pf[s].x * on, f.y += pf[s].y * on, f.z += pf[s].z * on;
        t.x += pt[s].x * on, t.y += pt[s].y * on, t.z += pt[s].z * on;
      }
      p.force[j] = f, p.torque[j] = t;
    }
  };
  if (near)
    partner_sums.template operator()<true>();
  else
    partner_sums.template operator()<false>();
  wall_forces_dispatch(begin, end, update_history);
  for (size_t i = begin; i < end; ++i) p.fluid_force[i] = {};
  for (const auto& model : forces_) model->add(p, begin, end, model->fluid() ? p.fluid_force : p.force, p.torque);
  for (size_t i = begin; i < end; ++i) p.force[i] += p.fluid_force[i];
}

// Team call: sort particles by cell, carry per-particle histories along, rebuild the list.
void DemSolver::rebuild_neighbors(bool rolling) {
  const auto& order = neighbors_.spatial_order(particles_);
#pragma omp single
  {
    particles_.permute(order);
    const size_t nw = settings_.walls.size();
    auto permute_rows = [&](std::vector<Vec3>& h) {
      if (h.empty()) return;
      std::vector<Vec3> old = h;
      for (size_t i = 0; i < order.size(); ++i)
        std::copy_n(old.begin() + ptrdiff_t(order[i] * nw), nw, h.begin() + ptrdiff_t(i * nw));
    };
    permute_rows(wall_shear_);
    permute_rows(wall_rolling_);
  }
  neighbors_.build(particles_, order, rolling, settings_.contact.wet());
  list_wall_candidates();
}

void DemSolver::advance(int64_t steps) {
  const double dt = settings_.dt, half = 0.5 * dt;
  // The list is rebuilt once some particle has moved more than (skin − reach)/2 from its reference position:
  // two particles then come at most skin − reach closer, so that a pair not listed (farther than skin beyond
  // contact at the build) is still farther than the reach of the near-pair forces (0 without them: no contact
  // goes unlisted).
  const double limit = 0.5 * (settings_.neighbor_skin - settings_.contact.near_reach());
  const double limit2 = limit * limit;
  const bool rolling = settings_.contact.rolling();
  bool flags[2] = {false, false};  // "a particle left its skin" in step s, alternating by parity
  auto& p = particles_;

  // Decided before the region: every thread must take the same branches (they contain barriers).
  const bool build_list = !neighbors_.valid(p.size()), list_walls = !walls_listed_, initial_forces = !forces_valid_;
#pragma omp parallel num_threads(threads_)
  {
    if (build_list) rebuild_neighbors(rolling);
    if (list_walls && !build_list) list_wall_candidates();
    if (initial_forces) {
      compute_forces(false);
#pragma omp barrier
    }
    const auto [begin, end] = thread_range(p.size());
    // The kicks run over the components as flat arrays (so they vectorise), with each particle's ½dt/m and
    // ½dt/I spread to its three components: the same products as per particle.
    std::vector<double> kick_v(3 * (end - begin)), kick_w(3 * (end - begin));
    uint64_t kicks_for = ~uint64_t(0);
    auto half_kick = [&] {
      if (kicks_for != p.permutations) {  // (again after a neighbour build re-sorts the particles)
        for (size_t i = begin; i < end; ++i)
          for (size_t c = 0; c < 3; ++c)
            kick_v[3 * (i - begin) + c] = half * p.inv_mass[i], kick_w[3 * (i - begin) + c] = half * p.inv_inertia[i];
        kicks_for = p.permutations;
      }
      double* __restrict v = &p.velocity[0].x + 3 * begin;
      double* __restrict w = &p.angular_velocity[0].x + 3 * begin;
      const double* __restrict f = &p.force[0].x + 3 * begin;
      const double* __restrict t = &p.torque[0].x + 3 * begin;
      const double* __restrict kv = kick_v.data(), * __restrict kw = kick_w.data();
      for (size_t k = 0; k < 3 * (end - begin); ++k) v[k] += f[k] * kv[k], w[k] += t[k] * kw[k];
    };
    for (int64_t s = 0; s < steps; ++s) {
      bool moved = false;
      const auto& ref = neighbors_.reference_position();
      half_kick();
      {
        double* __restrict x = &p.position[0].x + 3 * begin;
        const double* __restrict v = &p.velocity[0].x + 3 * begin;
        for (size_t k = 0; k < 3 * (end - begin); ++k) x[k] += v[k] * dt;
      }
      for (size_t i = begin; i < end; ++i) {
        const Vec3 d = p.position[i] - ref[i];
        moved |= dot(d, d) > limit2;
      }
      if (moved) {
#pragma omp atomic write
        flags[s & 1] = true;
      }
#pragma omp barrier
      bool rebuild;
#pragma omp atomic read
      rebuild = flags[s & 1];
#pragma omp master
      flags[(s + 1) & 1] = false;  // everyone has read it (last step, before the barrier above)

      if (rebuild) rebuild_neighbors(rolling);
      compute_forces(true);
      // Rebuilding re-sorts particles, but this thread's range holds whichever particles are there now.
      half_kick();
    }
  }
  step_ += steps;
  forces_valid_ = true;
}

// ---------------------------------------------------------------------------------------------------------

// Every touching particle pair of the neighbour list: f(i, j, overlap, cohesive force k·A).
template <class F>
void DemSolver::for_each_contact(F&& f) const {
  const auto& p = particles_;
  const auto& nl = neighbors_;
  const ContactLaw& law = settings_.contact;
  if (nl.offset.size() != p.size() + 1) return;  // no list yet
  for (size_t i = 0; i < p.size(); ++i)
    for (uint32_t s = nl.offset[i]; s < nl.offset[i + 1]; ++s) {
      const uint32_t j = nl.partner[s];
      const double r = norm(p.position[i] - p.position[j]);
      const double delta = p.radius[i] + p.radius[j] - r;
      if (delta <= 0.0) continue;
      const double r_eff = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);
      double area = 0.0;
      if (law.cohesion == CohesionModel::sjkr)
        area = CohesionSjkr::pair_area(r, p.radius[i], p.radius[j], delta, r_eff);
      if (law.cohesion == CohesionModel::sjkr2)
        area = CohesionSjkr2::pair_area(r, p.radius[i], p.radius[j], delta, r_eff);
      f(i, size_t(j), delta, law.cohesion_k * area);
    }
}

ContactStats DemSolver::contact_stats() const {
  ContactStats st;
  double sum_delta = 0.0, sum_coh = 0.0;
  for_each_contact([&](size_t, size_t, double delta, double cohesion) {
    ++st.contacts;
    sum_delta += delta;
    sum_coh += cohesion;
    st.max_overlap = std::max(st.max_overlap, delta);
  });
  if (st.contacts) {
    st.mean_overlap = sum_delta / double(st.contacts);
    st.mean_cohesive_force = sum_coh / double(st.contacts);
  }
  if (particles_.size()) st.coordination = 2.0 * double(st.contacts) / double(particles_.size());
  return st;
}

std::vector<double> DemSolver::cohesive_force_per_particle() const {
  std::vector<double> f(particles_.size(), 0.0);
  for_each_contact([&](size_t i, size_t j, double, double cohesion) { f[i] += cohesion, f[j] += cohesion; });
  return f;
}

void DemSolver::set_added_mass(const std::vector<double>& by_id) {
  auto& p = particles_;
  for (size_t i = 0; i < p.size(); ++i) p.inv_mass[i] = 1.0 / (p.mass[i] + by_id[p.id[i]]);
}

void DemSolver::set_velocities(const std::vector<Vec3>& velocity) {
  particles_.velocity = velocity;
  forces_valid_ = false;  // the velocity-dependent forces (damping, the liquid's) of the new state
}

double DemSolver::kinetic_energy() const {
  const auto& p = particles_;
  double e = 0.0;
  for (size_t i = 0; i < p.size(); ++i)
    e += 0.5 * p.mass[i] * dot(p.velocity[i], p.velocity[i]) +
         0.5 * sphere_inertia(p.mass[i], p.radius[i]) * dot(p.angular_velocity[i], p.angular_velocity[i]);
  return e;
}

uint64_t DemSolver::state_hash() const {
  const auto& p = particles_;
  std::vector<uint32_t> by_id(p.size());
  for (size_t i = 0; i < p.size(); ++i) by_id[p.id[i]] = uint32_t(i);
  uint64_t h = 1469598103934665603ull;
  auto mix = [&](const void* data, size_t bytes) {
    const auto* b = static_cast<const unsigned char*>(data);
    for (size_t k = 0; k < bytes; ++k) h = (h ^ b[k]) * 1099511628211ull;
  };
  mix(&step_, sizeof step_);
  for (uint32_t i : by_id) {
    mix(&p.position[i], sizeof(Vec3));
    mix(&p.velocity[i], sizeof(Vec3));
    mix(&p.angular_velocity[i], sizeof(Vec3));
  }
  return h;
}

void DemSolver::save(BinaryWriter& out) const {
  const auto& p = particles_;
  out.scalar<int64_t>(step_);
  out.scalar<uint8_t>(forces_valid_);
  out.array(p.position), out.array(p.velocity), out.array(p.angular_velocity);
  out.array(p.force), out.array(p.torque), out.array(p.fluid_force);
  out.array(p.radius), out.array(p.density), out.array(p.mass), out.array(p.id);
  out.array(wall_shear_), out.array(wall_rolling_);
  neighbors_.save(out);
}

DemSolver DemSolver::load(BinaryReader& in, DemSettings settings, std::vector<std::unique_ptr<ForceModel>> forces) {
  const auto step = in.scalar<int64_t>();
  const bool forces_valid = in.scalar<uint8_t>() != 0;
  Particles p;
  in.array(p.position), in.array(p.velocity), in.array(p.angular_velocity);
  in.array(p.force), in.array(p.torque), in.array(p.fluid_force);
  in.array(p.radius), in.array(p.density), in.array(p.mass), in.array(p.id);
  const size_t n = p.position.size();
  for (size_t size : {p.velocity.size(), p.angular_velocity.size(), p.force.size(), p.torque.size(),
                      p.fluid_force.size(), p.radius.size(), p.density.size(), p.mass.size(), p.id.size()})
    if (size != n) throw InputError("checkpoint: particle arrays of different lengths");
  if (n == 0 || n > (size_t(1) << 31)) throw InputError("checkpoint: " + std::to_string(n) + " particles");
  // Every particle's state finite, its radius, density and mass positive, the ids a permutation of 0..n-1:
  // the restored state is then one the solver could have made.
  std::vector<uint8_t> seen(n, 0);
  auto finite = [](const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); };
  for (size_t i = 0; i < n; ++i) {
    if (!finite(p.position[i]) || !finite(p.velocity[i]) || !finite(p.angular_velocity[i]) || !finite(p.force[i]) ||
        !finite(p.torque[i]) || !finite(p.fluid_force[i]))
      throw InputError("checkpoint: particle " + std::to_string(i) + " has a non-finite state");
    if (!(p.radius[i] > 0.0 && p.radius[i] < 1.0) || !(p.density[i] > 0.0 && std::isfinite(p.density[i])) ||
        !(p.mass[i] > 0.0 && std::isfinite(p.mass[i])))
      throw InputError("checkpoint: particle " + std::to_string(i) + " has a radius, density or mass out of range");
    if (p.id[i] >= n || seen[p.id[i]]++)
      throw InputError("checkpoint: particle ids are not 0.." + std::to_string(n - 1));
  }
  p.derive();
  DemSolver dem(std::move(settings), std::move(p), std::move(forces));
  in.array(dem.wall_shear_);
  in.array(dem.wall_rolling_);
  if (dem.wall_shear_.size() != n * dem.settings_.walls.size())
    throw InputError("checkpoint: wall contacts do not match the case's walls");
  dem.neighbors_.load(in, n, dem.settings_.contact.wet());
  if (step < 0) throw InputError("checkpoint: step " + std::to_string(step));
  dem.step_ = step;
  dem.forces_valid_ = forces_valid;
  return dem;
}

}  // namespace cohesim
