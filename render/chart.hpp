// Line charts as images, off screen (OSMesa): the plots of a study's report (calibration misfit, velocity
// curves with their band). Series of lines or markers, optional bands (lo..hi), vertical marker lines, tick
// labels, a legend; white page, dark ink.
#pragma once

#include <string>
#include <vector>

#include "render/colour_map.hpp"
#include "render/gl_context.hpp"

namespace cohesim::render {

struct ChartSeries {
  std::string label;  // empty: not in the legend
  Rgb colour{0.1f, 0.1f, 0.1f};
  std::vector<double> x, y;    // NaN y: a gap
  std::vector<double> lo, hi;  // a band under the line (same length as x), or empty
  bool markers = false;        // points instead of a line
  float width = 2.0f;
};

struct ChartMarker {
  double x;
  std::string label;
  Rgb colour{0.8f, 0.1f, 0.1f};
};

struct Chart {
  std::string title, x_label, y_label;
  std::vector<ChartSeries> series;
  std::vector<ChartMarker> markers;  // vertical lines
  double y_min = 0, y_max = 0;       // y_max <= y_min: from the data
  double x_min = 0, x_max = 0;       // x_max <= x_min: from the data; else what lies outside is not drawn
};

// A tick spacing of 1, 2 or 5 × 10^n giving about `count` ticks over `span` (also the GUI's plots).
double tick_step(double span, int count);

// Draws the chart at width × height (RenderError when no off-screen context can be made).
Image draw_chart(const Chart& chart, int width, int height);

class Overlay;
// The chart's primitives on a white rectangle [left, right) × [top, bottom) of the overlay's canvas, its text
// `text` px high (Overlay::text): the margins follow the text, so any size and canvas read alike.
void draw_chart_into(const Chart& chart, Overlay& overlay, float left, float top, float right, float bottom,
                     float text);

}  // namespace cohesim::render
