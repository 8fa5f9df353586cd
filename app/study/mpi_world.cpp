#include "app/study/mpi_world.hpp"

#define OMPI_SKIP_MPICXX 1  // the C API only (OpenMPI would pull in its deprecated C++ bindings)
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

#include <chrono>
#include <cstdlib>
#include <initializer_list>
#include <thread>

namespace cohesim::app {
namespace {

// Started by an MPI launcher: OpenMPI's mpirun, a PMI/PMIx launcher (srun, MPICH's hydra).
bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "PMI_RANK"})
    if (std::getenv(v)) return true;
  return false;
}

// Waits for a non-blocking collective without spinning: a rank that finished its share sleeps while the
// others compute, instead of taking a core from them (MPI's blocking calls busy-poll).
void wait_idle(MPI_Request& request) {
  for (int done = 0;;) {
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (done) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

}  // namespace

MpiWorld::MpiWorld() {
  if (!launched_by_mpi()) return;
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  initialised_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  MPI_Comm node;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank_, MPI_INFO_NULL, &node);
  MPI_Comm_size(node, &local_size_);
  MPI_Comm_free(&node);
}

MpiWorld::~MpiWorld() {
  if (!initialised_) return;
  MPI_Request request;  // every rank here first, idly: MPI_Finalize would wait for the others busily
  MPI_Ibarrier(MPI_COMM_WORLD, &request);
  wait_idle(request);
  MPI_Finalize();
}

bool MpiWorld::all(bool ok) const {
  if (!initialised_) return ok;
  int mine = ok ? 1 : 0, every = 0;
  MPI_Request request;
  MPI_Iallreduce(&mine, &every, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD, &request);
  wait_idle(request);
  return every == 1;
}

int MpiWorld::sum(int value) const {
  if (!initialised_) return value;
  int total = 0;
  MPI_Request request;
  MPI_Iallreduce(&value, &total, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD, &request);
  wait_idle(request);
  return total;
}

}  // namespace cohesim::app
