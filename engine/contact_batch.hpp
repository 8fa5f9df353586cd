// Particle–particle contacts resolved in batches.
//
// The touching pairs of a block of particles are gathered into structure-of-arrays scratch, resolved by
// one branch-free loop that the compiler vectorises (all slots in order: normal → cohesion → tangential →
// rolling), and scattered back. The contact law itself lives in the slot headers; this file only moves
// data. Blocks are fixed ranges of particle indices, so a batch, and therefore every rounding, is the
// same whatever the number of threads.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/cohesion_sjkr.hpp"
#include "engine/cohesion_sjkr2.hpp"
#include "engine/contact_hertz.hpp"
#include "engine/contact_law.hpp"
#include "engine/rolling_epsd2.hpp"
#include "engine/tangential_history.hpp"
#include "engine/vec3.hpp"

namespace cohesim {

struct ContactBatch {
  size_t count = 0;
  std::vector<uint32_t> slot, owner;  // the pair's slot; the particle i it belongs to
  std::vector<uint32_t> near_slot, near_owner;  // the same for the pairs within the near-pair forces' reach
  std::vector<uint8_t> was;           // whether the pair touched at the last evaluation
  // inputs: x_i − x_j, v_i − v_j, ω_i, ω_j, radii, masses, histories
  std::vector<double> dx, dy, dz, dvx, dvy, dvz, wix, wiy, wiz, wjx, wjy, wjz, ri, rj, mi, mj;
  std::vector<double> sx, sy, sz, qx, qy, qz;  // tangential elongation ξ; rolling torque (in and out)
  std::vector<double> wet_gamma;               // the contact's damping factor from its impact (wet restitution)
  // outputs: force on i, torques on i and j
  std::vector<double> fx, fy, fz, tix, tiy, tiz, tjx, tjy, tjz;

  void resize(size_t n) {
    for (auto* v : {&slot, &owner, &near_slot, &near_owner}) v->resize(n);
    was.resize(n);
    for (auto* v : {&dx, &dy, &dz, &dvx, &dvy, &dvz, &wix, &wiy, &wiz, &wjx, &wjy, &wjz, &ri,  &rj,  &mi, &mj,
                    &sx, &sy, &sz, &qx,  &qy,  &qz, &wet_gamma, &fx,  &fy,  &fz,  &tix, &tiy, &tiz, &tjx, &tjy, &tjz})
      v->resize(n);
  }
};

// Geometry and relative velocity as LIGGGHTS's surface_model_default.h: n points from j to i,
// δ = R_i + R_j − r, v_n = (v_i − v_j)·n, the contact point sits at c_i = R_i − δ/2 from the centre of i,
// and the tangential slip velocity is v_t − (c_i ω_i + c_j ω_j) × n.
template <class Cohesion, bool Rolling, bool UpdateHistory, bool Wet = false>
void resolve_contacts(const ContactLaw& law, ContactBatch& b, double dt) {
  const double k = law.cohesion_k, mu = law.friction, mu_r = law.rolling_friction;
  const size_t n = b.count;
  // Raw pointers, so the compiler knows the stores below do not move the arrays.
  const double* __restrict dx = b.dx.data(), * __restrict dy = b.dy.data(), * __restrict dz = b.dz.data();
  const double* __restrict dvx = b.dvx.data(), * __restrict dvy = b.dvy.data(), * __restrict dvz = b.dvz.data();
  const double* __restrict wix = b.wix.data(), * __restrict wiy = b.wiy.data(), * __restrict wiz = b.wiz.data();
  const double* __restrict wjx = b.wjx.data(), * __restrict wjy = b.wjy.data(), * __restrict wjz = b.wjz.data();
  const double* __restrict rip = b.ri.data(), * __restrict rjp = b.rj.data();
  const double* __restrict mip = b.mi.data(), * __restrict mjp = b.mj.data();
  double* __restrict sx = b.sx.data(), * __restrict sy = b.sy.data(), * __restrict sz = b.sz.data();
  double* __restrict qx = b.qx.data(), * __restrict qy = b.qy.data(), * __restrict qz = b.qz.data();
  double* __restrict fx = b.fx.data(), * __restrict fy = b.fy.data(), * __restrict fz = b.fz.data();
  double* __restrict tix = b.tix.data(), * __restrict tiy = b.tiy.data(), * __restrict tiz = b.tiz.data();
  double* __restrict tjx = b.tjx.data(), * __restrict tjy = b.tjy.data(), * __restrict tjz = b.tjz.data();
  const double* __restrict wet_gamma = b.wet_gamma.data();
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
