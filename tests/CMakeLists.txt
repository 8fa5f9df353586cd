find_package(GTest REQUIRED)
include(GoogleTest)

# Packings prepared by tests are cached inside the build tree, never in the user's cache.
# Tests run two at a time (ctest -j2) on two cores, one core each: with OMP_NUM_THREADS=1 the liquid's loops,
# the DEM and an ensemble's runs take one thread (a test that asks for more threads still gets them).
set(COHESIM_TEST_CACHE "COHESIM_CACHE_DIR=${CMAKE_BINARY_DIR}/test-cache")
set(COHESIM_TEST_ENV "${COHESIM_TEST_CACHE};OMP_NUM_THREADS=1")
# gtest_discover_tests writes its PROPERTIES out as words, so a list value loses its second item
# (OMP_NUM_THREADS=1 became a property name and was dropped): there each variable is its own property.
set(COHESIM_GTEST_PROPERTIES ENVIRONMENT "${COHESIM_TEST_CACHE}" ENVIRONMENT_MODIFICATION "OMP_NUM_THREADS=set:1")

add_executable(engine_tests
  engine/test_effects.cpp
  engine/test_piecewise_linear.cpp
  engine/test_effect_physics.cpp
  engine/test_case.cpp
  engine/test_cfdem_options.cpp
  engine/test_momentum_schemes.cpp
  engine/test_checked_files.cpp
  engine/test_clusters.cpp
  engine/test_contact_pair.cpp
  engine/test_coupling.cpp
  engine/test_wall_contact.cpp
  engine/test_energy.cpp
  engine/test_fluid.cpp
  engine/test_neighbor_list.cpp
  engine/test_determinism.cpp
  engine/test_packing.cpp
  engine/test_outputs.cpp
  engine/test_particle_files.cpp
  engine/test_fuzz_inputs.cpp
)
target_link_libraries(engine_tests PRIVATE cohesim_engine GTest::gtest_main)
target_include_directories(engine_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(engine_tests PRIVATE COHESIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")  # the shipped cases
gtest_discover_tests(engine_tests PROPERTIES ${COHESIM_GTEST_PROPERTIES} DISCOVERY_TIMEOUT 60)

add_executable(render_tests render/test_render.cpp)
target_link_libraries(render_tests PRIVATE cohesim_render GTest::gtest_main)
target_include_directories(render_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
gtest_discover_tests(render_tests PROPERTIES ${COHESIM_GTEST_PROPERTIES} DISCOVERY_TIMEOUT 60)

# The window backend needs a display: its test runs under a virtual X server (xvfb-run).
add_executable(window_tests render/test_window.cpp)
target_link_libraries(window_tests PRIVATE cohesim_render GTest::gtest_main)
find_program(XVFB_RUN xvfb-run REQUIRED)
add_test(NAME Window.SameFrameOnScreenAndOffScreen COMMAND ${XVFB_RUN} -a $<TARGET_FILE:window_tests>)
set_tests_properties(Window.SameFrameOnScreenAndOffScreen PROPERTIES ENVIRONMENT "${COHESIM_TEST_ENV}")

find_package(OpenCV REQUIRED COMPONENTS core imgproc videoio)  # a test writes MJPEG through OpenCV
add_executable(video_tests video/test_video.cpp video/test_footage.cpp video/test_blob_metrics.cpp)
target_link_libraries(video_tests PRIVATE cohesim_video opencv_videoio opencv_imgproc opencv_core GTest::gtest_main)
target_include_directories(video_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
find_program(FFPROBE ffprobe REQUIRED)
find_program(FFMPEG ffmpeg REQUIRED)  # remuxes test clips (faststart) and encodes them as other tools do
target_compile_definitions(video_tests PRIVATE FFPROBE="${FFPROBE}" FFMPEG="${FFMPEG}")
gtest_discover_tests(video_tests PROPERTIES ${COHESIM_GTEST_PROPERTIES} DISCOVERY_TIMEOUT 60)

# Across libraries: simulation state → render → image metrics.
add_executable(pipeline_tests pipeline/test_image_route.cpp pipeline/test_measurement_effects.cpp pipeline/test_blob_map.cpp)
target_link_libraries(pipeline_tests PRIVATE cohesim_film cohesim_render cohesim_video GTest::gtest_main)
target_compile_definitions(pipeline_tests PRIVATE COHESIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(pipeline_tests PROPERTIES ${COHESIM_GTEST_PROPERTIES} DISCOVERY_TIMEOUT 60)

add_executable(app_tests app/test_cli.cpp app/test_run_directory.cpp app/test_calibration.cpp app/test_calibrate.cpp
                         app/test_diagnosis.cpp app/test_read_again.cpp app/test_diagnosis_mixture.cpp app/test_ensemble.cpp app/test_diagnose.cpp app/test_fuzz_footage_inputs.cpp app/test_workflows.cpp
                         app/test_comparison_figure.cpp)
target_link_libraries(app_tests PRIVATE cohesim_workflows cohesim_film cohesim_study cohesim_engine cohesim_video GTest::gtest_main)
target_include_directories(app_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(app_tests PRIVATE COHESIM_BINARY="$<TARGET_FILE:cohesim>"
                                             COHESIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FFMPEG="${FFMPEG}")
add_dependencies(app_tests cohesim)
if(COHESIM_SANITIZE)
  target_compile_definitions(app_tests PRIVATE COHESIM_SANITIZE=1)
endif()
gtest_discover_tests(app_tests PROPERTIES ${COHESIM_GTEST_PROPERTIES} DISCOVERY_TIMEOUT 60)

# Longer validations, run on their own (build/tests/validation_tests), not by ctest.
add_executable(validation_tests validation/test_calibrate_coverage.cpp)
target_link_libraries(validation_tests PRIVATE cohesim_engine GTest::gtest_main)
target_include_directories(validation_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(validation_tests PRIVATE COHESIM_BINARY="$<TARGET_FILE:cohesim>")
add_dependencies(validation_tests cohesim)

# ParaView's own reader (VTK's XML reader, from python3-vtk9) opens the snapshots.
# Debian's interpreter, where python3-vtk9 lives (not a python3 earlier on PATH, e.g. pyenv's).
find_program(PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
add_test(NAME Snapshots.OpenWithVtkReader
         COMMAND ${PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/app/check_snapshots_with_vtk.py $<TARGET_FILE:cohesim>
                 ${CMAKE_BINARY_DIR}/test-scratch/vtk)
set_tests_properties(Snapshots.OpenWithVtkReader PROPERTIES ENVIRONMENT "${COHESIM_TEST_ENV}")

# The DEM peer: a cohesive pair comes to rest at the same overlap in cohesim and in LIGGGHTS 3.8, run live
# from the same case files (sjkr2 at k = 4000/5000/6000, sjkr at 4000; tolerance 0.5%).
add_test(NAME Liggghts.PairRestingOverlapAgrees
         COMMAND ${PROJECT_SOURCE_DIR}/bench/peers/liggghts/crosscheck.sh --pairs-only ${CMAKE_BINARY_DIR}/test-scratch/liggghts)
set_tests_properties(Liggghts.PairRestingOverlapAgrees PROPERTIES
                     ENVIRONMENT "${COHESIM_TEST_ENV};COHESIM=$<TARGET_FILE:cohesim>")

# The sources are as clang-format (the tree's .clang-format) writes them: drift fails the README's test command.
find_program(CLANG_FORMAT NAMES clang-format-14 clang-format REQUIRED)
add_test(NAME Format.TheSourcesAreAsClangFormatWritesThem
         COMMAND bash -c "find engine app render video tests bench -name '*.cpp' -o -name '*.hpp' -o -name '*.h' | sort | xargs '${CLANG_FORMAT}' --dry-run --Werror"
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
