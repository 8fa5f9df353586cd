// The cores this process may use: the machine's, or fewer when OMP_NUM_THREADS says so (a batch scheduler's
// share of a node, or ctest running two tests at a time on two cores). OpenMP reads the variable itself;
// omp_get_max_threads() is its answer, omp_get_num_procs() the machine's.
#pragma once

#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <string>

#include "engine/errors.hpp"

namespace cohesim {

inline int available_cores() { return std::max(1, std::min(omp_get_num_procs(), omp_get_max_threads())); }

// Threads a run may ask for: a few per core of the machine. Beyond that threads only wait on each other (and
// libgomp fails to start about 10^5 of them).
constexpr int kMaxThreadsPerCore = 4;
inline int64_t max_threads() { return int64_t(kMaxThreadsPerCore) * std::max(1, omp_get_num_procs()); }

// Refuses a thread count (a case key or an option, named by `what`) below 0 or above max_threads().
inline void check_thread_count(const std::string& what, int64_t threads) {
  if (threads >= 0 && threads <= max_threads()) return;
  throw InputError(what + " = " + std::to_string(threads) + ": must be from 0 (all cores) to " +
                   std::to_string(max_threads()) + " (" + std::to_string(kMaxThreadsPerCore) + " per core of the " +
                   std::to_string(omp_get_num_procs()) + " of this machine)");
}

}  // namespace cohesim
