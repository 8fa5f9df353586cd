# Experiments on film: footage calibrations, clips measured frame by frame, runs filmed through a clip's
# camera, the observables read from runs and tables, the measurement-side effects, the synthetic experiments
# made with them, and the diagnosis report that draws them.
add_library(cohesim_film STATIC
  footage_calibration.cpp
  footage_series.cpp
  filmed_run.cpp
  measurement_model.cpp
  experiment_reading.cpp
  snapshot_readings.cpp
  diagnosis_report.cpp
  blob_map.cpp
  comparison_figure.cpp
  synthetic_experiment.cpp
  view_set.cpp
  run_metrics.cpp
  velocity_table.cpp
)
target_include_directories(cohesim_film PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cohesim_film PUBLIC cohesim_study cohesim_engine cohesim_render cohesim_video
                      PRIVATE tomlplusplus::tomlplusplus)
