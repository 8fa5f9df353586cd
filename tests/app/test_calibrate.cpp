// `cohesim calibrate` end to end on a tiny liquid case: a clip filmed at a known k with a packing the
// calibration does not use is recovered; the run cache hits; a killed sweep resumes; two MPI ranks share the
// work and give the local pool's results. The coverage of the interval over five synthetic experiments is a
// longer validation (validation/test_calibrate_coverage.cpp, not in the suite).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <thread>

#include "app/cli_helpers.hpp"
#include "app/study/ensemble.hpp"
#include "engine/case.hpp"
#include "engine/file_util.hpp"
#include "fixtures/tiny_liquid.hpp"

namespace fs = std::filesystem;
using cohesim::test::read_json;
using cohesim::test::run_cli;
using cohesim::test::Scratch;

namespace {

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

}  // namespace

TEST(Calibrate, RecoversKFromAClipFilmedThroughItsCamera) {
  // A synthetic clip (cohesim synth: backlight, blur, sensor noise) of a run at k = 3200 from a packing the
  // calibration does not use; the runs are filmed through the clip's calibrated camera and measured by the
  // same code (front depth, width and height at the frames nearest every 0.1 s).
  Scratch s("calibrate-clip");
  const std::string c = s.write("tiny.toml", cohesim::test::kTinyLiquidToml);
  const std::string cam = s.write("cam.calib.toml", "mm_per_px = 0.05\nsurface_row = 20\n");
  const fs::path truth = s.dir / "truth";
  ASSERT_EQ(run_cli("run " + c +
                    " --set cohesion.k=3200 --set run.seed=101 --set run.duration=0.4 --set output.snapshot_every=0.04 "
                    "--quiet --out " +
                    truth.string())
                .status,
            0);
  const std::string clip = (s.dir / "clip.mp4").string();
  ASSERT_EQ(run_cli("synth " + truth.string() + " --calib " + cam + " --out " + clip + " --size 480x540").status, 0);
  fs::remove(s.dir / "clip.truth.toml");  // what made it stays unknown to the calibration
  const auto r = run_cli("calibrate " + c + " --against " + clip + " --k 2500:4000:500 --seeds 3 --cache " +
                         (s.dir / "cache").string() + " --out " + (s.dir / "out").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const auto j = read_json(s.dir / "out" / "calibration.json");
  EXPECT_EQ(j["kind"], "footage");
  // Front depth, width and height at the release (its background, the median from the release on, shows the
  // empty tank where the blob rested) and at 0.08, 0.2, 0.28 and 0.4 s.
  EXPECT_EQ(j["observables"].size(), 15u);
  const double lo = j["k_interval"][0], hi = j["k_interval"][1];
  const double best = j["k_best"], packing = j["k_packing_sd"];
  std::printf("clip at k = 3200: k = %.0f [%.0f, %.0f], packing sd %.0f\n", best, lo, hi, packing);
  // Three packings a grid point: the interval reaches at least 1.645 packing sd either side of the mode.
  EXPECT_GT(packing, 0.0);
  EXPECT_LE(lo, std::max(2500.0, best - 1.645 * packing) + 1e-6);
  EXPECT_GE(hi, std::min(4000.0, best + 1.645 * packing) - 1e-6);
  // One draw's 90% interval leaves the truth out one time in ten: the truth is asked to lie within its 99%
  // reach (the half-widths from the mode times 2.576/1.645).
  const double reach = 2.576 / 1.645;
  EXPECT_LE(best - reach * (best - lo), 3200.0);
  EXPECT_GE(best + reach * (hi - best), 3200.0);
  EXPECT_LT(hi - lo, 2000.0);
}

TEST(Calibrate, ResumesAfterAKillAndTwoMpiRanksShareTheWork) {
  Scratch s("calibrate-mpi");
  const std::string c = s.write("tiny.toml", cohesim::test::kTinyLiquidToml);
  const std::string table =
      s.write("table.csv", "# quantity: front_interval\ntime_s,velocity_m_s\n0.05,0.017\n0.10,0.030\n");
  const std::string args =
      "calibrate " + c + " --against " + table + " --k 3000:3500:500 --seeds 2 --noise 0.002 --workers 1";
  // The local pool, then again: every run is a cache hit, the result the same.
  const auto local =
      run_cli(args + " --cache " + (s.dir / "local").string() + " --out " + (s.dir / "local-out").string());
  ASSERT_EQ(local.status, 0) << local.output;
  const auto again =
      run_cli(args + " --cache " + (s.dir / "local").string() + " --out " + (s.dir / "again-out").string());
  ASSERT_EQ(again.status, 0) << again.output;
  EXPECT_NE(again.output.find("4 members, 4 cached, 0 resumed, 0 computed"), std::string::npos) << again.output;
  const auto jl = read_json(s.dir / "local-out" / "calibration.json");
  EXPECT_EQ(read_json(s.dir / "again-out" / "calibration.json")["runs"], jl["runs"]);

  // Two MPI ranks: each computes its share (its log says so), and the results are the local pool's.
  const auto mpi =
      cohesim::test::run_command(cohesim::test::kMpirun + "-n 2 " + std::string(COHESIM_BINARY) + " " + args +
                                 " --cache " + (s.dir / "mpi").string() + " --out " + (s.dir / "mpi-out").string());
  ASSERT_EQ(mpi.status, 0) << mpi.output;
  EXPECT_EQ(count(mpi.output, "rank 0/2: member"), 2) << mpi.output;
  EXPECT_EQ(count(mpi.output, "rank 1/2: member"), 2) << mpi.output;
  EXPECT_NE(mpi.output.find("rank 1/2: 2 members, 0 cached, 0 resumed, 2 computed"), std::string::npos) << mpi.output;
  const auto jm = read_json(s.dir / "mpi-out" / "calibration.json");
  EXPECT_EQ(jm["k_best"], jl["k_best"]);
  EXPECT_EQ(jm["k_interval"], jl["k_interval"]);
  for (size_t i = 0; i < jl["runs"].size(); ++i)
    EXPECT_EQ(jm["runs"][i]["observables"], jl["runs"][i]["observables"]) << i;

  // A sweep killed (SIGKILL) after its first run: the rerun reuses the finished runs and resumes or redoes the
  // rest, with the same results.
  const fs::path cache = s.dir / "killed";
  const pid_t pid = ::fork();
  if (pid == 0) {
    const std::string log = (s.dir / "killed.log").string();
    std::freopen(log.c_str(), "w", stderr);
    std::freopen(log.c_str(), "a", stdout);
    const std::string full = std::string(COHESIM_BINARY) + " " + args + " --cache " + cache.string() + " --out " +
                             (s.dir / "killed-out").string();
    ::execl("/bin/sh", "sh", "-c", ("exec " + full).c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  auto finished = [&] {
    int n = 0;
    if (fs::is_directory(cache))
      for (const auto& d : fs::directory_iterator(cache))
        if (fs::is_regular_file(d.path() / "summary.json") &&
            cohesim::read_file((d.path() / "summary.json").string()).find("\"completed\"") != std::string::npos)
          ++n;
    return n;
  };
  const auto start = std::chrono::steady_clock::now();
  while (finished() < 1 && std::chrono::steady_clock::now() - start < std::chrono::seconds(120))
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  const int done = finished();
  ASSERT_GE(done, 1);
  ASSERT_LT(done, 4) << "the sweep finished before it was killed";
  const auto resumed = run_cli(args + " --cache " + cache.string() + " --out " + (s.dir / "killed-out").string());
  ASSERT_EQ(resumed.status, 0) << resumed.output;
  EXPECT_EQ(count(resumed.output, ": cached"), done) << resumed.output;
  const auto jr = read_json(s.dir / "killed-out" / "calibration.json");
  EXPECT_EQ(jr["k_best"], jl["k_best"]);
  for (size_t i = 0; i < jl["runs"].size(); ++i)
    EXPECT_EQ(jr["runs"][i]["observables"], jl["runs"][i]["observables"]) << i;
}

TEST(Calibrate, RefusesBadInput) {
  Scratch s("calibrate-bad");
  const std::string c = s.write("tiny.toml", cohesim::test::kTinyLiquidToml);
  const std::string table = s.write("t.csv", "time_s,velocity_m_s\n0.1,0.03\n");
  auto error = [&](const std::string& a, const std::string& needle) {
    const auto r = run_cli("calibrate " + c + " --against " + table + " " + a);
    EXPECT_NE(r.status, 0) << r.output;
    EXPECT_NE(r.output.find(needle), std::string::npos) << r.output;
  };
  error("--k 2000:8000:700", "not a whole number of steps");
  error("--k 8000:2000:500", "FIRST:LAST:STEP");
  error("--seeds 0", "--seeds must be >= 1");
  error("--noise 0", "--noise must be > 0");
  error("--metrics width", "a velocity table gives 'velocity' only");
  error("--every-frame-until -1", "--every-frame-until must be >= 0");
  error("--every-frame-until 0.2", "t.csv is a table, not a clip");
  const auto missing = run_cli("calibrate " + c + " --against " + (s.dir / "none.csv").string());
  EXPECT_NE(missing.output.find("does not exist"), std::string::npos) << missing.output;
}

TEST(Calibrate, PlanWritesOneCasePerIndexAndOnlyRunsOne) {
  Scratch s("calibrate-plan");
  const std::string c = s.write("tiny.toml", cohesim::test::kTinyLiquidToml);
  const std::string table = s.write("t.csv", "time_s,velocity_m_s\n0.05,0.02\n");
  const std::string args = "calibrate " + c + " --against " + table + " --k 3000:4000:500 --seeds 2 --cache " +
                           (s.dir / "cache").string() + " --out " + (s.dir / "out").string();
  ASSERT_EQ(run_cli(args + " --plan").status, 0);
  const std::string plan = cohesim::read_file((s.dir / "out" / "plan.csv").string());
  EXPECT_EQ(count(plan, "\n"), 7);  // header + 3 k x 2 seeds
  EXPECT_NE(plan.find("\"k=3500,seed=2\""), std::string::npos);
  EXPECT_TRUE(fs::is_regular_file(s.dir / "out" / "members" / "0005.toml"));
  // A job-array task: exactly its run lands in the cache, at the directory the plan names.
  ASSERT_EQ(run_cli(args + " --only 3").status, 0);
  int runs = 0;
  for (const auto& d : fs::directory_iterator(s.dir / "cache")) runs += fs::is_regular_file(d.path() / "summary.json");
  EXPECT_EQ(runs, 1);
  std::stringstream rows(plan);
  std::string row;
  for (int i = 0; i <= 4; ++i) std::getline(rows, row);  // the header, then indices 0..3
  EXPECT_TRUE(fs::is_regular_file(fs::path(row.substr(row.rfind(',') + 1)) / "metrics.csv")) << row;
  EXPECT_NE(run_cli(args + " --only 6").status, 0);
}

TEST(Calibrate, AMemberDirectoryAKilledRunLeftHalfMadeIsComputedAgain) {
  // A run killed while it made its directory (before case.toml) left it behind; the next ensemble computes
  // the member there instead of refusing to replace "not a run directory". CI once met this in the kill test.
  namespace fs = std::filesystem;
  using namespace cohesim::app;
  Scratch s("ensemble-half-made");
  const cohesim::Case c = cohesim::load_case(s.write("tiny.toml", cohesim::test::kTinyLiquidToml),
                                             {cohesim::parse_override("run.duration=0.02")});
  const Member m{"half-made", c};
  const std::string cache = (s.dir / "cache").string();
  const fs::path dir = member_dir(cache, m);
  fs::create_directories(dir / "snapshots");
  cohesim::write_file_atomically((dir / "initial_particles.csv").string(), "x_m,y_m,z_m,radius_m\n");
  EnsembleOptions o;
  o.cache = cache, o.workers = 1, o.threads = 1, o.log = [](const std::string&) {};
  const EnsembleReport r = run_ensemble({m}, o);
  EXPECT_EQ(r.computed, 1);
  EXPECT_EQ(cache_state(dir.string()), CacheState::completed);
}
