// The comparison video read as a person reads it: a clip made from a run and that run's own simulation put the
// blob at the same rows of their two panels; every panel's title is there and large enough; the slice's colour
// bar says the same thing in the first frame as in the last.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "app/cli_helpers.hpp"
#include "fixtures/tiny_liquid.hpp"
#include "render/figure.hpp"
#include "video/footage.hpp"

namespace fs = std::filesystem;
using cohesim::render::PanelRect;
using cohesim::test::run_cli;
using cohesim::test::Scratch;

namespace {

// The grey level of a pixel of a frame.
int grey(const cohesim::video::Frame& f, int x, int y) {
  const uint8_t* p = &f.rgb[(size_t(y) * size_t(f.width) + size_t(x)) * 3];
  return (int(p[0]) + int(p[1]) + int(p[2])) / 3;
}

// The mean row of the dark pixels (grey < 160) inside r; NaN when there are none.
double dark_row(const cohesim::video::Frame& f, const PanelRect& r) {
  double sum = 0;
  long n = 0;
  for (int y = int(std::ceil(r.y0)); y < int(r.y1); ++y)
    for (int x = int(std::ceil(r.x0)); x < int(r.x1); ++x)
      if (grey(f, x, y) < 160) sum += y, ++n;
  return n ? sum / double(n) : std::nan("");
}

// The rows of r that hold a dark pixel (grey < 128): their count and their extent (last − first + 1).
std::pair<int, int> dark_rows(const cohesim::video::Frame& f, const PanelRect& r) {
  int count = 0, first = -1, last = -1;
  for (int y = int(std::ceil(r.y0)); y < int(r.y1); ++y) {
    bool any = false;
    for (int x = int(std::ceil(r.x0)); x < int(r.x1) && !any; ++x) any = grey(f, x, y) < 128;
    if (!any) continue;
    ++count, last = y;
    if (first < 0) first = y;
  }
  return {count, first < 0 ? 0 : last - first + 1};
}

struct Comparison {
  Scratch s{"comparison-figure"};
  std::vector<cohesim::video::Frame> frames;
  Comparison() {
    const std::string c = s.write("tiny.toml", cohesim::test::kTinyLiquidToml);
    const fs::path run = s.dir / "run";
    const auto r = run_cli("run " + c +
                           " --set run.duration=0.16 --set output.snapshot_every=0.04 --set output.slice_every=0.04 "
                           "--quiet --out " +
                           run.string());
    EXPECT_EQ(r.status, 0) << r.output;
    const std::string calib = s.write("clip.mp4.calib.toml", "mm_per_px = 0.05\nsurface_row = 20\nrelease_time = 0\n");
    const fs::path clip = s.dir / "clip.mp4";
    EXPECT_EQ(run_cli("render " + run.string() + " --views front --size 480x540 --plain --fps 25 --calib " + calib +
                      " --video " + clip.string() + " --out " + (s.dir / "f").string())
                  .status,
              0);
    const auto cmp =
        run_cli("compare " + run.string() + " --footage " + clip.string() + " --out " + (s.dir / "cmp").string());
    EXPECT_EQ(cmp.status, 0) << cmp.output;
    cohesim::video::Footage video((s.dir / "cmp" / "compare.mp4").string());
    cohesim::video::Frame f;
    while (video.next(f)) frames.push_back(f);
  }
};

const Comparison& comparison() {
  static const Comparison c;
  return c;
}

TEST(ComparisonFigure, IsFullHdWithTheClipAndItsRunAtTheSameRows) {
  const auto& frames = comparison().frames;
  ASSERT_GE(frames.size(), 4u);
  ASSERT_EQ(frames[0].width, 1920);
  ASSERT_EQ(frames[0].height, 1080);
  const auto g = cohesim::render::figure_geometry(1920, 1080, 4, cohesim::render::FigureLayout::grid);
  // Inside each picture, below the overlay's legend and above the scale bars.
  auto inner = [&](PanelRect r) {
    r.y0 += 1.6f * g.text, r.y1 -= 2.0f * g.text;
    return r;
  };
  for (size_t i = 0; i < frames.size(); ++i) {
    const double clip_row = dark_row(frames[i], inner(g.picture[0])),
                 sim_row = dark_row(frames[i], inner(g.picture[1]));
    ASSERT_TRUE(std::isfinite(clip_row) && std::isfinite(sim_row)) << "frame " << i;
    EXPECT_NEAR(clip_row, sim_row, 2.0) << "frame " << i;
  }
  // And the blob falls: its row moves down from the first frame to the last.
  EXPECT_GT(dark_row(frames.back(), inner(g.picture[1])), dark_row(frames.front(), inner(g.picture[1])) + 5);
}

TEST(ComparisonFigure, EveryPanelIsTitledInTextAtLeast18PixelsHigh) {
  const auto& frame = comparison().frames.at(0);
  const auto g = cohesim::render::figure_geometry(1920, 1080, 4, cohesim::render::FigureLayout::grid);
  for (size_t p = 0; p < 4; ++p) {
    const auto [rows, extent] = dark_rows(frame, g.title[p]);
    EXPECT_GT(rows, 0) << "panel " << p << " has no title";
    EXPECT_GE(extent, 18) << "panel " << p;
  }
  const auto [rows, extent] = dark_rows(frame, g.header);  // the time stamp
  EXPECT_GE(extent, 18);
}

TEST(ComparisonFigure, TheColourBarReadsTheSameInTheFirstAndTheLastFrame) {
  const auto& frames = comparison().frames;
  ASSERT_GE(frames.size(), 2u);
  const auto g = cohesim::render::figure_geometry(1920, 1080, 4, cohesim::render::FigureLayout::grid);
  // The strip at the slice panel's right (ComparisonFigure::colour_bar_strip): the bar, its ticks, its name.
  const PanelRect strip{g.picture[2].x1 - 5.5f * g.text, g.picture[2].y0, g.picture[2].x1, g.picture[2].y1};
  const auto [rows, extent] = dark_rows(frames.front(), strip);
  ASSERT_GT(rows, 20) << "no labels beside the colour bar";
  double diff = 0;
  long n = 0;
  for (int y = int(std::ceil(strip.y0)); y < int(strip.y1); ++y)
    for (int x = int(std::ceil(strip.x0)); x < int(strip.x1); ++x)
      diff += std::abs(grey(frames.front(), x, y) - grey(frames.back(), x, y)), ++n;
  // The video's compression leaves a grey level or so; a label that changed moves hundreds of pixels by ~200.
  EXPECT_LT(diff / double(n), 1.0);
}

}  // namespace
