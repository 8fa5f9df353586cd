// The MPI world of a study command: the ranks of `mpirun -n N cohesim ...` (or srun under Slurm), or a
// world of one when cohesim was started without a launcher (MPI is then not initialised at all).
#pragma once

namespace cohesim::app {

class MpiWorld {
 public:
  MpiWorld();
  // A world of this process alone, whatever started it (the desktop app's diagnoses): MPI is not initialised.
  struct Alone {};
  explicit MpiWorld(Alone) {}
  ~MpiWorld();
  MpiWorld(const MpiWorld&) = delete;
  MpiWorld& operator=(const MpiWorld&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }
  // The ranks on this machine (the launcher's local size; 1 without a launcher).
  int local_size() const { return local_size_; }
  // Whether every rank says ok (a collective: every rank must call it; a rank waiting for the others sleeps).
  bool all(bool ok) const;
  // The sum over the ranks (a collective).
  int sum(int value) const;

 private:
  bool initialised_ = false;
  int rank_ = 0, size_ = 1, local_size_ = 1;
};

}  // namespace cohesim::app
