// Figures for people: panels laid out on one canvas (a video frame, a README figure), each with a title band
// above its picture, a scale bar in millimetres on a spatial panel, colour bars with round-number ticks, line
// charts, and one time stamp for the whole canvas. Text is sized to the canvas: its capitals at least 18 px
// high on 1080 rows.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "render/chart.hpp"
#include "render/colour_map.hpp"
#include "render/gl_context.hpp"

namespace cohesim::render {

class Overlay;
class Renderer;

// A rectangle of canvas pixels, origin top-left, y down.
struct PanelRect {
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  float width() const { return x1 - x0; }
  float height() const { return y1 - y0; }
};

enum class FigureLayout { grid, row };

// Where n panels go on a width × height canvas: a grid of ⌈√n⌉ columns or one row, below a header band that
// holds the time stamp; each cell a title band above its picture area.
struct FigureGeometry {
  int width = 0, height = 0;
  float text = 0;  // the line height of all text, px (stb_easy_font: capitals are 7/12 of it)
  PanelRect header;
  std::vector<PanelRect> title, picture;
};
FigureGeometry figure_geometry(int width, int height, size_t panels, FigureLayout layout);

// The line height that gives capitals of at least 18 px on 1080 rows, scaled with the canvas's height.
float figure_text_height(int canvas_height);

// An image of image_width × image_height fitted inside `cell`, its aspect kept, centred.
PanelRect fitted(const PanelRect& cell, int image_width, int image_height);

// Round-number ticks over [lo, hi]: multiples of tick_step(hi - lo, about `count`) inside the range.
std::vector<double> round_ticks(double lo, double hi, int count);
// A tick's label with as many decimals as the step needs ("0.05", "120").
std::string tick_label(double value, double step);

// A vertical colour bar of the colour map over `range` on [x0, x1) × [top, bottom) of an overlay's canvas:
// round-number ticks on its left, `label` above it clear of the top tick, text `text` px high.
void draw_colour_bar(Overlay& overlay, float x0, float x1, float top, float bottom, const Range& range,
                     const std::string& label, float text, const Rgb& ink);

// A canvas of fixed size, off screen, drawn panel by panel and read back.
class Figure {
 public:
  Figure(int width, int height);  // RenderError when no off-screen context of that size can be made
  ~Figure();
  Figure(const Figure&) = delete;
  Figure& operator=(const Figure&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }
  // A white page: every frame starts here.
  void clear();
  // The image fitted into `cell` (see fitted()); returns where it went.
  PanelRect image(const Image& image, const PanelRect& cell);
  // The image at `scale` canvas pixels per image pixel, centred in `cell`; returns where it went.
  PanelRect image(const Image& image, const PanelRect& cell, float scale);
  // Text centred in `band`, at the figure's text height.
  void title(const std::string& text, const PanelRect& band);
  // The header band's two texts: `left` at its left (the time stamp), `right` at its right (the case).
  void header(const PanelRect& band, const std::string& left, const std::string& right);
  // Text at its top-left corner (x, y), at `scale` times the figure's text height.
  void text(const std::string& text, float x, float y, const Rgb& colour, float scale = 1.0f);
  // A bar of a round length in millimetres (1, 2, 5 × 10^n, at most a sixth of the picture's width) at the
  // picture's lower left, for a picture of `m_per_px` metres per canvas pixel, with its length written above.
  void scale_bar(const PanelRect& picture, double m_per_px, const Rgb& ink);
  // A vertical colour bar of the colour map over `range` at the right edge of `picture`: round-number ticks
  // on its left, `label` above it, clear of the top tick.
  void colour_bar(const PanelRect& picture, const Range& range, const std::string& label);
  // Coloured squares with their names in a row at the top left of `picture` (what an overlay's colours mean).
  void legend(const PanelRect& picture, const std::vector<std::pair<Rgb, std::string>>& entries);
  // A line chart drawn into `cell` at the figure's text height.
  void chart(const Chart& chart, const PanelRect& cell);
  // The finished canvas, top row first.
  Image finish();

 private:
  int width_, height_;
  float text_;
  std::unique_ptr<GlContext> context_;
  std::unique_ptr<Renderer> renderer_;
  std::unique_ptr<Overlay> overlay_;
};

}  // namespace cohesim::render
