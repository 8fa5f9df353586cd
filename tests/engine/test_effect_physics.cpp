// Each physical effect checked in isolation against a known answer: added mass and the Basset force on a
// sphere released from rest (exact solutions), lubrication on two approaching spheres (the integral of
// 6πμR*²v/h), the cohesion range's force across a gap, wet restitution against e_dry exp(−St_c/St), Saffman's
// lift, Beetstra's Stokes limit, the drawn size distribution's moments, and the release's wall layer.
#include <gtest/gtest.h>

#include <unistd.h>
#include <complex>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <utility>
#include <vector>

#include "engine/case.hpp"
#include "engine/contact_law.hpp"
#include "engine/dem_fixture.hpp"  // tests/engine
#include "engine/effect.hpp"
#include "engine/errors.hpp"
#include "engine/fluid_force.hpp"
#include "engine/near_pair.hpp"
#include "engine/packing.hpp"
#include "engine/simulation.hpp"

using namespace cohesim;
namespace fs = std::filesystem;

namespace {

constexpr double kPi = std::numbers::pi;

std::string exact(double v) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

// A case with one particle at the middle of a tank of still liquid on coarse (5 mm) cells, so that the
// particle barely moves the liquid: drag, pressure-gradient and viscous forces off, buoyancy on, and a
// Stokes drag c = 6πμR as dem.linear_drag, which makes the motion solvable exactly.
Case single_sphere_case(const std::string& extra) {
  const fs::path dir = fs::temp_directory_path() / ("cohesim-effects-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "one.csv") << "x_m,y_m,z_m,radius_m\n0.01,0.01,0.04," << test::kRadius << "\n";
  const double c = 6.0 * kPi * 0.591e-3 * test::kRadius;
  const std::string toml =
      "particles.init = \"one.csv\"\ndomain.size = [0.02, 0.02, 0.06]\ngrid.cells = [4, 4, 12]\n"
      "coupling.drag = \"none\"\ncoupling.pressure_gradient = false\ncoupling.viscous = false\n"
      "dem.linear_drag = " +
      exact(c) + "\nrun.threads = 1\n" + extra;
  return case_from_toml_text(toml, "one.toml", {}, dir.string());
}

// v_z(t) of the single sphere, sampled every coupling step up to `duration`.
std::vector<std::pair<double, double>> fall(const Case& c, double duration) {
  Simulation sim(c, initial_particles(c));
  std::vector<std::pair<double, double>> out;
  while (sim.time() < duration - 1e-12) {
    sim.advance(sim.coupling_interval());
    out.emplace_back(sim.time(), sim.dem().particles().velocity[0].z);
  }
  return out;
}

struct Sphere {
  double r = test::kRadius, rho_p = test::kDensity, rho_f = 700.0, mu = 0.591e-3, g = 9.81;
  double volume() const { return 4.0 / 3.0 * kPi * r * r * r; }
  double mass() const { return rho_p * volume(); }
  double stokes() const { return 6.0 * kPi * mu * r; }
  double weight() const { return (rho_p - rho_f) * volume() * g; }  // buoyant
};

// Exact v(t) (downward) of a sphere released from rest, A dv/dt = F − B v − C ∫ v'(τ)/√(t−τ) dτ. Laplace:
// V(s) = F / (s (A s + C√π √s + B)), inverted with the fixed Talbot contour (Abate & Valkó 2004, M = 24).
double released_sphere_speed(double a, double b, double c, double f, double t) {
  using cd = std::complex<double>;
  auto transform = [&](cd s) { return f / (s * (a * s + c * std::sqrt(kPi) * std::sqrt(s) + b)); };
  const int m = 24;
  const double r = 2.0 * m / (5.0 * t);
  double sum = 0.5 * std::real(transform(cd(r, 0.0)) * std::exp(r * t));
  for (int k = 1; k < m; ++k) {
    const double theta = k * kPi / m, cot = std::cos(theta) / std::sin(theta);
    const cd s = r * theta * cd(cot, 1.0);
    const cd ds = cd(1.0, theta + (theta * cot - 1.0) * cot);
    sum += std::real(std::exp(t * s) * transform(s) * ds);
  }
  return r / m * sum;
}

// Two spheres approaching each other at v0 from a gap h0 under lubrication alone (its cut-off `cutoff`, its
// minimum gap 0.1 µm), no liquid: the film's rate 6πμR*²/m* and the relative speed when the gap first falls
// below each of `gaps`.
struct Approach {
  double rate = 0;                            // m/s: the speed the film takes per unit of ln(h0 / h)
  std::vector<std::pair<double, double>> at;  // (gap, relative speed)
};
Approach approach_under_lubrication(double cutoff, double h0, double v0, const std::vector<double>& gaps) {
  Case cs;
  cs.fluid.enabled = false;
  apply_overrides(cs, {{"effects.lubrication.enabled", "true"},
                       {"effects.lubrication.strength", exact(cutoff)},
                       {"effects.lubrication.min_gap", "1e-7"}});
  ContactLaw law = test::law(0.5, 0.3);
  apply_contact_effects(cs, law);
  test::World w(law, 1e-6);
  const double r = test::kRadius;
  w.add({0, 0, 0}, {0.5 * v0, 0, 0});
  w.add({2 * r + h0, 0, 0}, {-0.5 * v0, 0, 0});
  DemSolver dem = w.build();
  Approach out;
  const double r_eff = 0.5 * r, m_eff = 0.5 * w.particles.mass[0];
  out.rate = 6.0 * kPi * cs.fluid.viscosity * r_eff * r_eff / m_eff;
  for (int step = 0; step < 200000 && out.at.size() < gaps.size(); ++step) {
    dem.advance(1);
    const auto& p = dem.particles();
    const size_t i = test::index_of(p, 0), j = test::index_of(p, 1);
    const double gap = p.position[j].x - p.position[i].x - 2 * r;
    if (gap <= gaps[out.at.size()]) out.at.emplace_back(gap, p.velocity[i].x - p.velocity[j].x);
  }
  return out;
}

}  // namespace

TEST(EffectPhysics, TalbotInversionReproducesTheExponentialRelaxation) {
  // C = 0: v = F/B (1 − exp(−Bt/A)), a check of the inversion itself.
  for (double t : {0.005, 0.02, 0.08})
    EXPECT_NEAR(released_sphere_speed(2.0, 3.0, 0.0, 6.0, t), 2.0 * (1.0 - std::exp(-1.5 * t)), 1e-8);
}

TEST(EffectPhysics, AddedMassStretchesTheRelaxationOfAReleasedSphereByTheLiquidItCarries) {
  const Sphere s;
  for (double cm : {0.0, 0.5, 1.0}) {
    const std::string on =
        cm > 0 ? "effects.added_mass.enabled = true\neffects.added_mass.strength = " + exact(cm) + "\n" : "";
    const auto v = fall(single_sphere_case(on), 0.1);
    const double tau = (s.mass() + cm * s.rho_f * s.volume()) / s.stokes(), vt = s.weight() / s.stokes();
    double worst = 0.0;
    for (const auto& [t, vz] : v) worst = std::max(worst, std::abs(-vz - vt * (1.0 - std::exp(-t / tau))));
    std::printf("added mass C_m = %g: tau = %.4g s, worst |v - exact| = %.3g of v_t\n", cm, tau, worst / vt);
    EXPECT_LT(worst, 0.003 * vt) << "C_m = " << cm << ", tau = " << tau;
    // The effect is far larger than that: at t = 20 ms, C_m = 0.5 is 12% slower than none.
  }
}

TEST(EffectPhysics, BuoyancyDeficitTakesItsFractionOfTheArchimedesForceAway) {
  // A Stokes sphere released from rest: v(t) = v_t (1 − exp(−t/τ)), τ = m/c, v_t = (m − (1 − s) ρ_f V) g / c.
  const Sphere s;
  for (double deficit : {0.0, 0.4, 1.0, -0.5}) {
    const std::string on =
        deficit != 0
            ? "effects.buoyancy_deficit.enabled = true\neffects.buoyancy_deficit.strength = " + exact(deficit) + "\n"
            : "";
    const auto v = fall(single_sphere_case(on), 0.1);
    const double tau = s.mass() / s.stokes();
    const double vt = (s.mass() - (1.0 - deficit) * s.rho_f * s.volume()) * s.g / s.stokes();
    double worst = 0.0;
    for (const auto& [t, vz] : v) worst = std::max(worst, std::abs(-vz - vt * (1.0 - std::exp(-t / tau))));
    EXPECT_LT(worst, 0.003 * std::abs(vt)) << "deficit " << deficit << ", v_t = " << vt;  // (s < 0: it rises)
  }
  // A case without buoyancy has none to take away: refused, naming the key.
  try {
    const Case c = single_sphere_case("coupling.buoyancy = false\neffects.buoyancy_deficit.enabled = true\n");
    check_effects(c);
    ADD_FAILURE() << "a deficit on a case without buoyancy was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("effects.buoyancy_deficit"), std::string::npos) << e.what();
  }
}

TEST(EffectPhysics, BassetForceMatchesTheExactSolutionOfASphereReleasedFromRest) {
  const Sphere s;
  const double a = s.mass() + 0.5 * s.rho_f * s.volume(), b = s.stokes();
  const double c = 6.0 * s.r * s.r * std::sqrt(kPi * s.rho_f * s.mu);
  const auto v = fall(single_sphere_case("effects.added_mass.enabled = true\neffects.basset.enabled = true\n"
                                         "effects.basset.window = 0.2\n"),
                      0.1);
  const double vt = s.weight() / b;
  double worst = 0.0, effect = 0.0;
  for (const auto& [t, vz] : v) {
    const double exact = released_sphere_speed(a, b, c, s.weight(), t);
    worst = std::max(worst, std::abs(-vz - exact));
    effect = std::max(effect, std::abs(exact - vt * (1.0 - std::exp(-t * b / a))));  // Basset's share
  }
  std::printf("Basset: worst |v - exact| = %.3g of v_t; the force's share up to %.3g of v_t\n", worst / vt,
              effect / vt);
  EXPECT_LT(worst, 0.01 * vt);
  EXPECT_GT(effect, 0.05 * vt);  // the force is there: it slows the sphere by more than 5% of v_t
  EXPECT_LT(worst, 0.15 * effect);
}

TEST(EffectPhysics, LubricationSlowsTwoApproachingSpheresAsTheFilmIntegralSays) {
  // m* dv/dt = −6πμR*² v/h and dh/dt = −v give v(h) = v0 − (6πμR*²/m*) ln(h0/h).
  const double h0 = 2e-5, v0 = 0.02;
  const Approach a = approach_under_lubrication(2.5e-5, h0, v0, {1e-5, 5e-6, 2e-6, 1e-6});
  ASSERT_EQ(a.at.size(), 4u) << "the spheres stopped before the last gap";
  for (const auto& [gap, v] : a.at) {
    std::printf("lubrication: gap %.3g m, v %.5g m/s, film integral %.5g m/s\n", gap, v,
                v0 - a.rate * std::log(h0 / gap));
    EXPECT_NEAR(v, v0 - a.rate * std::log(h0 / gap), 0.01 * v0) << "gap " << gap;
  }
  EXPECT_GT(a.rate * std::log(h0 / 1e-6), 0.5 * v0);  // the film takes more than half the speed
}

TEST(EffectPhysics, LubricationActsOnAPairTheListDidNotHoldWhenItWasBuilt) {
  // Two spheres farther apart than the skin when the list is built, approaching each other: they are not
  // listed, and each moves less than skin/2 before they are within the lubrication's reach. The list must be
  // rebuilt before then ((skin − reach)/2 of travel), or the film acts only once they nearly touch; from the
  // cut-off on, v(h) = v0 − (6πμR*²/m*) ln(h_c/h) as above.
  const double cutoff = 2.5e-5, v0 = 0.02;
  const double skin = test::World(test::law(0.5, 0.3), 1e-6).settings.neighbor_skin;
  ASSERT_LE(cutoff, 0.5 * skin);
  const Approach a = approach_under_lubrication(cutoff, skin + 2e-6, v0, {2e-5, 1e-5, 5e-6});
  ASSERT_EQ(a.at.size(), 3u) << "the spheres stopped before the last gap";
  for (const auto& [gap, v] : a.at) EXPECT_NEAR(v, v0 - a.rate * std::log(cutoff / gap), 0.01 * v0) << "gap " << gap;
  EXPECT_GT(a.rate * std::log(cutoff / 1e-5), 0.05 * v0);  // the film has taken 5% of the speed by 10 µm
}

TEST(EffectPhysics, CohesionRangePullsAcrossAGapBelowTheRangeOnly) {
  Case cs;
  cs.fluid.enabled = false;
  apply_overrides(cs, {{"effects.cohesion_range.enabled", "true"}, {"effects.cohesion_range.strength", "1e-6"}});
  const double k = 4000.0, r = test::kRadius;
  for (double gap : {0.25e-6, 0.5e-6, 0.9e-6, 1.5e-6}) {
    ContactLaw law = test::law(0.5, 0.3, CohesionModel::sjkr2, k);
    apply_contact_effects(cs, law);
    test::World w(law, 5e-6);
    w.add({0, 0, 0});
    w.add({2 * r + gap, 0, 0});
    DemSolver dem = w.build();
    dem.advance(0);
    const auto& p = dem.particles();
    const double expected = gap < 1e-6 ? 2 * kPi * k * 0.5 * r * (1e-6 - gap) : 0.0;  // on particle 0, towards +x
    EXPECT_NEAR(p.force[test::index_of(p, 0)].x, expected, 1e-12) << "gap " << gap;
    EXPECT_NEAR(p.force[test::index_of(p, 1)].x, -expected, 1e-12) << "gap " << gap;
  }
}

TEST(EffectPhysics, WetRestitutionFallsWithTheCollisionStokesNumber) {
  // e = e_dry exp(−St_c/St), St = m* v/(6πμR*²), measured as the ratio of separation to approach speed.
  Case cs;
  cs.fluid.enabled = false;
  apply_overrides(cs, {{"effects.wet_restitution.enabled", "true"},
                       {"effects.wet_restitution.strength", "5"},
                       {"effects.wet_restitution.dry_restitution", "0.9"}});
  const double r = test::kRadius;
  for (double v0 : {0.02, 0.05, 0.2}) {
    ContactLaw law = test::law(0.5, 0.0);
    apply_contact_effects(cs, law);
    test::World w(law, 2e-7);
    w.add({0, 0, 0}, {0.5 * v0, 0, 0});
    w.add({2 * r + 1e-7, 0, 0}, {-0.5 * v0, 0, 0});
    DemSolver dem = w.build();
    bool touched = false;
    for (int step = 0; step < 400000; ++step) {
      dem.advance(1);
      const auto& p = dem.particles();
      const double gap = p.position[test::index_of(p, 1)].x - p.position[test::index_of(p, 0)].x - 2 * r;
      if (gap < 0) touched = true;
      if (touched && gap > 1e-7) break;
    }
    const auto& p = dem.particles();
    const double v_after = p.velocity[test::index_of(p, 1)].x - p.velocity[test::index_of(p, 0)].x;
    const double m_eff = 0.5 * w.particles.mass[0], stokes = m_eff * v0 / (6 * kPi * cs.fluid.viscosity * 0.25 * r * r);
    std::printf("wet restitution: St = %.3g, e = %.4f, e_dry exp(-St_c/St) = %.4f\n", stokes, v_after / v0,
                0.9 * std::exp(-5.0 / stokes));
    EXPECT_NEAR(v_after / v0, 0.9 * std::exp(-5.0 / stokes), 0.02) << "v0 = " << v0 << ", St = " << stokes;
  }
}

TEST(EffectPhysics, SaffmanLiftWithMeisCorrection) {
  Case c;
  apply_overrides(c, {{"effects.lift.enabled", "true"}});
  const EffectInfo* lift = find_effect("lift");
  auto force = lift->fluid_force(*c.effect_setting("lift"), c);
  const LiquidProperties l;
  const double r = test::kRadius, nu = l.viscosity / l.density;
  // A particle at rest in u = γ y x̂ (ω = −γ ẑ) lags the flow: pushed towards +y, the faster side.
  for (double slip : {1e-4, 0.01}) {
    const double gamma = 20.0;
    ParticleFlow f;
    f.velocity = {slip, 0, 0};
    f.vorticity = {0, 0, -gamma};
    const Vec3 fl = force->force({r, 1e-7, {}, 0}, f, l);
    // Saffman (1965): F = 6.46 μ R² |u_r| √(γ/ν); Mei (1992) factor from Re_p and β = γ d²/(2ν Re_p).
    const double re_p = 2 * r * slip / nu, beta = 0.5 * gamma * 4 * r * r / nu / re_p;
    const double mei = (1 - 0.3314 * std::sqrt(beta)) * std::exp(-re_p / 10) + 0.3314 * std::sqrt(beta);
    EXPECT_NEAR(fl.y, 6.46 * l.viscosity * r * r * slip * std::sqrt(gamma / nu) * mei, 2e-3 * std::abs(fl.y));
    EXPECT_GT(fl.y, 0.0);
    EXPECT_DOUBLE_EQ(fl.x, 0.0);
    if (slip < 1e-3) {
      EXPECT_NEAR(mei, 1.0, 0.05);  // Saffman's limit: f → 1 as Re_p → 0
    }
  }
}

TEST(EffectPhysics, BeetstraClosureHasTheStokesLimitAndBlends) {
  Case c;
  apply_overrides(c, {{"effects.drag_closure.enabled", "true"}, {"effects.drag_closure.strength", "1"}});
  const LiquidProperties l;
  const double r = test::kRadius;
  auto beetstra = apply_drag_effects(c, make_drag_model("difelice"));
  EXPECT_EQ(beetstra->name(), "beetstra");
  ParticleFlow dilute;
  dilute.velocity = {0, 0, 1e-7};  // Re ≈ 1e-4
  dilute.void_fraction = 1.0 - 1e-9;
  EXPECT_NEAR(beetstra->coefficient({r, 1e-7, {}, 0}, dilute, l) / (6 * kPi * l.viscosity * r), 1.0, 2e-3);
  // Half and half is the mean of the two closures.
  apply_overrides(c, {{"effects.drag_closure.strength", "0.5"}});
  auto half = apply_drag_effects(c, make_drag_model("difelice"));
  ParticleFlow dense;
  dense.velocity = {0, 0, 0.02};
  dense.void_fraction = 0.42;
  const ParticleState p{r, 1e-7, {}, 0};
  EXPECT_NEAR(half->coefficient(p, dense, l),
              0.5 * (beetstra->coefficient(p, dense, l) + make_drag_model("difelice")->coefficient(p, dense, l)),
              1e-15);
}

TEST(EffectPhysics, PolydispersityDrawsTheDistributionItIsAskedFor) {
  BlobSpec b;
  b.diameter_spread = 0.011, b.density_spread = 0.0047;
  const ParticleSizes s = draw_particle_sizes(b);
  ASSERT_EQ(s.radius.size(), size_t(b.count));
  auto moments = [](const std::vector<double>& x, double nominal) {
    double m = 0, m2 = 0, lo = 1e300, hi = -1e300;
    for (double v : x) m += v / nominal, lo = std::min(lo, v / nominal), hi = std::max(hi, v / nominal);
    m /= double(x.size());
    for (double v : x) m2 += (v / nominal - m) * (v / nominal - m);
    return std::array<double, 4>{m, std::sqrt(m2 / double(x.size() - 1)), lo, hi};
  };
  for (const auto& [values, nominal, spread] : {std::tuple{s.radius, 0.5 * b.diameter, b.diameter_spread},
                                                std::tuple{s.density, b.density, b.density_spread}}) {
    const auto [mean, sd, lo, hi] = moments(values, nominal);
    EXPECT_NEAR(mean, 1.0, 4 * spread / std::sqrt(double(b.count)));  // 4 standard errors
    EXPECT_NEAR(sd, spread, 0.05 * spread);                           // sd of the sd: 1.2% for N = 6000
    EXPECT_GE(lo, 1 - std::sqrt(3.0) * spread);
    EXPECT_LE(hi, 1 + std::sqrt(3.0) * spread);
    EXPECT_LT(lo, 1 - 0.99 * std::sqrt(3.0) * spread);  // uniform: the ends are reached
  }
  // Monodisperse by default, and the packing key changes only with a spread.
  EXPECT_EQ(draw_particle_sizes(BlobSpec{}).radius, std::vector<double>(6000, 0.5 * BlobSpec{}.diameter));
  EXPECT_NE(packing_cache_key(b), packing_cache_key(BlobSpec{}));
  Case c;
  apply_overrides(c, {{"effects.polydispersity.enabled", "true"}});
  EXPECT_DOUBLE_EQ(blob_spec_from_case(c).diameter_spread, 0.011);
}

TEST(EffectPhysics, ReleaseLeavesTheSamplersWallLayerMoving) {
  Case c = case_from_toml_text(
      "domain.size = [0.02, 0.02, 0.06]\ngrid.cells = [20, 20, 60]\nparticles.count = 300\nparticles.blob_diameter = "
      "0.005\n"
      "particles.blob_height = 0.004\nparticles.blob_top_depth = 0.003\nrun.threads = 1\n"
      "effects.release.enabled = true\neffects.release.strength = 0.04\neffects.release.layer = 0.001\n",
      "release.toml");
  const BlobSpec blob = blob_spec_from_case(c);
  Simulation sim(c, initial_particles(c));
  const auto& p = sim.dem().particles();
  double worst = 0.0, fastest = 0.0;
  for (size_t i = 0; i < p.size(); ++i) {
    const double rr = std::hypot(p.position[i].x - blob.center_x, p.position[i].y - blob.center_y);
    const double expected = 0.04 * std::max(0.0, 1.0 - std::abs(rr - 0.0025) / 0.001);
    worst = std::max(worst, std::abs(p.velocity[i].z - expected));
    fastest = std::max(fastest, p.velocity[i].z);
    EXPECT_EQ(p.velocity[i].x, 0.0);
  }
  EXPECT_LT(worst, 1e-15);
  EXPECT_GT(fastest, 0.01);  // the outer shell of the blob moves up
  ASSERT_NE(sim.coupling(), nullptr);
  EXPECT_NEAR(sim.coupling()->fluid().max_speed(), 0.04, 0.01);  // the liquid's layer, before the first step
  sim.advance(sim.coupling_interval());
  EXPECT_LT(sim.coupling()->fluid().divergence_rms(), 1e-3);  // projected
}
