# Other codes' files: the LIGGGHTS input deck and its dumps.
add_library(cohesim_interop STATIC liggghts_export.cpp)
target_include_directories(cohesim_interop PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cohesim_interop PUBLIC cohesim_engine)
