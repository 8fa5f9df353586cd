# The study logic without graphics (calibration statistics, ensembles, measured tables, run metrics): its own
# library, so that the tests link it directly.
find_package(OpenMP REQUIRED)
add_library(cohesim_study STATIC
  calibration.cpp
  diagnosis.cpp
  ensemble.cpp
  read_again.cpp
  run_metrics.cpp
  velocity_table.cpp
)
target_include_directories(cohesim_study PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cohesim_study PUBLIC cohesim_engine Eigen3::Eigen nlohmann_json::nlohmann_json PRIVATE OpenMP::OpenMP_CXX)

# Experiments on film: footage calibrations, clips measured frame by frame, runs filmed through a clip's
# camera, the measurement-side effects and the synthetic experiments made with them (linked by the tests).
add_library(cohesim_filming STATIC
  footage_calibration.cpp
  footage_series.cpp
  filmed_run.cpp
  measurement_model.cpp
  experiment_reading.cpp
  snapshot_readings.cpp
  diagnosis_report.cpp
  blob_map.cpp
  synthetic_experiment.cpp
  view_set.cpp
)
target_include_directories(cohesim_filming PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cohesim_filming PUBLIC cohesim_study cohesim_engine cohesim_render cohesim_video PRIVATE tomlplusplus::tomlplusplus)

# What a user runs: the cohesim command line.
add_executable(cohesim
  main.cpp
  cmd_run.cpp
  cmd_keys.cpp
  cmd_liggghts.cpp
  cmd_validate.cpp
  cmd_render.cpp
  cmd_measure.cpp
  cmd_compare.cpp
  cmd_synth.cpp
  cmd_calibrate.cpp
  cmd_effects.cpp
  cmd_diagnose.cpp
  cmd_gui.cpp
  mpi_world.cpp
  study_ranks.cpp
  gui/desktop.cpp
  gui/diagnose_panel.cpp
  gui/footage_view.cpp
  gui/lessons.cpp
  gui/live_run.cpp
  gui/plot.cpp
  gui/script.cpp
  liggghts_export.cpp
)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)  # Debian's libimgui.a holds the GLFW and OpenGL3 backends
find_package(glfw3 REQUIRED)
find_package(MPI REQUIRED COMPONENTS C)  # OpenMPI: calibration ensembles across ranks
target_include_directories(cohesim PRIVATE ${PROJECT_SOURCE_DIR} /usr/include/imgui/backends)
target_compile_definitions(cohesim PRIVATE COHESIM_ASSETS="${PROJECT_SOURCE_DIR}/assets")  # the GUI's presets
target_link_libraries(cohesim PRIVATE cohesim_filming cohesim_study cohesim_engine cohesim_render cohesim_video CLI11::CLI11 tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json PkgConfig::IMGUI glfw MPI::MPI_C OpenMP::OpenMP_CXX ${CMAKE_DL_LIBS})
