// A small line plot drawn with Dear ImGui's draw list: several series against time on shared axes, lines
// or point markers, a legend, tick labels and a cursor at the current time.
#pragma once

#include <imgui.h>

#include <string>
#include <vector>

namespace cohesim::app::gui {

struct PlotSeries {
  std::string label;
  ImU32 colour;
  std::vector<double> x, y;  // NaN y: a gap
  bool markers = false;      // points (a measured table) instead of a line
  float thickness = 2.0f;
};

struct PlotAxes {
  std::string title, x_label;  // the title carries the y quantity and its unit
  double x_min = 0, x_max = 1;
  double y_min = 0, y_max = 0;  // y_max <= y_min: fitted to the data
  double cursor = -1;           // x of a vertical line (< x_min: none)
};

// Draws into a child region of `size` at the cursor position.
void plot(const char* id, const PlotAxes& axes, const std::vector<PlotSeries>& series, ImVec2 size);

}  // namespace cohesim::app::gui
