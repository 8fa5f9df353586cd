// The runs of a study command (calibrate, diagnose) on every rank of its MPI world: the ensemble options
// for this machine's share of cores, and an ensemble run by all ranks together, each its share, where a
// failure on any rank stops every rank and each rank logs what it found in the cache and what it computed.
#pragma once

#include <string>
#include <vector>

#include "app/study/ensemble.hpp"
#include "app/study/mpi_world.hpp"

namespace cohesim::app {

// The machine's cores shared by its ranks; workers and threads as asked (0: automatic).
EnsembleOptions rank_ensemble_options(const MpiWorld& world, const std::string& cache, int workers, int threads);

// A collective: every rank must call it. Logs "rank R/N: [LABEL: ]M members, H cached, S resumed, C computed"
// on stderr; InputError on every rank when any rank failed (its own message where it failed).
EnsembleReport run_on_ranks(const MpiWorld& world, const std::vector<Member>& members, const EnsembleOptions& options,
                            const std::string& label = "");

}  // namespace cohesim::app
