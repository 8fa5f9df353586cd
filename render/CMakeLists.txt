# The renderer: OpenGL 3.3 core, drawing a read-only scene (render/scene.hpp) through a camera. The GL entry
# points come from a glad loader generated at build time (Debian's python3-glad, offline with
# --reproducible) and resolved through each backend's own lookup, so no libGL dispatcher is linked in.
find_program(GLAD_EXECUTABLE glad REQUIRED)
set(GLAD_DIR ${CMAKE_CURRENT_BINARY_DIR}/glad)
add_custom_command(
  OUTPUT ${GLAD_DIR}/src/gl.c ${GLAD_DIR}/include/glad/gl.h
  COMMAND ${GLAD_EXECUTABLE} --quiet --reproducible --api gl:core=3.3 --out-path ${GLAD_DIR} c
  COMMENT "Generating the OpenGL 3.3 core loader (glad)"
  VERBATIM)
add_library(cohesim_glad STATIC ${GLAD_DIR}/src/gl.c)
target_include_directories(cohesim_glad PUBLIC ${GLAD_DIR}/include)

find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(glfw3 REQUIRED)

add_library(cohesim_render STATIC
  camera.cpp
  chart.cpp
  colour_map.cpp
  figure.cpp
  context_glfw.cpp
  context_osmesa.cpp
  gl_context.cpp
  gl_program.cpp
  overlay.cpp
  render_target.cpp
  renderer.cpp
  snapshot.cpp
)
target_include_directories(cohesim_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cohesim_render PUBLIC cohesim_engine Eigen3::Eigen PRIVATE cohesim_glad PkgConfig::OSMESA glfw)
