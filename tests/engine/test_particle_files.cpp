// Particle files: the CSV a case can start from (exact round trip, clear errors, no deep overlaps) and LIGGGHTS
// dumps; the health check that stops a run whose particles blew up.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "engine/case.hpp"
#include "engine/errors.hpp"
#include "engine/particle_csv.hpp"
#include "engine/simulation.hpp"
#include "fixtures/small_blob.hpp"

using namespace cohesim;
namespace fs = std::filesystem;

namespace {

std::string write(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("cohesim-pf-" + std::to_string(::getpid()) + "-" + name);
  std::ofstream(p) << text;
  return p.string();
}

std::string error_reading(const std::string& text) {
  const std::string path = write("bad.csv", text);
  try {
    read_particle_csv(path, 853.0);
  } catch (const InputError& e) {
    fs::remove(path);
    return e.what();
  }
  fs::remove(path);
  return "";
}

}  // namespace

TEST(ParticleCsv, RoundTripIsExact) {
  Particles p;
  p.add({0.1 / 3.0, 2.0 / 7.0, 1e-17 + 0.1}, 265e-6 * (1.0 + 1e-15), 853.25);
  p.add({0.03, 0.03, 0.19}, 255e-6, 867.0);
  const std::string path = write("rt.csv", "");
  write_particle_csv(path, p, "two particles");
  const Particles q = read_particle_csv(path, 1.0);
  EXPECT_EQ(q.position, p.position);
  EXPECT_EQ(q.radius, p.radius);
  EXPECT_EQ(q.density, p.density);
  fs::remove(path);
}

TEST(ParticleCsv, ColumnsInAnyOrderAndDefaultDensity) {
  const std::string path = write("order.csv", "# a comment\nradius_m,z_m,y_m,x_m\n0.0002,3,2,1\n");
  const Particles p = read_particle_csv(path, 900.0);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p.position[0], (Vec3{1, 2, 3}));
  EXPECT_EQ(p.density[0], 900.0);
  fs::remove(path);
}

TEST(ParticleCsv, BadFilesAreNamedWithTheLine) {
  EXPECT_NE(error_reading("").find("empty particle file"), std::string::npos);
  EXPECT_NE(error_reading("x_m,y_m,z_m,radius_m\n").find("no particles"), std::string::npos);
  EXPECT_NE(error_reading("x_m,y_m,radius_m\n1,2,3\n").find("lacks column 'z_m'"), std::string::npos);
  const std::string e = error_reading("x_m,y_m,z_m,radius_m\n1,2,3,1e-4\n1,2,three,1e-4\n");
  EXPECT_NE(e.find(":3: 'three' is not a number"), std::string::npos) << e;
  EXPECT_NE(error_reading("x_m,y_m,z_m,radius_m\n1,2,3\n").find("expected 4 fields"), std::string::npos);
  EXPECT_NE(error_reading("x_m,y_m,z_m,radius_m\n1,2,3,-1\n").find("radius must be > 0"), std::string::npos);
}

TEST(LiggghtsDump, LastSnapshotInIdOrder) {
  const std::string path =
      write("dump.liggghts",
            "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n0 1\n"
            "ITEM: ATOMS id type x y z radius\n1 1 0.1 0.1 0.1 0.0002\n2 1 0.2 0.2 0.2 0.0002\n"
            "ITEM: TIMESTEP\n100\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n0 1\n"
            "ITEM: ATOMS id type x y z radius\n2 1 0.25 0.2 0.2 0.0003\n1 1 0.15 0.1 0.1 0.0002\n");
  const Particles p = read_liggghts_dump(path, 853.0);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p.position[0], (Vec3{0.15, 0.1, 0.1}));  // id 1 first
  EXPECT_EQ(p.radius[1], 0.0003);
  fs::remove(path);
}

namespace {

// A DEM-only case starting from `csv` (a file's text), in a fresh folder.
Case case_from(const std::string& csv, const std::string& extra = "") {
  const fs::path dir = fs::temp_directory_path() / ("cohesim-pf-case-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "start.csv") << csv;
  return case_from_toml_text("particles.init = \"start.csv\"\nfluid.enabled = false\n" + extra, "start.toml", {},
                             dir.string());
}

std::string pair_at(double distance) {
  char text[200];
  std::snprintf(text, sizeof text, "x_m,y_m,z_m,radius_m\n0.03,0.03,0.1,0.000265\n0.03,0.03,%.9f,0.000265\n",
                0.1 + distance);
  return text;
}

std::string start_error(const Case& c) {
  try {
    initial_particles(c);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(StartingParticles, DeepOverlapsAreRefusedNamingThePair) {
  // Coincident (once NaN from the first step) and 0.01 mm apart (once thrown apart at 3.5 m/s).
  for (const double d : {0.0, 1e-5}) {
    const std::string e = start_error(case_from(pair_at(d)));
    EXPECT_NE(e.find("particles 0 and 1 overlap by"), std::string::npos) << e;
    EXPECT_NE(e.find("at most 25%"), std::string::npos) << e;
  }
  // A quarter of the radius is the limit; the first offending pair by id is named among many.
  const double r = 265e-6;
  EXPECT_NE(start_error(case_from(pair_at(2 * r - 0.26 * r))), "");
  EXPECT_EQ(start_error(case_from(pair_at(2 * r - 0.24 * r))), "");
  std::string many = "x_m,y_m,z_m,radius_m\n";
  for (int i = 0; i < 50; ++i) many += "0.01," + std::to_string(0.002 + 0.0006 * i) + ",0.1,0.000265\n";
  many += "0.01,0.0062,0.1,0.000265\n";  // 50: on top of particle 7
  EXPECT_NE(start_error(case_from(many)).find("particles 7 and 50 overlap"), std::string::npos);
}

TEST(StartingParticles, APackedBlobPassesTheOverlapCheck) {
  // The blob preparation's own bound is 2% of a diameter: its packings start far inside the 25% limit.
  const Case c = case_from_toml_text(test::kSmallBlobToml, "blob.toml");
  PackingReport rep;
  const Particles p = initial_particles(c, &rep);
  EXPECT_LT(rep.max_overlap, 0.04 * 0.5 * c.particles.diameter);
  EXPECT_NO_THROW(check_start_particles(c, p, "blob"));
}

TEST(HealthCheck, ARunWithoutTheLiquidStopsAtANonFiniteState) {
  // Coincident particles past the start checks: the contact's normal is 0/0. Stopped at the first check
  // (step 100) naming the particle, as the coupled run does.
  Case c = case_from(pair_at(0.3e-3));
  Particles p;
  p.add({0.03, 0.03, 0.1}, 265e-6, 853.0);
  p.add({0.03, 0.03, 0.1}, 265e-6, 853.0);
  Simulation sim(c, p);
  try {
    sim.advance(1000);
    ADD_FAILURE() << "no blow-up";
  } catch (const SimulationError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("particle blow-up: particle 0 at ("), std::string::npos) << m;
    EXPECT_NE(m.find("nan"), std::string::npos) << m;
    EXPECT_NE(m.find("at step 100 "), std::string::npos) << m;
  }
  EXPECT_EQ(sim.step(), 100);
}

TEST(HealthCheck, ARunawayParticleStopsTheRun) {
  Particles p;
  p.add({0.03, 0.03, 0.1}, 265e-6, 853.0);
  p.velocity[0] = {0.0, 0.0, -11.0};  // faster than any fall in the tank under the case's gravity
  EXPECT_THROW(check_particle_health(p, max_particle_speed(case_from(pair_at(1e-3))), 7, 5e-6), SimulationError);
  p.velocity[0] = {0.0, 0.0, -2.0};  // free fall from the top of the 0.2 m tank: 2 m/s
  EXPECT_NO_THROW(check_particle_health(p, max_particle_speed(case_from(pair_at(1e-3))), 7, 5e-6));
  // A case with strong gravity allows its fall: twice the speed across the tank's diagonal.
  const Case strong = case_from(pair_at(1e-3), "gravity = [0.0, 0.0, -1000.0]\n");
  EXPECT_NEAR(max_particle_speed(strong), 2 * std::sqrt(2 * 1000 * std::sqrt(0.06 * 0.06 * 2 + 0.2 * 0.2)), 1e-9);
}
