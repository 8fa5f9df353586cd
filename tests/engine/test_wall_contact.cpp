// A sphere on a floor: Coulomb sliding decelerates it at μg until it rolls at 5/7 of its speed; EPSD2
// rolling resistance decelerates a rolling sphere at (5/7)μ_r g.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/case.hpp"
#include "engine/dem_fixture.hpp"
#include "engine/dem_solver.hpp"
#include "engine/effect.hpp"

using namespace cohesim;
using namespace cohesim::test;

namespace {

constexpr double kG = 9.81;

// A sphere resting on the floor z = 0 at its equilibrium overlap under gravity, moving along x.
DemSolver sphere_on_floor(const ContactLaw& contact, double vx, double wy, double dt) {
  World world(contact, dt);
  const double mass = 4.0 / 3.0 * M_PI * std::pow(kRadius, 3) * kDensity;
  // (4/3)Y*√R δ^1.5 = m g, wall: R* = R
  const double y_eff = contact.y_eff;
  const double delta = std::pow(mass * kG / (4.0 / 3.0 * y_eff * std::sqrt(kRadius)), 2.0 / 3.0);
  world.add({0.0, 0.0, kRadius - delta}, {vx, 0.0, 0.0});
  world.particles.angular_velocity[0] = {0.0, wy, 0.0};
  world.settings.walls = {{"floor", PlaneWall{{0, 0, 0}, {0, 0, 1}}}};
  world.forces.push_back(make_gravity({0.0, 0.0, -kG}));
  return world.build();
}

}  // namespace

TEST(FloorContact, SlidingDeceleratesAtMuG) {
  const double mu = 0.3, v0 = 0.05, dt = 1e-6;
  DemSolver dem = sphere_on_floor(law(0.5, mu), v0, 0.0, dt);
  // Sliding lasts until v = ωR, at t = 2v0/(7μg) = 4.9 ms.
  dem.advance(500);
  const double t1 = dem.step() * dt, v1 = dem.particles().velocity[0].x;
  dem.advance(3000);
  const double t2 = dem.step() * dt, v2 = dem.particles().velocity[0].x;
  EXPECT_NEAR((v2 - v1) / (t2 - t1), -mu * kG, 0.01 * mu * kG);
  dem.advance(10000);  // rolling by now
  const Vec3 v = dem.particles().velocity[0], w = dem.particles().angular_velocity[0];
  EXPECT_NEAR(v.x, 5.0 / 7.0 * v0, 0.01 * 5.0 / 7.0 * v0);
  EXPECT_NEAR(w.y * kRadius, v.x, 0.01 * v.x);  // rolling without slip
}

TEST(FloorContact, RollingResistanceDeceleratesAtFiveSeventhsMuRG) {
  const double mu_r = 0.1, v0 = 0.05, dt = 2e-6;
  // μ = 1: no sliding; the rolling torque is capped at μ_r R |F_n|.
  DemSolver dem = sphere_on_floor(law(0.5, 1.0, CohesionModel::none, 0.0, mu_r), v0, v0 / kRadius, dt);
  dem.advance(2500);
  const double t1 = dem.step() * dt, v1 = dem.particles().velocity[0].x;
  dem.advance(15000);
  const double t2 = dem.step() * dt, v2 = dem.particles().velocity[0].x;
  const double expected = -5.0 / 7.0 * mu_r * kG;
  EXPECT_NEAR((v2 - v1) / (t2 - t1), expected, 0.01 * std::fabs(expected));
}

TEST(FloorContact, WithoutRollingResistanceARollingSphereKeepsRolling) {
  DemSolver dem = sphere_on_floor(law(0.5, 1.0), 0.05, 0.05 / kRadius, 2e-6);
  dem.advance(20000);
  EXPECT_NEAR(dem.particles().velocity[0].x, 0.05, 1e-5);
}

TEST(FloorContact, WallFrictionEffectSetsTheWallsMuOnly) {
  // effects.wall_friction: μ_w = 0.6 against the walls while the particles keep μ = 0.3 between them.
  Case c;
  apply_overrides(c, {{"effects.wall_friction.enabled", "true"}, {"effects.wall_friction.strength", "0.6"}});
  ContactLaw contact = law(0.5, 0.3);
  apply_contact_effects(c, contact);
  EXPECT_DOUBLE_EQ(contact.friction, 0.3);
  const double dt = 1e-6;
  DemSolver dem = sphere_on_floor(contact, 0.05, 0.0, dt);
  dem.advance(500);
  const double t1 = dem.step() * dt, v1 = dem.particles().velocity[0].x;
  dem.advance(1500);  // sliding lasts 2v0/(7μ_w g) = 2.4 ms
  const double t2 = dem.step() * dt, v2 = dem.particles().velocity[0].x;
  EXPECT_NEAR((v2 - v1) / (t2 - t1), -0.6 * kG, 0.01 * 0.6 * kG);
}
