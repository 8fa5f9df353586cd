// Video files: H.264 in .mp4 (OpenCV's FFmpeg backend, fourcc avc1: libx264, yuv420p), written to a
// temporary name and moved into place only when complete. Reading is footage.hpp's.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

namespace cohesim::video {

class VideoWriter {
 public:
  // Throws std::runtime_error naming the path when the encoder cannot be opened (the size must be even).
  VideoWriter(const std::string& path, int width, int height, double fps);
  ~VideoWriter();  // without finish(): the partial file is removed
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  void write(const uint8_t* rgb);  // width × height × 3 bytes, rows top to bottom
  void finish();                   // closes the file and moves it into place
  int frames() const { return frames_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string path_, partial_;
  int width_, height_, frames_ = 0;
};

}  // namespace cohesim::video
