#include "app/study/study_ranks.hpp"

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

EnsembleReport run_on_ranks(const MpiWorld& world, const std::vector<Member>& members, const EnsembleOptions& options,
                            const std::string& label) {
  std::string failure;
  bool interrupted = false;
  EnsembleReport rep;
  try {
    rep = run_ensemble(members, options);
  } catch (const Interrupted& ex) {
    failure = ex.what(), interrupted = true;
  } catch (const std::exception& ex) {
    failure = ex.what();
  }
  if (!world.all(failure.empty())) {
    if (interrupted) throw Interrupted(failure);
    throw InputError(failure.empty() ? "another rank failed (see its message)" : failure);
  }
  char line[200];
  std::snprintf(line, sizeof line, "rank %d/%d: %s%s%zu members, %d cached, %d resumed, %d computed", world.rank(),
                world.size(), label.c_str(), label.empty() ? "" : ": ", rep.mine.size(), rep.hits, rep.resumed,
                rep.computed);
  if (options.log)
    options.log(line);
  else
    std::fprintf(stderr, "%s\n", line);
  return rep;
}

}  // namespace cohesim::app
