// Still images: PNG files of rendered frames (OpenCV's encoder).
#pragma once

#include <cstdint>
#include <string>

namespace cohesim::video {

// Writes an RGB image (rows top to bottom, 3 bytes a pixel) as PNG, atomically (a temporary file renamed
// into place). Throws std::runtime_error naming the path when it cannot be written.
void write_png(const std::string& path, int width, int height, const uint8_t* rgb);

}  // namespace cohesim::video
