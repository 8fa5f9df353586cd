# The renderer (OpenGL 3.3 core; GLFW window and OSMesa off-screen backends) arrives with the render issue.
# The target exists so the layout and the link graph are fixed from the start: render reads engine state.
add_library(cohesim_render INTERFACE)
target_link_libraries(cohesim_render INTERFACE cohesim_engine)
