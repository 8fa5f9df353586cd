// Still images: PNG files of rendered frames and plots (OpenCV's codecs).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace cohesim::video {

// Writes an RGB image (rows top to bottom, 3 bytes a pixel) as PNG, atomically (a temporary file renamed
// into place). Throws std::runtime_error naming the path when it cannot be written.
void write_png(const std::string& path, int width, int height, const uint8_t* rgb);
// Reads a PNG (or any image OpenCV decodes) as RGB, rows top to bottom; false when it cannot.
bool read_png(const std::string& path, int& width, int& height, std::vector<uint8_t>& rgb);

}  // namespace cohesim::video
