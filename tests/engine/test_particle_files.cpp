// Particle files: the CSV a case can start from (exact round trip, clear errors) and LIGGGHTS dumps.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "engine/errors.hpp"
#include "engine/particle_csv.hpp"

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
