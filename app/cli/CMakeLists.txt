# What a user runs: the cohesim command line, one file per command.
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
)
# The binary stays at build/app/cohesim, where the README, the scripts and the tests find it.
set_target_properties(cohesim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/app)
target_compile_definitions(cohesim PRIVATE COHESIM_ASSETS="${PROJECT_SOURCE_DIR}/assets")  # the default footage
target_link_libraries(cohesim PRIVATE cohesim_gui cohesim_workflows cohesim_interop cohesim_film cohesim_study
                      cohesim_engine cohesim_render cohesim_video CLI11::CLI11 tomlplusplus::tomlplusplus
                      nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
