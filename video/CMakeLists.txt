# Footage and frames: image files now (OpenCV); decode/encode and the image-based blob metrics arrive with
# the footage issue. video never links the engine: it works on plain images.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
add_library(cohesim_video STATIC image_io.cpp)
target_include_directories(cohesim_video PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cohesim_video PRIVATE opencv_core opencv_imgproc opencv_imgcodecs)
