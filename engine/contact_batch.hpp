// Particle–particle contacts resolved in batches.
//
// The touching pairs of a block of particles are gathered into structure-of-arrays scratch, resolved by
// one branch-free loop that the compiler vectorises (all slots in order: normal → cohesion → tangential →
// rolling), and scattered back. The contact law itself lives in the slot headers; this file only moves
// data. Blocks are fixed ranges of particle indices, so a batch, and therefore every rounding, is the
// same whatever the number of threads.
#pragma once

#include <cstddef>
#include <cstdint>

#include "engine/cohesion_sjkr.hpp"
#include "engine/cohesion_sjkr2.hpp"
#include "engine/contact_hertz.hpp"
#include "engine/contact_law.hpp"
#include "engine/rolling_epsd2.hpp"
#include "engine/tangential_history.hpp"
#include "engine/vec3.hpp"

namespace cohesim {

struct ContactBatch {
  // Fixed-size arrays at fixed offsets: a loop over a batch needs one base register, not one per array. Not a
  // power of two: arrays 4 KiB apart make loads wait on stores to the same offset of another array (the
  // store buffer compares addresses modulo 4 KiB).
  static constexpr size_t kCapacity = 520;
  size_t count = 0;
  alignas(64) uint32_t slot[kCapacity], owner[kCapacity];            // the pair's slot; the particle i it belongs to
  alignas(64) uint32_t near_slot[kCapacity], near_owner[kCapacity];  // the pairs within the near-pair forces' reach
  alignas(64) uint8_t was[kCapacity];                                // whether the pair touched at the last evaluation
  // inputs: x_i − x_j, v_i − v_j, ω_i, ω_j, radii, masses, histories
  alignas(64) double dx[kCapacity], dy[kCapacity], dz[kCapacity], dvx[kCapacity], dvy[kCapacity], dvz[kCapacity];
  alignas(64) double wix[kCapacity], wiy[kCapacity], wiz[kCapacity], wjx[kCapacity], wjy[kCapacity], wjz[kCapacity];
  alignas(64) double ri[kCapacity], rj[kCapacity], mi[kCapacity], mj[kCapacity];
  // tangential elongation ξ; rolling torque (in and out)
  alignas(64) double sx[kCapacity], sy[kCapacity], sz[kCapacity], qx[kCapacity], qy[kCapacity], qz[kCapacity];
  alignas(64) double wet_gamma[kCapacity];  // the contact's damping factor from its impact (wet restitution)
  // outputs: force on i, torques on i and j
  alignas(64) double fx[kCapacity], fy[kCapacity], fz[kCapacity];
  alignas(64) double tix[kCapacity], tiy[kCapacity], tiz[kCapacity], tjx[kCapacity], tjy[kCapacity], tjz[kCapacity];
  // near pairs (near_pair.hpp): x_i − x_j, v_i − v_j, radii in; the force on i out
  alignas(64) double near_dx[kCapacity], near_dy[kCapacity], near_dz[kCapacity];
  alignas(64) double near_dvx[kCapacity], near_dvy[kCapacity], near_dvz[kCapacity];
  alignas(64) double near_ri[kCapacity], near_rj[kCapacity];
  alignas(64) double near_fx[kCapacity], near_fy[kCapacity], near_fz[kCapacity];
};

// Geometry and relative velocity as LIGGGHTS's surface_model_default.h: n points from j to i,
// δ = R_i + R_j − r, v_n = (v_i − v_j)·n, the contact point sits at c_i = R_i − δ/2 from the centre of i,
// and the tangential slip velocity is v_t − (c_i ω_i + c_j ω_j) × n.
template <class Cohesion, bool Rolling, bool UpdateHistory, bool Wet = false>
void resolve_contacts(const ContactLaw& law, ContactBatch& b, double dt) {
  const double k = law.cohesion_k, mu = law.friction, mu_r = law.rolling_friction;
  const size_t n = b.count;
  // Raw pointers, so the compiler knows the stores below do not overlap the loads.
  const double* __restrict dx = b.dx, * __restrict dy = b.dy, * __restrict dz = b.dz;
  const double* __restrict dvx = b.dvx, * __restrict dvy = b.dvy, * __restrict dvz = b.dvz;
  const double* __restrict wix = b.wix, * __restrict wiy = b.wiy, * __restrict wiz = b.wiz;
  const double* __restrict wjx = b.wjx, * __restrict wjy = b.wjy, * __restrict wjz = b.wjz;
  const double* __restrict rip = b.ri, * __restrict rjp = b.rj;
  const double* __restrict mip = b.mi, * __restrict mjp = b.mj;
  double* __restrict sx = b.sx, * __restrict sy = b.sy, * __restrict sz = b.sz;
  double* __restrict qx = b.qx, * __restrict qy = b.qy, * __restrict qz = b.qz;
  double* __restrict fx = b.fx, * __restrict fy = b.fy, * __restrict fz = b.fz;
  double* __restrict tix = b.tix, * __restrict tiy = b.tiy, * __restrict tiz = b.tiz;
  double* __restrict tjx = b.tjx, * __restrict tjy = b.tjy, * __restrict tjz = b.tjz;
  const double* __restrict wet_gamma = b.wet_gamma;
#pragma GCC ivdep
  for (size_t c = 0; c < n; ++c) {
    const Vec3 d{dx[c], dy[c], dz[c]};
    const double ri = rip[c], rj = rjp[c], radsum = ri + rj;
    const double r = std::sqrt(dot(d, d));
    const Vec3 en = d * (1.0 / r);
    const double delta = radsum - r;
    const Vec3 vr{dvx[c], dvy[c], dvz[c]};
    const Vec3 wi{wix[c], wiy[c], wiz[c]}, wj{wjx[c], wjy[c], wjz[c]};
    const double vn = dot(vr, en);
    const double cri = ri - 0.5 * delta, crj = rj - 0.5 * delta;
    const Vec3 vt = vr - en * vn - cross(wi * cri + wj * crj, en);
    const double r_eff = ri * rj / radsum, m_eff = mip[c] * mjp[c] / (mip[c] + mjp[c]);

    const double gamma_factor = Wet ? wet_gamma[c] : law.gamma_factor();  // wet: set at the contact's first touch
    const HertzResult h = hertz_normal(law, delta, r_eff, m_eff, vn, gamma_factor);
    const double f_coh = -k * Cohesion::pair_area(r, ri, rj, delta, r_eff);
    Vec3 shear{sx[c], sy[c], sz[c]};
    const Vec3 ft = tangential_history<UpdateHistory>(shear, vt, en, h.kt, h.gamma_t, h.fn, mu, dt);
    const Vec3 f = en * (h.fn + f_coh) + ft;
    const Vec3 n_x_ft = cross(en, ft);
    Vec3 tor_i = n_x_ft * -cri, tor_j = n_x_ft * -crj;
    if constexpr (Rolling) {
      Vec3 hist{qx[c], qy[c], qz[c]};
      const Vec3 mr = rolling_epsd2<UpdateHistory>(hist, wi - wj, en, h.kt, r_eff, h.fn, mu_r, dt);
      tor_i -= mr;
      tor_j += mr;
      qx[c] = hist.x, qy[c] = hist.y, qz[c] = hist.z;
    }
    sx[c] = shear.x, sy[c] = shear.y, sz[c] = shear.z;
    fx[c] = f.x, fy[c] = f.y, fz[c] = f.z;
    tix[c] = tor_i.x, tiy[c] = tor_i.y, tiz[c] = tor_i.z;
    tjx[c] = tor_j.x, tjy[c] = tor_j.y, tjz[c] = tor_j.z;
  }
}

}  // namespace cohesim
