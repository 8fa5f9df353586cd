// The calibrate and diagnose workflows called as a library, as the desktop app calls them: a stop asked of
// one call ends it with Interrupted and keeps its finished runs, the same call again resumes from the cache
// and gives what the command line gives; the app's option line is parsed and checked as the command line is.
// And the rooms of app/ are layered: nothing includes a room above its own.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <map>
#include <regex>
#include <thread>

#include "app/cli_helpers.hpp"
#include "app/study/mpi_world.hpp"
#include "app/workflows/calibrate.hpp"
#include "app/workflows/diagnose.hpp"
#include "engine/errors.hpp"
#include "fixtures/tiny_liquid.hpp"

namespace fs = std::filesystem;
using cohesim::test::read_json;
using cohesim::test::run_cli;
using cohesim::test::Scratch;

namespace {

// A velocity table for the tiny case: its k is not what these tests check.
constexpr const char* kTable = "# quantity: centroid\ntime_s,velocity_m_s\n0.1,0.030\n0.2,0.040\n";

}  // namespace

TEST(Workflows, ADiagnosisStoppedByItsTokenKeepsItsRunsAndResumesToTheCommandLinesAnswer) {
  Scratch s("workflow-stop");
  const std::string c = s.write("tiny.toml", cohesim::test::kTinyLiquidToml);
  const std::string table = s.write("table.csv", kTable);
  const std::string cache = (s.dir / "cache").string();
  cohesim::app::DiagnoseOptions o = cohesim::app::parse_diagnose_arguments(
      c + " --against " + table +
      " --effects time_origin --extend-k 0 --k 2500:3500:1000 --seeds 2 --workers 1 --cache " + cache + " --out " +
      (s.dir / "lib").string());
  std::atomic<bool> stop{false};
  std::vector<std::string> lines;
  cohesim::app::WorkflowControl control;
  control.stop = cohesim::StopToken(&stop);
  control.log = [&](const std::string& line) { lines.push_back(line); };
  const cohesim::app::MpiWorld alone{cohesim::app::MpiWorld::Alone{}};

  // Stopped once its first run is stepping (its metrics.csv written): Interrupted soon after, and no diagnosis.
  std::atomic<bool> returned{false};
  std::chrono::steady_clock::time_point asked;
  std::thread stopper([&] {
    auto stepping = [&] {
      std::error_code ec;
      for (const auto& run : fs::directory_iterator(cache, ec))
        if (fs::exists(run.path() / "metrics.csv")) return true;
      return false;
    };
    while (!returned && !stepping()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    asked = std::chrono::steady_clock::now();
    stop = true;
  });
  EXPECT_THROW(cohesim::app::run_diagnosis(o, alone, control), cohesim::Interrupted);
  const auto ended = std::chrono::steady_clock::now();
  returned = true;
  stopper.join();
  EXPECT_LT(std::chrono::duration<double>(ended - asked).count(), 20.0)
      << "a stop should end the diagnosis within a chunk of steps";
  EXPECT_FALSE(fs::exists(s.dir / "lib" / "diagnosis.json"));
  EXPECT_FALSE(cohesim::stop_requested()) << "the token's stop must not stop the process";

  // Again without the stop: it resumes what the first call left (a checkpoint or a finished run), and ends.
  stop = false, lines.clear();
  const cohesim::app::DiagnoseOutcome r = cohesim::app::run_diagnosis(o, alone, control);
  bool reused = false;
  for (const std::string& line : lines)
    reused |= line.find(": cached") != std::string::npos || line.find("resumed in") != std::string::npos;
  EXPECT_TRUE(reused) << "the second call computed every run afresh";
  ASSERT_TRUE(fs::exists(s.dir / "lib" / "diagnosis.json"));

  // The command line over the same cache: every run cached, and the same verdict and k.
  const auto cli = run_cli("diagnose " + c + " --against " + table +
                           " --effects time_origin --extend-k 0 --k 2500:3500:1000 --seeds 2 --cache " + cache +
                           " --out " + (s.dir / "cli").string());
  ASSERT_EQ(cli.status, 0) << cli.output;
  EXPECT_NE(cli.output.find("base: 4 members, 4 cached"), std::string::npos) << cli.output;
  const auto j = read_json(s.dir / "cli" / "diagnosis.json");
  EXPECT_EQ(j["verdict"], r.result.verdict);
  EXPECT_DOUBLE_EQ(j["k"].get<double>(), r.result.k);
  EXPECT_NE(cli.output.find(cohesim::app::diagnosis_summary(r).front()), std::string::npos) << cli.output;
}

TEST(Workflows, TheAppsOptionLineIsParsedAndCheckedAsTheCommandLines) {
  const cohesim::app::DiagnoseOptions o = cohesim::app::parse_diagnose_arguments(
      "\"my case.toml\" --against a.csv --against b.csv --k 1000:3000:500 --signature-strengths 0.25,1 --seeds 4 "
      "--candidate cool:fluid.density=704");
  EXPECT_EQ(o.case_file, "my case.toml");
  EXPECT_EQ(o.against, (std::vector<std::string>{"a.csv", "b.csv"}));
  EXPECT_EQ(o.k_grid, "1000:3000:500");
  EXPECT_EQ(o.signature_strengths, (std::vector<double>{0.25, 1.0}));
  EXPECT_EQ(o.seeds, 4);
  EXPECT_EQ(o.candidates, (std::vector<std::string>{"cool:fluid.density=704"}));
  auto message = [](const std::string& line) {
    try {
      cohesim::app::parse_diagnose_arguments(line);
    } catch (const cohesim::InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message("c.toml --against a.csv --signature-strengths 0.5,0").find("in (0, 5], not '0'"),
            std::string::npos);
  EXPECT_NE(message("c.toml --against a.csv --seeds two").find("--seeds"), std::string::npos);
  EXPECT_NE(message("c.toml").find("--against"), std::string::npos);
}

TEST(Workflows, NothingInAppIncludesARoomAboveItsOwn) {
  // Lowest first; rooms on one level may not include each other either. The command line is the top floor:
  // its `gui` command opens the desktop app.
  const std::map<std::string, int> level = {{"interop", 0},   {"study", 0}, {"film", 1},
                                            {"workflows", 2}, {"gui", 3},   {"cli", 4}};
  const std::regex include(R"(#include\s+"app/([a-z_]+)/)");
  int files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(fs::path(COHESIM_SOURCE_DIR) / "app")) {
    const fs::path p = entry.path();
    if (p.extension() != ".cpp" && p.extension() != ".hpp") continue;
    const std::string room = p.parent_path().filename().string();
    ASSERT_TRUE(level.count(room)) << p << " is in no room of app/ (" << room << ")";
    ++files;
    std::ifstream in(p);
    int line_no = 0;
    for (std::string line; std::getline(in, line);) {
      ++line_no;
      std::smatch m;
      if (!std::regex_search(line, m, include)) continue;
      const std::string to = m[1];
      ASSERT_TRUE(level.count(to)) << p << ":" << line_no << " includes an unknown room '" << to << "'";
      if (to == room) continue;
      EXPECT_LT(level.at(to), level.at(room)) << p << ":" << line_no << ": " << room << " includes " << to;
    }
  }
  EXPECT_GT(files, 50);
}
