// Run directory outputs: ParaView snapshots read back, metrics definitions, and a resumed run that
// equals an uninterrupted one.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "engine/case.hpp"
#include "engine/errors.hpp"
#include "engine/file_util.hpp"
#include "engine/metrics.hpp"
#include "engine/run.hpp"
#include "engine/simulation.hpp"
#include "engine/vtk_writer.hpp"
#include "fixtures/small_blob.hpp"

using namespace cohesim;
namespace fs = std::filesystem;

namespace {

// The shared small blob, with frequent outputs.
Case small_case(double duration) {
  return case_from_toml_text(std::string(test::kSmallBlobToml) + R"(
[run]
duration = )" + std::to_string(duration) +
                                 R"(
threads = 2
[output]
metrics_every = 0.002
snapshot_every = 0.004
checkpoint_every = 0.003
)",
                             "small.toml");
}

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("cohesim-test-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}

}  // namespace

TEST(Quantile, InterpolatesBetweenOrderStatistics) {
  std::vector<double> v = {5, 1, 4, 2, 3};
  EXPECT_DOUBLE_EQ(quantile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(quantile(v, 1.0), 5.0);
  EXPECT_DOUBLE_EQ(quantile(v, 0.5), 3.0);
  EXPECT_DOUBLE_EQ(quantile(v, 0.125), 1.5);
}

TEST(Snapshots, ImageAndCollectionReadBack) {
  const fs::path dir = scratch("vti");
  fs::create_directories(dir);
  CellArray speed{"speed", 1, {0.5f, 1.5f, 2.5f, 3.5f, 4.5f, 5.5f}};
  CellArray vel{"velocity", 3, std::vector<float>(18)};
  for (size_t i = 0; i < 18; ++i) vel.values[i] = float(i) * 0.25f;
  write_cell_image((dir / "s.vti").string(), {0.0, 0.03, 0.0}, {1e-3, 1e-3, 2e-3}, {3, 0, 2}, {speed, vel}, 0.04);
  const CellImage img = read_cell_image((dir / "s.vti").string());
  EXPECT_EQ(img.cells, (std::array<int, 3>{3, 0, 2}));
  EXPECT_EQ(img.origin, (Vec3{0.0, 0.03, 0.0}));
  EXPECT_EQ(img.spacing, (Vec3{1e-3, 1e-3, 2e-3}));
  ASSERT_TRUE(img.data.find("speed") && img.data.find("velocity"));
  EXPECT_EQ(*img.data.find("speed"), std::vector<double>(speed.values.begin(), speed.values.end()));
  EXPECT_EQ(img.data.find("velocity")->at(17), 4.25);
  write_pvd((dir / "s.pvd").string(), {{0.0, "a.vti"}, {0.04, "b.vti"}});
  const auto entries = read_pvd((dir / "s.pvd").string());
  ASSERT_EQ(entries.size(), 2u);
  EXPECT_EQ(entries[1], (std::pair<double, std::string>{0.04, "b.vti"}));
  EXPECT_THROW(read_pvd((dir / "s.vti").string()), InputError);
  fs::remove_all(dir);
}

TEST(Snapshots, VtuReadsBackExactly) {
  const Case c = small_case(0.001);
  Simulation sim(c, initial_particles(c));
  sim.advance(50);
  const fs::path dir = scratch("vtu");
  fs::create_directories(dir);
  write_particles_vtu((dir / "p.vtu").string(), sim.dem());
  const VtuData data = read_particles_vtu((dir / "p.vtu").string());
  const Particles& p = sim.dem().particles();
  ASSERT_EQ(data.points.size(), p.size());
  const auto* ids = data.find("id");
  const auto* vel = data.find("velocity");
  const auto* radius = data.find("radius");
  ASSERT_TRUE(ids && vel && radius);
  for (size_t i = 0; i < p.size(); ++i) {  // points are stored in id order
    const size_t k = p.id[i];
    EXPECT_EQ((*ids)[k], double(p.id[i]));
    EXPECT_EQ(data.points[k], p.position[i]);
    EXPECT_EQ((*vel)[3 * k + 2], double(float(p.velocity[i].z)));  // Float32 for viewing
    EXPECT_EQ((*radius)[k], p.radius[i]);
  }
  fs::remove_all(dir);
}

TEST(Metrics, CentroidFrontAndSilhouetteFollowTheDefinitions) {
  const Case c = small_case(0.001);
  Simulation sim(c, initial_particles(c));
  const MetricsRow row = measure_metrics(sim.dem(), 0.0, nullptr);
  const Particles& p = sim.dem().particles();
  double m = 0, mz = 0;
  std::vector<double> bottoms, xs, zs;
  for (size_t i = 0; i < p.size(); ++i) {
    m += p.mass[i], mz += p.mass[i] * p.position[i].z;
    bottoms.push_back(p.position[i].z - p.radius[i]);
    xs.push_back(p.position[i].x), zs.push_back(p.position[i].z);
  }
  // Percentiles from fully sorted copies, linear interpolation between order statistics.
  auto percentile = [](std::vector<double> v, double q) {
    std::sort(v.begin(), v.end());
    const double pos = q * double(v.size() - 1);
    const size_t lo = size_t(pos);
    return v[lo] + (pos - double(lo)) * (v[std::min(lo + 1, v.size() - 1)] - v[lo]);
  };
  EXPECT_NEAR(row.centroid_z, mz / m, 1e-15);
  EXPECT_DOUBLE_EQ(row.front_z, percentile(bottoms, 0.01));
  EXPECT_DOUBLE_EQ(row.highest_bottom_z, percentile(bottoms, 1.0));
  // the packed blob's top layer sits about its height above its front (within a diameter at each end)
  EXPECT_GT(row.highest_bottom_z - row.front_z, c.particles.blob_height - 4.0 * p.radius[0]);
  const double d = 2.0 * p.radius[0];
  EXPECT_DOUBLE_EQ(row.width, percentile(xs, 0.99) - percentile(xs, 0.01) + d);
  EXPECT_DOUBLE_EQ(row.height, percentile(zs, 0.99) - percentile(zs, 0.01) + d);
  // The packed blob's silhouette is about as wide as its cylinder.
  EXPECT_NEAR(row.width, c.particles.blob_diameter, 0.1 * c.particles.blob_diameter);
  EXPECT_EQ(row.front_vz, 0.0);  // no previous row
}

TEST(Run, WritesTheRunDirectory) {
  const fs::path dir = scratch("run");
  RunOptions opt;
  opt.progress = false;
  ASSERT_EQ(run_case(small_case(0.01), dir.string(), opt), RunStatus::completed);
  for (const char* f : {"case.toml", "metrics.csv", "summary.json", "particles.pvd", "checkpoint.bin",
                        "initial_particles.csv", "snapshots/particles_000000.vtu", "snapshots/particles_000002.vtu"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  // One metrics row per 0.002 s from t = 0 to 0.01 s, plus the header.
  std::ifstream in(dir / "metrics.csv");
  std::string line;
  int rows = -1;
  while (std::getline(in, line)) ++rows;
  EXPECT_EQ(rows, 6);
  const auto summary = nlohmann::json::parse(read_file((dir / "summary.json").string()));
  EXPECT_EQ(summary["status"], "completed");
  EXPECT_EQ(summary["steps"], 2000);
  // The echoed case is the resolved one and reads back to the same case.
  EXPECT_TRUE(differing_keys(load_case((dir / "case.toml").string()), small_case(0.01)).empty());
  // A second fresh run into the same directory is refused and changes nothing.
  const auto before = fs::last_write_time(dir / "metrics.csv");
  EXPECT_THROW(run_case(small_case(0.01), dir.string(), opt), InputError);
  EXPECT_EQ(fs::last_write_time(dir / "metrics.csv"), before);
  fs::remove_all(dir);
}

TEST(Run, ResumeEqualsUninterrupted) {
  const fs::path whole = scratch("whole"), parts = scratch("parts");
  RunOptions opt;
  opt.progress = false;
  ASSERT_EQ(run_case(small_case(0.02), whole.string(), opt), RunStatus::completed);
  // Stop at 0.007 s (not a checkpoint or output instant of the longer run), then continue to 0.02 s.
  ASSERT_EQ(run_case(small_case(0.007), parts.string(), opt), RunStatus::completed);
  opt.mode = DirectoryMode::resume;
  ASSERT_EQ(run_case(small_case(0.02), parts.string(), opt), RunStatus::completed);
  EXPECT_EQ(read_file((whole / "metrics.csv").string()), read_file((parts / "metrics.csv").string()));
  const auto a = nlohmann::json::parse(read_file((whole / "summary.json").string()));
  const auto b = nlohmann::json::parse(read_file((parts / "summary.json").string()));
  EXPECT_EQ(a["state_hash"], b["state_hash"]);
  EXPECT_EQ(read_file((whole / "particles.pvd").string()), read_file((parts / "particles.pvd").string()));
  EXPECT_EQ(read_file((whole / "snapshots/particles_000005.vtu").string()),
            read_file((parts / "snapshots/particles_000005.vtu").string()));
  // Resuming with different physics is refused, naming the key.
  try {
    Case other = small_case(0.03);
    other.cohesion.k = 5000;
    run_case(other, parts.string(), opt);
    FAIL() << "resume with another k was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cohesion.k"), std::string::npos) << e.what();
  }
  fs::remove_all(whole);
  fs::remove_all(parts);
}
