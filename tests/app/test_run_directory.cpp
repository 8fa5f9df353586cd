// A run directory through the command line: what the commands write into it is listed in its manifest,
// --force removes exactly that (a user's notes stay), and a file changed behind the manifest's back is
// named when a command reads it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "app/cli_helpers.hpp"
#include "engine/file_util.hpp"
#include "fixtures/small_blob.hpp"

namespace fs = std::filesystem;

using cohesim::test::Result;
using cohesim::test::run_cli;
using cohesim::test::Scratch;

namespace {

const std::string kCase = std::string(cohesim::test::kSmallBlobToml) + R"(
[run]
duration = 0.02
[output]
metrics_every = 0.001
snapshot_every = 0.01
)";

}  // namespace

TEST(RunDirectory, ForceRemovesWhatTheCommandsWroteAndKeepsTheRest) {
  Scratch s("run-directory");
  const std::string c = s.write("small.toml", kCase);
  const fs::path run = s.dir / "run";
  const std::string table =
      s.write("table.csv", "# quantity: front_interval\ntime_s,velocity_m_s\n0.01,0.002\n0.02,0.003\n");
  ASSERT_EQ(run_cli("run " + c + " --out " + run.string() + " --quiet").status, 0);
  // compare writes RUN/comparison/, render RUN/frames/: both go into the manifest.
  const Result cmp = run_cli("compare " + run.string() + " --table " + table);
  ASSERT_EQ(cmp.status, 0) << cmp.output;
  const auto manifest = cohesim::test::read_json(run / "manifest.json");
  EXPECT_TRUE(manifest["files"].contains("comparison/summary.json")) << manifest.dump();
  EXPECT_EQ(manifest["files"]["comparison/summary.json"]["by"], "compare");
  s.write("run/notes.txt", "my notes\n");
  // The same commands again, as the README's quick start runs them: the run replaced, the notes kept.
  const Result again = run_cli("run " + c + " --out " + run.string() + " --force --quiet");
  ASSERT_EQ(again.status, 0) << again.output;
  EXPECT_FALSE(fs::exists(run / "comparison"));
  EXPECT_EQ(cohesim::read_file((run / "notes.txt").string()), "my notes\n");
  ASSERT_EQ(run_cli("compare " + run.string() + " --table " + table).status, 0);

  // metrics.csv changed by hand: compare names the file and the manifest instead of comparing it.
  std::string metrics = cohesim::read_file((run / "metrics.csv").string());
  metrics[metrics.size() / 2] = metrics[metrics.size() / 2] == '1' ? '2' : '1';
  std::ofstream(run / "metrics.csv", std::ios::binary) << metrics;
  const Result bad = run_cli("compare " + run.string() + " --table " + table);
  EXPECT_EQ(bad.status, 2) << bad.output;
  EXPECT_NE(bad.output.find("metrics.csv"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("manifest.json"), std::string::npos) << bad.output;
}
