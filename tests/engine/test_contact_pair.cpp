// Two spheres: restitution and contact time of a head-on impact, and the resting overlap of a cohesive
// pair, against the analytic answers and against LIGGGHTS 3.8.0 (numbers in docs/validation.md).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/dem_fixture.hpp"
#include "engine/dem_solver.hpp"

using namespace cohesim;
using namespace cohesim::test;

namespace {

struct Impact {
  double restitution;   // −(relative normal velocity after) / (before)
  double contact_time;  // s, while δ > 0 (interpolated to the crossing of δ = 0)
};

// Head-on impact of two equal spheres at relative speed v, no friction, no gravity.
Impact head_on(double e, double v, double dt) {
  World world(law(e, 0.0), dt);
  const double gap = 0.2 * kRadius;
  world.add({0.0, 0.0, 0.0}, {0.5 * v, 0.0, 0.0});
  world.add({2.0 * kRadius + gap, 0.0, 0.0}, {-0.5 * v, 0.0, 0.0});
  DemSolver dem = world.build();
  auto overlap = [&] {
    const Particles& p = dem.particles();
    return 2.0 * kRadius - norm(p.position[index_of(p, 0)] - p.position[index_of(p, 1)]);
  };
  double t_start = -1.0, t_end = -1.0, prev = overlap();
  for (int64_t step = 1; step < 10000000 && t_end < 0.0; ++step) {
    dem.advance(1);
    const double d = overlap();
    const double t = double(step) * dt;
    if (prev <= 0.0 && d > 0.0) t_start = t - dt * d / (d - prev);
    if (prev > 0.0 && d <= 0.0) t_end = t - dt * d / (d - prev);
    prev = d;
  }
  const Particles& p = dem.particles();
  const double v_after = p.velocity[index_of(p, 1)].x - p.velocity[index_of(p, 0)].x;
  return {v_after / v, t_end - t_start};
}

// Two touching spheres pulled together by cohesion, damped until at rest; returns the overlap.
double resting_overlap(CohesionModel model, double k, double initial_overlap = 1e-9) {
  World world(law(0.5, 0.3, model, k), 5e-6);
  world.add({0.0, 0.0, 0.0});
  world.add({2.0 * kRadius - initial_overlap, 0.0, 0.0});
  DemSolver dem = world.build();
  dem.advance(40000);  // 0.2 s, hundreds of periods of the pair's oscillation
  const Particles& p = dem.particles();
  return 2.0 * kRadius - norm(p.position[0] - p.position[1]);
}

const double y_eff = effective_youngs(kYoungs, kPoisson, kYoungs, kPoisson);
const double r_eff = 0.5 * kRadius;

}  // namespace

TEST(HeadOnImpact, GivesTheSetRestitution) {
  for (double e : {0.1, 0.3, 0.5, 0.7, 0.9}) {
    const Impact imp = head_on(e, 0.02, 2e-7);
    EXPECT_NEAR(imp.restitution, e, 0.01 * e) << "e = " << e;
  }
}

TEST(HeadOnImpact, RestitutionDoesNotDependOnSpeed) {
  // The Hertz damping γ_n ∝ δ^(1/4) makes e independent of the impact velocity.
  const double slow = head_on(0.5, 0.005, 2e-7).restitution, fast = head_on(0.5, 0.1, 1e-7).restitution;
  EXPECT_NEAR(slow, fast, 1e-3);
}

TEST(HeadOnImpact, NearlyElasticContactTimeIsHertzian) {
  const double mass = 4.0 / 3.0 * std::numbers::pi * std::pow(kRadius, 3) * kDensity;
  for (double v : {0.01, 0.05}) {
    const Impact imp = head_on(0.99, v, 1e-7);
    const double expected = hertz_contact_time(0.5 * mass, r_eff, y_eff, v);
    EXPECT_NEAR(imp.contact_time, expected, 0.02 * expected) << "v = " << v;
  }
}

TEST(CohesivePair, Sjkr2RestsAtTheAnalyticOverlap) {
  // (4/3)Y*√R* δ^1.5 = 4πkR*δ  ⇒  δ = 9π²k²R*/Y*²
  const double liggghts_overlap[] = {6.2376e-7, 9.7463e-7, 1.4035e-6};  // LIGGGHTS 3.8.0, docs/validation.md
  const double liggghts_force[] = {4.154e-6, 8.114e-6, 14.02e-6};       // N
  int n = 0;
  for (double k : {4000.0, 5000.0, 6000.0}) {
    const double delta = resting_overlap(CohesionModel::sjkr2, k);
    const double analytic = 9.0 * std::numbers::pi * std::numbers::pi * k * k * r_eff / (y_eff * y_eff);
    EXPECT_NEAR(delta, analytic, 0.005 * analytic) << "k = " << k;
    EXPECT_NEAR(delta, liggghts_overlap[n], 0.005 * liggghts_overlap[n]) << "k = " << k;
    const double force = k * 4.0 * std::numbers::pi * r_eff * delta;
    EXPECT_NEAR(force, liggghts_force[n], 0.005 * liggghts_force[n]) << "k = " << k;
    ++n;
  }
}

TEST(CohesivePair, SjkrRestsAtLiggghtsOverlap) {
  const double liggghts_overlap[] = {1.55895e-7, 2.43546e-7, 3.50636e-7};  // LIGGGHTS 3.8.0, docs/validation.md
  const double liggghts_force[] = {0.519e-6, 1.014e-6, 1.751e-6};
  int n = 0;
  for (double k : {4000.0, 5000.0, 6000.0}) {
    const double delta = resting_overlap(CohesionModel::sjkr, k);
    EXPECT_NEAR(delta, liggghts_overlap[n], 0.005 * liggghts_overlap[n]) << "k = " << k;
    // Equal spheres: lens area π(Rδ − δ²/4); about a quarter of sjkr2's overlap.
    const double force = k * std::numbers::pi * (kRadius * delta - 0.25 * delta * delta);
    EXPECT_NEAR(force, liggghts_force[n], 0.005 * liggghts_force[n]) << "k = " << k;
    ++n;
  }
}

TEST(CohesivePair, ShallowWellLetsACompressedPairRebound) {
  // Started at 3 µm overlap (5× the resting one), the stored elastic energy exceeds the well's depth.
  const double delta = resting_overlap(CohesionModel::sjkr2, 4000.0, 3e-6);
  EXPECT_LT(delta, 0.0);
}
