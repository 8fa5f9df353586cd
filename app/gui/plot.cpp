#include "app/gui/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "render/chart.hpp"

namespace cohesim::app::gui {
void plot(const char* id, const PlotAxes& axes, const std::vector<PlotSeries>& series, ImVec2 size) {
  ImGui::BeginChild(id, size, false, ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const float line = ImGui::GetTextLineHeight();
  const ImVec2 lo(origin.x + 4.5f * line, origin.y + 1.6f * line),
      hi(origin.x + size.x - 0.8f * line, origin.y + size.y - 2.4f * line);
  double y_min = axes.y_min, y_max = axes.y_max;
  if (y_max <= y_min) {
    y_min = 0, y_max = 0;
    for (const auto& s : series)
      for (size_t i = 0; i < s.y.size(); ++i)
        if (std::isfinite(s.y[i]) && s.x[i] >= axes.x_min && s.x[i] <= axes.x_max)
          y_min = std::min(y_min, s.y[i]), y_max = std::max(y_max, s.y[i]);
    if (y_max <= y_min) y_max = y_min + 1;
    y_max += 0.08 * (y_max - y_min);
  }
  auto to_screen = [&](double x, double y) {
    return ImVec2(lo.x + float((x - axes.x_min) / (axes.x_max - axes.x_min)) * (hi.x - lo.x),
                  hi.y - float((y - y_min) / (y_max - y_min)) * (hi.y - lo.y));
  };
  const ImU32 ink = ImGui::GetColorU32(ImGuiCol_Text), grid = ImGui::GetColorU32(ImGuiCol_Border);
  dl->AddRectFilled(lo, hi, ImGui::GetColorU32(ImGuiCol_FrameBg));
  char label[64];
  const double xs = render::tick_step(axes.x_max - axes.x_min, 6), ys = render::tick_step(y_max - y_min, 4);
  for (double x = std::ceil(axes.x_min / xs) * xs; x <= axes.x_max + 1e-9; x += xs) {
    const ImVec2 p = to_screen(x, y_min);
    dl->AddLine(ImVec2(p.x, lo.y), ImVec2(p.x, hi.y), grid);
    std::snprintf(label, sizeof label, "%g", std::abs(x) < 1e-12 ? 0.0 : x);
    dl->AddText(ImVec2(p.x - 0.5f * ImGui::CalcTextSize(label).x, hi.y + 0.2f * line), ink, label);
  }
  for (double y = std::ceil(y_min / ys) * ys; y <= y_max + 1e-12; y += ys) {
    const ImVec2 p = to_screen(axes.x_min, y);
    dl->AddLine(ImVec2(lo.x, p.y), ImVec2(hi.x, p.y), grid);
    std::snprintf(label, sizeof label, "%g", std::abs(y) < 1e-12 * ys ? 0.0 : y);
    dl->AddText(ImVec2(lo.x - ImGui::CalcTextSize(label).x - 0.3f * line, p.y - 0.5f * line), ink, label);
  }
  dl->AddText(ImVec2(lo.x, origin.y), ink, axes.title.c_str());
  dl->AddText(ImVec2(hi.x - ImGui::CalcTextSize(axes.x_label.c_str()).x, hi.y + 1.2f * line), ink,
              axes.x_label.c_str());
  dl->PushClipRect(lo, hi, true);
  for (const auto& s : series) {
    ImVec2 previous;
    bool have = false;
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.y[i])) {
        have = false;
        continue;
      }
      const ImVec2 p = to_screen(s.x[i], s.y[i]);
      if (s.markers)
        dl->AddCircleFilled(p, 4.0f, s.colour);
      else if (have)
        dl->AddLine(previous, p, s.colour, s.thickness);
      previous = p, have = true;
    }
  }
  if (axes.cursor >= axes.x_min && axes.cursor <= axes.x_max) {
    const ImVec2 p = to_screen(axes.cursor, y_min);
    dl->AddLine(ImVec2(p.x, lo.y), ImVec2(p.x, hi.y), IM_COL32(200, 60, 60, 200), 1.0f);
  }
  dl->PopClipRect();
  dl->AddRect(lo, hi, grid);
  // The legend, top right inside the axes.
  float y = lo.y + 0.3f * line;
  for (const auto& s : series) {
    const float w = ImGui::CalcTextSize(s.label.c_str()).x;
    const ImVec2 at(hi.x - w - 0.6f * line, y);
    if (s.markers)
      dl->AddCircleFilled(ImVec2(at.x - 1.2f * line, y + 0.5f * line), 4.0f, s.colour);
    else
      dl->AddLine(ImVec2(at.x - 2.0f * line, y + 0.5f * line), ImVec2(at.x - 0.4f * line, y + 0.5f * line), s.colour,
                  s.thickness);
    dl->AddText(at, ink, s.label.c_str());
    y += line;
  }
  ImGui::EndChild();
}

}  // namespace cohesim::app::gui
