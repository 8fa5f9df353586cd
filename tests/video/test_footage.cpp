// Footage decoding: every frame with its container timestamp, frame-accurate seeking, H.264 and MJPEG, and a
// clear error for each kind of bad file.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "video/footage.hpp"
#include "video/frames.hpp"
#include "video/image_io.hpp"
#include "video/video_file.hpp"

namespace fs = std::filesystem;
using namespace cohesim::video;
using cohesim::test::psnr;
const auto pattern = cohesim::test::moving_square;

namespace {

struct Dir {
  fs::path path = fs::temp_directory_path() / ("cohesim-footage-" + std::to_string(::getpid()));
  Dir() { fs::create_directories(path); }
  ~Dir() { fs::remove_all(path); }
};

std::string write_h264(const fs::path& p, int n) {
  VideoWriter v(p.string(), 320, 96, 25.0);
  for (int i = 0; i < n; ++i) v.write(pattern(320, 96, i).data());
  v.finish();
  return p.string();
}

}  // namespace

TEST(Footage, DecodesEveryFrameWithItsTimestampAndSeeksExactly) {
  Dir d;
  const std::string path = write_h264(d.path / "clip.mp4", 30);
  Footage f(path);
  EXPECT_EQ(f.info().width, 320);
  EXPECT_EQ(f.info().height, 96);
  EXPECT_NEAR(f.info().fps, 25.0, 1e-9);
  EXPECT_EQ(f.info().frames, 30);
  EXPECT_EQ(f.info().codec, "h264");
  Frame fr;
  int n = 0;
  while (f.next(fr)) {
    EXPECT_EQ(fr.index, n);
    EXPECT_NEAR(fr.time, n / 25.0, 1e-9);
    EXPECT_GT(psnr(fr.rgb, pattern(320, 96, n)), 35.0) << n;
    ++n;
  }
  EXPECT_EQ(n, 30);
  // Seeking lands on the asked frame, forwards and backwards, away from key frames too.
  for (int target : {17, 3, 29, 0, 12}) {
    ASSERT_TRUE(f.seek(target));
    ASSERT_TRUE(f.next(fr));
    EXPECT_EQ(fr.index, target);
    EXPECT_NEAR(fr.time, target / 25.0, 1e-9);
    EXPECT_GT(psnr(fr.rgb, pattern(320, 96, target)), 35.0) << target;
    EXPECT_LT(psnr(fr.rgb, pattern(320, 96, target + 1)), 30.0) << target;  // not its neighbour
  }
  EXPECT_FALSE(f.seek(30));
}

TEST(Footage, DecodesFramesWhoseRowsAreNoWholeNumberOfVectors) {
  // 118 px: 354-byte RGB rows. swscale's vector writes ran past such rows, and past the frame's buffer on the
  // last one (a heap corruption glibc caught as "malloc(): invalid size" a few frames later).
  Dir d;
  const int w = 118, h = 90;
  VideoWriter v((d.path / "narrow.mp4").string(), w, h, 25.0);
  for (int i = 0; i < 12; ++i) v.write(pattern(w, h, i).data());
  v.finish();
  Footage f((d.path / "narrow.mp4").string());
  Frame fr;
  int n = 0;
  while (f.next(fr)) {
    ASSERT_EQ(fr.rgb.size(), size_t(w * h * 3));
    EXPECT_GT(psnr(fr.rgb, pattern(w, h, n)), 35.0) << n;
    ++n;
  }
  EXPECT_EQ(n, 12);
}

TEST(Footage, ReadsMjpegAvi) {
  Dir d;
  const std::string path = (d.path / "clip.avi").string();
  {
    cv::VideoWriter w(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25.0, cv::Size(320, 96));
    ASSERT_TRUE(w.isOpened());
    for (int i = 0; i < 8; ++i) {
      std::vector<uint8_t> rgb = pattern(320, 96, i);
      cv::Mat bgr;
      cv::cvtColor(cv::Mat(96, 320, CV_8UC3, rgb.data()), bgr, cv::COLOR_RGB2BGR);  // OpenCV writes BGR
      w.write(bgr);
    }
  }
  Footage f(path);
  EXPECT_EQ(f.info().codec, "mjpeg");
  Frame fr;
  int n = 0;
  while (f.next(fr)) EXPECT_GT(psnr(fr.rgb, pattern(320, 96, n++)), 30.0);
  EXPECT_EQ(n, 8);
}

TEST(Footage, BadFilesGiveClearErrors) {
  Dir d;
  auto error_of = [](const fs::path& p) {
    try {
      Footage f(p.string());
      Frame fr;
      while (f.next(fr)) {
      }
    } catch (const FootageError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error_of(d.path / "missing.mp4").find("no such file"), std::string::npos);
  { std::ofstream(d.path / "empty.mp4"); }
  EXPECT_NE(error_of(d.path / "empty.mp4").find("empty file"), std::string::npos);
  { std::ofstream(d.path / "text.mp4") << "this is not a video, only some words in a file"; }
  EXPECT_NE(error_of(d.path / "text.mp4").find("not a video FFmpeg can read"), std::string::npos);
  // Truncated: the first half of a real clip (its index, at the end of an .mp4, is gone).
  const std::string whole = write_h264(d.path / "whole.mp4", 30);
  {
    std::ifstream in(whole, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(d.path / "half.mp4", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  }
  const std::string half = error_of(d.path / "half.mp4");
  EXPECT_NE(half.find("half.mp4"), std::string::npos) << half;
  EXPECT_FALSE(half.empty());
  // An image is not footage: no video stream, or a single frame at most, never a crash.
  EXPECT_NO_THROW(error_of(d.path / "text.mp4"));
}

namespace {

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void write_bytes(const fs::path& p, const std::string& bytes) { std::ofstream(p, std::ios::binary) << bytes; }

// Every frame read; the error that stopped the reading ("" when none) and the frames read before it.
std::string read_all(const fs::path& p, int& frames) {
  frames = 0;
  try {
    Footage f(p.string());
    Frame fr;
    while (f.next(fr)) ++frames;
  } catch (const FootageError& e) {
    return e.what();
  }
  return "";
}

int shell(const std::string& command) { return std::system((command + " >/dev/null 2>&1").c_str()); }

}  // namespace

TEST(Footage, RefusesAClipCutShortOfTheLengthItsContainerStates) {
  // A faststart .mp4 (its index before the frames) cut short keeps its index: FFmpeg opens it and reads the
  // frames that are left, then stops as at a normal end. The container's 30 frames are the reference.
  Dir d;
  const std::string whole = write_h264(d.path / "whole.mp4", 30);
  const fs::path faststart = d.path / "faststart.mp4";
  ASSERT_EQ(shell(std::string(FFMPEG) + " -y -i " + whole + " -c copy -movflags +faststart " + faststart.string()), 0);
  int frames = 0;
  EXPECT_EQ(read_all(faststart, frames), "");
  EXPECT_EQ(frames, 30);
  const std::string bytes = bytes_of(faststart);
  write_bytes(d.path / "cut.mp4", bytes.substr(0, bytes.size() / 2));
  {
    Footage f((d.path / "cut.mp4").string());
    EXPECT_EQ(f.info().frames, 30);  // as the index states
  }
  const std::string cut = read_all(d.path / "cut.mp4", frames);
  EXPECT_NE(cut.find("cut.mp4: its frames end after"), std::string::npos) << cut;
  EXPECT_NE(cut.find("of the 30 its container states"), std::string::npos) << cut;
  EXPECT_EQ(cut.find('\n'), std::string::npos) << cut;
  EXPECT_GT(frames, 0);
  EXPECT_LT(frames, 30 - 2);
  // Seeking past the cut and reading on ends the same way.
  {
    Footage f((d.path / "cut.mp4").string());
    Frame fr;
    ASSERT_TRUE(f.seek(25));
    EXPECT_THROW(f.next(fr), FootageError);
  }
  // Within the tolerance: the last frame's bytes lost.
  write_bytes(d.path / "last.mp4", bytes.substr(0, bytes.size() - 50));
  EXPECT_EQ(read_all(d.path / "last.mp4", frames), "");
  EXPECT_GE(frames, 30 - 2);
}

TEST(Footage, RefusesAStillImageAndASingleFrame) {
  Dir d;
  write_png((d.path / "still.png").string(), 64, 48, pattern(64, 48, 1).data());
  fs::copy(d.path / "still.png", d.path / "still.mp4");
  int frames = 0;
  for (const char* name : {"still.png", "still.mp4"}) {
    const std::string e = read_all(d.path / name, frames);
    EXPECT_NE(e.find(std::string(name) + ": a still image (png), not a video clip"), std::string::npos) << e;
  }
  write_h264(d.path / "one.mp4", 1);
  const std::string one = read_all(d.path / "one.mp4", frames);
  EXPECT_NE(one.find("one.mp4: a single frame, not a video clip"), std::string::npos) << one;
  write_h264(d.path / "two.mp4", 2);  // two frames: a (short) clip
  EXPECT_EQ(read_all(d.path / "two.mp4", frames), "");
  EXPECT_EQ(frames, 2);
}

TEST(Footage, ClipsFromOtherEncodersReachTheirStatedLength) {
  // No false alarm on what other tools write: B-frames and an edit list (libx264's defaults), Matroska's
  // duration without a frame count, QuickTime, MJPEG in AVI, VP9 in WebM.
  Dir d;
  const std::string source = std::string(FFMPEG) + " -y -f lavfi -i testsrc=size=160x120:rate=25 -frames:v 40 ";
  for (const char* out : {"x264.mp4", "x264.mkv", "x264.mov", "mjpeg.avi", "vp9.webm"}) {
    const std::string name(out);
    const std::string codec = name == "mjpeg.avi"  ? "-c:v mjpeg "
                              : name == "vp9.webm" ? "-c:v libvpx-vp9 -deadline realtime "
                                                   : "-c:v libx264 ";
    ASSERT_EQ(shell(source + codec + (d.path / out).string()), 0) << out;
    int frames = 0;
    EXPECT_EQ(read_all(d.path / out, frames), "") << out;
    EXPECT_EQ(frames, 40) << out;
  }
}
