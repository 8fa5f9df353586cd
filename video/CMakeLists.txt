# Footage and frames: footage decoding with frame-accurate seeking (FFmpeg's libraries), image files and
# H.264 video writing (OpenCV and its FFmpeg backend). video never links the engine: it works on plain images.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavformat libavcodec libavutil libswscale)
add_library(cohesim_video STATIC blob_metrics.cpp footage.cpp image_io.cpp optics.cpp video_file.cpp)
target_include_directories(cohesim_video PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cohesim_video PRIVATE opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio PkgConfig::LIBAV)
