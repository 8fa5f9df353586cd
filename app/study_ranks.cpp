#include "app/study_ranks.hpp"

#include <algorithm>
#include <cstdio>
#include <exception>

#include "engine/cores.hpp"
#include "engine/errors.hpp"

namespace cohesim::app {

EnsembleOptions rank_ensemble_options(const MpiWorld& world, const std::string& cache, int workers, int threads) {
  check_thread_count("--workers", workers);
  check_thread_count("--threads", threads);
  EnsembleOptions eo;
  eo.cache = cache, eo.workers = workers, eo.threads = threads, eo.rank = world.rank(), eo.ranks = world.size();
  eo.cores = std::max(1, available_cores() / world.local_size());
  return eo;
}

EnsembleReport run_on_ranks(const MpiWorld& world, const std::vector<Member>& members, const EnsembleOptions& options, const std::string& label) {
  std::string failure;
  EnsembleReport rep;
  try {
    rep = run_ensemble(members, options);
  } catch (const std::exception& ex) {
    failure = ex.what();
  }
  if (!world.all(failure.empty())) throw InputError(failure.empty() ? "another rank failed (see its message)" : failure);
  std::fprintf(stderr, "rank %d/%d: %s%s%zu members, %d cached, %d resumed, %d computed\n", world.rank(), world.size(), label.c_str(), label.empty() ? "" : ": ",
               rep.mine.size(), rep.hits, rep.resumed, rep.computed);
  return rep;
}

}  // namespace cohesim::app
