// Footage: a clip decoded frame by frame with FFmpeg (libavformat/libavcodec, whatever they read: .mp4, .mov,
// .avi; H.264, MJPEG, ...), each frame as RGB with its presentation time from the container, and
// frame-accurate seeking (seek to the key frame before, then decode forward to the asked frame).
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace cohesim::video {

struct FootageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct FootageInfo {
  int width = 0, height = 0;
  double fps = 0.0;       // the stream's average frame rate
  int64_t frames = 0;     // as the container states it (0 when it does not)
  double duration = 0.0;  // s
  std::string codec;
};

struct Frame {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;  // rows top to bottom
  double time = 0.0;         // s, from the stream's start
  int64_t index = 0;         // 0-based, in presentation order
};

class Footage {
 public:
  // Throws FootageError naming the file: missing, empty, not a video FFmpeg reads, no video stream, a
  // codec without a decoder, a still image or a single frame.
  explicit Footage(const std::string& path);
  ~Footage();
  Footage(const Footage&) = delete;
  Footage& operator=(const Footage&) = delete;

  const FootageInfo& info() const { return info_; }
  // The next frame in presentation order; false at the end. Throws FootageError on corrupt data, and at the
  // end when the frames stop more than kLengthTolerance frames short of the length the container states.
  bool next(Frame& frame);
  // Positions the reader so that next() returns frame `index` (0-based). False if beyond the end.
  bool seek(int64_t index);

  static constexpr int64_t kLengthTolerance = 2;  // frames

 private:
  void check_length() const;
  struct Impl;
  std::unique_ptr<Impl> impl_;
  FootageInfo info_;
  std::string path_;
};

}  // namespace cohesim::video
