# Footage and frames: image files and H.264 video (OpenCV's FFmpeg backend); the image-based blob metrics
# arrive with the footage issue. video never links the engine: it works on plain images.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
add_library(cohesim_video STATIC image_io.cpp video_file.cpp)
target_include_directories(cohesim_video PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cohesim_video PRIVATE opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio)
