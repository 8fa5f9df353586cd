# Benchmarks: built with the project, run by the scripts in this folder, never as tests.
add_executable(bench_fluid_step fluid_step.cpp)
target_link_libraries(bench_fluid_step PRIVATE cohesim_engine)
add_executable(bench_render_frame render_frame.cpp)
target_link_libraries(bench_render_frame PRIVATE cohesim_render)
add_executable(bench_measure_frame measure_frame.cpp)
target_link_libraries(bench_measure_frame PRIVATE cohesim_video)
add_executable(bench_chart_csv chart_csv.cpp)
target_link_libraries(bench_chart_csv PRIVATE cohesim_render cohesim_video)
