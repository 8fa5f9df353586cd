// Ensembles of runs: many cases (k values × seeds × model switches) computed on a pool of workers on one
// machine, or spread over MPI ranks, with every run cached by a hash of its resolved case.
//
//   CACHE/<hash>/           a run directory (engine/run.hpp) of the case whose hash it is
//
// A run whose summary.json says "completed" is a cache hit and is never computed again; one with a
// checkpoint (a sweep that was interrupted or killed) is resumed from it; anything else is computed afresh.
// Runs are bit-identical whatever the thread count (the engine's determinism tests), so the number of
// threads a run gets is not part of its hash.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "engine/case.hpp"
#include "engine/stop_request.hpp"

namespace cohesim::app {

struct Member {
  std::string tag;  // "k=4000,seed=1": what distinguishes it in logs and result tables
  Case c;
};

// The hash of the resolved case (its TOML echo with name and thread count left out), 16 hex digits.
std::string case_hash(const Case& c);

// A member's run directory in the cache: completed only when its summary says so and every file its manifest
// lists matches its length and CRC-32; partial when its checkpoint passes its own checks; damaged otherwise
// (`why` says what failed), and then computed again.
enum class CacheState { missing, partial, completed, damaged };
CacheState cache_state(const std::string& run_dir, std::string* why = nullptr);

struct EnsembleOptions {
  std::string cache;                            // the cache root
  int workers = 0;                              // runs at a time on this rank (0: one per core this rank has)
  int threads = 0;                              // threads per run (0: this rank's cores / workers)
  int cores = 0;                                // the cores this rank has (0: all of the machine's)
  int rank = 0, ranks = 1;                      // this process's share: members i with i % ranks == rank
  std::function<void(const std::string&)> log;  // one line per event (nullptr: stderr)
  StopToken stop;  // asked: the runs under way checkpoint, no new one starts, Interrupted is thrown
};

struct EnsembleReport {
  int hits = 0, resumed = 0, computed = 0;  // by this rank
  std::vector<size_t> mine;                 // the members this rank was responsible for
};

// Makes sure every member of this rank's share is in the cache (InputError naming the member whose run
// fails). Returns what it did.
EnsembleReport run_ensemble(const std::vector<Member>& members, const EnsembleOptions& options);

// Where a member's run lives.
std::string member_dir(const std::string& cache, const Member& m);

}  // namespace cohesim::app
