// The memory a run needs, estimated from the arrays its solvers allocate, against what the machine has: a
// case too big is refused before anything is allocated or written.
#pragma once

#include <cstddef>

#include "engine/case.hpp"

namespace cohesim {

// Bytes a run of `c` with `particles` particles allocates: the particles, their contacts and neighbour
// list and, with the liquid on, the fields of the liquid, the void fraction and the pressure multigrid.
double estimated_run_memory(const Case& c, double particles);

// Bytes this process may still allocate: MemAvailable of /proc/meminfo, lowered by a cgroup's memory.max
// (sysconf's available pages without /proc); 0 when unknown.
double available_memory();

// Throws InputError with the estimate when it exceeds available_memory().
void check_run_memory(const Case& c, double particles);

}  // namespace cohesim
