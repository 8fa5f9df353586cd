#include "video/video_file.hpp"

#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <stdexcept>
#include <system_error>

namespace cohesim::video {

struct VideoWriter::Impl {
  cv::VideoWriter writer;
};

VideoWriter::VideoWriter(const std::string& path, int width, int height, double fps)
    : impl_(std::make_unique<Impl>()), path_(path), partial_(path + ".part.mp4"), width_(width), height_(height) {
  if (width <= 0 || height <= 0 || width % 2 || height % 2)
    throw std::runtime_error("video size " + std::to_string(width) + "x" + std::to_string(height) +
                             " must be positive and even (yuv420p)");
  if (!(fps > 0)) throw std::runtime_error("video frame rate must be positive");
  impl_->writer.open(partial_, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('a', 'v', 'c', '1'), fps,
                     cv::Size(width, height));
  if (!impl_->writer.isOpened()) {
    std::error_code ec;
    std::filesystem::remove(partial_, ec);
    throw std::runtime_error("cannot write the video " + path + " (H.264 encoder or path)");
  }
}

VideoWriter::~VideoWriter() {
  if (impl_ && impl_->writer.isOpened()) {
    impl_->writer.release();
    std::error_code ec;
    std::filesystem::remove(partial_, ec);
  }
}

void VideoWriter::write(const uint8_t* rgb) {
  const cv::Mat view(height_, width_, CV_8UC3, const_cast<uint8_t*>(rgb));
  cv::Mat bgr;
  cv::cvtColor(view, bgr, cv::COLOR_RGB2BGR);
  impl_->writer.write(bgr);
  ++frames_;
}

void VideoWriter::finish() {
  impl_->writer.release();
  std::error_code ec;
  std::filesystem::rename(partial_, path_, ec);
  if (ec) {
    std::filesystem::remove(partial_, ec);
    throw std::runtime_error("cannot move the video into place at " + path_);
  }
}

}  // namespace cohesim::video
