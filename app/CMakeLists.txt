# The application, in rooms that match its libraries, lowest layer first; nothing includes upward:
#   interop, study  →  film  →  workflows  →  gui  →  cli (whose `gui` command opens the app)
find_package(OpenMP REQUIRED)
add_subdirectory(interop)
add_subdirectory(study)
add_subdirectory(film)
add_subdirectory(workflows)
add_subdirectory(gui)
add_subdirectory(cli)
