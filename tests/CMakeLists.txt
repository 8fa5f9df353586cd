find_package(GTest REQUIRED)
include(GoogleTest)

# Packings prepared by tests are cached inside the build tree, never in the user's cache.
set(COHESIM_TEST_ENV "COHESIM_CACHE_DIR=${CMAKE_BINARY_DIR}/test-cache")

add_executable(engine_tests
  engine/test_case.cpp
  engine/test_contact_pair.cpp
  engine/test_wall_contact.cpp
  engine/test_energy.cpp
  engine/test_neighbor_list.cpp
  engine/test_determinism.cpp
  engine/test_packing.cpp
  engine/test_outputs.cpp
)
target_link_libraries(engine_tests PRIVATE cohesim_engine GTest::gtest_main)
target_include_directories(engine_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
gtest_discover_tests(engine_tests PROPERTIES ENVIRONMENT "${COHESIM_TEST_ENV}" DISCOVERY_TIMEOUT 60)

add_executable(app_tests app/test_cli.cpp)
target_link_libraries(app_tests PRIVATE cohesim_engine GTest::gtest_main)
target_compile_definitions(app_tests PRIVATE COHESIM_BINARY="$<TARGET_FILE:cohesim>"
                                             COHESIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(app_tests cohesim)
gtest_discover_tests(app_tests PROPERTIES ENVIRONMENT "${COHESIM_TEST_ENV}" DISCOVERY_TIMEOUT 60)
