// The cores this process may use: the machine's, or fewer when OMP_NUM_THREADS says so (a batch scheduler's
// share of a node, or ctest running two tests at a time on two cores). OpenMP reads the variable itself;
// omp_get_max_threads() is its answer, omp_get_num_procs() the machine's.
#pragma once

#include <omp.h>

#include <algorithm>

namespace cohesim {

inline int available_cores() { return std::max(1, std::min(omp_get_num_procs(), omp_get_max_threads())); }

}  // namespace cohesim
