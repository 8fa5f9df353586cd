// The diagnosis's ask/tell protocol over MPI ranks: rank 0 reads the runs and diagnoses, and asks every rank
// for the runs its next step needs; the other ranks wait for what is asked, run their share, and wait again,
// until rank 0 asks for nothing.
#pragma once

#include <vector>

#include "app/study/mpi_world.hpp"
#include "engine/effect.hpp"

namespace cohesim::app {

// What rank 0 asks every rank to run next: per physical candidate, a strength to run its signature again at
// (0: none), or whether to run it on the base's packings it has not been run on. Nothing asked: no step follows.
struct Asked {
  std::vector<double> again;
  std::vector<bool> more_packings;
  bool empty() const { return again.empty() && more_packings.empty(); }
};

// Rank 0's `mine`, told to every rank (a collective): its kind first, then per physical candidate a strength
// as its number of read-again steps (read_again_step), or 1 for more packings.
Asked told_to_ranks(const MpiWorld& world, const Asked& mine, const std::vector<const EffectInfo*>& physical);

}  // namespace cohesim::app
