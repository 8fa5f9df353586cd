# What a user runs: the cohesim command line.
add_executable(cohesim
  main.cpp
  cmd_run.cpp
  cmd_keys.cpp
)
target_link_libraries(cohesim PRIVATE cohesim_engine CLI11::CLI11)
