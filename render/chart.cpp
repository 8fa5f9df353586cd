#include "render/chart.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "render/figure.hpp"
#include "render/overlay.hpp"
#include "render/renderer.hpp"

namespace cohesim::render {
double tick_step(double span, int count) {
  if (!(span > 0)) return 1.0;
  const double raw = span / std::max(count, 1);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (m * p >= raw) return m * p;
  return 10.0 * p;
}

Image draw_chart(const Chart& chart, int width, int height) {
  auto context = make_offscreen_context(width, height);
  Renderer page;
  Style blank;
  blank.tank = false, blank.annotations = false;
  page.draw(Scene{}, front_camera(Vec3{1, 1, 1}, width, height), blank);  // a white page
  Overlay o;
  draw_chart_into(chart, o, 0, 0, float(width), float(height), std::max(11.0f, 0.028f * float(height)));
  o.flush(width, height);
  return context->read_frame();
}

void draw_chart_into(const Chart& chart, Overlay& o, float left, float top, float right, float bottom, float text) {
  o.rect(left, top, right, bottom, Rgb{1.0f, 1.0f, 1.0f});
  double x_min = 1e300, x_max = -1e300, y_min = chart.y_min, y_max = chart.y_max;
  const bool fit_y = !(y_max > y_min);
  if (fit_y) y_min = 1e300, y_max = -1e300;
  for (const auto& s : chart.series)
    for (size_t i = 0; i < s.x.size(); ++i) {
      x_min = std::min(x_min, s.x[i]), x_max = std::max(x_max, s.x[i]);
      if (!fit_y) continue;
      for (double v : {s.y[i], s.lo.empty() ? s.y[i] : s.lo[i], s.hi.empty() ? s.y[i] : s.hi[i]})
        if (std::isfinite(v)) y_min = std::min(y_min, v), y_max = std::max(y_max, v);
    }
  if (chart.x_max > chart.x_min) x_min = chart.x_min, x_max = chart.x_max;
  if (!(x_max > x_min)) x_min -= 0.5, x_max += 0.5;
  if (fit_y) {
    if (!(y_max > y_min)) y_min -= 0.5, y_max += 0.5;
    const double pad = 0.08 * (y_max - y_min);
    y_min -= pad, y_max += pad;
  }
  const double xs = tick_step(x_max - x_min, 6), ys = tick_step(y_max - y_min, 5);
  // Margins in text heights: the widest y tick label on the left, the title and the y axis's name above, the
  // x tick labels and the x axis's name below.
  float widest = 0;
  for (double y = std::ceil(y_min / ys) * ys; y <= y_max + 1e-9 * ys; y += ys)
    widest = std::max(widest, Overlay::text_width(tick_label(y, ys), text));
  // The last x tick's label is centred on the axis's end: room for its half on the right.
  const double last_x = std::floor(x_max / xs + 1e-9) * xs;
  const float x0 = left + widest + 0.9f * text,
              x1 =
                  right - std::max(0.6f * text, 0.5f * Overlay::text_width(tick_label(last_x, xs), text) + 0.2f * text),
              y0 = top + (chart.title.empty() ? 1.6f : 3.0f) * text, y1 = bottom - 2.9f * text;
  auto px = [&](double x) { return float(x0 + (x1 - x0) * (x - x_min) / (x_max - x_min)); };
  auto py = [&](double y) { return float(y1 - (y1 - y0) * (y - y_min) / (y_max - y_min)); };
  const Rgb ink{0.1f, 0.1f, 0.1f}, grid{0.85f, 0.85f, 0.85f};
  for (double x = std::ceil(x_min / xs) * xs; x <= x_max + 1e-9 * xs; x += xs) {
    const std::string label = tick_label(x, xs);
    o.line(px(x), y0, px(x), y1, grid);
    o.text(px(x) - 0.5f * Overlay::text_width(label, text), y1 + 0.4f * text, label, text, ink);
  }
  for (double y = std::ceil(y_min / ys) * ys; y <= y_max + 1e-9 * ys; y += ys) {
    const std::string label = tick_label(y, ys);
    o.line(x0, py(y), x1, py(y), grid);
    o.text(x0 - Overlay::text_width(label, text) - 0.4f * text, py(y) - 0.35f * text, label, text, ink);
  }
  o.line(x0, y1, x1, y1, ink), o.line(x0, y0, x0, y1, ink);
  if (!chart.title.empty()) {  // at 1.1 text heights, or smaller where it would run past the right edge
    const float room = right - x0 - 0.3f * text, wide = Overlay::text_width(chart.title, text);
    o.text(x0, y0 - 2.7f * text, chart.title, std::min(1.1f, room / std::max(wide, 1.0f)) * text, ink);
  }
  o.text(x0, y0 - 1.3f * text, chart.y_label, text, ink);
  o.text(x1 - Overlay::text_width(chart.x_label, text), y1 + 1.6f * text, chart.x_label, text, ink);
  auto clip_y = [&](double y) { return std::clamp(py(y), y0, y1); };
  auto inside_x = [&](double x) {
    return x >= x_min - 1e-12 * (x_max - x_min) && x <= x_max + 1e-12 * (x_max - x_min);
  };
  for (const auto& s : chart.series) {  // bands first, lines over them
    if (s.lo.size() != s.x.size() || s.hi.size() != s.x.size()) continue;
    const Rgb pale{0.55f + 0.45f * s.colour[0], 0.55f + 0.45f * s.colour[1], 0.55f + 0.45f * s.colour[2]};
    for (size_t i = 1; i < s.x.size(); ++i) {
      if (!std::isfinite(s.lo[i - 1] + s.hi[i - 1] + s.lo[i] + s.hi[i])) continue;
      if (!inside_x(s.x[i - 1]) || !inside_x(s.x[i])) continue;
      const float a = px(s.x[i - 1]), b = px(s.x[i]);
      o.triangle(a, clip_y(s.lo[i - 1]), b, clip_y(s.lo[i]), b, clip_y(s.hi[i]), pale);
      o.triangle(a, clip_y(s.lo[i - 1]), b, clip_y(s.hi[i]), a, clip_y(s.hi[i - 1]), pale);
    }
  }
  // Markers left to right, a label one line lower when it would run into the one before.
  std::vector<const ChartMarker*> markers;
  for (const auto& m : chart.markers)
    if (inside_x(m.x)) markers.push_back(&m);
  std::stable_sort(markers.begin(), markers.end(),
                   [](const ChartMarker* a, const ChartMarker* b) { return a->x < b->x; });
  float label_end = -1e30f, label_y = y0 + 0.3f * text;
  for (const ChartMarker* m : markers) {
    o.line(px(m->x), y0, px(m->x), y1, m->colour, 1.5f);
    const float lx = px(m->x) + 0.3f * text;
    label_y = lx < label_end ? label_y + 1.2f * text : y0 + 0.3f * text;
    o.text(lx, label_y, m->label, text, m->colour);
    if (!m->label.empty()) label_end = std::max(label_end, lx + Overlay::text_width(m->label, text) + 0.3f * text);
  }
  for (const auto& s : chart.series)
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.y[i]) || !inside_x(s.x[i])) continue;
      if (s.markers) {
        const float r = 0.25f * text;
        o.rect(px(s.x[i]) - r, py(s.y[i]) - r, px(s.x[i]) + r, py(s.y[i]) + r, s.colour);
      } else if (i && std::isfinite(s.y[i - 1]) && inside_x(s.x[i - 1])) {
        o.line(px(s.x[i - 1]), clip_y(s.y[i - 1]), px(s.x[i]), clip_y(s.y[i]), s.colour, s.width);
      }
    }
  float ly = y0 + 0.5f * text;
  for (const auto& s : chart.series) {
    if (s.label.empty()) continue;
    const float lx = x1 - Overlay::text_width(s.label, text) - 0.5f * text;
    if (s.markers)
      o.rect(lx - 1.5f * text, ly + 0.25f * text, lx - 1.0f * text, ly + 0.75f * text, s.colour);
    else
      o.line(lx - 2.2f * text, ly + 0.5f * text, lx - 0.6f * text, ly + 0.5f * text, s.colour, s.width);
    o.text(lx, ly, s.label, text, ink);
    ly += 1.4f * text;
  }
}

}  // namespace cohesim::render
