# The calibrate and diagnose workflows as library calls over study and film, used by the command line, the
# desktop app and the tests.
add_library(cohesim_workflows STATIC
  calibrate.cpp
  diagnose.cpp
  rank_protocol.cpp
)
target_include_directories(cohesim_workflows PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cohesim_workflows PUBLIC cohesim_film cohesim_study cohesim_engine cohesim_render cohesim_video CLI11::CLI11
                      nlohmann_json::nlohmann_json)
