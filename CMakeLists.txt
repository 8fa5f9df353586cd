cmake_minimum_required(VERSION 3.25)
project(cohesim VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# The CPU the Release build targets (-march). x86-64-v3 (AVX2 and FMA) makes the same binary on every machine
# that has them, and so the same runs. The DEM is chaotic: builds for two CPUs (native Zen 3 and x86-64-v3)
# part in the last digits at the first output and by 0.1 mm in the tiny case's front at 0.3 s, so that a
# run cache, the tests' fitted numbers and the README's would hold on one kind of machine only. "native"
# optimises for this machine alone.
set(COHESIM_ARCH "x86-64-v3" CACHE STRING "-march of the Release build: x86-64-v3 (the same runs on every such machine), native, or empty (the compiler's default)")
# -fno-math-errno and -fno-trapping-math change no result: they let the compiler compute a square root or a
# division that a branch may not need, so that the contact loop (contact_batch.hpp) is vectorised. Without
# the second, GCC 12 turns its selects back into branches and leaves it scalar.
add_compile_options(-Wall -Wextra -fno-math-errno -fno-trapping-math)
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
if(COHESIM_ARCH STREQUAL "x86-64-v3")
  file(WRITE ${CMAKE_BINARY_DIR}/cpu_check.cpp "int main() { return __builtin_cpu_supports(\"x86-64-v3\") ? 0 : 1; }\n")
  try_run(cohesim_cpu_run cohesim_cpu_compiles ${CMAKE_BINARY_DIR}/cpu_check ${CMAKE_BINARY_DIR}/cpu_check.cpp COMPILE_DEFINITIONS -march=x86-64-v3)
  if(NOT cohesim_cpu_compiles OR NOT cohesim_cpu_run EQUAL 0)
    message(FATAL_ERROR "this CPU lacks x86-64-v3 (AVX2, FMA): configure with -DCOHESIM_ARCH=native (its runs will differ from other machines')")
  endif()
endif()
if(COHESIM_ARCH)
  add_compile_options($<$<CONFIG:Release>:-march=${COHESIM_ARCH}>)
endif()
# What the packing and run caches name besides the case: another build's packings and runs are other draws
# of it. The Release x86-64-v3 build is the reference and adds nothing to the keys; "native" is resolved to the
# CPU the compiler chose (e.g. znver3), since two machines' native builds differ too.
set(cohesim_target "${COHESIM_ARCH}")
if(COHESIM_ARCH STREQUAL "native")
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -march=native -Q --help=target OUTPUT_VARIABLE cohesim_q ERROR_QUIET)
  string(REGEX MATCH "-march=[ \t]+([A-Za-z0-9_.-]+)" cohesim_m "${cohesim_q}")
  set(cohesim_target "native-${CMAKE_MATCH_1}")
elseif(NOT COHESIM_ARCH)
  set(cohesim_target "default")
endif()
# AddressSanitizer and UndefinedBehaviorSanitizer over everything, tests included (docs/building.md). Any
# undefined behaviour stops the program; the build is its own cache key, as its arithmetic may differ.
option(COHESIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(COHESIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
  set(cohesim_target "${cohesim_target}+sanitize")
  add_library(cohesim_leak_suppressions OBJECT tests/sanitizer/leak_suppressions.cpp)
  link_libraries(cohesim_leak_suppressions)  # every program made after this line
endif()
set(COHESIM_BUILD_TARGET "${CMAKE_BUILD_TYPE}/${cohesim_target}")
message(STATUS "cohesim build target (named by the caches unless Release/x86-64-v3): ${COHESIM_BUILD_TARGET}")

find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)  # Boost.Math (header-only): the diagnosis's distributions
find_package(ZLIB REQUIRED)  # CRC-32 of the files cohesim reads back

enable_testing()

add_subdirectory(engine)
add_subdirectory(render)
add_subdirectory(video)
add_subdirectory(app)
add_subdirectory(tests)
add_subdirectory(bench)
