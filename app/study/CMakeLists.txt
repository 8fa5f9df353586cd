# Studies over many runs without graphics: ensembles and their cache, the calibration and diagnosis statistics,
# the read-again check, and the MPI world the ensembles' runs are shared over.
find_package(MPI REQUIRED COMPONENTS C)  # OpenMPI: calibration ensembles across ranks
add_library(cohesim_study STATIC
  calibration.cpp
  diagnosis.cpp
  diagnosis_alike.cpp
  diagnosis_checks.cpp
  diagnosis_distributions.cpp
  diagnosis_grids.cpp
  diagnosis_mixture.cpp
  diagnosis_power.cpp
  diagnosis_response.cpp
  diagnosis_single.cpp
  ensemble.cpp
  read_again.cpp
  mpi_world.cpp
  study_ranks.cpp
)
target_include_directories(cohesim_study PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cohesim_study PUBLIC cohesim_engine Eigen3::Eigen nlohmann_json::nlohmann_json
                      PRIVATE Boost::headers MPI::MPI_C OpenMP::OpenMP_CXX)
