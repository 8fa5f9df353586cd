# The desktop app: live runs, footage beside them, the lessons and the diagnosis panel (Dear ImGui on GLFW).
find_package(PkgConfig REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)  # Debian's libimgui.a holds the GLFW and OpenGL3 backends
find_package(glfw3 REQUIRED)
add_library(cohesim_gui STATIC
  desktop.cpp
  diagnose_panel.cpp
  footage_view.cpp
  lessons.cpp
  live_run.cpp
  plot.cpp
  script.cpp
)
target_include_directories(cohesim_gui PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE /usr/include/imgui/backends)
target_compile_definitions(cohesim_gui PRIVATE COHESIM_ASSETS="${PROJECT_SOURCE_DIR}/assets")  # the presets
target_link_libraries(cohesim_gui PUBLIC cohesim_workflows cohesim_film cohesim_engine cohesim_render cohesim_video
                      PkgConfig::IMGUI glfw ${CMAKE_DL_LIBS} PRIVATE OpenMP::OpenMP_CXX)
