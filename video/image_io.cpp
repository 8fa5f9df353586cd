#include "video/image_io.hpp"

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <system_error>

namespace cohesim::video {

void write_png(const std::string& path, int width, int height, const uint8_t* rgb) {
  const cv::Mat view(height, width, CV_8UC3, const_cast<uint8_t*>(rgb));
  cv::Mat bgr;
  cv::cvtColor(view, bgr, cv::COLOR_RGB2BGR);
  const std::string tmp = path + ".part.png";
  bool ok = false;
  try {
    ok = cv::imwrite(tmp, bgr, {cv::IMWRITE_PNG_COMPRESSION, 1});
  } catch (const cv::Exception&) {
    ok = false;
  }
  std::error_code ec;
  if (ok) std::filesystem::rename(tmp, path, ec);
  if (!ok || ec) {
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error("cannot write " + path);
  }
}

bool read_png(const std::string& path, int& width, int& height, std::vector<uint8_t>& rgb) {
  cv::Mat bgr;
  try {
    bgr = cv::imread(path, cv::IMREAD_COLOR);
  } catch (const cv::Exception&) {
    return false;
  }
  if (bgr.empty()) return false;
  cv::Mat out;
  cv::cvtColor(bgr, out, cv::COLOR_BGR2RGB);
  width = out.cols, height = out.rows;
  rgb.assign(out.data, out.data + size_t(width) * size_t(height) * 3);
  return true;
}

}  // namespace cohesim::video
