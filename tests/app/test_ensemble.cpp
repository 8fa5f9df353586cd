// The run cache of ensembles (app/study/ensemble.hpp): its keys, the state of a member's run directory, and a
// damaged member computed again.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "app/study/ensemble.hpp"
#include "engine/case.hpp"
#include "engine/errors.hpp"
#include "engine/file_util.hpp"
#include "engine/run.hpp"
#include "fixtures/tiny_liquid.hpp"

TEST(RunCache, TheHashIgnoresThreadsAndNameButNotPhysics) {
  cohesim::Case c;
  const std::string h = cohesim::app::case_hash(c);
  EXPECT_EQ(h.size(), 16u);
  cohesim::Case threads = c;
  threads.run.threads = 7, threads.name = "other";
  EXPECT_EQ(cohesim::app::case_hash(threads), h);
  cohesim::Case k = c;
  k.cohesion.k = 4001;
  EXPECT_NE(cohesim::app::case_hash(k), h);
  cohesim::Case seed = c;
  seed.run.seed = 2;
  EXPECT_NE(cohesim::app::case_hash(seed), h);
}

TEST(RunCache, StateFollowsTheRunDirectory) {
  namespace fs = std::filesystem;
  using cohesim::app::CacheState;
  const fs::path dir = fs::temp_directory_path() / ("cohesim-cache-state-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  EXPECT_EQ(cohesim::app::cache_state(dir.string()), CacheState::missing);
  // A run directory without a manifest (or with a checkpoint that is not one) is not trusted.
  fs::create_directories(dir);
  cohesim::write_file_atomically((dir / "checkpoint.bin").string(), "x");
  cohesim::write_file_atomically((dir / "summary.json").string(), "{\"status\": \"completed\"}");
  std::string why;
  EXPECT_EQ(cohesim::app::cache_state(dir.string(), &why), CacheState::damaged);
  EXPECT_NE(why.find("manifest"), std::string::npos) << why;
  fs::remove_all(dir);

  cohesim::Case c = cohesim::case_from_toml_text(cohesim::test::kTinyLiquidToml, "tiny.toml");
  c.fluid.enabled = false, c.run.duration = 0.01, c.output.checkpoint_every = 0.005;
  cohesim::RunOptions ro;
  ro.progress = false;
  ASSERT_EQ(cohesim::run_case(c, dir.string(), ro), cohesim::RunStatus::completed);
  EXPECT_EQ(cohesim::app::cache_state(dir.string()), CacheState::completed);
  // One byte changed in any file the manifest lists: damaged, naming the file.
  const fs::path snapshot = dir / "snapshots/particles_000000.vtu";
  std::string text = cohesim::read_file(snapshot.string());
  text[text.size() / 2] ^= 1;
  cohesim::write_file_atomically(snapshot.string(), text);
  EXPECT_EQ(cohesim::app::cache_state(dir.string(), &why), CacheState::damaged);
  EXPECT_NE(why.find("particles_000000.vtu"), std::string::npos) << why;
  // Not completed, with a sound checkpoint: partial; with a damaged one: damaged.
  cohesim::write_file_atomically((dir / "summary.json").string(), "{\"status\": \"interrupted\"}");
  EXPECT_EQ(cohesim::app::cache_state(dir.string()), CacheState::partial);
  std::string ck = cohesim::read_file((dir / "checkpoint.bin").string());
  ck[ck.size() - 3] ^= 0x10;
  cohesim::write_file_atomically((dir / "checkpoint.bin").string(), ck);
  EXPECT_EQ(cohesim::app::cache_state(dir.string(), &why), CacheState::damaged);
  EXPECT_NE(why.find("CRC-32"), std::string::npos) << why;
  fs::remove_all(dir);
}

TEST(RunCache, ADamagedMemberIsComputedAgainWithOneLine) {
  namespace fs = std::filesystem;
  using namespace cohesim::app;
  const fs::path root = fs::temp_directory_path() / ("cohesim-cache-damaged-" + std::to_string(::getpid()));
  fs::remove_all(root);
  cohesim::Case c = cohesim::case_from_toml_text(cohesim::test::kTinyLiquidToml, "tiny.toml");
  c.fluid.enabled = false, c.run.duration = 0.01;
  const Member m{"damaged", c};
  std::vector<std::string> lines;
  EnsembleOptions o;
  o.cache = root.string(), o.workers = 1, o.threads = 1, o.log = [&](const std::string& l) { lines.push_back(l); };
  ASSERT_EQ(run_ensemble({m}, o).computed, 1);
  const fs::path metrics = fs::path(member_dir(o.cache, m)) / "metrics.csv";
  const std::string good = cohesim::read_file(metrics.string());
  std::string bad = good;
  bad[bad.size() - 2] = bad[bad.size() - 2] == '1' ? '2' : '1';  // one digit of the last row
  cohesim::write_file_atomically(metrics.string(), bad);
  lines.clear();
  const EnsembleReport r = run_ensemble({m}, o);
  EXPECT_EQ(r.hits, 0);
  EXPECT_EQ(r.computed, 1);
  ASSERT_FALSE(lines.empty());
  EXPECT_NE(lines[0].find("metrics.csv"), std::string::npos) << lines[0];
  EXPECT_EQ(lines[0].find('\n'), std::string::npos);
  EXPECT_EQ(cohesim::read_file(metrics.string()), good);  // the same member, computed again
  fs::remove_all(root);
}
