// `cohesim diagnose` end to end on the tiny liquid case, against velocity tables made from a run at a known k
// with packings the diagnosis does not use: one read with its time origin 0.04 s late (a measurement effect
// withheld), one read correctly. The first is attributed to time_origin with 0.04 s inside the interval and
// the gap closed; the second shows no significant gap, and reuses every run of the first from the cache.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "app/cli_helpers.hpp"
#include "app/film/experiment_reading.hpp"
#include "app/film/footage_series.hpp"
#include "app/film/snapshot_readings.hpp"
#include "app/synthetic_table.hpp"
#include "engine/errors.hpp"
#include "engine/file_util.hpp"
#include "fixtures/tiny_liquid.hpp"
#include "video/video_file.hpp"

namespace fs = std::filesystem;
using cohesim::test::read_json;
using cohesim::test::run_cli;
using cohesim::test::Scratch;
using cohesim::test::synthetic_table;

// The tiny case (case file `c`) run at k = 3000 for 0.4 s with packing `seed`, into s.dir / `name`.
fs::path tiny_truth(Scratch& s, const std::string& c, const std::string& name, int seed) {
  const fs::path truth = s.dir / name;
  EXPECT_EQ(run_cli("run " + c + " --set cohesion.k=3000 --set run.seed=" + std::to_string(seed) +
                    " --set run.duration=0.4 --quiet --out " + truth.string())
                .status,
            0);
  return truth;
}

TEST(Diagnose, NamesAWithheldTimeOriginAndReusesItsRunsForTheNextExperiment) {
  Scratch s("diagnose");
  const std::string c = s.write("tiny.toml", cohesim::test::kTinyLiquidToml);
  const fs::path truth = tiny_truth(s, c, "truth", 101);
  const std::string late = s.write("late.csv", synthetic_table(truth, 0.3, 0.002, 1, 0.04));
  const std::string right = s.write("right.csv", synthetic_table(truth, 0.3, 0.002, 2));
  // The signatures pinned at one grid k (--signature-k): the next experiment's k may be nearer another.
  const std::string args =
      " --effects release,time_origin,camera_scale --extend-k 0 --k 2500:3500:500 --seeds 3 --signature-k 3000 --noise "
      "0.002 "
      "--cache " +
      (s.dir / "cache").string();

  const auto r = run_cli("diagnose " + c + " --against " + late + args + " --out " + (s.dir / "late").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("base: 9 members, 0 cached, 0 resumed, 9 computed"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("signatures: 3 members, 0 cached, 0 resumed, 3 computed"), std::string::npos) << r.output;
  const auto j = read_json(s.dir / "late" / "diagnosis.json");
  EXPECT_EQ(j["verdict"], "time_origin");
  // Where: the early rows (the acceleration) carry the gap.
  bool early = false;
  for (const auto& w : j["where"]) early |= w["window"] == "acceleration" && w["significant"].get<bool>();
  EXPECT_TRUE(early) << j["where"].dump();
  // Which: ranked by the criterion, each with its strength, interval and gap reduction.
  ASSERT_EQ(j["which"].size(), 3u);
  for (size_t i = 1; i < j["which"].size(); ++i)
    EXPECT_LE(j["which"][i - 1]["criterion"].get<double>(), j["which"][i]["criterion"].get<double>());
  const auto& top = j["which"][0];
  EXPECT_EQ(top["effect"], "time_origin");
  const double lo = top["interval"][0], hi = top["interval"][1];
  std::printf("time origin 0.04 s: %.4f [%.4f, %.4f] s, gap reduction %.2f, k %.0f\n", top["strength"].get<double>(),
              lo, hi, top["gap_reduction"].get<double>(), top["k"].get<double>());
  EXPECT_LE(lo, 0.04);
  EXPECT_GE(hi, 0.04);
  EXPECT_GT(top["gap_reduction"].get<double>(), 0.7);
  // Three seeds: the strength's scatter over them is measured, and the interval reaches at least 1.645 of it.
  const double packing = top["packing_sd"], mode = top["strength"];
  EXPECT_GT(packing, 0.0);
  EXPECT_LE(lo, mode - 1.645 * packing + 1e-12);
  EXPECT_FALSE(top["at_range_end"].get<bool>());
  // How far: every observable before and after; the residuals shrink.
  ASSERT_EQ(j["how_far"].size(), 6u);
  double before = 0, after = 0;
  for (const auto& h : j["how_far"])
    before += std::pow(h["before"].get<double>(), 2), after += std::pow(h["after"].get<double>(), 2);
  EXPECT_LT(after, 0.3 * before);
  const std::string report = cohesim::read_file((s.dir / "late" / "report.md").string());
  EXPECT_NE(report.find("**Verdict: time_origin**"), std::string::npos) << report;
  EXPECT_NE(report.find("| packing sd |"), std::string::npos) << report;

  // The same base, another experiment: every run is a cache hit; read correctly, it shows no gap.
  const auto q = run_cli("diagnose " + c + " --against " + right + args + " --out " + (s.dir / "right").string());
  ASSERT_EQ(q.status, 0) << q.output;
  EXPECT_NE(q.output.find("base: 9 members, 9 cached, 0 resumed, 0 computed"), std::string::npos) << q.output;
  EXPECT_NE(q.output.find("signatures: 3 members, 3 cached, 0 resumed, 0 computed"), std::string::npos) << q.output;
  EXPECT_EQ(read_json(s.dir / "right" / "diagnosis.json")["verdict"], "no significant gap");
  EXPECT_NE(report.find("### What these data can tell"), std::string::npos) << report;
  EXPECT_EQ(j["power"].size(), 3u);

  // --power: from the runs at the signature k and its neighbours (here the whole grid, all cached), and
  // never from the measured values: the late table and the right one give the same table. The time origin
  // the late table was named for lies above its detectable strength, which lies inside its realistic range.
  const auto p1 = run_cli("diagnose " + c + " --against " + late + args + " --power --out " + (s.dir / "p1").string());
  const auto p2 = run_cli("diagnose " + c + " --against " + right + args + " --power --out " + (s.dir / "p2").string());
  ASSERT_EQ(p1.status, 0) << p1.output;
  ASSERT_EQ(p2.status, 0) << p2.output;
  EXPECT_NE(p1.output.find("base: 9 members, 9 cached, 0 resumed, 0 computed"), std::string::npos) << p1.output;
  EXPECT_NE(p1.output.find("what this experiment can tell at k = 3000"), std::string::npos) << p1.output;
  const auto power1 = read_json(s.dir / "p1" / "power.json")["power"];
  const auto power2 = read_json(s.dir / "p2" / "power.json")["power"];
  ASSERT_EQ(power1.size(), 3u);
  EXPECT_EQ(power1, power2);
  bool time_origin = false;
  for (const auto& row : power1) {
    if (row["effect"] != "time_origin") continue;
    time_origin = true;
    const double detectable = row["detectable"];
    std::printf("time origin detectable from %.4f s, %.0f%% of its realistic range\n", detectable,
                100 * row["share_detectable"].get<double>());
    EXPECT_LT(detectable, 0.04);
    EXPECT_GT(detectable, 0.0);
    EXPECT_NEAR(row["share_detectable"].get<double>(), (0.04 - detectable) / 0.04, 1e-9);  // realistic ±0.04 s
  }
  EXPECT_TRUE(time_origin) << power1.dump();
  EXPECT_FALSE(fs::exists(s.dir / "p1" / "diagnosis.json"));

  // Two drops, the late one and another packing's read late too: diagnosed as their mean from the same runs.
  // Their strength's packing sd is one drop's times sqrt((1/2 + 1/3) / (1 + 1/3)) = 0.79 (3 seeds): the
  // same packings read as one-drop experiments, the scatter of two drops' mean against three seeds'.
  const fs::path other = tiny_truth(s, c, "other", 102);
  const std::string late2 = s.write("late2.csv", synthetic_table(other, 0.3, 0.002, 3, 0.04));
  const auto t = run_cli("diagnose " + c + " --against " + late + " --against " + late2 + args + " --out " +
                         (s.dir / "two").string());
  ASSERT_EQ(t.status, 0) << t.output;
  EXPECT_NE(t.output.find("base: 9 members, 9 cached, 0 resumed, 0 computed"), std::string::npos) << t.output;
  const auto two = read_json(s.dir / "two" / "diagnosis.json");
  EXPECT_EQ(two["drops"], 2);
  ASSERT_EQ(two["against"].size(), 2u);
  EXPECT_EQ(two["verdict"], "time_origin");
  const auto& both = two["which"][0];
  std::printf("two drops: time origin %.4f [%.4f, %.4f] s, packing sd %.4f (one drop's %.4f)\n",
              both["strength"].get<double>(), both["interval"][0].get<double>(), both["interval"][1].get<double>(),
              both["packing_sd"].get<double>(), packing);
  EXPECT_NEAR(both["packing_sd"].get<double>() / packing, std::sqrt((1.0 / 2 + 1.0 / 3) / (1 + 1.0 / 3)), 0.02);
  EXPECT_LE(both["interval"][0].get<double>(), 0.04);
  EXPECT_GE(both["interval"][1].get<double>(), 0.04);
  EXPECT_NE(cohesim::read_file((s.dir / "two" / "report.md").string()).find("2 drops ("), std::string::npos);
}

// The tiny case at k = 3000 released at `release` m/s (seed 101) for `duration` s, read as a table up to
// `last` with its time origin `time_origin` off (synthetic_table): the case file and the table, in `s`.
std::pair<std::string, std::string> released_tiny_table(Scratch& s, double release, double duration, double last,
                                                        double time_origin) {
  const std::string c = s.write("tiny.toml", cohesim::test::kTinyLiquidToml);
  const fs::path truth = s.dir / "truth";
  char sets[160];
  std::snprintf(sets, sizeof sets,
                " --set cohesion.k=3000 --set run.seed=101 --set run.duration=%g --set effects.release.enabled=true "
                "--set effects.release.strength=%g",
                duration, release);
  EXPECT_EQ(run_cli("run " + c + sets + " --quiet --out " + truth.string()).status, 0);
  return {c, s.write("released.csv", synthetic_table(truth, last, 0.002, 1, time_origin))};
}

TEST(Diagnose, RunsAReleaseAgainWhereItsFitLayBeyondItsSignature) {
  // An experiment released three times as hard as the release's default (0.15 m/s against 0.05): its
  // signature, run at 0.05, is extended linearly past it, and the fit lies beyond 1.25 times 0.05. The
  // diagnosis runs the release again near its fit (a multiple of a quarter of 0.05), reads it there too and
  // fits again: 0.127 at first here, run again at 0.125, then 0.158, run again at 0.1625: 0.156 [0.127, 0.184].
  Scratch s("diagnose-read-again");
  const auto [c, table] = released_tiny_table(s, 0.15, 0.4, 0.3, 0);
  const std::string args =
      " --effects release,time_origin --extend-k 0 --k 2500:3500:500 --seeds 3 --signature-k 3000 --noise 0.002 "
      "--cache " +
      (s.dir / "cache").string();
  const auto r = run_cli("diagnose " + c + " --against " + table + args + " --out " + (s.dir / "out").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("signatures read again: 3 members, 0 cached, 0 resumed, 3 computed"), std::string::npos)
      << r.output;
  const auto j = read_json(s.dir / "out" / "diagnosis.json");
  ASSERT_GE(j["read_again"].size(), 1u) << j.dump();
  EXPECT_EQ(j["read_again"][0].get<std::string>().rfind("release run again at ", 0), 0u) << j["read_again"].dump();
  const auto& top = j["which"][0];
  std::printf("release 0.15 m/s: verdict %s, %s; release %.4f [%.4f, %.4f], gap reduction %.2f\n",
              j["verdict"].get<std::string>().c_str(), j["read_again"].dump().c_str(), top["strength"].get<double>(),
              top["interval"][0].get<double>(), top["interval"][1].get<double>(), top["gap_reduction"].get<double>());
  EXPECT_EQ(j["verdict"], "release");
  EXPECT_LE(top["interval"][0].get<double>(), 0.15);
  EXPECT_GE(top["interval"][1].get<double>(), 0.15);
  const std::string report = cohesim::read_file((s.dir / "out" / "report.md").string());
  EXPECT_NE(report.find("release run again at"), std::string::npos) << report;
}

TEST(Diagnose, RunsAPairNamedOnTheRestOfThePackings) {
  // An experiment released at three times the default (0.15 m/s) and read with its time origin 0.06 s early,
  // each about three times the strength this case can detect (0.047 m/s and 0.019 s): the release moves the
  // table as a lower k does and the early origin as a higher one, so k takes up neither and the pair is
  // named. (At 0.1 m/s and 0.03 s, twice and 1.5 times those, one draw of the fall named the pair and
  // another the time origin alone.) Its signatures run on 2 of the base's 3 packings (--signature-seeds 2), the
  // release, a member of it, is run on the third at every strength it was read at (its default and two
  // runs again) and the time origin read on those runs too: the diagnosis made again with 3 packings of it.
  Scratch s("diagnose-more-packings");
  const auto [c, table] = released_tiny_table(s, 0.15, 0.5, 0.45, -0.06);
  const std::string args = " --against " + table +
                           " --effects release,time_origin --extend-k 0 --k 2000:4000:1000 --seeds 3 --signature-seeds "
                           "2 --signature-k 3000 " +
                           "--noise 0.002 --cache ";
  const std::string local = "diagnose " + c + args + (s.dir / "cache").string() + " --out " + (s.dir / "out").string();
  const auto r = run_cli(local);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("signatures on more packings: 3 members, 0 cached, 0 resumed, 3 computed"), std::string::npos)
      << r.output;
  const auto j = read_json(s.dir / "out" / "diagnosis.json");
  ASSERT_EQ(j["verdict"], "release + time_origin") << j.dump();
  const auto& m = j["mixture"];
  std::printf("release 0.15 m/s, time origin -0.06 s: %s %.4f [%.4f, %.4f], %s %.4f [%.4f, %.4f]; %s\n",
              m["effects"][0].get<std::string>().c_str(), m["strength"][0].get<double>(),
              m["interval"][0][0].get<double>(), m["interval"][0][1].get<double>(),
              m["effects"][1].get<std::string>().c_str(), m["strength"][1].get<double>(),
              m["interval"][1][0].get<double>(), m["interval"][1][1].get<double>(), j["read_again"].dump().c_str());
  EXPECT_TRUE(m["joint"].get<bool>());
  const size_t rel = m["effects"][0] == "release" ? 0 : 1;
  // One draw's 90% intervals leave a truth out one time in ten: each truth is asked to lie within the
  // 99% reach of its interval (its half-widths from the mode times 2.576/1.645).
  auto reaches = [&](size_t e, double truth) {
    const double mode = m["strength"][e], lo = m["interval"][e][0], hi = m["interval"][e][1], r = 2.576 / 1.645;
    return mode - r * (mode - lo) <= truth && truth <= mode + r * (hi - mode);
  };
  EXPECT_TRUE(reaches(rel, 0.15)) << m.dump();
  EXPECT_TRUE(reaches(1 - rel, -0.06)) << m.dump();
  const std::string last = j["read_again"].back();
  EXPECT_EQ(last.rfind("release run on 1 more packing at 3 strengths", 0), 0u) << j["read_again"].dump();

  // Two MPI ranks, the third packing's runs taken from the cache: both ranks run them, and the diagnosis
  // is the same to the last digit.
  const fs::path copy = s.dir / "mpi-cache";
  fs::copy(s.dir / "cache", copy, fs::copy_options::recursive);
  for (size_t at = r.output.find("seed=3,release"); at != std::string::npos;
       at = r.output.find("seed=3,release", at + 1)) {
    const size_t from = r.output.find(", ", at) + 2, to = r.output.find(')', from);
    fs::remove_all(copy / r.output.substr(from, to - from));
  }
  const auto mpi =
      cohesim::test::run_command(cohesim::test::kMpirun + "-n 2 " + std::string(COHESIM_BINARY) + " diagnose " + c +
                                 args + copy.string() + " --workers 1 --out " + (s.dir / "mpi").string());
  ASSERT_EQ(mpi.status, 0) << mpi.output;
  EXPECT_NE(mpi.output.find("rank 1/2: signatures on more packings: 1 members, 0 cached, 0 resumed, 1 computed"),
            std::string::npos)
      << mpi.output;
  EXPECT_NE(mpi.output.find("rank 0/2: signatures on more packings: 2 members, 0 cached, 0 resumed, 2 computed"),
            std::string::npos)
      << mpi.output;
  const auto jm = read_json(s.dir / "mpi" / "diagnosis.json");
  EXPECT_EQ(jm["mixture"], j["mixture"]);
  EXPECT_EQ(jm["read_again"], j["read_again"]);
}

TEST(Diagnose, NamesACandidateOfTheUsersOwn) {
  // An experiment whose particles are 3% denser than the case says (853 -> 878.6 kg/m^3): a change of the
  // case, not an effect of the library. Given as a candidate of the user's own, its signature is run from the
  // same packings and it is named, with its strength 1 (the change as given) inside the interval; the
  // library's time origin, the candidate a faster fall would otherwise go to, ranks below it.
  Scratch s("diagnose-user-candidate");
  const std::string c = s.write("tiny.toml", cohesim::test::kTinyLiquidToml);
  const fs::path truth = s.dir / "truth";
  ASSERT_EQ(run_cli("run " + c +
                    " --set cohesion.k=3000 --set run.seed=101 --set run.duration=0.4 --set particles.density=878.6 "
                    "--quiet --out " +
                    truth.string())
                .status,
            0);
  const std::string table = s.write("denser.csv", synthetic_table(truth, 0.3, 0.002, 1));
  const auto r = run_cli("diagnose " + c + " --against " + table +
                         " --effects time_origin --candidate denser:particles.density=878.6" +
                         " --extend-k 0 --k 2500:3500:500 --seeds 3 --noise 0.002 --cache " +
                         (s.dir / "cache").string() + " --out " + (s.dir / "out").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("signatures: 3 members, 0 cached, 0 resumed, 3 computed"), std::string::npos) << r.output;
  const auto j = read_json(s.dir / "out" / "diagnosis.json");
  ASSERT_EQ(j["which"].size(), 2u);
  const auto& top = j["which"][0];
  const auto& second = j["which"][1];
  std::printf(
      "3%% denser: verdict %s, chi2 %.1f (p %.2g); %s %.3f [%.3f, %.3f], gap reduction %.2f, p after %.2f, AIC %.1f; "
      "%s AIC %.1f\n",
      j["verdict"].get<std::string>().c_str(), j["chi2"].get<double>(), j["p"].get<double>(),
      top["effect"].get<std::string>().c_str(), top["strength"].get<double>(), top["interval"][0].get<double>(),
      top["interval"][1].get<double>(), top["gap_reduction"].get<double>(), top["p_after"].get<double>(),
      top["criterion"].get<double>(), second["effect"].get<std::string>().c_str(), second["criterion"].get<double>());
  EXPECT_TRUE(j["gap"].get<bool>());
  EXPECT_EQ(j["verdict"], "denser");
  EXPECT_EQ(top["effect"], "denser");
  EXPECT_LE(top["interval"][0].get<double>(), 1.0);
  EXPECT_GE(top["interval"][1].get<double>(), 1.0);
  EXPECT_GE(top["p_after"].get<double>(), 0.01);  // what is left is within the noise
  EXPECT_LT(top["criterion"].get<double>(), second["criterion"].get<double>());
  ASSERT_EQ(j["user_candidates"].size(), 1u);
  EXPECT_EQ(j["user_candidates"][0]["changes"], "particles.density=878.6");
  EXPECT_NE(r.output.find("x the change"), std::string::npos) << r.output;
}

TEST(Diagnose, NamesAWithheldCameraScaleInAClip) {
  // A clip made by `cohesim synth` with the camera's true scale 5% above the calibration it claims: the runs
  // are filmed through the clip's camera and, for the measurement candidates, through the camera each would
  // imply; the scale is named with 0.05 inside its interval. A clip has no velocity window to fit.
  Scratch s("diagnose-clip");
  const std::string c = s.write("tiny.toml", cohesim::test::kTinyLiquidToml);
  const std::string cam = s.write("cam.calib.toml", "mm_per_px = 0.05\nsurface_row = 20\n");
  const fs::path clip = s.dir / "exp";
  ASSERT_EQ(run_cli("synth " + c +
                    " --effect camera_scale=0.05 --set 'grid.cells=[10,10,30]' --set run.duration=0.3 --set "
                    "cohesion.k=3000 --size 480x540 --camera " +
                    cam + " --quiet --out " + clip.string())
                .status,
            0);
  fs::remove(s.dir / "exp.truth.toml");  // what made it stays unknown to the diagnosis
  const auto r =
      run_cli("diagnose " + c + " --against " + (clip / "footage.mp4").string() +
              " --effects camera_scale,time_origin,velocity_window --extend-k 0 --k 2500:3500:500 --seeds 3 --cache " +
              (s.dir / "cache").string() + " --out " + (s.dir / "out").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const auto j = read_json(s.dir / "out" / "diagnosis.json");
  EXPECT_EQ(j["kind"], "footage");
  // Front depth, width and height at the frames nearest 0.1, 0.2 and 0.3 s: 0.08, 0.2 and 0.28 s (25 fps;
  // 0.28 s is the last frame, and 0.08 and 0.12 s tie for 0.1 s).
  EXPECT_EQ(j["how_far"].size(), 9u);
  EXPECT_EQ(j["verdict"], "camera_scale") << j.dump(1);
  ASSERT_FALSE(j["which"].empty());
  const auto& top = j["which"][0];
  std::printf("camera scale 0.05: %.4f [%.4f, %.4f], gap reduction %.2f\n", top["strength"].get<double>(),
              top["interval"][0].get<double>(), top["interval"][1].get<double>(), top["gap_reduction"].get<double>());
  EXPECT_EQ(top["effect"], "camera_scale");
  // One clip is one draw of the chaotic fall, and another build's arithmetic draws another (the sanitizer
  // build's misses 0.05 by 0.0006): a 90% interval leaves the truth out one time in ten, and its coverage is
  // checked over many draws (Calibration.NinetyPercentIntervalsCover...). Here the truth lies within twice the
  // interval's half-width of its centre (3.3 sd), which one draw misses one time in a thousand.
  const double lo = top["interval"][0].get<double>(), hi = top["interval"][1].get<double>();
  EXPECT_LE(std::fabs(0.05 - 0.5 * (lo + hi)), hi - lo) << "[" << lo << ", " << hi << "]";
  EXPECT_LT(hi - lo, 0.05);  // and the interval is narrower than the strength itself
  // Where in the image: the silhouettes at those times; the clip's 5% larger blob shows as a rim.
  ASSERT_TRUE(j.contains("where_image")) << j.dump(1);
  EXPECT_EQ(j["where_image"]["time"].size(), 3u);
  for (const auto& m : j["where_image"]["mismatch"]) EXPECT_TRUE(m.get<double>() > 0.05 && m.get<double>() < 0.6) << m;
  EXPECT_TRUE(fs::is_regular_file(s.dir / "out" / "blob_map.png"));
  EXPECT_TRUE(fs::is_regular_file(s.dir / "out" / "residuals.png") &&
              fs::is_regular_file(s.dir / "out" / "curves-front_depth.png"));
  ASSERT_EQ(j["skipped"].size(), 1u);
  EXPECT_NE(j["skipped"][0].get<std::string>().find("velocity_window"), std::string::npos);

  // Every run's snapshots were filmed once per camera and reading and kept beside it (snapshot_readings.hpp):
  // the base's 9 runs through the clip's camera, and the 3 at the signature's k through the camera of each of
  // the scale's 16 strengths too (±0.5, 1, 1.5, 2, 2.5, 3, 4 and 5 times its default). A time origin's
  // re-readings film through the clip's camera: no more files.
  std::vector<fs::path> kept;
  for (const auto& run : fs::directory_iterator(s.dir / "cache"))
    if (fs::is_directory(run.path() / "readings"))
      for (const auto& f : fs::directory_iterator(run.path() / "readings")) kept.push_back(f.path());
  EXPECT_EQ(kept.size(), 9u + 3u * 16u);
  // The same diagnosis again films nothing and gives the same answer, number for number.
  const auto again =
      run_cli("diagnose " + c + " --against " + (clip / "footage.mp4").string() +
              " --effects camera_scale,time_origin,velocity_window --extend-k 0 --k 2500:3500:500 --seeds 3 --cache " +
              (s.dir / "cache").string() + " --out " + (s.dir / "again").string());
  ASSERT_EQ(again.status, 0) << again.output;
  const auto j2 = read_json(s.dir / "again" / "diagnosis.json");
  for (const char* key : {"k", "chi2", "chi2_scale", "which", "how_far", "where", "verdict"})
    EXPECT_EQ(j[key], j2[key]) << key;
  // And it is the kept readings that are read: a run whose kept fronts are moved 1 mm down reads 1 mm deeper.
  const cohesim::Case base = cohesim::case_from_toml_text(cohesim::test::kTinyLiquidToml, "tiny");
  const auto e = cohesim::app::footage_experiment((clip / "footage.mp4").string(), "",
                                                  {base.domain.size[0], base.domain.size[1], base.domain.size[2]}, 1.5);
  const fs::path run = kept.front().parent_path().parent_path();
  const std::vector<double> before = e.read(run);
  for (const auto& f : fs::directory_iterator(run / "readings")) {
    std::stringstream in(cohesim::read_file(f.path().string())), out;
    std::string line;
    std::getline(in, line);
    out << line << "\n";
    while (std::getline(in, line)) {  // index,file,time,found,front_depth_m,...
      std::vector<std::string> cells;
      std::stringstream row(line);
      for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
      ASSERT_GE(cells.size(), 5u) << line;
      char deeper[32];
      std::snprintf(deeper, sizeof deeper, "%.17g", std::stod(cells[4]) + 1e-3);
      cells[4] = deeper;
      for (size_t q = 0; q < cells.size(); ++q) out << (q ? "," : "") << cells[q];
      out << "\n";
    }
    cohesim::write_file_atomically(f.path().string(), out.str());
  }
  const std::vector<double> moved = e.read(run);
  ASSERT_EQ(moved.size(), before.size());
  for (size_t q = 0; q < moved.size(); ++q)
    EXPECT_NEAR(moved[q] - before[q], e.metric[q] == "front_depth" ? 1e-3 : 0.0, 1e-6) << e.names[q];
}

namespace {

// A backlit tank filmed at 25 fps, the liquid's surface on row 20, 0.4 mm pixels: a dark disc (radius 8 px)
// centred on row 40 rests for `rest` frames, then falls 4 px a frame; `frames` in all.
void film_falling_disc(const Scratch& s, int frames, int rest) {
  const int w = 120, h = 200;  // 360-byte rows: once past swscale's vector writes
  cohesim::video::VideoWriter clip((s.dir / "fall.mp4").string(), w, h, 25);
  for (int n = 0; n < frames; ++n) {
    std::vector<uint8_t> rgb(size_t(w * h * 3), 220);
    const double cy = 40 + 4.0 * std::max(0, n - rest);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if ((x - 60) * (x - 60) + (y - cy) * (y - cy) < 64) std::fill_n(&rgb[size_t((y * w + x) * 3)], 3, uint8_t(30));
    clip.write(rgb.data());
  }
  clip.finish();
}

cohesim::Case tiny_case() { return cohesim::case_from_toml_text(cohesim::test::kTinyLiquidToml, "tiny"); }

// The clip read with its release at `release` s into it, or found from the fall when negative, for `metrics`
// (empty: the default ones), at every frame up to `every_frame_until`.
cohesim::app::Experiment read_fall(const Scratch& s, double release, const std::string& metrics = "",
                                   double every_frame_until = 0) {
  s.write("fall.mp4.calib.toml", "mm_per_px = 0.4\nsurface_row = 20\n" +
                                     (release < 0 ? "" : "release_time = " + std::to_string(release) + "\n"));
  const cohesim::Case base = tiny_case();
  return cohesim::app::footage_experiment((s.dir / "fall.mp4").string(), metrics,
                                          {base.domain.size[0], base.domain.size[1], base.domain.size[2]}, 1.5,
                                          every_frame_until);
}

// A falling disc (film_falling_disc) read with its release at `release` s (read_fall), in a scratch
// directory of its own.
cohesim::app::Experiment read_disc(const std::string& name, int frames, int rest, double release) {
  Scratch s(name);
  film_falling_disc(s, frames, rest);
  return read_fall(s, release);
}

// The experiment's reading times, each once (an observable per metric at each).
std::vector<double> reading_times(const cohesim::app::Experiment& e) {
  std::vector<double> t;
  for (double x : e.time)
    if (t.empty() || x > t.back()) t.push_back(x);
  return t;
}

}  // namespace

TEST(Diagnose, ClipsWhoseTimeOriginsDifferByAFrameAndATableOfTheSameFallShareTheirRuns) {
  // One fall filmed at 25 fps, its release put at 0.20 s into the clip by one reading and at 0.24 s by another
  // (a time origin one frame late): the late one ends at 0.96 s, its last observable is its frame nearest
  // 0.9 s (0.88 s: a tie goes to the earlier frame), not 1.0 s (0.96 s is two half-frames away). Both must
  // still ask for the same runs, so that experiments diagnosed against one base share them.
  Scratch s("diagnose-shared-runs");
  film_falling_disc(s, 31, 5);
  const auto on_time = read_fall(s, 0.2), late = read_fall(s, 0.24);
  EXPECT_NEAR(on_time.last_time, 1.0, 1e-9);  // a frame at 1.0 s itself counts
  EXPECT_NEAR(late.last_time, 0.88, 1e-9);
  // The frames are 0.04 s apart from the release on: 0.08 and 0.12 s tie for 0.1 s, 0.2 s is a frame.
  const auto times = reading_times(on_time);
  ASSERT_GE(times.size(), 3u);
  EXPECT_NEAR(times[1], 0.08, 1e-9);
  EXPECT_NEAR(times[2], 0.2, 1e-9);
  const cohesim::Case base = tiny_case();
  const auto a = cohesim::app::grid_members(base, {3000}, 1, 1, on_time),
             b = cohesim::app::grid_members(base, {3000}, 1, 1, late);
  // To 1.0 s + 0.1 s of room for a shifted time origin, ended on a snapshot: 28 frames, 1.12 s.
  EXPECT_NEAR(a[0].c.run.duration, 1.12, 1e-9);
  EXPECT_NEAR(a[0].c.output.snapshot_every, 0.04, 1e-12);  // a snapshot at every frame of the clip
  EXPECT_EQ(a[0].c.run.duration, b[0].c.run.duration);
  EXPECT_TRUE(cohesim::differing_keys(a[0].c, b[0].c).empty());
  // A velocity table read off a 25-fps film at Table 3's times asks for the same runs too, so that the paper's
  // table and a clip of the same fall share one ensemble: it reads metrics.csv, but its runs keep the frames.
  const auto table = cohesim::app::table_experiment(
      s.write(
          "table.csv",
          "# quantity: front_interval\ntime_s,velocity_m_s\n0.2,0.095\n0.4,0.080\n0.6,0.085\n0.8,0.080\n1.0,0.080\n"),
      0.005, "");
  const auto t = cohesim::app::grid_members(base, {3000}, 1, 1, table);
  EXPECT_EQ(t[0].c.run.duration, a[0].c.run.duration);
  EXPECT_EQ(t[0].c.output.snapshot_every, a[0].c.output.snapshot_every);
  EXPECT_TRUE(cohesim::differing_keys(a[0].c, t[0].c).empty());
}

TEST(Diagnose, AClipIsReadAtEveryFrameThroughTheAccelerationWindowWhenAsked) {
  // The falling disc read at every frame up to 0.2 s: the release, the 5 frames 0.04 s apart to 0.2 s (the
  // 0.1-s steps read 2 of them), then the frames nearest 0.3, 0.4, ... s as before; the front 4 px = 1.6 mm
  // lower at each early frame than at the one before. The runs' snapshots are the clip's frames either way.
  Scratch s("diagnose-every-frame");
  film_falling_disc(s, 31, 5);
  const auto every = read_fall(s, 0.2, "", 0.2), steps = read_fall(s, 0.2);
  const auto t = reading_times(every), t0 = reading_times(steps);
  const std::vector<double> early{0, 0.04, 0.08, 0.12, 0.16, 0.2};
  ASSERT_EQ(t.size(), t0.size() + 3);
  for (size_t q = 0; q < early.size(); ++q) EXPECT_NEAR(t[q], early[q], 1e-9) << q;
  for (size_t q = early.size(); q < t.size(); ++q) EXPECT_EQ(t[q], t0[q - 3]) << q;  // 0.28, 0.4, ... as before
  for (size_t q = 1; q < early.size(); ++q) {
    ASSERT_EQ(every.metric[3 * q], "front_depth");
    EXPECT_NEAR(every.measured[3 * q] - every.measured[3 * (q - 1)], 1.6e-3, 0.2e-3) << every.names[3 * q];
  }
  EXPECT_EQ(every.names[3], "front_depth_at_0.04_s");
  EXPECT_EQ(every.noise[3], steps.noise[3]);  // the noise is read at rest, whichever frames are read
  const cohesim::Case base = tiny_case();
  const auto a = cohesim::app::grid_members(base, {3000}, 1, 1, every),
             b = cohesim::app::grid_members(base, {3000}, 1, 1, steps);
  EXPECT_TRUE(cohesim::differing_keys(a[0].c, b[0].c).empty());  // the same runs
}

TEST(Diagnose, AClipIsReadForItsCentroidAreaAndFragmentsEachWithItsOwnRounding) {
  // The falling disc (radius 8 px of 0.4 mm) read for its front, centroid and rear depth, area and fragments.
  // The centroid lies a radius, 3.2 mm, above the front and the rear as far above it; the area is π 8² px²
  // = 32 mm²; the disc is one fragment. The centroid, an average over the disc, is read far finer than an
  // edge: its rounding is a fifth of a pixel's (metric_rounding), and so is its noise here, where the disc
  // falls exactly 4 px a frame.
  Scratch s("diagnose-more-metrics");
  film_falling_disc(s, 31, 5);
  const auto e = read_fall(s, 0.2, "front_depth,centroid_depth,rear_depth,area,fragments");
  ASSERT_EQ(e.names.size() % 5, 0u);
  ASSERT_GE(e.names.size(), 15u);
  std::map<std::string, double> noise;
  for (size_t i = 0; i + 4 < e.names.size(); i += 5) {
    ASSERT_EQ(e.metric[i + 1], "centroid_depth");
    const double front = e.measured[i], centroid = e.measured[i + 1], rear = e.measured[i + 2],
                 area = e.measured[i + 3];
    EXPECT_NEAR(front - centroid, 3.2e-3, 0.4e-3) << e.names[i];
    EXPECT_NEAR(centroid - rear, 3.2e-3, 0.4e-3) << e.names[i];
    EXPECT_NEAR(area, 32.2e-6, 0.15 * 32.2e-6) << e.names[i];
    EXPECT_EQ(e.measured[i + 4], 1.0) << e.names[i];
    for (size_t q = 0; q < 5; ++q) noise[e.metric[i + q]] = e.noise[i + q];
  }
  std::printf(
      "noise: front %.3g mm, centroid %.3g mm, rear %.3g mm, area %.3g mm^2, fragments %.3g; area at 0 s %.3g mm^2\n",
      1e3 * noise["front_depth"], 1e3 * noise["centroid_depth"], 1e3 * noise["rear_depth"], 1e6 * noise["area"],
      noise["fragments"], 1e6 * e.measured[3]);
  EXPECT_NEAR(e.measured[6] - e.measured[1], 3.2e-3,
              0.2e-3);  // the centroid falls 2 frames x 4 px by 0.08 s, as the front
  const double edge = cohesim::app::pixel_rounding(0.4e-3);
  EXPECT_GE(noise["front_depth"], edge);
  EXPECT_LT(noise["centroid_depth"], 0.5 * edge) << noise["centroid_depth"];
  EXPECT_NEAR(cohesim::app::metric_rounding("centroid_depth", 0.4e-3, 32.2e-6), edge / std::sqrt(8 * std::numbers::pi),
              0.02 * edge);
  try {
    read_fall(s, 0.2, "front_depth,speed");
    ADD_FAILURE() << "an unknown metric was read";
  } catch (const cohesim::InputError& ex) {
    EXPECT_NE(std::string(ex.what()).find("--metrics: 'speed'"), std::string::npos) << ex.what();
  }
}

TEST(Diagnose, AClipIsReadAtTheReleaseOnlyWhereItsBackgroundShowsTheEmptyTank) {
  // The background is the per-pixel median of the frames from the release on. A disc that leaves its
  // resting place within 5 of the 26 frames from its release is gone from it: the clip is read at the
  // release too, the disc at rest, and the front has fallen 2 frames x 4 px = 3.2 mm by the reading at 0.08 s.
  {
    const auto e = read_disc("diagnose-at-release", 31, 5, 0.2);
    ASSERT_EQ(e.names.size() % 3, 0u);  // front depth, width and height at each time
    EXPECT_NEAR(e.time[0], 0.0, 1e-9);
    EXPECT_EQ(e.names[0], "front_depth_at_0_s");
    EXPECT_EQ(e.metric[3], "front_depth");
    EXPECT_NEAR(e.time[3], 0.08, 1e-9);
    EXPECT_NEAR(e.measured[3] - e.measured[0], 3.2e-3, 0.2e-3);
  }
  // At rest for 20 of 31 frames, then 11 falling: the resting place's deepest row is covered for the first 5
  // of those, so the median of the 11 shows the tank there (the disc, its rear below that row in 6 of them,
  // is not in it), and a short clip whose release is known is still read at the release, the disc whole.
  {
    const auto e = read_disc("diagnose-short-fall", 31, 20, 0.8);
    ASSERT_FALSE(e.time.empty());
    EXPECT_NEAR(e.time[0], 0.0, 1e-9);
    EXPECT_EQ(e.metric[2], "height");
    EXPECT_NEAR(e.measured[2], 6.4e-3, 0.8e-3);  // 16 px, blurred by the codec by a pixel or so
  }
  // Its release found from the fall instead, the clip measured first against every frame's median (the disc
  // in it), then against the median from the release found: the same reading at the release, and the release
  // found at the last frame at rest (the front 2 frames x 4 px lower at 0.08 s, not 1 frame's).
  {
    const auto e = read_disc("diagnose-release-found", 31, 20, -1);
    ASSERT_GE(e.time.size(), 4u);
    EXPECT_NEAR(e.time[0], 0.0, 1e-9);
    EXPECT_NEAR(e.measured[2], 6.4e-3, 0.8e-3);
    EXPECT_NEAR(e.measured[3] - e.measured[0], 3.2e-3, 0.2e-3);
  }
  // A clip that ends 3 frames after the release: the disc covers its resting place's deepest row in all 4
  // frames of the median, it is in the background and would not be seen at the release, and the clip is
  // read from 0.08 s on only.
  {
    const auto e = read_disc("diagnose-resting-in-background", 24, 20, 0.8);
    ASSERT_FALSE(e.time.empty());
    EXPECT_NEAR(e.time[0], 0.08, 1e-9);
  }
}

TEST(Diagnose, AClipIsNotReadWhereTheFrameCutsTheBlob) {
  // The disc (16 px across, 200-px frame) falls 4 px a frame from frame 5: at 1.4 s (35 frames) its lowest
  // row is 187, clear of the bottom; at 1.6 s (40 frames, centre on row 200) the frame cuts it through its
  // middle. Its front and height are then not read, its width (clear of the sides) still is.
  Scratch s("diagnose-leaves-the-frame");
  film_falling_disc(s, 50, 5);
  s.write("fall.mp4.calib.toml", "mm_per_px = 0.4\nsurface_row = 20\nrelease_time = 0.2\n");
  const cohesim::Case base = tiny_case();
  const auto e = cohesim::app::footage_experiment((s.dir / "fall.mp4").string(), "",
                                                  {base.domain.size[0], base.domain.size[1], base.domain.size[2]}, 1.8);
  auto read_at = [&](const std::string& name) {
    return std::find(e.names.begin(), e.names.end(), name) != e.names.end();
  };
  EXPECT_TRUE(read_at("front_depth_at_1.4_s"));
  EXPECT_TRUE(read_at("height_at_1.4_s"));
  EXPECT_FALSE(read_at("front_depth_at_1.6_s"));
  EXPECT_FALSE(read_at("height_at_1.6_s"));
  EXPECT_TRUE(read_at("width_at_1.6_s"));
  // Every front read is clear of the frame: none sits at its last row (199 - 20 rows = 71.6 mm).
  for (size_t j = 0; j < e.names.size(); ++j)
    if (e.metric[j] == "front_depth") {
      EXPECT_LT(e.measured[j], 71.6e-3 - 0.4e-3) << e.names[j];
    }
}

TEST(Diagnose, GrowsItsKGridWhereKsIntervalReachesItsEnd) {
  // A table at k = 3000 diagnosed on a grid from 3500: k fitted on it sits at its lower end. Grown by its step
  // (3 more base runs at 3000, and again while the interval reaches an end: the blob holds together whatever
  // k above 3500, so the interval reaches the top too), k is fitted inside the grid and its interval holds
  // the truth; with --extend-k 0 the grid stays as given, k at its end.
  Scratch s("diagnose-grows-its-grid");
  const std::string c = s.write("tiny.toml", cohesim::test::kTinyLiquidToml);
  const fs::path truth = tiny_truth(s, c, "truth", 101);
  const std::string table = s.write("at-3000.csv", synthetic_table(truth, 0.3, 0.002, 1));
  const std::string args = " --against " + table + " --effects time_origin --k 3500:4500:500 --seeds 3 --noise 0.002" +
                           " --cache " + (s.dir / "cache").string();
  const auto kept = run_cli("diagnose " + c + args + " --extend-k 0 --out " + (s.dir / "kept").string());
  ASSERT_EQ(kept.status, 0) << kept.output;
  const auto as_given = read_json(s.dir / "kept" / "diagnosis.json");
  EXPECT_EQ(as_given["k_grid"].size(), 3u);
  EXPECT_EQ(as_given["k"].get<double>(), 3500.0);
  EXPECT_TRUE(as_given["k_at_grid_end"].get<bool>());

  const auto grown = run_cli("diagnose " + c + args + " --out " + (s.dir / "grown").string());
  ASSERT_EQ(grown.status, 0) << grown.output;
  const auto j = read_json(s.dir / "grown" / "diagnosis.json");
  const std::vector<double> grid = j["k_grid"];
  std::printf("grown grid %g-%g: k = %g [%g, %g]\n", grid.front(), grid.back(), j["k"].get<double>(),
              j["k_interval"][0].get<double>(), j["k_interval"][1].get<double>());
  ASSERT_GE(grid.size(), 4u);
  ASSERT_LE(grid.size(), 7u);  // at most --extend-k (2) points a side
  EXPECT_GE(grid.back(), 4500.0);
  EXPECT_LE(grid.front(), 3000.0);
  for (size_t i = 1; i < grid.size(); ++i) EXPECT_EQ(grid[i] - grid[i - 1], 500.0);
  EXPECT_FALSE(j["k_at_grid_end"].get<bool>());
  EXPECT_LE(j["k_interval"][0].get<double>(), 3000.0);
  EXPECT_GE(j["k_interval"][1].get<double>(), 3000.0);
  EXPECT_NE(j["read_again"].dump().find("k grid grown to"), std::string::npos) << j["read_again"].dump();
  // Only the new grid points' runs are made: the given grid's 9 are found in the cache, and the last base is
  // every point of the grid grown.
  EXPECT_NE(grown.output.find("base: 9 members, 9 cached, 0 resumed, 0 computed"), std::string::npos) << grown.output;
  EXPECT_NE(grown.output.find("base: " + std::to_string(3 * grid.size()) + " members"), std::string::npos)
      << grown.output;
}

TEST(Diagnose, RefusesBadInput) {
  Scratch s("diagnose-bad");
  const std::string c = s.write("tiny.toml", cohesim::test::kTinyLiquidToml);
  const std::string table = s.write("t.csv", "time_s,velocity_m_s\n0.1,0.03\n");
  auto error = [&](const std::string& a, const std::string& needle) {
    const auto r = run_cli("diagnose " + c + " --against " + table + " --cache " + (s.dir / "cache").string() +
                           " --out " + (s.dir / "out").string() + " " + a);
    EXPECT_NE(r.status, 0) << r.output;
    EXPECT_NE(r.output.find(needle), std::string::npos) << r.output;
  };
  error("--effects release,gravity_waves", "unknown effect 'gravity_waves'");
  error("--against " + s.write("t2.csv", "time_s,velocity_m_s\n0.1,0.03\n0.2,0.05\n"),
        "observables that are not the 1 of");
  error("--seeds 1", "--seeds must be >= 2");
  error("--seed-base 0", "--seed-base");
  error("--extend-k -1", "--extend-k");
  error("--k 2000:8000:700", "not a whole number of steps");
  error("--noise 0", "--noise must be > 0");
  error("--alpha 1.5", "--alpha must be in (0, 1)");
  error("--signature-seeds 4", "--signature-seeds must be from 2 to --seeds");
  error("--signature-strengths 0.5,0", "in (0, 5], not '0'");
  error("--signature-strengths 0.5,x", "not 'x'");
  error("--signature-strengths 6", "not '6'");
  error("--every-frame-until -0.1", "--every-frame-until must be >= 0");
  error("--every-frame-until 0.2", "t.csv is a table, not a clip");
  error("--candidate particles.density=900", "expected NAME:KEY=VALUE");
  error("--candidate 'bath 80C:fluid.density=704'", "a name of letters, digits");
  error("--candidate release:particles.density=900", "'release' is an effect of the library");
  error("--candidate stiffer:cohesion.k=5000", "'cohesion.k' cannot be a candidate's change");
  error("--candidate longer:run.duration=2", "'run.duration' cannot be a candidate's change");
  error("--candidate bath:fluid.colour=blue", "fluid.colour");
  error("--candidate same:fluid.density=700", "its changes leave the case as it is");
  error("--candidate a:fluid.density=704 --candidate a:fluid.density=710", "'a' is named twice");
  error("--candidate 'coarse:grid.cells=[10,10,30],fluid.colour=blue'",
        "fluid.colour");  // the cells parse as one change
  error("--candidate 'coarse:grid.cells=[10,10,30]'", "its changes leave the case as it is");
  EXPECT_FALSE(fs::exists(s.dir / "out"));  // refused before anything is written
  EXPECT_FALSE(fs::exists(s.dir / "cache"));
}

TEST(Diagnose, KeptReadingsAreFoundOnlyForTheirSnapshotAndTheirCamera) {
  using cohesim::app::FootageCalibration;
  using cohesim::app::SnapshotReadings;
  Scratch s("diagnose-kept-readings");
  FootageCalibration cam;
  cam.scale.m_per_px = 5e-5, cam.scale.surface_row = 20;
  FootageCalibration wider = cam, biased = cam;
  wider.scale.m_per_px *= 1.05;
  biased.scale.threshold_offset = 3;
  const cohesim::Vec3 box{0.024, 0.024, 0.072};
  const std::string key = cohesim::app::filming_key(cam, cam, 480, 540, box);
  ASSERT_FALSE(key.empty());
  EXPECT_EQ(key, cohesim::app::filming_key(cam, cam, 480, 540, box));
  for (const auto& other :
       {cohesim::app::filming_key(wider, cam, 480, 540, box), cohesim::app::filming_key(cam, biased, 480, 540, box),
        cohesim::app::filming_key(cam, cam, 480, 520, box),
        cohesim::app::filming_key(cam, cam, 480, 540, {0.024, 0.024, 0.06})})
    EXPECT_NE(other, key);
  cohesim::video::BlobMeasurement b;
  b.found = true, b.front_depth_m = 0.1 / 3, b.rear_depth_m = 1e-3 / 7, b.centroid_depth_m = 2.0 / 3e3,
  b.width_m = 5e-3, b.height_m = 0.7e-3;
  b.area_m2 = 2.4e-5 / 3, b.fragments = 2, b.width_profile_m = {1e-3, 2e-3};
  {
    SnapshotReadings kept(s.dir, key);
    EXPECT_EQ(kept.find(3, "snapshots/p_3.vtu", 0.12), nullptr);
    kept.add(3, "snapshots/p_3.vtu", 0.12, b);
    kept.add(4, "snapshots/p_4.vtu", 0.16, cohesim::video::BlobMeasurement{});
    kept.save();
  }
  const fs::path file = s.dir / "readings" / (key + ".csv");
  ASSERT_TRUE(fs::is_regular_file(file));
  {
    const SnapshotReadings kept(s.dir, key);
    const auto* r = kept.find(3, "snapshots/p_3.vtu", 0.12);
    ASSERT_NE(r, nullptr);
    EXPECT_TRUE(r->found);
    EXPECT_EQ(r->front_depth_m, b.front_depth_m);  // exactly: 17 digits
    EXPECT_EQ(r->rear_depth_m, b.rear_depth_m);
    EXPECT_EQ(r->centroid_depth_m, b.centroid_depth_m);
    EXPECT_EQ(r->area_m2, b.area_m2);
    EXPECT_EQ(r->fragments, 2);
    EXPECT_TRUE(r->width_profile_m.empty());  // only the scalars are kept
    ASSERT_NE(kept.find(4, "snapshots/p_4.vtu", 0.16), nullptr);
    EXPECT_FALSE(kept.find(4, "snapshots/p_4.vtu", 0.16)->found);
    // Another file or time at that index (a run made again) is filmed again.
    EXPECT_EQ(kept.find(3, "snapshots/p_3b.vtu", 0.12), nullptr);
    EXPECT_EQ(kept.find(3, "snapshots/p_3.vtu", 0.08), nullptr);
    EXPECT_EQ(SnapshotReadings(s.dir, cohesim::app::filming_key(wider, cam, 480, 540, box))
                  .find(3, "snapshots/p_3.vtu", 0.12),
              nullptr);
  }
  // A damaged line is filmed again; the others are kept.
  std::string text = cohesim::read_file(file.string());
  text.replace(text.rfind("\n4,"), std::string::npos, "\n4,snapshots/p_4.vtu,0.16,1,oops\n");
  cohesim::write_file_atomically(file.string(), text);
  {
    const SnapshotReadings kept(s.dir, key);
    EXPECT_NE(kept.find(3, "snapshots/p_3.vtu", 0.12), nullptr);
    EXPECT_EQ(kept.find(4, "snapshots/p_4.vtu", 0.16), nullptr);
  }
  // A file of another layout is not read at all.
  cohesim::write_file_atomically(file.string(), "index,file,time,found\n3,snapshots/p_3.vtu,0.12,1\n");
  EXPECT_EQ(SnapshotReadings(s.dir, key).find(3, "snapshots/p_3.vtu", 0.12), nullptr);
}
