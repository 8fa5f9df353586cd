// The cohesim command line: bad input gets one clear line and a non-zero exit, existing results are never
// touched, an interrupted run resumes to exactly the uninterrupted result.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "app/cli_helpers.hpp"
#include "app/film/footage_calibration.hpp"
#include "engine/effect.hpp"
#include "engine/file_util.hpp"
#include "fixtures/small_blob.hpp"
#include "fixtures/tiny_liquid.hpp"
#include "video/footage.hpp"
#include "video/image_io.hpp"
#include "video/video_file.hpp"

namespace fs = std::filesystem;

using cohesim::test::Result;
using cohesim::test::run_cli;
using cohesim::test::Scratch;

namespace {

const std::string kSmallCase = std::string(cohesim::test::kSmallBlobToml) + R"(
[output]
metrics_every = 0.002
snapshot_every = 0.004
checkpoint_every = 0.05
)";

// Two particles overlapping by a fifth of their radius, of a material a thousand times stiffer than the
// paper's (the time step resolving it): a start the overlap check lets through, that blows up.
constexpr const char* kStiffPair = "x_m,y_m,z_m,radius_m\n0.03,0.03,0.1,0.000265\n0.03,0.03,0.100477,0.000265\n";
constexpr const char* kStiffPairKeys =
    "[contact]\nyoungs_modulus = 1e9\n[time]\ndem_dt = 2e-7\n[run]\nduration = 0.001\n";

void expect_one_line_error(const Result& r, const std::string& needle) {
  EXPECT_NE(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("cohesim: error: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(needle), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
}

// Bad input: exit status 2 and one line naming the problem.
void expect_bad_input(const Result& r, const std::string& needle) {
  EXPECT_EQ(r.status, 2) << r.output;
  expect_one_line_error(r, needle);
}

// A dark disc on a bright backlight, still for 5 frames, then falling 4 px a frame; W x H px, N frames at 25 fps.
void write_drop_clip(const fs::path& path, int w, int h, int n) {
  cohesim::video::VideoWriter out(path.string(), w, h, 25.0);
  for (int f = 0; f < n; ++f) {
    std::vector<uint8_t> rgb(size_t(w) * size_t(h) * 3);
    const double cy = 40 + 4.0 * std::max(0, f - 5);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const bool in = (x + 0.5 - w / 2.0) * (x + 0.5 - w / 2.0) + (y + 0.5 - cy) * (y + 0.5 - cy) < 15 * 15;
        const uint8_t g = uint8_t(in ? 40 : 200 + (x * 7 + y * 13 + f) % 5);
        for (int c = 0; c < 3; ++c) rgb[(size_t(y) * size_t(w) + size_t(x)) * 3 + size_t(c)] = g;
      }
    out.write(rgb.data());
  }
  out.finish();
}

// The first half of CLIP's bytes after moving its index to the front (a faststart .mp4): the index still
// states every frame, the frames end half-way.
void write_cut_clip(const fs::path& clip, const fs::path& cut) {
  const fs::path faststart = cut.string() + ".faststart.mp4";
  ASSERT_EQ(cohesim::test::run_command(std::string(FFMPEG) + " -y -i " + clip.string() +
                                       " -c copy -movflags +faststart " + faststart.string())
                .status,
            0);
  const std::string bytes = cohesim::read_file(faststart.string());
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  fs::remove(faststart);
}

// A run directory as far as compare looks before it reads the clip.
fs::path fake_run(const Scratch& s) {
  fs::create_directories(s.dir / "run");
  s.write("run/case.toml", kSmallCase);
  s.write("run/particles.pvd", "");
  return s.dir / "run";
}

}  // namespace

TEST(Cli, HelpDocumentsTheSubcommands) {
  const Result r = run_cli("--help");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.output.find("run"), std::string::npos);
  const Result run = run_cli("run --help");
  EXPECT_EQ(run.status, 0);
  EXPECT_NE(run.output.find("--resume"), std::string::npos);
  EXPECT_NE(run.output.find("--set"), std::string::npos);
}

TEST(Cli, EachKindOfBadInputGetsAClearError) {
  Scratch s("bad");
  const std::string out = " --out " + (s.dir / "run").string();
  expect_one_line_error(run_cli("run " + s.write("a.toml", "[contact\nfriction = 0.3\n") + out), "a.toml:1:");
  expect_one_line_error(run_cli("run " + s.write("b.toml", "[contact]\nfrition = 0.3\n") + out),
                        "unknown key 'contact.frition'");
  expect_one_line_error(run_cli("run " + s.write("c.toml", "[particles]\ndiameter = -5e-4\n") + out),
                        "'particles.diameter'");
  expect_one_line_error(run_cli("run " + s.write("d.toml", "[contact]\nrestitution = 1.5\n") + out),
                        "'contact.restitution'");
  expect_one_line_error(run_cli("run " + s.write("e.toml", "[particles]\ncount = 0\n") + out), "'particles.count'");
  expect_one_line_error(run_cli("run " + s.write("f.toml", "[time]\ndem_dt = 2e-5\n") + out),
                        "exceeds 20% of the Rayleigh time");
  expect_one_line_error(run_cli("run " + s.write("g.toml", "[particles]\ncount = 9000\n") + out), "more than fit");
  expect_one_line_error(run_cli("run " + (s.dir / "missing.toml").string() + out), "cannot read the case file");
  expect_one_line_error(run_cli("run " + s.write("h.toml", "") + " --set cohesion.k=-1" + out), "'cohesion.k'");
  expect_one_line_error(run_cli("run " + s.write("i.toml", "") + " --set nope=1" + out), "unknown key 'nope'");
  // A particle file with a particle outside the tank.
  s.write("p.csv", "x_m,y_m,z_m,radius_m\n0.03,0.03,0.1,0.000265\n0.03,0.03,0.1999,0.000265\n");
  expect_one_line_error(run_cli("run " + s.write("j.toml", "[particles]\ninit = \"p.csv\"\n") + out),
                        "lies outside the tank");
  s.write("q.csv", "x_m,y_m,radius_m\n0.03,0.03,0.000265\n");
  expect_one_line_error(run_cli("run " + s.write("k.toml", "[particles]\ninit = \"q.csv\"\n") + out),
                        "header lacks column 'z_m'");
  expect_one_line_error(run_cli("run " + s.write("l.toml", "[particles]\ninit = \"p.csv\"\ncount = 5\n") + out),
                        "cannot be set with particles.init");
  EXPECT_FALSE(fs::exists(s.dir / "run"));  // nothing was written
}

TEST(Cli, ExistingResultsAreNeverOverwritten) {
  Scratch s("existing");
  const std::string c = s.write("small.toml", kSmallCase);
  const fs::path run = s.dir / "run";
  ASSERT_EQ(run_cli("run " + c + " --set run.duration=0.004 --quiet --out " + run.string()).status, 0);
  const std::string metrics = cohesim::read_file((run / "metrics.csv").string());
  // Again without --force: refused, untouched.
  expect_one_line_error(run_cli("run " + c + " --set run.duration=0.004 --quiet --out " + run.string()),
                        "exists and is not empty");
  EXPECT_EQ(cohesim::read_file((run / "metrics.csv").string()), metrics);
  // --force with a bad case: refused before anything is deleted.
  expect_one_line_error(run_cli("run " + c + " --set contact.restitution=0 --force --out " + run.string()),
                        "'contact.restitution'");
  EXPECT_EQ(cohesim::read_file((run / "metrics.csv").string()), metrics);
  // --force never deletes a folder that is not a run directory.
  s.write("notes.txt", "precious");
  expect_one_line_error(run_cli("run " + c + " --force --out " + s.dir.string()), "not a cohesim run directory");
  EXPECT_TRUE(fs::exists(s.dir / "notes.txt"));
  // --force replaces a run directory.
  EXPECT_EQ(run_cli("run " + c + " --set run.duration=0.002 --quiet --force --out " + run.string()).status, 0);
  EXPECT_NE(cohesim::read_file((run / "metrics.csv").string()), metrics);
  // --resume needs a run directory with a checkpoint.
  expect_one_line_error(run_cli("run " + c + " --resume --out " + (s.dir / "nothing").string()), "does not exist");
}

TEST(Cli, InterruptedRunResumesToTheUninterruptedResult) {
  Scratch s("interrupt");
  const std::string c = s.write("small.toml", kSmallCase);
  const fs::path whole = s.dir / "whole", parts = s.dir / "parts";
  ASSERT_EQ(run_cli("run " + c + " --set run.duration=0.3 --quiet --out " + whole.string()).status, 0);

  // Start the same run, interrupt it with SIGINT once it is under way.
  const pid_t child = ::fork();
  if (child == 0) {
    const std::string out = parts.string();
    ::execl(COHESIM_BINARY, "cohesim", "run", c.c_str(), "--set", "run.duration=0.3", "--quiet", "--out", out.c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  for (int i = 0; i < 600 && !fs::exists(parts / "snapshots/particles_000003.vtu"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ::kill(child, SIGINT);
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 130);
  const auto interrupted = nlohmann::json::parse(cohesim::read_file((parts / "summary.json").string()));
  EXPECT_EQ(interrupted["status"], "interrupted");
  ASSERT_LT(interrupted["steps"].get<int64_t>(), 60000);

  const Result resumed = run_cli("run " + c + " --set run.duration=0.3 --quiet --resume --out " + parts.string());
  ASSERT_EQ(resumed.status, 0) << resumed.output;
  EXPECT_EQ(cohesim::read_file((whole / "metrics.csv").string()), cohesim::read_file((parts / "metrics.csv").string()));
  const auto a = nlohmann::json::parse(cohesim::read_file((whole / "summary.json").string()));
  const auto b = nlohmann::json::parse(cohesim::read_file((parts / "summary.json").string()));
  EXPECT_EQ(a["state_hash"], b["state_hash"]);
}

TEST(Cli, SigtermWhilePackingTheBlobEndsAtOnceWritingNothing) {
  // The paper's 6000 particles packed afresh (an empty packing cache) take tens of seconds; SIGTERM a second
  // into it ends the command within a few seconds, with 130, no run directory and no cached packing.
  Scratch s("stop-packing");
  const std::string c = s.write("blob.toml", "[grid]\ncells = [30, 30, 100]\n[run]\nduration = 0.01\n");
  const fs::path out = s.dir / "run", cache = s.dir / "cache";
  const pid_t child = ::fork();
  if (child == 0) {
    ::setenv("COHESIM_CACHE_DIR", cache.c_str(), 1);
    ::execl(COHESIM_BINARY, "cohesim", "run", c.c_str(), "--quiet", "--out", out.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  const auto asked = std::chrono::steady_clock::now();
  ::kill(child, SIGTERM);
  int status = 0;
  ::waitpid(child, &status, 0);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - asked).count();
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_LT(took, 10.0);
  EXPECT_FALSE(fs::exists(out));
  size_t cached = 0;
  if (fs::exists(cache))
    for (const auto& e : fs::recursive_directory_iterator(cache)) cached += e.is_regular_file();
  EXPECT_EQ(cached, 0u);
}

TEST(Cli, LiquidInputErrorsAreNamed) {
  Scratch s("liquid");
  const std::string out = " --out " + (s.dir / "run").string();
  // A CFD step beyond the diffusion limit of the liquid, cells smaller than a particle, a coupling interval
  // that is not a whole number of DEM steps, an unknown drag closure.
  expect_one_line_error(run_cli("run " + s.write("a.toml", "[time]\ncfd_dt = 0.5\n") + out), "diffusion limit");
  expect_one_line_error(run_cli("run " + s.write("b.toml", "[grid]\ncells = [200, 200, 400]\n") + out),
                        "smaller than a particle diameter");
  expect_one_line_error(run_cli("run " + s.write("c.toml", "[time]\ncfd_dt = 5.2e-5\n") + out),
                        "not a whole number of DEM steps");
  expect_one_line_error(run_cli("run " + s.write("d.toml", "[coupling]\ndrag = \"ergun\"\n") + out),
                        "unknown drag model");
  EXPECT_FALSE(fs::exists(s.dir / "run"));
}

TEST(Cli, BlowUpAndVoidFractionFloorStopTheRunNamingWhere) {
  Scratch s("blowup");
  // A stiff pair overlapping by a fifth of its radius (within what a particle file may start from): the
  // contact throws it apart at 22 m/s. The run stops naming the particle and the step, with a non-zero exit,
  // what was written kept and the summary saying why.
  s.write("stiff.csv", kStiffPair);
  const std::string c = s.write(
      "stiff.toml", "[particles]\ninit = \"stiff.csv\"\n[grid]\ncells = [30, 30, 100]\n" + std::string(kStiffPairKeys));
  Result r = run_cli("run " + c + " --quiet --out " + (s.dir / "run").string());
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("particle blow-up: particle 0 "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("at step 2500 "), std::string::npos) << r.output;  // the first coupling interval
  auto summary = nlohmann::json::parse(cohesim::read_file((s.dir / "run" / "summary.json").string()));
  EXPECT_NE(summary["status"].get<std::string>().find("failed"), std::string::npos);
  EXPECT_TRUE(fs::exists(s.dir / "run" / "metrics.csv"));
  // The packed blob against a floor no packing can meet: stopped at the first coupling step, naming the cell.
  const std::string floor = s.write("floor.toml", kSmallCase);
  r = run_cli("run " + floor +
              " --set fluid.enabled=true --set fluid.min_void_fraction=0.9 --set 'grid.cells=[30,30,100]'" +
              " --quiet --out " + (s.dir / "floor").string());
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("void fraction"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("in cell ("), std::string::npos) << r.output;
}

TEST(Cli, BlowUpWithoutTheLiquidStopsTheRunToo) {
  // The DEM-only run has the coupled run's health check, every 100 steps: it once ran on with NaN metrics
  // or particles thrown at 22 m/s to "completed", exit 0.
  Scratch s("blowup-dem");
  s.write("stiff.csv", kStiffPair);
  const std::string c = s.write(
      "stiff.toml", "[particles]\ninit = \"stiff.csv\"\n[fluid]\nenabled = false\n" + std::string(kStiffPairKeys));
  const Result r = run_cli("run " + c + " --quiet --out " + (s.dir / "run").string());
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("particle blow-up: particle 0 "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("at step 100 "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("the limit is 10 m/s"), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  const auto summary = nlohmann::json::parse(cohesim::read_file((s.dir / "run" / "summary.json").string()));
  EXPECT_EQ(summary["status"].get<std::string>().rfind("failed: particle blow-up: particle 0 ", 0), 0u)
      << summary["status"];
}

TEST(Cli, DeepOverlapsInAParticleFileAreRefused) {
  // Coincident particles (NaN from the first step) and particles 0.01 mm apart (thrown apart at 3.5 m/s).
  Scratch s("overlap");
  const std::string out = " --out " + (s.dir / "run").string();
  s.write("same.csv", "x_m,y_m,z_m,radius_m\n0.03,0.03,0.1,0.000265\n0.02,0.02,0.1,0.000265\n0.03,0.03,0.1,0.000265\n");
  s.write("near.csv", "x_m,y_m,z_m,radius_m\n0.03,0.03,0.1,0.000265\n0.03,0.03,0.10001,0.000265\n");
  for (const bool liquid : {false, true}) {
    const std::string keys = std::string("[fluid]\nenabled = ") + (liquid ? "true" : "false") + "\n";
    expect_one_line_error(run_cli("run " + s.write("a.toml", "[particles]\ninit = \"same.csv\"\n" + keys) + out),
                          "particles 0 and 2 overlap by 0.00053 m, 200% of the smaller radius (at most 25%");
    const Result r = run_cli("run " + s.write("b.toml", "[particles]\ninit = \"near.csv\"\n" + keys) + out);
    expect_one_line_error(r, "particles 0 and 1 overlap by 0.00052 m");
    EXPECT_EQ(r.status, 2);
  }
  expect_one_line_error(
      run_cli("liggghts " + s.write("c.toml", "") + " --particles " + (s.dir / "near.csv").string() + out),
      "particles 0 and 1 overlap");
  EXPECT_FALSE(fs::exists(s.dir / "run"));
}

TEST(Cli, CountsFromUserValuesAreBoundedBeforeAnythingIsWritten) {
  Scratch s("bounds");
  const std::string c = s.write("small.toml", kSmallCase);
  const std::string out = " --quiet --out " + (s.dir / "run").string();
  // 1e300 s once overflowed the step count: 0 steps, "completed", exit 0.
  const std::pair<const char*, const char*> cases[] = {
      {"run.duration=1e300", "key 'run.duration' = 1e+300 s spans 2e+305 DEM steps"},
      {"output.metrics_every=1e300", "key 'output.metrics_every'"},
      {"output.snapshot_every=1e300", "key 'output.snapshot_every'"},
      {"output.checkpoint_every=1e300", "key 'output.checkpoint_every'"},
      {"output.slice_every=1e300", "key 'output.slice_every'"},
      {"output.field_every=1e300", "key 'output.field_every'"},
      {"run.duration=1e-7", "key 'run.duration' = 1e-07: must be at least one DEM step"},
      {"particles.count=10000000000", "key 'particles.count' = 1e+10: at most 4294967295"},
      {"grid.cells=[100000,100000,100000]", "key 'grid.cells' = 1e+15: cells in all"},
      {"run.threads=100000", "key 'run.threads' = 100000: must be from 0"},
      {"run.threads=-1", "key 'run.threads'"},
  };
  for (const auto& [set, needle] : cases) {
    const Result r = run_cli("run " + c + " --set '" + set + "'" + out);
    expect_one_line_error(r, needle);
    EXPECT_EQ(r.status, 2) << set;
  }
  const Result r =
      run_cli("run " + c + " --set fluid.enabled=true --set 'grid.cells=[20,20,60]' --set time.cfd_dt=1e300" + out);
  expect_one_line_error(r, "key 'time.cfd_dt' = 1e+300 s spans 2e+305 DEM steps");
  EXPECT_FALSE(fs::exists(s.dir / "run"));
}

TEST(Cli, ThreadCountsAndEnsembleSizesAreBounded) {
  // 100000 threads once crashed in libgomp, 20000 took minutes to start.
  Scratch s("threads");
  const std::string c = s.write("tiny.toml", cohesim::test::kTinyLiquidToml);
  const std::string table = s.write("t.csv", "time_s,velocity_m_s\n0.1,0.03\n");
  const std::string where = " --cache " + (s.dir / "cache").string() + " --out " + (s.dir / "out").string();
  for (const char* command : {"calibrate", "diagnose"})
    for (const char* option : {"--threads", "--workers"}) {
      const Result r =
          run_cli(std::string(command) + " " + c + " --against " + table + " " + option + " 100000" + where);
      expect_one_line_error(r, std::string(option) + " = 100000: must be from 0 (all cores) to ");
      EXPECT_EQ(r.status, 2) << command << " " << option;
    }
  expect_one_line_error(run_cli("liggghts " + c + " --set run.threads=100000 --out " + (s.dir / "out").string()),
                        "key 'run.threads' = 100000");
  // The ensembles' other counts: the k grid's points and the seeds.
  for (const char* command : {"calibrate", "diagnose"}) {
    const std::string run = std::string(command) + " " + c + " --against " + table;
    expect_one_line_error(run_cli(run + " --k 0:1e300:1" + where), "--k '0:1e300:1': 1e+300 points, at most 1000");
    expect_one_line_error(run_cli(run + " --seeds 100000" + where), "--seeds must be at most 1000");
  }
  EXPECT_FALSE(fs::exists(s.dir / "cache"));
  EXPECT_FALSE(fs::exists(s.dir / "out"));
}

TEST(Cli, ADirectoryIsNotACaseFile) {
  // A directory read as an empty case, i.e. the full paper case, exit 0.
  Scratch s("dir-case");
  fs::create_directories(s.dir / "folder.toml");
  const std::string dir = (s.dir / "folder.toml").string(), out = " --out " + (s.dir / "out").string();
  const std::string table = s.write("t.csv", "time_s,velocity_m_s\n0.1,0.03\n");
  for (const std::string& args :
       {"run " + dir + out, "liggghts " + dir + out, "calibrate " + dir + " --against " + table + out,
        "diagnose " + dir + " --against " + table + out}) {
    const Result r = run_cli(args);
    expect_one_line_error(r, "folder.toml: is a directory, not a case file");
    EXPECT_EQ(r.status, 2) << args;
  }
  EXPECT_FALSE(fs::exists(s.dir / "out"));
}

TEST(Cli, CaseNamesStayInsideRuns) {
  // The default run directory is runs/<name>-<time>: a name with ../ put it outside runs/.
  Scratch s("names");
  fs::create_directories(s.dir / "work");
  const std::string c = s.write("small.toml", kSmallCase);
  for (const char* name : {"../escaped", "a/b", "..", ".", "", "tab\\there"}) {
    const Result r = cohesim::test::run_command(
        "cd " + (s.dir / "work").string() + " && " + COHESIM_BINARY + " run " +
        s.write("named.toml", "name = \"" + std::string(name) + "\"\n" + kSmallCase) + " --quiet");
    expect_one_line_error(r, "key 'name'");
    EXPECT_EQ(r.status, 2) << name;
  }
  expect_one_line_error(run_cli("run " + c + " --set name=../../x --quiet"), "key 'name' = \"../../x\"");
  EXPECT_TRUE(fs::is_empty(s.dir / "work"));
  for (const auto& entry : fs::directory_iterator(s.dir))
    EXPECT_NE(entry.path().filename().string().rfind("escaped", 0), 0u);
}

TEST(Cli, ACaseTooBigForTheMemoryIsRefusedBeforeWriting) {
  // 1000 x 1000 x 2000 liquid cells need about 1 TB: refused with the estimate, exit 2, no run directory
  // (it once died of a bare std::bad_alloc, leaving a half-made one).
  Scratch s("memory");
  std::ifstream meminfo("/proc/meminfo");
  double available_kb = 0;
  for (std::string key; meminfo >> key;)
    if (key == "MemAvailable:") meminfo >> available_kb;
  if (available_kb > 0.8e9) GTEST_SKIP() << "this machine has the memory for the case";
  const std::string c = s.write("big.toml", "domain.size = [1.0, 1.0, 2.0]\ngrid.cells = [1000, 1000, 2000]\n");
  const Result r = run_cli("run " + c + " --quiet --out " + (s.dir / "run").string());
  expect_one_line_error(r, "the case needs about ");
  EXPECT_NE(r.output.find(" GB of memory (6000 particles, 1000 x 1000 x 2000 liquid cells), more than the "),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("available: lower grid.cells or particles.count"), std::string::npos) << r.output;
  EXPECT_EQ(r.status, 2);
  EXPECT_FALSE(fs::exists(s.dir / "run"));
}

TEST(Cli, MessagesSayWhatIsWrong) {
  Scratch s("messages");
  const std::string c = s.write("small.toml", kSmallCase);
  // --resume: which file is missing.
  fs::create_directories(s.dir / "notes");
  expect_one_line_error(run_cli("run " + c + " --resume --out " + (s.dir / "notes").string()),
                        "has no case.toml: not a cohesim run directory");
  s.write("notes/case.toml", kSmallCase);
  expect_one_line_error(run_cli("run " + c + " --resume --out " + (s.dir / "notes").string()),
                        "has no checkpoint.bin to continue from");
  // A packing that fails under extreme gravity: the contacts are too soft for it, not too many particles.
  Result r = run_cli("run " + c + " --set 'gravity=[0,0,-1000]' --quiet --out " + (s.dir / "run").string());
  expect_one_line_error(r, "blob preparation: the largest overlap of the packed bed");
  EXPECT_NE(r.output.find("are too soft for the 1000 m/s^2 the blob settles under"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("lower particles.count"), std::string::npos) << r.output;
  EXPECT_EQ(r.status, 2);
  // A count beyond 64 bits: out of range, not "not a string".
  r = run_cli("run " + c + " --set particles.count=1e20 --out " + (s.dir / "run").string());
  expect_one_line_error(r, "'particles.count' must be an integer (at most 9223372036854775807), not 1e+20");
  r = run_cli("run " + c + " --set particles.count=100000000000000000000 --out " + (s.dir / "run").string());
  expect_one_line_error(r, "'100000000000000000000' is not a number TOML can hold");
  EXPECT_EQ(r.output.find("string"), std::string::npos) << r.output;
  // An --out that cannot be made is bad input (exit 2), found before the blob is prepared.
  s.write("file", "x");
  for (const std::string& out : {std::string("/proc/cohesim-x"), (s.dir / "file" / "run").string()}) {
    r = run_cli("run " + c + " --quiet --out " + out);
    expect_one_line_error(r, "run directory '" + out + "' cannot be created");
    EXPECT_EQ(r.status, 2) << out;
    r = run_cli("liggghts " + c + " --out " + out);
    expect_one_line_error(r, out + ": cannot create the folder");
    EXPECT_EQ(r.status, 2) << out;
  }
  EXPECT_FALSE(fs::exists(s.dir / "run"));
}

TEST(Cli, RenderWritesFramesAndRefusesBadInput) {
  Scratch s("render");
  const std::string c = s.write("small.toml", kSmallCase);
  const fs::path run = s.dir / "run", frames = s.dir / "frames";
  ASSERT_EQ(
      run_cli("run " + c + " --set run.duration=0.004 --set output.snapshot_every=0.002 --quiet --out " + run.string())
          .status,
      0);
  const auto r =
      run_cli("render " + run.string() + " --views front,top,3d --plain --size 64x48 --out " + frames.string());
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* f : {"front_000000.png", "top_000001.png", "3d_000002.png"})
    EXPECT_TRUE(fs::is_regular_file(frames / f)) << f;
  EXPECT_FALSE(fs::exists(frames / "front_000003.png"));  // three snapshots: t = 0, 0.002, 0.004 s
  // The video: one frame per 1/fps of simulated time (0.004 s at 500 fps: 3 frames); plain, two views side by
  // side at --size each; by default a 1920x1080 figure of the views.
  const fs::path mp4 = s.dir / "v.mp4";
  ASSERT_EQ(run_cli("render " + run.string() + " --views front,top --plain --size 64x48 --fps 500 --video " +
                    mp4.string() + " --out " + frames.string())
                .status,
            0);
  const cohesim::video::FootageInfo info = cohesim::video::Footage(mp4.string()).info();
  EXPECT_EQ(info.frames, 3);
  EXPECT_EQ(info.width, 128);
  EXPECT_EQ(info.height, 48);
  const fs::path figure = s.dir / "figure.mp4";
  ASSERT_EQ(run_cli("render " + run.string() + " --views front,top --fps 500 --video " + figure.string() + " --out " +
                    (s.dir / "figure-frames").string())
                .status,
            0);
  const cohesim::video::FootageInfo fi = cohesim::video::Footage(figure.string()).info();
  EXPECT_EQ(fi.frames, 3);
  EXPECT_EQ(fi.width, 1920);
  EXPECT_EQ(fi.height, 1080);
  expect_one_line_error(run_cli("render " + run.string() + " --views front,top,3d --size 64x48"), "too small");
  expect_one_line_error(run_cli("render " + run.string() + " --layout diagonal"), "--layout must be grid or row");
  expect_one_line_error(
      run_cli("render " + run.string() + " --plain --size 63x48 --video " + (s.dir / "odd.mp4").string()),
      "must be positive and even");
  EXPECT_FALSE(fs::exists(s.dir / "odd.mp4"));
  expect_one_line_error(run_cli("render " + run.string() + " --video " + (s.dir / "v.avi").string()),
                        "must end in .mp4");
  // Rendering while running: the live state every 1/fps of simulated time, nothing stored in between.
  const fs::path live = s.dir / "live";
  ASSERT_EQ(run_cli("run " + c +
                    " --set run.duration=0.004 --quiet --render --render-views front,slice --render-size 64x48 "
                    "--render-fps 500 --out " +
                    live.string())
                .status,
            0);
  const cohesim::video::FootageInfo li = cohesim::video::Footage((live / "render.mp4").string()).info();
  EXPECT_EQ(li.frames, 3);
  EXPECT_EQ(li.width, 128);
  expect_one_line_error(run_cli("run " + c + " --render --render-views side --out " + (s.dir / "live2").string()),
                        "unknown view 'side'");
  EXPECT_FALSE(fs::exists(s.dir / "live2"));
  expect_one_line_error(run_cli("render " + (s.dir / "missing").string()), "does not exist");
  // Incomplete: a listed snapshot gone; no half-written video left behind.
  fs::remove(run / "snapshots" / "particles_000002.vtu");
  expect_one_line_error(
      run_cli("render " + run.string() + " --video " + (s.dir / "broken.mp4").string() + " --fps 500"),
      "is missing: the run directory is incomplete");
  EXPECT_FALSE(fs::exists(s.dir / "broken.mp4"));
  EXPECT_FALSE(fs::exists(s.dir / "broken.mp4.part.mp4"));
  // From a newer cohesim.
  const std::string summary = cohesim::read_file((run / "summary.json").string());
  std::string newer = summary;
  newer.replace(newer.find("\"cohesim_version\": \"") + 20, 5, "9.0.0");
  { std::ofstream(run / "summary.json") << newer; }
  expect_one_line_error(run_cli("render " + run.string()), "newer than this");
  { std::ofstream(run / "summary.json") << summary; }
  expect_one_line_error(run_cli("render " + s.dir.string()), "not a run directory");
  expect_one_line_error(run_cli("render " + run.string() + " --views front,side"), "unknown view 'side'");
  expect_one_line_error(run_cli("render " + run.string() + " --size 0x100"), "--size 0x100");
  expect_one_line_error(run_cli("render " + run.string() + " --out /proc/cohesim-frames"),
                        "cannot create the output folder");
  expect_one_line_error(run_cli("render " + run.string() + " --size 100000x100"), "exceeds");
}

TEST(Cli, MeasureReadsABlobFallingAtAKnownSpeed) {
  // A dark disc on a bright, slightly noisy backlight: still for 10 frames, then falling at 0.05 m/s
  // (0.1 mm a pixel at 25 fps: 20 px a frame). The sidecar calibration is found next to the clip.
  Scratch s("measure");
  const int w = 320, h = 720, still = 10, n = 30;
  const double px = 1e-4, fps = 25.0, v = 0.05, surface = 30;
  const fs::path clip = s.dir / "drop.mp4";
  {
    cohesim::video::VideoWriter out(clip.string(), w, h, fps);
    for (int f = 0; f < n; ++f) {
      std::vector<uint8_t> rgb(size_t(w) * size_t(h) * 3);
      const double cy = 100 + (f < still ? 0.0 : v / fps / px * (f - still));
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          const bool in = (x + 0.5 - 160) * (x + 0.5 - 160) + (y + 0.5 - cy) * (y + 0.5 - cy) < 30 * 30;
          const uint8_t g = uint8_t(in ? 40 : 200 + (x * 7 + y * 13 + f) % 5);
          for (int c = 0; c < 3; ++c) rgb[(size_t(y) * size_t(w) + size_t(x)) * 3 + size_t(c)] = g;
        }
      out.write(rgb.data());
    }
    out.finish();
  }
  s.write("drop.calib.toml", "mm_per_px = 0.1\nsurface_row = 30\n");
  const fs::path csv = s.dir / "m.csv";
  const auto r = run_cli("measure " + clip.string() + " --out " + csv.string());
  ASSERT_EQ(r.status, 0) << r.output;
  std::istringstream in(cohesim::read_file(csv.string()));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("time_s,front_depth_m,", 0), 0u) << line;
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream cells(line);
    for (std::string c; std::getline(cells, c, ',');) row.push_back(c.empty() ? NAN : std::stod(c));
    rows.push_back(row);
  }
  ASSERT_EQ(int(rows.size()), n);
  // The width profile of the first frame: widest (the diameter, 60 px) at the disc's middle row (depth 70 px).
  std::istringstream prof(cohesim::read_file((s.dir / "m.width_profile.csv").string()));
  std::getline(prof, line);
  std::vector<std::pair<double, double>> first;  // (depth, width) of the first frame
  while (std::getline(prof, line)) {
    double t = 0, d = 0, wd = 0;
    if (std::sscanf(line.c_str(), "%lf,%lf,%lf", &t, &d, &wd) == 3 && std::fabs(t - rows[0][0]) < 1e-6)
      first.push_back({d, wd});
  }
  ASSERT_NEAR(double(first.size()), 60.0, 2.0);  // one row per pixel of the disc's height
  double widest = 0, sum = 0, count = 0;
  for (const auto& [d, wd] : first) widest = std::max(widest, wd);
  for (const auto& [d, wd] : first)
    if (wd >= widest - 1.5 * px) sum += d, ++count;  // the rows of the widest chords, about the middle
  EXPECT_NEAR(widest, 60 * px, 1.5 * px);
  EXPECT_NEAR(sum / count, (100 - surface) * px, 1.0 * px);
  // Released between the last still frame and the first moving one: time 0 at frame 9 or 10.
  EXPECT_NEAR(rows[size_t(still)][0], 0.0, 1.01 / fps);
  EXPECT_NEAR(rows[0][1], (130 - surface) * px, 1.5 * px);  // front depth of the still disc
  for (int f = still + 6; f < n; ++f) {
    EXPECT_NEAR(rows[size_t(f)][6], v, 1.5 * px * fps / 5) << f;  // s/t over 5 frames
    EXPECT_NEAR(rows[size_t(f)][7], 60 * px, 1.5 * px) << f;      // width
  }
  expect_one_line_error(run_cli("measure " + (s.dir / "none.mp4").string() + " --mm-per-px 0.1 --surface-row 3"),
                        "no such file");
  s.write("bare.mp4", "");
  expect_one_line_error(run_cli("measure " + (s.dir / "bare.mp4").string() + " --mm-per-px 0.1 --surface-row 3"),
                        "empty file");
  fs::copy(clip, s.dir / "raw.mp4");
  expect_one_line_error(run_cli("measure " + (s.dir / "raw.mp4").string()), "no calibration");
  s.write("raw.calib.toml", "mm_per_px = -1\nsurface_row = 3\n");
  expect_one_line_error(run_cli("measure " + (s.dir / "raw.mp4").string()), "give the scale");
  EXPECT_FALSE(fs::exists(s.dir / "raw.metrics.csv"));  // nothing written
  // The same scale from two points 30 mm apart, or from the tank's width: the same metrics.
  s.write("raw.calib.toml",
          "scale_points = [[10.0, 50.0], [10.0, 350.0]]\nscale_distance_mm = 30.0\nsurface_row = 30\n");
  ASSERT_EQ(run_cli("measure " + (s.dir / "raw.mp4").string() + " --out " + (s.dir / "p.csv").string()).status, 0);
  EXPECT_EQ(cohesim::read_file((s.dir / "p.csv").string()), cohesim::read_file(csv.string()));
  s.write("raw.calib.toml",
          "camera = \"perspective\"\ndistance_mm = 3000\nfocal_length_px = 30000\nsurface_row = 30\n");
  ASSERT_EQ(run_cli("measure " + (s.dir / "raw.mp4").string() + " --out " + (s.dir / "l.csv").string()).status, 0);
  EXPECT_EQ(cohesim::read_file((s.dir / "l.csv").string()),
            cohesim::read_file(csv.string()));  // 0.1 mm a pixel on the mid-plane
  s.write("raw.calib.toml", "camera = \"perspective\"\nsurface_row = 30\n");
  expect_one_line_error(run_cli("measure " + (s.dir / "raw.mp4").string()),
                        "needs 'distance_mm' > 0 and 'focal_length_px' > 0");
  s.write("raw.calib.toml", "tank_width_px = 600\nsurface_row = 30\n");
  ASSERT_EQ(run_cli("measure " + (s.dir / "raw.mp4").string() + " --out " + (s.dir / "t.csv").string()).status, 0);
  EXPECT_EQ(cohesim::read_file((s.dir / "t.csv").string()), cohesim::read_file(csv.string()));
}

TEST(Cli, CompareReadsTheTableAsItWasMeasured) {
  // A front falling at exactly 0.05 m/s, a centroid at 0.03 m/s; tables of each quantity.
  Scratch s("compare");
  const fs::path run = s.dir / "run";
  fs::create_directories(run);
  std::string metrics = "time_s,centroid_z_m,centroid_vz_m_s,front_z_m\n";
  for (int i = 0; i <= 100; ++i) {
    const double t = 0.01 * i;
    metrics +=
        std::to_string(t) + "," + std::to_string(0.19 - 0.03 * t) + ",-0.03," + std::to_string(0.18 - 0.05 * t) + "\n";
  }
  s.write("run/metrics.csv", metrics);
  const std::string front =
      s.write("front.csv", "# quantity: front_interval\ntime_s,velocity_m_s\n0.2,0.04\n0.4,0.05\n0.6,0.06\n");
  const auto r = run_cli("compare " + run.string() + " --table " + front + " --out " + (s.dir / "out").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const auto j = nlohmann::json::parse(cohesim::read_file((s.dir / "out" / "summary.json").string()));
  EXPECT_NEAR(j["mean_abs_difference_m_s"].get<double>(), 0.02 / 3, 1e-6);
  EXPECT_NEAR(j["rms_difference_m_s"].get<double>(), std::sqrt(2e-4 / 3), 1e-6);
  const std::string centroid = s.write("centroid.csv", "# quantity: centroid\ntime_s,velocity_m_s\n0.5,0.03\n");
  ASSERT_EQ(run_cli("compare " + run.string() + " --table " + centroid + " --out " + (s.dir / "c").string()).status, 0);
  EXPECT_NEAR(nlohmann::json::parse(cohesim::read_file((s.dir / "c" / "summary.json").string()))["rms_difference_m_s"]
                  .get<double>(),
              0.0, 1e-9);
  expect_one_line_error(
      run_cli("compare " + run.string() + " --table " + s.write("bad.csv", "time_s,velocity_m_s\n0.2\n")),
      "bad.csv:2:");
  expect_one_line_error(
      run_cli("compare " + run.string() + " --table " + s.write("late.csv", "time_s,velocity_m_s\n2.0,0.05\n")),
      "late.csv:2: t = 2 s lies beyond the run's end");
  expect_one_line_error(run_cli("compare " + (s.dir / "nope").string() + " --table " + front), "does not exist");
}

TEST(Cli, CompareWithFootageMeasuresBothTheSameWay) {
  // Footage made from a run through a calibrated camera compares with that run at zero difference; a
  // calibration that puts the surface 10 rows lower makes every footage front exactly 10 px shallower.
  Scratch s("footage");
  const std::string c = s.write("small.toml", kSmallCase);
  const fs::path run = s.dir / "run";
  ASSERT_EQ(
      run_cli("run " + c + " --set run.duration=0.04 --set output.snapshot_every=0.002 --quiet --out " + run.string())
          .status,
      0);
  s.write("make.calib.toml", "mm_per_px = 0.05\nsurface_row = 20\nrelease_time = 0\n");
  const fs::path clip = s.dir / "clip.mp4";
  ASSERT_EQ(
      run_cli("render " + run.string() + " --views front --size 400x600 --plain --fps 500 --calib " +
              (s.dir / "make.calib.toml").string() + " --video " + clip.string() + " --out " + (s.dir / "f").string())
          .status,
      0);
  // (The blob barely moves in 0.04 s: no background from the clip's median; the grey level alone.)
  s.write("clip.calib.toml",
          "mm_per_px = 0.05\nsurface_row = 20\nrelease_time = 0\nopen_px = 0\nmin_fragment_px = 2\nbackground = "
          "\"none\"\n");
  const auto same =
      run_cli("compare " + run.string() + " --footage " + clip.string() + " --out " + (s.dir / "same").string());
  ASSERT_EQ(same.status, 0) << same.output;
  auto j = nlohmann::json::parse(cohesim::read_file((s.dir / "same" / "summary.json").string()));
  EXPECT_GT(j["frames"].get<int>(), 15);
  EXPECT_LE(j["front_depth_m"]["overall"]["mean_abs"].get<double>(), 0.05e-3);  // within 1 px
  EXPECT_LE(j["width_m"]["overall"]["mean_relative"].get<double>(), 0.02);
  EXPECT_TRUE(fs::is_regular_file(s.dir / "same" / "compare.mp4"));
  s.write("clip.calib.toml",
          "mm_per_px = 0.05\nsurface_row = 30\nrelease_time = 0\nopen_px = 0\nmin_fragment_px = 2\nbackground = "
          "\"none\"\n");
  ASSERT_EQ(run_cli("compare " + run.string() + " --footage " + clip.string() + " --out " + (s.dir / "shift").string())
                .status,
            0);
  j = nlohmann::json::parse(cohesim::read_file((s.dir / "shift" / "summary.json").string()));
  EXPECT_NEAR(j["front_depth_m"]["overall"]["mean_abs"].get<double>(), 10 * 0.05e-3, 0.05e-3);
  // A synthetic experiment from the run: a lead-in, the clip, its sidecar calibration and, apart, the truth.
  const fs::path synth = s.dir / "synth" / "exp.mp4";
  fs::create_directories(synth.parent_path());
  ASSERT_EQ(run_cli("synth " + run.string() + " --calib " + (s.dir / "make.calib.toml").string() +
                    " --size 320x480 --fps 500 "
                    "--lead-in 0.01 --out " +
                    synth.string())
                .status,
            0);
  EXPECT_EQ(cohesim::video::Footage(synth.string()).info().frames,
            5 + 21);  // 0.01 s of lead-in, 0.04 s of run at 500 fps
  EXPECT_TRUE(fs::is_regular_file(s.dir / "synth" / "exp.calib.toml"));
  EXPECT_EQ(cohesim::app::read_calibration((s.dir / "synth" / "exp.calib.toml").string()).blur_px,
            1.0);  // the lens, --blur's default
  EXPECT_NE(cohesim::read_file((s.dir / "synth" / "exp.truth.toml").string()).find("release_time = 0.01"),
            std::string::npos);
  expect_one_line_error(run_cli("compare " + run.string() + " --footage " + clip.string() + " --table x.csv"),
                        "give one of");
  expect_one_line_error(run_cli("compare " + run.string() + " --footage " + (s.dir / "nope.mp4").string() +
                                " --calib " + (s.dir / "clip.calib.toml").string()),
                        "no such file");
}

namespace {

cohesim::video::Frame read_png(const fs::path& png) {
  cohesim::video::Frame f;
  EXPECT_TRUE(cohesim::video::read_png(png.string(), f.width, f.height, f.rgb)) << png;
  return f;
}

double mean_grey(const cohesim::video::Frame& f, int x0, int y0, int x1, int y1) {
  double sum = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const uint8_t* p = &f.rgb[(size_t(y) * size_t(f.width) + size_t(x)) * 3];
      sum += (p[0] + p[1] + p[2]) / 3.0;
    }
  return sum / double((x1 - x0) * (y1 - y0));
}

// The fraction of pixels of [x0, x1) x [y0, y1) that differ between two frames.
double changed_fraction(const cohesim::video::Frame& a, const cohesim::video::Frame& b, int x0, int y0, int x1,
                        int y1) {
  size_t changed = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const size_t i = (size_t(y) * size_t(a.width) + size_t(x)) * 3;
      if (std::abs(a.rgb[i] - b.rgb[i]) + std::abs(a.rgb[i + 1] - b.rgb[i + 1]) +
              std::abs(a.rgb[i + 2] - b.rgb[i + 2]) >
          12)
        ++changed;
    }
  return double(changed) / double((x1 - x0) * (y1 - y0));
}

}  // namespace

TEST(Cli, FootageCutShortOrAStillImageIsRefusedByEveryCommand) {
  // Every command that reads a clip reads it to the length its container states; a still image is no clip.
  Scratch s("footage-cut");
  write_drop_clip(s.dir / "drop.mp4", 160, 240, 30);
  write_cut_clip(s.dir / "drop.mp4", s.dir / "cut.mp4");
  const std::string calib = "mm_per_px = 0.1\nsurface_row = 10\n";
  s.write("drop.calib.toml", calib), s.write("cut.calib.toml", calib), s.write("still.calib.toml", calib);
  cohesim::video::write_png((s.dir / "still.mp4").string(), 64, 48, std::vector<uint8_t>(64 * 48 * 3, 200).data());
  const Result whole = run_cli("measure " + (s.dir / "drop.mp4").string());
  ASSERT_EQ(whole.status, 0) << whole.output;
  EXPECT_NE(whole.output.find("30 frames"), std::string::npos) << whole.output;
  const std::string cut = (s.dir / "cut.mp4").string(), still = (s.dir / "still.mp4").string();
  const std::string cut_error = cut + ": its frames end after",
                    still_error = still + ": a still image (png), not a video clip";
  expect_bad_input(run_cli("measure " + cut), cut_error);
  expect_bad_input(run_cli("measure " + cut), "of the 30 its container states");
  expect_bad_input(run_cli("measure " + still), still_error);
  EXPECT_FALSE(fs::exists(s.dir / "cut.metrics.csv"));
  EXPECT_FALSE(fs::exists(s.dir / "still.metrics.csv"));
  const std::string run = fake_run(s).string(), small = s.write("small.toml", kSmallCase);
  for (const std::string& clip : {cut, still}) {
    const std::string error = clip == cut ? cut_error : still_error;
    expect_bad_input(run_cli("compare " + run + " --footage " + clip + " --out " + (s.dir / "cmp").string()), error);
    expect_bad_input(run_cli("calibrate " + small + " --against " + clip + " --out " + (s.dir / "cal").string() +
                             " --cache " + (s.dir / "cache").string()),
                     error);
    expect_bad_input(run_cli("diagnose " + small + " --against " + clip + " --out " + (s.dir / "dia").string() +
                             " --cache " + (s.dir / "cache").string()),
                     error);
  }
  for (const char* out : {"cmp", "cal", "dia", "cache"}) EXPECT_FALSE(fs::exists(s.dir / out)) << out;
}

TEST(Cli, CalibrationValuesAreCheckedAgainstTheClip) {
  // A 160 x 240 clip of 30 frames (1.2 s at 25 fps): every value of its sidecar and of the command line
  // bounded by it, each refused by its key and file or its option.
  Scratch s("calib-bounds");
  const fs::path clip = s.dir / "drop.mp4";
  write_drop_clip(clip, 160, 240, 30);
  const std::string sidecar = (s.dir / "drop.calib.toml").string(), out = " --out " + (s.dir / "m.csv").string();
  s.write("drop.calib.toml", "mm_per_px = 0.1\nsurface_row = 10\n");
  ASSERT_EQ(run_cli("measure " + clip.string() + out).status, 0);
  fs::remove(s.dir / "m.csv");
  const std::pair<const char*, const char*> bad[] = {
      {"mm_per_px = inf\nsurface_row = 10\n", "'mm_per_px' = inf is not a finite number"},
      {"mm_per_px = 1e300\nsurface_row = 10\n", "'mm_per_px' gives 1e+300 mm a pixel"},
      {"mm_per_px = 1e-6\nsurface_row = 10\n", "'mm_per_px' = 1e-06 makes "},
      {"mm_per_px = 100\nsurface_row = 10\n", "24 m across (a plausible field of view: 1 mm to 10 m)"},
      {"mm_per_px = 0.1\nsurface_row = nan\n", "'surface_row' = nan is not a finite number"},
      {"mm_per_px = 0.1\nsurface_row = 1e9\n", "'surface_row' = 1e+09 must be an image row"},
      {"mm_per_px = 0.1\nsurface_row = -1e9\n", "'surface_row' = -1e+09 must be an image row"},
      {"mm_per_px = 0.1\nsurface_row = 241\n", "'surface_row' = 241 is off "},
      {"mm_per_px = 0.1\nsurface_row = 10\nroi = [100, 0, 100, 50]\n", "'roi' = [100, 0, 100, 50] reaches outside "},
      {"mm_per_px = 0.1\nsurface_row = 10\nroi = [0, 200, 50, 50]\n", "'roi' = [0, 200, 50, 50] reaches outside "},
      {"mm_per_px = 0.1\nsurface_row = 10\nroi = [0, 0, 0, 50]\n", "'roi' w = 0 must be in [1, 65536]"},
      {"mm_per_px = 0.1\nsurface_row = 10\nroi = [-1, 0, 10, 50]\n", "'roi' x = -1 must be in [0, 65536]"},
      {"mm_per_px = 0.1\nsurface_row = 10\nrelease_time = 1e9\n", "'release_time' = 1e+09 s is past the end of "},
      {"mm_per_px = 0.1\nsurface_row = 10\nrelease_time = 1.3\n", "'release_time' = 1.3 s is past the end of "},
      {"mm_per_px = 0.1\nsurface_row = 10\nrelease_time = nan\n", "'release_time' = nan is not a finite number"},
      {"mm_per_px = 0.1\nsurface_row = 10\nopen_px = 100000\n", "'open_px' = 100000 must be in [0, 65536]"},
      {"mm_per_px = 0.1\nsurface_row = 10\nopen_px = 160\n", "'open_px' = 160 is not below the smaller side of "},
      {"mm_per_px = 0.1\nsurface_row = 10\nroi = [0, 0, 20, 20]\nopen_px = 20\n", "the roi (20 x 20 px)"},
      {"mm_per_px = 0.1\nsurface_row = 10\nmin_fragment_px = 40000\n",
       "'min_fragment_px' = 40000 exceeds the area of "},
      {"mm_per_px = 0.1\nsurface_row = 10\nthreshold = \"high\"\n", "'threshold' must be a number"},
      {"mm_per_px = 0.1\nsurface_row = 10\nthreshold = 256\n", "'threshold' = 256 must be in [0, 255]"},
      {"mm_per_px = 0.1\nsurface_row = 10\nblur_px = inf\n", "'blur_px' = inf is not a finite number"},
      {"mm_per_px = 0.1\nsurface_row = 10\npolarity = 1\n", "'polarity' must be a string"},
      {"tank_width_px = 1e-300\nsurface_row = 10\n", "'tank_width_px' gives 6e+301 mm a pixel"},
      {"scale_points = [[0, 0], [inf, 0]]\nscale_distance_mm = 5\nsurface_row = 10\n",
       "'scale_points' = inf is not a finite number"},
      {"camera = \"perspective\"\ndistance_mm = 1e308\nfocal_length_px = 1e-300\nsurface_row = 10\n",
       "'distance_mm / focal_length_px' gives inf mm a pixel"},
      {"camera = \"perspective\"\ndistance_mm = 300\nfocal_length_px = 1e9\nsurface_row = 10\n",
       "the scale from 'distance_mm / focal_length_px', 3e-07 mm a pixel, makes "},
      {"mm_per_px = 0.1\nsurface_row = 10\n\"a\\nb\" = 1\n", "unknown key 'a\\nb'"},
  };
  for (const auto& [text, needle] : bad) {
    s.write("drop.calib.toml", text);
    // Refused at once: an opening wider than the frame was a measurement that never ended (killed here).
    const Result r =
        cohesim::test::run_command("timeout 60 " + std::string(COHESIM_BINARY) + " measure " + clip.string() + out);
    expect_bad_input(r, sidecar + ": ");
    expect_bad_input(r, needle);
  }
  // The command line's values: used when given (never taken for "not given"), and bounded the same way.
  s.write("drop.calib.toml", "mm_per_px = 0.1\nsurface_row = 10\n");
  const std::pair<const char*, const char*> options[] = {
      {"--mm-per-px 0", "--mm-per-px 0: the scale must be a finite number of mm a pixel > 0"},
      {"--mm-per-px -1", "--mm-per-px -1: the scale must be"},
      {"--mm-per-px nan", "--mm-per-px nan: the scale must be"},
      {"--mm-per-px inf", "--mm-per-px inf: the scale must be"},
      {"--mm-per-px 1e-9", "--mm-per-px 1e-09 makes "},
      {"--surface-row nan", "--surface-row nan: must be a finite image row"},
      {"--surface-row 1e9", "--surface-row 1e+09 is off "},
      {"--surface-row -5", "--surface-row -5 is off "},
      {"--release-time 1e9", "--release-time 1e+09 s is past the end of "},
      {"--release-time -1", "--release-time -1: must be a finite time >= 0 s"},
      {"--release-time nan", "--release-time nan: must be a finite time >= 0 s"},
  };
  for (const auto& [option, needle] : options)
    expect_bad_input(run_cli("measure " + clip.string() + " " + option + out), needle);
  EXPECT_FALSE(fs::exists(s.dir / "m.csv"));  // nothing written
  // Within the bounds: the clip's last frame as the release, the surface on the bottom row.
  EXPECT_EQ(run_cli("measure " + clip.string() + " --release-time 1.16 --surface-row 240" + out).status, 0);
}

TEST(Cli, FootageMessagesNameTheFileAndCompareKeepsOtherFiles) {
  Scratch s("footage-messages");
  // A missing clip is missing, whether or not a calibration could be found for it.
  const std::string nowhere = (s.dir / "nowhere.mp4").string();
  for (const Result& r :
       {run_cli("measure " + nowhere), run_cli("measure " + nowhere + " --mm-per-px 0.1 --surface-row 3")}) {
    expect_bad_input(r, "clip " + nowhere + ": no such file");
    EXPECT_EQ(r.output.find("no calibration"), std::string::npos) << r.output;
  }
  expect_bad_input(run_cli("calibrate " + s.write("small.toml", kSmallCase) + " --against " + nowhere + " --out " +
                           (s.dir / "cal").string()),
                   "clip " + nowhere + ": no such file");
  // The background of frames past the cut of a clip cut short: the clip named.
  write_drop_clip(s.dir / "drop.mp4", 160, 240, 30);
  write_cut_clip(s.dir / "drop.mp4", s.dir / "cut.mp4");
  s.write("cut.calib.toml", "mm_per_px = 0.1\nsurface_row = 10\nrelease_time = 1.0\n");
  expect_bad_input(run_cli("measure " + (s.dir / "cut.mp4").string()), (s.dir / "cut.mp4").string() + ": ");
  // compare --out: a folder holding anything compare did not write is refused before anything is written.
  const fs::path run = s.dir / "run";
  fs::create_directories(run);
  std::string metrics = "time_s,centroid_z_m,centroid_vz_m_s,front_z_m\n";
  for (int i = 0; i <= 100; ++i)
    metrics += std::to_string(0.01 * i) + "," + std::to_string(0.19 - 0.03 * 0.01 * i) + ",-0.03," +
               std::to_string(0.18 - 0.05 * 0.01 * i) + "\n";
  s.write("run/metrics.csv", metrics);
  s.write("run/case.toml", kSmallCase), s.write("run/particles.pvd", "");
  const std::string table =
      s.write("front.csv", "# quantity: front_interval\ntime_s,velocity_m_s\n0.2,0.04\n0.4,0.05\n");
  fs::create_directories(s.dir / "mine");
  s.write("mine/notes.txt", "precious");
  s.write("mine/summary.json", "{\"mine\": true}\n");
  const std::string refused = "output folder " + (s.dir / "mine").string() + " is not empty and holds 'notes.txt'";
  expect_bad_input(run_cli("compare " + run.string() + " --table " + table + " --out " + (s.dir / "mine").string()),
                   refused);
  s.write("drop.calib.toml", "mm_per_px = 0.1\nsurface_row = 10\n");
  expect_bad_input(run_cli("compare " + run.string() + " --footage " + (s.dir / "drop.mp4").string() + " --out " +
                           (s.dir / "mine").string()),
                   refused);
  EXPECT_EQ(cohesim::read_file((s.dir / "mine" / "notes.txt").string()), "precious");
  EXPECT_EQ(cohesim::read_file((s.dir / "mine" / "summary.json").string()), "{\"mine\": true}\n");
  EXPECT_FALSE(fs::exists(s.dir / "mine" / "comparison.csv"));
  // A new folder, then the same one again (compare's own files only): written, then rewritten.
  const std::string again = "compare " + run.string() + " --table " + table + " --out " + (s.dir / "ours").string();
  ASSERT_EQ(run_cli(again).status, 0);
  const Result rewritten = run_cli(again);
  EXPECT_EQ(rewritten.status, 0) << rewritten.output;
  s.write("ours/summary.json.tmp123", "");  // a write that was interrupted
  EXPECT_EQ(run_cli(again).status, 0);
  fs::create_directories(s.dir / "ours" / "sub");
  expect_bad_input(run_cli(again), "holds 'sub', which compare did not write");
  // The default folder, RUN_DIR/comparison, the same.
  fs::create_directories(run / "comparison");
  s.write("run/comparison/plot.png", "");
  expect_bad_input(run_cli("compare " + run.string() + " --table " + table), "holds 'plot.png'");
}

TEST(Cli, GuiRunsInAWindowAndSavesIt) {
  // Under a virtual display: the controls (dark, left) beside the live front view (a white page).
  Scratch s("gui");
  const std::string c = s.write("small.toml", kSmallCase);
  const fs::path shot = s.dir / "gui.png";
  const std::string cmd =
      cohesim::test::kXvfbGui + c + " --frames 30 --screenshot " + shot.string() + " > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const cohesim::video::Frame f = read_png(shot);
  EXPECT_EQ(f.width, 1600);
  EXPECT_EQ(f.height, 900);
  EXPECT_LT(mean_grey(f, 250, 860, 370, 895), 80.0);   // the controls panel
  EXPECT_GT(mean_grey(f, 400, 150, 640, 500), 240.0);  // the white page beside the tank
}

TEST(Cli, GuiScriptOpensACaseAndTheFootageChangesKAndSteps) {
  // The issue's script: open a case and the sample footage, screenshot, change k, step, screenshot again.
  Scratch s("gui-script");
  const std::string c = s.write("small.toml", kSmallCase);
  const fs::path a = s.dir / "a.png", b = s.dir / "b.png";
  const std::string footage = std::string(COHESIM_SOURCE_DIR) + "/assets/footage/synthetic-blob.mp4";
  const std::string script = s.write("session.txt",
                                     "# open, look, change k, step, look again\n"
                                     "open " +
                                         c + "\nfootage " + footage +
                                         "\nview front\nstep 2\n"
                                         "screenshot " +
                                         a.string() + "\nk 9000\nstep 2\nrecord " + (s.dir / "session.mp4").string() +
                                         "\nstep 40\nstop\nscreenshot " + b.string() + "\noverlay off\nscreenshot " +
                                         (s.dir / "c.png").string() + "\n");
  // The case on the command line too: without one the app would first pack the paper's 6000 particles.
  const std::string cmd =
      cohesim::test::kXvfbGui + c + " --script " + script + " > " + (s.dir / "log").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cohesim::read_file((s.dir / "log").string());
  const auto ja = nlohmann::json::parse(cohesim::read_file(a.string() + ".panels.json"));
  const auto jb = nlohmann::json::parse(cohesim::read_file(b.string() + ".panels.json"));
  // Every panel is there, and in the same place in both shots.
  for (const char* panel : {"Controls", "Views", "Footage", "Plots"}) {
    ASSERT_TRUE(ja["panels"].contains(panel)) << panel;
    EXPECT_EQ(ja["panels"][panel], jb["panels"][panel]) << panel;
  }
  // The run restarted at the new k and has gone on further; the clip follows it.
  EXPECT_DOUBLE_EQ(ja["runs"][0]["k"].get<double>(), 4000.0);
  EXPECT_DOUBLE_EQ(jb["runs"][0]["k"].get<double>(), 9000.0);
  EXPECT_NEAR(ja["runs"][0]["time_s"].get<double>(), 0.010, 1e-9);  // 2 steps of 5 ms
  EXPECT_NEAR(jb["runs"][0]["time_s"].get<double>(), 0.210, 1e-9);
  EXPECT_GT(jb["footage_frame"].get<int>(), ja["footage_frame"].get<int>());
  // The recording: the window, one frame per 0.04 s simulated from 0.01 s to 0.21 s.
  cohesim::video::Footage video((s.dir / "session.mp4").string());
  EXPECT_EQ(video.info().width, 1600);
  EXPECT_EQ(video.info().height, 900);
  int frames = 0;
  for (cohesim::video::Frame f; video.next(f);) ++frames;
  EXPECT_EQ(frames, 6);
  const cohesim::video::Frame fa = read_png(a), fb = read_png(b);
  auto rect = [](const nlohmann::json& r) {
    return std::array<int, 4>{int(r[0]), int(r[1]), int(r[0]) + int(r[2]), int(r[1]) + int(r[3])};
  };
  const auto views = rect(ja["panels"]["Views"]), controls = rect(ja["panels"]["Controls"]),
             clip = rect(ja["panels"]["Footage"]), plots = rect(ja["panels"]["Plots"]);
  // The controls are dark ImGui panels that stayed put: only their readouts and the k fields changed.
  EXPECT_LT(mean_grey(fa, controls[0], controls[1], controls[2], controls[3]), 90.0);
  EXPECT_LT(changed_fraction(fa, fb, controls[0], controls[1], controls[2], controls[3]), 0.05);
  EXPECT_EQ(changed_fraction(fa, fb, controls[0], controls[1], controls[2], controls[1] + 20), 0.0);  // the title bar
  // The views drew the blob further down: their pixels changed below the captions (a 4-mm blob that
  // moved by about its size covers some 500 pixels).
  EXPECT_GT(changed_fraction(fa, fb, views[0], views[1] + 100, views[2], views[3]) * (views[2] - views[0]) *
                (views[3] - views[1] - 100),
            200.0);
  // The footage panel shows the clip (its bright backlight) and moved on with the run; the plots drew more.
  EXPECT_GT(mean_grey(fa, (clip[0] + clip[2]) / 2 - 40, clip[1] + 150, (clip[0] + clip[2]) / 2 + 40, clip[3] - 20),
            150.0);
  EXPECT_GT(changed_fraction(fa, fb, clip[0], clip[1], clip[2], clip[3]), 0.001);
  EXPECT_GT(changed_fraction(fa, fb, plots[0], plots[1], plots[2], plots[3]), 0.0005);
  // The silhouette overlay in the blob map's colours: where the run and the clip differ, red (the clip's blob
  // alone) or blue (the run's alone) over the grey clip; none when switched off.
  auto coloured = [&](const cohesim::video::Frame& f) {
    int n = 0;
    for (int y = clip[1]; y < clip[3]; ++y)
      for (int x = clip[0]; x < clip[2]; ++x) {
        const uint8_t* p = &f.rgb[(size_t(y) * size_t(f.width) + size_t(x)) * 3];
        auto near = [&](int r, int g, int b) {
          return std::abs(p[0] - r) < 30 && std::abs(p[1] - g) < 30 && std::abs(p[2] - b) < 30;
        };
        n += near(220, 40, 40) || near(40, 80, 220);  // the map's two one-sided colours (blob_map.hpp)
      }
    return n;
  };
  EXPECT_GT(coloured(fb), 20);
  EXPECT_EQ(coloured(read_png(s.dir / "c.png")), 0);
}

TEST(Cli, GuiLessonShowsThePapersModelBesideThePhysicalOne) {
  // "Why did the paper's blob fall so fast?": the physical run beside one with the as-published preset's keys
  // (no buoyancy), which falls faster; the model switch turns the base case into the as-published preset.
  Scratch s("gui-lesson");
  const std::string c = s.write("coupled.toml", R"(
[particles]
count = 300
blob_diameter = 0.004
blob_height = 0.004
blob_top_depth = 0.003
[domain]
size = [0.02, 0.02, 0.06]
[grid]
cells = [10, 10, 30]
)");
  const fs::path shot = s.dir / "lesson.png", saved = s.dir / "published.toml";
  const std::string script =
      s.write("l.txt", "open " + c + "\nmodel as-published\nsave " + saved.string() + "\nopen " + c +
                           "\nlesson why-so-fast\nstep 40\nscreenshot " + shot.string() + "\nframes 2\n");
  const std::string cmd =
      cohesim::test::kXvfbGui + c + " --script " + script + " > " + (s.dir / "log").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cohesim::read_file((s.dir / "log").string());
  const auto runs = nlohmann::json::parse(cohesim::read_file(shot.string() + ".panels.json"))["runs"];
  ASSERT_EQ(runs.size(), 2u) << runs.dump();
  EXPECT_TRUE(runs[0]["buoyancy"].get<bool>());
  EXPECT_FALSE(runs[1]["buoyancy"].get<bool>());
  EXPECT_GT(runs[1]["u_p"].get<double>(), 1.5 * runs[0]["u_p"].get<double>()) << runs.dump();
  const std::string text = cohesim::read_file(saved.string());
  EXPECT_NE(text.find("\nbuoyancy = false"), std::string::npos) << text;
  EXPECT_NE(text.find("\nsampling = \"cell\""), std::string::npos) << text;
}

TEST(Cli, GuiSwitchesAnEffectAndSavesItInTheCase) {
  // The models panel's switches are case keys: an effect switched on with its strength restarts the run with
  // it and is saved with the case.
  Scratch s("gui-effect");
  const std::string c = s.write("small.toml", kSmallCase);
  const fs::path saved = s.dir / "saved.toml";
  const std::string script = s.write("effect.txt", "open " + c +
                                                       "\nset effects.release.enabled true\n"
                                                       "set effects.release.strength 0.03\nstep 1\nsave " +
                                                       saved.string() + "\n");
  const std::string cmd =
      cohesim::test::kXvfbGui + c + " --script " + script + " > " + (s.dir / "log").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cohesim::read_file((s.dir / "log").string());
  const std::string text = cohesim::read_file(saved.string());
  EXPECT_NE(text.find("\nrelease.enabled = true"), std::string::npos) << text;  // in the [effects] table
  EXPECT_NE(text.find("\nrelease.strength = 0.03"), std::string::npos) << text;
  EXPECT_NE(text.find("\nadded_mass.enabled = false"), std::string::npos) << text;
}

TEST(Cli, GuiShowsADiagnosisInItsDiagnosePanel) {
  // A diagnosis.json (the format cohesim diagnose writes) opened by a script: the Diagnose panel appears
  // beside the plots and draws its residual map, an observable 3 sd above the prediction as a red cell and
  // 3 sd below as a blue one; a file that is not a diagnosis is refused with its name; diagnosing without a
  // clip says to load one.
  Scratch s("gui-diagnose");
  const std::string c = s.write("small.toml", kSmallCase);
  nlohmann::json how = nlohmann::json::array();
  for (int j = 0; j < 4; ++j)
    how.push_back({{"observable", "velocity_at_" + std::to_string(j)},
                   {"metric", "velocity"},
                   {"time", 0.2 * (j + 1)},
                   {"window", "acceleration"},
                   {"measured", 0.05},
                   {"predicted_before", 0.04},
                   {"predicted_after", 0.05},
                   {"before", j % 2 ? -3.5 : 3.5},
                   {"after", 0.0}});
  const nlohmann::json d = {
      {"verdict", "release"},
      {"k", 7000.0},
      {"p", 1e-6},
      {"where",
       {{{"metric", "velocity"}, {"window", "acceleration"}, {"observables", 4}, {"p", 1e-6}, {"significant", true}}}},
      {"which",
       {{{"effect", "release"},
         {"strength", 0.05},
         {"interval", {0.03, 0.07}},
         {"gap_reduction", 0.9},
         {"criterion", -20.0},
         {"explains", true}}}},
      {"how_far", how}};
  const std::string json = s.write("diagnosis.json", d.dump());
  const fs::path shot = s.dir / "d.png";
  const std::string script =
      s.write("d.txt", "open " + c + "\ndiagnosis " + json + "\nframes 3\nscreenshot " + shot.string() + "\n");
  const std::string cmd =
      cohesim::test::kXvfbGui + c + " --script " + script + " > " + (s.dir / "log").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cohesim::read_file((s.dir / "log").string());
  const auto panels = nlohmann::json::parse(cohesim::read_file(shot.string() + ".panels.json"))["panels"];
  ASSERT_TRUE(panels.contains("Diagnose")) << panels.dump();
  EXPECT_EQ(panels["Diagnose"][1], panels["Plots"][1]);  // beside the plots
  const cohesim::video::Frame f = read_png(shot);
  const int x0 = panels["Diagnose"][0], y0 = panels["Diagnose"][1], x1 = x0 + int(panels["Diagnose"][2]),
            y1 = y0 + int(panels["Diagnose"][3]);
  int red = 0, blue = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const uint8_t* p = &f.rgb[(size_t(y) * size_t(f.width) + size_t(x)) * 3];
      red += p[0] > 230 && p[1] < 80 && p[2] < 80;
      blue += p[2] > 230 && p[0] < 80 && p[1] < 130;
    }
  EXPECT_GT(red, 100);  // two cells of about 40 x 15 px each
  EXPECT_GT(blue, 100);
  const std::string bad = s.write("bad.json", "{\"verdict\": \"x\"}");
  const std::string bad_script = s.write("bad.txt", "open " + c + "\ndiagnosis " + bad + "\n");
  const auto refused = cohesim::test::run_command(cohesim::test::kXvfbGui + c + " --script " + bad_script);
  EXPECT_NE(refused.status, 0);
  EXPECT_NE(refused.output.find("bad.txt:2: " + bad + ": not a diagnosis (no 'where'"), std::string::npos)
      << refused.output;
  // Started with a case and no clip (without a case the app loads the sample clip).
  const std::string no_clip = s.write("noclip.txt", "diagnose " + (s.dir / "out").string() + " --seeds 2\n");
  const auto r = cohesim::test::run_command(cohesim::test::kXvfbGui + c + " --script " + no_clip);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("noclip.txt:1: diagnose: load the experiment's clip first"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(s.dir / "out.case.toml"));
  // With a clip, --power (a power table alone, which the panel cannot show) is refused before anything is saved.
  const std::string power = s.write("power.txt", "footage " + std::string(COHESIM_SOURCE_DIR) +
                                                     "/assets/footage/synthetic-blob.mp4\ndiagnose " +
                                                     (s.dir / "out").string() + " --seeds 2 --power\n");
  const auto p = cohesim::test::run_command(cohesim::test::kXvfbGui + c + " --script " + power);
  EXPECT_NE(p.status, 0);
  EXPECT_NE(p.output.find("power.txt:2: diagnose: --power is cohesim diagnose's"), std::string::npos) << p.output;
  EXPECT_FALSE(fs::exists(s.dir / "out.case.toml"));
}

TEST(Cli, GuiRefusesBadInputBeforeOpeningAWindow) {
  Scratch s("gui-bad-script");
  const std::string script = s.write("bad.txt", "step 2\nzoom 3\n");
  expect_one_line_error(run_cli("gui --script " + script), "bad.txt:2: unknown action 'zoom'");
  const std::string arity = s.write("arity.txt", "k\n");
  expect_one_line_error(run_cli("gui --script " + arity), "arity.txt:1: 'k' takes 1 argument(s), got 0");
  expect_one_line_error(run_cli("gui --footage " + (s.dir / "missing.mp4").string()), "missing.mp4");
  expect_one_line_error(run_cli("gui " + (s.dir / "missing.toml").string()), "missing.toml: cannot read the case file");
}

TEST(Cli, EffectsListsTheRegistryWithItsKeys) {
  const Result r = run_cli("effects");
  EXPECT_EQ(r.status, 0);
  const Result keys = run_cli("keys");
  ASSERT_EQ(cohesim::effect_registry().size(), 18u);
  for (const auto& e : cohesim::effect_registry()) {
    EXPECT_NE(r.output.find("effects." + e.name + ".enabled, effects." + e.name + ".strength"), std::string::npos)
        << e.name;
    EXPECT_NE(keys.output.find("effects." + e.name + ".strength"), std::string::npos) << e.name;
    for (const auto& o : e.options) {
      EXPECT_NE(r.output.find("option: effects." + e.name + "." + o.name), std::string::npos)
          << e.name << "." << o.name;
      EXPECT_NE(keys.output.find("effects." + e.name + "." + o.name), std::string::npos) << e.name << "." << o.name;
    }
  }
}

TEST(Cli, EffectsCsvGivesEachEffectsRealisticRangeAndWhatAReadingSees) {
  const Result r = run_cli("effects --csv");
  ASSERT_EQ(r.status, 0);
  std::istringstream in(r.output);
  std::string line;
  std::getline(in, line);
  ASSERT_EQ(line.rfind("effect,acts_on,unit,default_strength,realistic_low,realistic_high,", 0), 0u) << line;
  size_t rows = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream row(line);
    for (std::string item; std::getline(row, item, ',');) f.push_back(item);
    ASSERT_EQ(f.size(), 12u) << line;
    const cohesim::EffectInfo* e = cohesim::find_effect(f[0]);
    ASSERT_NE(e, nullptr) << line;
    EXPECT_EQ(std::stod(f[4]), e->realistic_low) << line;  // printed to 17 digits: exact
    EXPECT_EQ(std::stod(f[5]), e->realistic_high) << line;
    EXPECT_EQ(f[10], e->needs_frames ? "1" : "0") << line;
    EXPECT_EQ(f[11], e->velocity_reading ? "1" : "0") << line;
    ++rows;
  }
  EXPECT_EQ(rows, cohesim::effect_registry().size());
}

TEST(Cli, TheKeyTableInTheDocsIsTheOneKeysPrints) {
  // docs/cases.md carries `cohesim keys --markdown` as it is: a key added, renamed or given another default
  // without the page made again fails here.
  const Result keys = run_cli("keys --markdown");
  ASSERT_EQ(keys.status, 0);
  const std::string page = cohesim::read_file(std::string(COHESIM_SOURCE_DIR) + "/docs/cases.md");
  EXPECT_NE(page.find(keys.output), std::string::npos)
      << "docs/cases.md's key table differs from `cohesim keys --markdown`: paste the command's output into it";
}

TEST(Cli, SynthMakesAnExperimentWhoseEffectsStayOutsideIt) {
  Scratch s("synth-experiment");
  const std::string tiny = s.write("tiny.toml", cohesim::test::kTinyLiquidToml);
  const std::string cam = s.write("cam.calib.toml", "mm_per_px = 0.1\nsurface_row = 10\nrelease_time = 0.5\n");
  const std::string out = (s.dir / "exp").string();
  const std::string make =
      "synth " + tiny + " --set 'grid.cells=[10,10,30]' --set run.duration=0.4 --camera " + cam +
      " --size 240x640 --quiet --effect added_mass=0.5 --effect time_origin=0.04 --effect camera_scale --out ";
  const Result r = run_cli(make + out);
  ASSERT_EQ(r.status, 0) << r.output;
  std::set<std::string> files;
  for (const auto& f : fs::directory_iterator(out)) files.insert(f.path().filename().string());
  EXPECT_EQ(files, (std::set<std::string>{"footage.mp4", "footage.mp4.calib.toml", "velocity.csv"}));
  EXPECT_EQ(cohesim::video::Footage(out + "/footage.mp4").info().frames, 5 + 11);  // 0.2 s lead-in, 0.4 s at 25 fps
  // The clip claims the camera it was given, with the release where the reading put it (0.2 s + 0.04 s).
  const std::string calib = cohesim::read_file(out + "/footage.mp4.calib.toml");
  EXPECT_NE(calib.find("release_time = 0.24"), std::string::npos) << calib;
  EXPECT_EQ(calib.find("release_time = 0.5"), std::string::npos) << calib;
  EXPECT_NE(calib.find("mm_per_px = 0.1"), std::string::npos) << calib;
  EXPECT_NE(calib.find("blur_px = 1 "), std::string::npos) << calib;  // the lens's blur: the camera's, not an effect
  const std::string table = cohesim::read_file(out + "/velocity.csv");
  EXPECT_NE(table.find("# quantity: front_interval\ntime_s,velocity_m_s\n0.2,"), std::string::npos) << table;
  // The truth is beside the directory, and nothing inside names an effect.
  const std::string truth = cohesim::read_file(out + ".truth.toml");
  EXPECT_NE(truth.find("[effect.added_mass]\nstrength = 0.5"), std::string::npos) << truth;
  EXPECT_NE(truth.find("[effect.camera_scale]\nstrength = 0.02"), std::string::npos)
      << truth;  // the registry's default
  for (const char* secret : {"added_mass", "camera_scale", "time_origin", "effect"})
    EXPECT_EQ((calib + table).find(secret), std::string::npos) << secret;
  // Bad input: nothing is overwritten.
  const auto stamp = fs::last_write_time(out + "/footage.mp4");
  expect_one_line_error(run_cli(make + out), "exists and is not empty");
  EXPECT_EQ(fs::last_write_time(out + "/footage.mp4"), stamp);
  expect_one_line_error(run_cli("synth " + tiny + " --effect added_mas --out " + (s.dir / "x").string()),
                        "unknown effect 'added_mas'");
  expect_one_line_error(run_cli("synth " + tiny + " --effect camera_scale=0.9 --out " + (s.dir / "x").string()),
                        "effects.camera_scale.strength");
  expect_one_line_error(run_cli("synth " + tiny + " --effect lubrication=1e-3 --out " + (s.dir / "x").string()),
                        "effects.lubrication.strength");
  EXPECT_FALSE(fs::exists(s.dir / "x"));
}
