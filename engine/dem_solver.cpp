#include "engine/dem_solver.hpp"

#include <omp.h>

#include <algorithm>
#include <cstring>

#include "engine/binary_io.hpp"
#include "engine/cohesion_sjkr.hpp"
#include "engine/cohesion_sjkr2.hpp"
#include "engine/contact_hertz.hpp"
#include "engine/rolling_epsd2.hpp"
#include "engine/tangential_history.hpp"

namespace cohesim {
namespace {

// This thread's share [begin, end) of n particles, in blocks of 8, the same in every call of a step.
std::pair<size_t, size_t> thread_range(size_t n) {
  const auto t = size_t(omp_get_thread_num()), nt = size_t(omp_get_num_threads());
  const size_t blocks = (n + 7) / 8;
  return {std::min(n, blocks * t / nt * 8), std::min(n, blocks * (t + 1) / nt * 8)};
}

int resolve_threads(int requested) { return requested > 0 ? requested : std::max(1, omp_get_num_procs()); }

}  // namespace

DemSolver::DemSolver(DemSettings settings, Particles particles, std::vector<std::unique_ptr<ForceModel>> forces)
    : settings_(std::move(settings)),
      particles_(std::move(particles)),
      forces_(std::move(forces)),
      neighbors_(settings_.neighbor_skin),
      threads_(resolve_threads(settings_.threads)) {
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
}

void DemSolver::set_contact_law(const ContactLaw& law) {
  const bool rolling = law.rolling();
  settings_.contact = law;
  if (rolling && neighbors_.rolling.size() != neighbors_.pair_count())
    neighbors_.rolling.assign(neighbors_.pair_count(), Vec3{});
  if (!rolling) neighbors_.rolling.clear();
  wall_rolling_.assign(rolling ? particles_.size() * settings_.walls.size() : 0, Vec3{});
  forces_valid_ = false;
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
// Contacts. Geometry and relative velocity as LIGGGHTS's surface_model_default.h: n points from j to i,
// δ = R_i + R_j − r, v_n = (v_i − v_j)·n, the contact point sits at c_i = R_i − δ/2 from the centre of i,
// and the tangential slip velocity is v_t − (c_i ω_i + c_j ω_j) × n.

template <class Cohesion, bool Rolling>
void DemSolver::pair_forces(bool update_history) {
  const ContactLaw law = settings_.contact;
  const double dt = settings_.dt, k = law.cohesion_k;
  const Vec3* x = particles_.position.data();
  const Vec3* v = particles_.velocity.data();
  const Vec3* w = particles_.angular_velocity.data();
  const double* rad = particles_.radius.data();
  const double* m = particles_.mass.data();
  Vec3* force = particles_.force.data();
  Vec3* torque = particles_.torque.data();
  const uint32_t* off = neighbors_.offset.data();
  const uint32_t* partner = neighbors_.partner.data();
  Vec3* shear = neighbors_.shear.data();
  Vec3* rolling = neighbors_.rolling.data();
  Vec3* pf = neighbors_.partner_force.data();
  Vec3* pt = neighbors_.partner_torque.data();
  const auto n = int64_t(particles_.size());

#pragma omp for schedule(static)
  for (int64_t ii = 0; ii < n; ++ii) {
    const auto i = size_t(ii);
    const Vec3 xi = x[i], vi = v[i], wi = w[i];
    const double ri = rad[i], mi = m[i];
    Vec3 fi{}, ti{};
    for (uint32_t s = off[i]; s < off[i + 1]; ++s) {
      const uint32_t j = partner[s];
      const Vec3 d = xi - x[j];
      const double rj = rad[j], radsum = ri + rj, r2 = dot(d, d);
      if (r2 >= radsum * radsum) {  // apart: histories reset (LIGGGHTS surfacesClose)
        shear[s] = {};
        if constexpr (Rolling) rolling[s] = {};
        pf[s] = {};
        pt[s] = {};
        continue;
      }
      const double r = std::sqrt(r2);
      const Vec3 en = d * (1.0 / r);
      const double delta = radsum - r;
      const Vec3 vr = vi - v[j];
      const double vn = dot(vr, en);
      const double cri = ri - 0.5 * delta, crj = rj - 0.5 * delta;
      const Vec3 vt = vr - en * vn - cross(wi * cri + w[j] * crj, en);
      const double r_eff = ri * rj / radsum, m_eff = mi * m[j] / (mi + m[j]);

      const HertzResult h = hertz_normal(law, delta, r_eff, m_eff, vn);
      const double f_coh = -k * Cohesion::pair_area(r, ri, rj, delta, r_eff);
      const Vec3 ft = tangential_history(shear[s], vt, en, h.kt, h.gamma_t, h.fn, law.friction, dt, update_history);
      const Vec3 f = en * (h.fn + f_coh) + ft;
      const Vec3 n_x_ft = cross(en, ft);
      Vec3 tor_i = n_x_ft * -cri, tor_j = n_x_ft * -crj;
      if constexpr (Rolling) {
        const Vec3 mr = rolling_epsd2(rolling[s], wi - w[j], en, h.kt, r_eff, h.fn, law.rolling_friction, dt,
                                      update_history);
        tor_i -= mr;
        tor_j += mr;
      }
      fi += f;
      ti += tor_i;
      pf[s] = -f;
      pt[s] = tor_j;
    }
    force[i] = fi;
    torque[i] = ti;
  }
}

// Walls as LIGGGHTS fix wall/gran: R* = R_i, m* = m_i, the wall at rest.
template <class Cohesion, bool Rolling>
void DemSolver::wall_forces(size_t begin, size_t end, bool update_history) {
  const ContactLaw& law = settings_.contact;
  const double dt = settings_.dt, k = law.wall_cohesion ? law.cohesion_k : 0.0;
  const size_t nw = settings_.walls.size();
  auto& p = particles_;
  for (size_t i = begin; i < end; ++i) {
    const double ri = p.radius[i];
    for (size_t wall = 0; wall < nw; ++wall) {
      const size_t h_index = i * nw + wall;
      const WallGap gap = std::visit([&](const auto& s) { return wall_gap(s, p.position[i]); },
                                     settings_.walls[wall].shape);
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
          tangential_history(wall_shear_[h_index], vt, en, h.kt, h.gamma_t, h.fn, law.friction, dt, update_history);
      Vec3 tor = cross(en, ft) * -cr;
      if constexpr (Rolling) {
        // LIGGGHTS passes the wall contact the angular velocity scaled by c_i / r.
        const Vec3 w_rel = p.angular_velocity[i] * (cr / gap.distance);
        tor -= rolling_epsd2(wall_rolling_[h_index], w_rel, en, h.kt, ri, h.fn, law.rolling_friction, dt,
                             update_history);
      }
      p.force[i] += en * (h.fn + f_coh) + ft;
      p.torque[i] += tor;
    }
  }
}

void DemSolver::pair_forces_dispatch(bool update) {
  const bool rolling = settings_.contact.rolling();
  switch (settings_.contact.cohesion) {
    case CohesionModel::none:
      return rolling ? pair_forces<CohesionNone, true>(update) : pair_forces<CohesionNone, false>(update);
    case CohesionModel::sjkr:
      return rolling ? pair_forces<CohesionSjkr, true>(update) : pair_forces<CohesionSjkr, false>(update);
    case CohesionModel::sjkr2:
      return rolling ? pair_forces<CohesionSjkr2, true>(update) : pair_forces<CohesionSjkr2, false>(update);
  }
}

void DemSolver::wall_forces_dispatch(size_t b, size_t e, bool update) {
  const bool rolling = settings_.contact.rolling();
  switch (settings_.contact.cohesion) {
    case CohesionModel::none:
      return rolling ? wall_forces<CohesionNone, true>(b, e, update) : wall_forces<CohesionNone, false>(b, e, update);
    case CohesionModel::sjkr:
      return rolling ? wall_forces<CohesionSjkr, true>(b, e, update) : wall_forces<CohesionSjkr, false>(b, e, update);
    case CohesionModel::sjkr2:
      return rolling ? wall_forces<CohesionSjkr2, true>(b, e, update)
                     : wall_forces<CohesionSjkr2, false>(b, e, update);
  }
}

// Team call. Each particle's force is summed in a fixed order: its own pairs, the pairs where it is the
// partner, walls, body forces.
void DemSolver::compute_forces(bool update_history) {
  pair_forces_dispatch(update_history);  // ends with a barrier
  auto& p = particles_;
  const auto [begin, end] = thread_range(p.size());
  const auto& nl = neighbors_;
  for (size_t j = begin; j < end; ++j)
    for (uint32_t r = nl.reverse_offset[j]; r < nl.reverse_offset[j + 1]; ++r) {
      p.force[j] += nl.partner_force[nl.reverse_slot[r]];
      p.torque[j] += nl.partner_torque[nl.reverse_slot[r]];
    }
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
  neighbors_.build(particles_, order, rolling);
}

void DemSolver::advance(int64_t steps) {
  const double dt = settings_.dt, half = 0.5 * dt;
  const double limit2 = 0.25 * settings_.neighbor_skin * settings_.neighbor_skin;
  const bool rolling = settings_.contact.rolling();
  bool flags[2] = {false, false};  // "a particle left its skin" in step s, alternating by parity
  auto& p = particles_;

#pragma omp parallel num_threads(threads_)
  {
    if (!forces_valid_) {
      if (!neighbors_.valid(p.size())) rebuild_neighbors(rolling);
      compute_forces(false);
#pragma omp barrier
#pragma omp single
      forces_valid_ = true;
    }
    const auto [begin, end] = thread_range(p.size());
    for (int64_t s = 0; s < steps; ++s) {
      bool moved = false;
      const auto& ref = neighbors_.reference_position();
      for (size_t i = begin; i < end; ++i) {
        const double inv_m = 1.0 / p.mass[i];
        const double inv_i = 1.0 / sphere_inertia(p.mass[i], p.radius[i]);
        p.velocity[i] += p.force[i] * (half * inv_m);
        p.angular_velocity[i] += p.torque[i] * (half * inv_i);
        p.position[i] += p.velocity[i] * dt;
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
      for (size_t i = begin; i < end; ++i) {
        p.velocity[i] += p.force[i] * (half / p.mass[i]);
        p.angular_velocity[i] += p.torque[i] * (half / sphere_inertia(p.mass[i], p.radius[i]));
      }
    }
  }
  step_ += steps;
}

// ---------------------------------------------------------------------------------------------------------

ContactStats DemSolver::contact_stats() const {
  ContactStats st;
  const auto& p = particles_;
  const auto& nl = neighbors_;
  const ContactLaw& law = settings_.contact;
  double sum_delta = 0.0, sum_coh = 0.0;
  if (nl.offset.size() != p.size() + 1) return st;  // no list yet
  for (size_t i = 0; i < p.size(); ++i)
    for (uint32_t s = nl.offset[i]; s < nl.offset[i + 1]; ++s) {
      const uint32_t j = nl.partner[s];
      const double r = norm(p.position[i] - p.position[j]);
      const double delta = p.radius[i] + p.radius[j] - r;
      if (delta <= 0.0) continue;
      const double r_eff = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);
      double area = 0.0;
      if (law.cohesion == CohesionModel::sjkr) area = CohesionSjkr::pair_area(r, p.radius[i], p.radius[j], delta, r_eff);
      if (law.cohesion == CohesionModel::sjkr2) area = CohesionSjkr2::pair_area(r, p.radius[i], p.radius[j], delta, r_eff);
      ++st.contacts;
      sum_delta += delta;
      sum_coh += law.cohesion_k * area;
      st.max_overlap = std::max(st.max_overlap, delta);
    }
  if (st.contacts) {
    st.mean_overlap = sum_delta / double(st.contacts);
    st.mean_cohesive_force = sum_coh / double(st.contacts);
  }
  if (p.size()) st.coordination = 2.0 * double(st.contacts) / double(p.size());
  return st;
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
  DemSolver dem(std::move(settings), std::move(p), std::move(forces));
  in.array(dem.wall_shear_);
  in.array(dem.wall_rolling_);
  if (dem.wall_shear_.size() != n * dem.settings_.walls.size())
    throw InputError("checkpoint: wall contacts do not match the case's walls");
  dem.neighbors_.load(in, n);
  dem.step_ = step;
  dem.forces_valid_ = forces_valid;
  return dem;
}

}  // namespace cohesim
