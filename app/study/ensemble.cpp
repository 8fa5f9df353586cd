#include "app/study/ensemble.hpp"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "engine/checkpoint.hpp"
#include "engine/cores.hpp"
#include "engine/errors.hpp"
#include "engine/file_util.hpp"
#include "engine/run.hpp"
#include "engine/run_manifest.hpp"
#include "engine/simulation.hpp"
#include "engine/text_hash.hpp"
#include "engine/version.hpp"

namespace fs = std::filesystem;

namespace cohesim::app {

std::string case_hash(const Case& c_in) {
  Case c = c_in;
  c.name = "member";
  c.run.threads = 0;
  // Another build's run is another draw of the case; so is one whose near pairs were listed by another rule.
  const std::string near =
      dem_settings_from_case(c).contact.near_forces() ? " near_pairs=" + std::to_string(kNearPairRevision) : "";
  return text_hash(case_to_toml(c) + build_key_suffix() + near);
}

std::string member_dir(const std::string& cache, const Member& m) {
  return (fs::path(cache) / case_hash(m.c)).string();
}

CacheState cache_state(const std::string& run_dir, std::string* why) {
  const fs::path dir(run_dir);
  auto damaged = [&](const std::string& reason) {
    if (why) *why = reason;
    return CacheState::damaged;
  };
  const bool has_checkpoint = fs::is_regular_file(dir / "checkpoint.bin");
  if (!fs::is_regular_file(dir / "summary.json") && !has_checkpoint) return CacheState::missing;
  std::optional<RunManifest> manifest;
  try {
    manifest = RunManifest::load(dir);
  } catch (const InputError& e) {
    return damaged(e.what());
  }
  if (!manifest) return damaged("no manifest.json (written before run manifests)");
  bool completed = false;
  if (manifest->check("summary.json").empty()) {
    try {
      completed = nlohmann::json::parse(read_file((dir / "summary.json").string())).value("status", "") == "completed";
    } catch (const std::exception&) {
    }
  }
  if (completed) {
    if (std::string bad = manifest->check_all(); !bad.empty()) return damaged(bad);
    return CacheState::completed;
  }
  if (!has_checkpoint) return CacheState::missing;
  try {  // the checkpoint carries its own length and CRC-32
    checkpoint_body(read_file((dir / "checkpoint.bin").string()), (dir / "checkpoint.bin").string());
  } catch (const InputError& e) {
    return damaged(e.what());
  }
  return CacheState::partial;
}

EnsembleReport run_ensemble(const std::vector<Member>& members, const EnsembleOptions& o) {
  EnsembleReport report;
  for (size_t i = size_t(o.rank); i < members.size(); i += size_t(std::max(1, o.ranks))) report.mine.push_back(i);
  const int cores = o.cores > 0 ? o.cores : available_cores();
  const int workers = std::max(1, std::min(o.workers > 0 ? o.workers : cores, int(report.mine.size())));
  const int threads = o.threads > 0 ? o.threads : std::max(1, cores / workers);
  std::mutex mutex;
  auto log = [&](const std::string& line) {
    std::lock_guard<std::mutex> lock(mutex);
    if (o.log)
      o.log(line);
    else
      std::fprintf(stderr, "%s\n", line.c_str());
  };
  make_directories(o.cache);
  std::atomic<size_t> next{0};
  std::atomic<int> hits{0}, resumed{0}, computed{0};
  std::string failure;
  auto work = [&] {
    for (size_t j; (j = next++) < report.mine.size();) {
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (!failure.empty()) return;
      }
      if (o.stop.requested()) return;  // no new run starts
      const size_t i = report.mine[j];
      const Member& m = members[i];
      const std::string dir = member_dir(o.cache, m);
      std::string why;
      CacheState state = cache_state(dir, &why);
      // The cache names its directories by hash, so what is there is ours: a damaged member is computed again,
      // and so is one a killed run left without its case.toml.
      if (state == CacheState::damaged) {
        log("cache: " + dir + ": " + why + "; computing the member again");
        fs::remove_all(dir);
        state = CacheState::missing;
      }
      if (state == CacheState::missing && fs::is_directory(dir) && !fs::exists(fs::path(dir) / "case.toml"))
        fs::remove_all(dir);
      char head[160];
      std::snprintf(head, sizeof head, "rank %d/%d: member %zu/%zu (%s, %s)", o.rank, o.ranks, i + 1, members.size(),
                    m.tag.c_str(), case_hash(m.c).c_str());
      if (state == CacheState::completed) {
        ++hits;
        log(std::string(head) + ": cached");
        continue;
      }
      Case c = m.c;
      c.run.threads = threads;
      RunOptions ro;
      ro.progress = false;
      ro.stop = o.stop;
      ro.mode = state == CacheState::partial ? DirectoryMode::resume : DirectoryMode::replace;
      const auto t0 = std::chrono::steady_clock::now();
      try {
        if (run_case(c, dir, ro) != RunStatus::completed) {
          log(std::string(head) + ": interrupted, its checkpoint kept");
          return;
        }
      } catch (const Interrupted&) {
        log(std::string(head) + ": interrupted while packing its blob");
        return;
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(mutex);
        if (failure.empty()) failure = m.tag + ": " + e.what();
        return;
      }
      ++(state == CacheState::partial ? resumed : computed);
      char tail[96];
      std::snprintf(tail, sizeof tail, ": %s in %.1f s on %d thread(s)",
                    state == CacheState::partial ? "resumed" : "computed",
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), threads);
      log(head + std::string(tail));
    }
  };
  std::vector<std::thread> pool;
  for (int w = 1; w < workers; ++w) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  if (!failure.empty()) throw InputError("ensemble member " + failure);
  if (o.stop.requested())
    throw Interrupted("interrupted: the finished runs are cached, run the same command again to resume");
  report.hits = hits, report.resumed = resumed, report.computed = computed;
  return report;
}

}  // namespace cohesim::app
