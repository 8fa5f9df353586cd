// The packed blob: dense, inside its cylinder, reproducible by seed, the same from the cache.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <sstream>

#include "engine/errors.hpp"
#include "engine/file_util.hpp"
#include "engine/packing.hpp"

using namespace cohesim;

namespace {

// A small blob: 700 paper particles (N V_p / V_cyl = 0.556) in a 5 mm × 5 mm cylinder (D/d ≈ 9.4).
BlobSpec small_blob(uint64_t seed, int64_t count = 700, double cylinder = 0.005) {
  BlobSpec s;
  s.count = count;
  s.cylinder_diameter = cylinder;
  s.cylinder_height = cylinder;
  s.center_x = s.center_y = 0.01;
  s.bottom_z = 0.01;
  s.settle_gravity = 1.76;
  s.seed = seed;
  return s;
}

}  // namespace

TEST(Packing, FillsTheCylinderDensely) {
  const BlobSpec s = small_blob(1);
  PackingReport rep;
  const Particles p = prepare_blob(s, &rep, false);
  ASSERT_EQ(int64_t(p.size()), s.count);
  // N V_p / V_cylinder: the solid fraction of a blob that exactly fills the cylinder.
  const double required = double(s.count) * std::numbers::pi / 6 * std::pow(s.diameter, 3) /
                          (std::numbers::pi / 4 * s.cylinder_diameter * s.cylinder_diameter * s.cylinder_height);
  EXPECT_NEAR(rep.solid_fraction, required, 0.02);  // the lid brought it to the cylinder's height
  EXPECT_GT(rep.solid_fraction, 0.5);
  EXPECT_LT(rep.max_overlap, 0.01 * s.diameter);
  EXPECT_GT(rep.mean_coordination, 3.0);
  for (size_t i = 0; i < p.size(); ++i) {
    const Vec3 x = p.position[i];
    const double rho = std::hypot(x.x - s.center_x, x.y - s.center_y);
    EXPECT_LE(rho + p.radius[i], 0.5 * s.cylinder_diameter + 1e-6);
    EXPECT_GE(x.z - p.radius[i], s.bottom_z - 1e-6);
    EXPECT_LE(x.z + p.radius[i], s.bottom_z + s.cylinder_height + 1e-6);
  }
}

TEST(Packing, ReproducibleBySeedAndIdenticalFromTheCache) {
  auto blob = [](uint64_t seed) { return small_blob(seed, 150, 0.003); };
  const Particles a = prepare_blob(blob(2), nullptr, false);
  const Particles b = prepare_blob(blob(2), nullptr, false);
  EXPECT_EQ(a.position, b.position);
  const Particles c = prepare_blob(blob(3), nullptr, false);
  EXPECT_NE(a.position, c.position);

  std::filesystem::remove_all(cache_directory() + "/packings");
  PackingReport miss, hit;
  const Particles m = prepare_blob(blob(2), &miss, true);
  const Particles h = prepare_blob(blob(2), &hit, true);
  EXPECT_FALSE(miss.from_cache);
  EXPECT_TRUE(hit.from_cache);
  EXPECT_EQ(m.position, h.position);
  EXPECT_EQ(m.position, a.position);  // the CSV round trip is exact
}

// A cached packing is used only when its check line matches: a coordinate moved by 1e-7 or 1e-4 m, or an entry
// without its check line, is packed again (the same particles as a fresh packing), with one line on stderr.
TEST(Packing, ADamagedCacheEntryIsPackedAgain) {
  const BlobSpec s = small_blob(4, 150, 0.003);
  PackingReport rep;
  const Particles fresh = prepare_blob(s, nullptr, false);
  prepare_blob(s, &rep, true);
  ASSERT_FALSE(rep.cache_file.empty());
  const std::string good = read_file(rep.cache_file);
  auto moved = [&](double dx) {  // the first particle's x changed by dx, everything else as it was
    std::string text = good;
    const size_t row = text.find('\n', text.find("x_m,")) + 1;
    const size_t comma = text.find(',', row);
    std::ostringstream x;
    x.precision(17);
    x << std::stod(text.substr(row, comma - row)) + dx;
    return text.replace(row, comma - row, x.str());
  };
  const size_t check_line = good.rfind("# cohesim-check");
  ASSERT_NE(check_line, std::string::npos);
  for (const std::string& damaged : {moved(1e-7), moved(1e-4), good.substr(0, check_line)}) {
    write_file_atomically(rep.cache_file, damaged);
    testing::internal::CaptureStderr();
    PackingReport again;
    const Particles p = prepare_blob(s, &again, true);
    const std::string err = testing::internal::GetCapturedStderr();
    EXPECT_FALSE(again.from_cache);
    EXPECT_EQ(p.position, fresh.position);
    EXPECT_NE(err.find(rep.cache_file), std::string::npos) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_EQ(read_file(rep.cache_file), good);  // rewritten whole
  }
}

TEST(Packing, RefusesMoreParticlesThanFit) {
  BlobSpec s = small_blob(1);
  s.count = 1000;
  EXPECT_THROW(prepare_blob(s, nullptr, false), InputError);
}
