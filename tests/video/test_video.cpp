// H.264 .mp4 round trip: frame count, timestamps and content survive encode → decode; a failed or
// abandoned encode leaves no file behind.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "video/footage.hpp"
#include "video/frames.hpp"
#include "video/video_file.hpp"

namespace fs = std::filesystem;
using namespace cohesim::video;
using cohesim::test::psnr;
const auto pattern = cohesim::test::moving_square;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("cohesim-video-" + name + "-" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST(Video, EncodeDecodeRoundTripsFramesTimesAndContent) {
  const fs::path dir = scratch("roundtrip");
  const int w = 320, h = 240, n = 30;
  const std::string path = (dir / "v.mp4").string();
  {
    VideoWriter v(path, w, h, 25.0);
    for (int i = 0; i < n; ++i) v.write(pattern(w, h, i).data());
    EXPECT_FALSE(fs::exists(path));  // in place only when complete
    v.finish();
  }
  Footage clip(path);  // the project's decoder (FFmpeg's libraries)
  EXPECT_EQ(clip.info().frames, n);
  EXPECT_EQ(clip.info().width, w);
  EXPECT_EQ(clip.info().height, h);
  EXPECT_NEAR(clip.info().fps, 25.0, 1e-6);
  std::vector<Frame> frames;
  for (Frame f; clip.next(f);) frames.push_back(f);
  ASSERT_EQ(int(frames.size()), n);
  for (int i = 0; i < n; ++i) {
    EXPECT_NEAR(frames[size_t(i)].time, i / 25.0, 1e-3) << i;
    EXPECT_GT(psnr(frames[size_t(i)].rgb, pattern(w, h, i)), 35.0) << i;
  }
  // Every frame's timestamp as the file stores it (FFmpeg's own reader): i/25 s, the last ones included.
  const std::string cmd =
      std::string(FFPROBE) + " -v error -select_streams v -show_entries frame=pts_time -of csv=p=0 " + path;
  FILE* pipe = popen(cmd.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::vector<double> pts;
  char line[256];
  while (std::fgets(line, sizeof line, pipe))  // "0.040000" (the first may carry a trailing comma)
    if (double t = 0; std::sscanf(line, "%lf", &t) == 1) pts.push_back(t);
  pclose(pipe);
  ASSERT_EQ(int(pts.size()), n);
  for (int i = 0; i < n; ++i) EXPECT_NEAR(pts[size_t(i)], i / 25.0, 1e-6) << i;
  // A frame compared with its neighbour is clearly worse: the check sees content, not just noise.
  EXPECT_LT(psnr(frames[10].rgb, pattern(w, h, 14)), 30.0);
  fs::remove_all(dir);
}

TEST(Video, AbandonedOrImpossibleEncodesLeaveNoFile) {
  const fs::path dir = scratch("abandon");
  const std::string path = (dir / "v.mp4").string();
  {
    VideoWriter v(path, 64, 48, 25.0);
    v.write(pattern(64, 48, 0).data());
  }  // no finish(): dropped
  EXPECT_TRUE(fs::is_empty(dir));
  EXPECT_THROW(VideoWriter((dir / "odd.mp4").string(), 63, 48, 25.0), std::runtime_error);
  EXPECT_THROW(VideoWriter((dir / "missing" / "v.mp4").string(), 64, 48, 25.0), std::runtime_error);
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir);
}
