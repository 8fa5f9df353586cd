#include "render/figure.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "render/camera.hpp"
#include "render/overlay.hpp"
#include "render/renderer.hpp"

namespace cohesim::render {

namespace {
const Rgb kInk{0.08f, 0.08f, 0.08f};
}

float figure_text_height(int canvas_height) {
  // Capitals are 7 of the font's 12 units: a line of 32 px gives capitals of 18.7 px at 1080 rows.
  return std::max(14.0f, 32.0f * float(canvas_height) / 1080.0f);
}

FigureGeometry figure_geometry(int width, int height, size_t panels, FigureLayout layout) {
  FigureGeometry g;
  g.width = width, g.height = height, g.text = figure_text_height(height);
  const size_t n = std::max<size_t>(panels, 1);
  const size_t cols = layout == FigureLayout::row ? n : size_t(std::ceil(std::sqrt(double(n))));
  const size_t rows = (n + cols - 1) / cols;
  const float header = 1.5f * g.text, band = 1.5f * g.text, gap = 0.3f * g.text;
  g.header = {0, 0, float(width), header};
  const float cw = float(width) / float(cols), ch = (float(height) - header) / float(rows);
  for (size_t i = 0; i < panels; ++i) {
    const float x0 = cw * float(i % cols), y0 = header + ch * float(i / cols);
    g.title.push_back({x0, y0, x0 + cw, y0 + band});
    g.picture.push_back({x0 + gap, y0 + band, x0 + cw - gap, y0 + ch - gap});
  }
  return g;
}

PanelRect fitted(const PanelRect& cell, int image_width, int image_height) {
  if (image_width <= 0 || image_height <= 0) return cell;
  const float s = std::min(cell.width() / float(image_width), cell.height() / float(image_height));
  const float w = s * float(image_width), h = s * float(image_height);
  const float x0 = cell.x0 + 0.5f * (cell.width() - w), y0 = cell.y0 + 0.5f * (cell.height() - h);
  return {x0, y0, x0 + w, y0 + h};
}

std::vector<double> round_ticks(double lo, double hi, int count) {
  std::vector<double> ticks;
  if (!(hi > lo)) return {lo};
  const double step = tick_step(hi - lo, count);
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + 1e-9 * step; v += step)
    ticks.push_back(std::abs(v) < 1e-9 * step ? 0.0 : v);
  return ticks;
}

std::string tick_label(double value, double step) {
  // Decimals enough to tell ticks `step` apart: none for a step of 1 or more, else -floor(log10(step)).
  const int decimals = step >= 1 ? 0 : std::min(9, int(std::ceil(-std::log10(step) - 1e-9)));
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, std::abs(value) < 1e-12 * step ? 0.0 : value);
  return buf;
}

Figure::Figure(int width, int height)
    : width_(width),
      height_(height),
      text_(figure_text_height(height)),
      context_(make_offscreen_context(width, height)),
      renderer_(std::make_unique<Renderer>()),
      overlay_(std::make_unique<Overlay>()) {}

Figure::~Figure() = default;

void Figure::clear() {
  context_->make_current();
  Style blank;
  blank.tank = false, blank.annotations = false;
  renderer_->draw(Scene{}, front_camera(Vec3{1, 1, 1}, width_, height_), blank);
}

PanelRect Figure::image(const Image& image, const PanelRect& cell) {
  const PanelRect r = fitted(cell, image.width, image.height);
  renderer_->draw_image(image, r.x0, r.y0, r.x1, r.y1, width_, height_);
  return r;
}

PanelRect Figure::image(const Image& image, const PanelRect& cell, float scale) {
  const float w = scale * float(image.width), h = scale * float(image.height);
  const float x0 = cell.x0 + 0.5f * (cell.width() - w), y0 = cell.y0 + 0.5f * (cell.height() - h);
  renderer_->draw_image(image, x0, y0, x0 + w, y0 + h, width_, height_);
  return {x0, y0, x0 + w, y0 + h};
}

void Figure::title(const std::string& s, const PanelRect& band) {
  const float w = Overlay::text_width(s, text_);
  overlay_->text(band.x0 + 0.5f * (band.width() - w), band.y0 + 0.5f * (band.height() - 0.6f * text_) - 0.1f * text_, s,
                 text_, kInk);
}

void Figure::header(const PanelRect& band, const std::string& left, const std::string& right) {
  const float y = band.y0 + 0.35f * text_;
  overlay_->text(band.x0 + 0.5f * text_, y, left, text_, kInk);
  overlay_->text(band.x1 - Overlay::text_width(right, text_) - 0.5f * text_, y, right, text_, kInk);
}

void Figure::text(const std::string& s, float x, float y, const Rgb& colour, float scale) {
  overlay_->text(x, y, s, scale * text_, colour);
}

void Figure::scale_bar(const PanelRect& picture, double m_per_px, const Rgb& ink) {
  if (!(m_per_px > 0)) return;
  const double width_mm = picture.width() * m_per_px * 1e3;
  // The largest of 1, 2 or 5 × 10^n mm within a sixth of the picture's width.
  const double target = width_mm / 6, decade = std::pow(10.0, std::floor(std::log10(target)));
  const double mm = 5 * decade <= target ? 5 * decade : 2 * decade <= target ? 2 * decade : decade;
  const float px = float(mm * 1e-3 / m_per_px);
  const float x0 = picture.x0 + 0.6f * text_, y = picture.y1 - 0.6f * text_;
  char label[32];
  std::snprintf(label, sizeof label, "%g mm", mm);
  // On a white card, so that it reads over any picture.
  const float right = x0 + std::max(px, Overlay::text_width(label, text_));
  overlay_->rect(x0 - 0.25f * text_, y - 1.25f * text_, right + 0.25f * text_, y + 0.3f * text_, Rgb{1, 1, 1});
  overlay_->rect(x0, y - 0.12f * text_, x0 + px, y + 0.12f * text_, ink);
  overlay_->text(x0, y - 1.1f * text_, label, text_, ink);
}

void draw_colour_bar(Overlay& overlay, float x0, float x1, float top, float bottom, const Range& range,
                     const std::string& label, float text, const Rgb& ink) {
  const int bands = 64;
  for (int b = 0; b < bands; ++b) {
    const float ya = bottom - (bottom - top) * float(b) / bands, yb = bottom - (bottom - top) * float(b + 1) / bands;
    const Rgb lo = colour_at(double(b) / bands), hi = colour_at(double(b + 1) / bands);
    const Rgb four[4] = {hi, hi, lo, lo};
    overlay.rect(x0, yb, x1, ya, four);
  }
  if (range.hi > range.lo) {
    const double step = tick_step(range.hi - range.lo, 4);
    for (double v : round_ticks(range.lo, range.hi, 4)) {
      const float y = bottom - (bottom - top) * float((v - range.lo) / (range.hi - range.lo));
      const std::string s = tick_label(v, step);
      overlay.rect(x0 - 0.25f * text, y - 1, x0, y + 1, ink);
      overlay.text(x0 - 0.4f * text - Overlay::text_width(s, text), y - 0.35f * text, s, text, ink);
    }
  }
  // The name above the bar: its baseline a full line above the top tick's label.
  overlay.text(x1 - Overlay::text_width(label, text), top - 2.1f * text, label, text, ink);
}

void Figure::colour_bar(const PanelRect& picture, const Range& range, const std::string& label) {
  const float x1 = picture.x1 - 0.5f * text_, x0 = x1 - 0.6f * text_;
  draw_colour_bar(*overlay_, x0, x1, picture.y0 + 2.6f * text_, picture.y0 + 0.6f * picture.height(), range, label,
                  text_, kInk);
}

void Figure::legend(const PanelRect& picture, const std::vector<std::pair<Rgb, std::string>>& entries) {
  float x = picture.x0 + 0.5f * text_;
  const float y = picture.y0 + 0.4f * text_;
  for (const auto& [colour, name] : entries) {
    overlay_->rect(x, y, x + 0.6f * text_, y + 0.6f * text_, colour);
    overlay_->text(x + 0.8f * text_, y - 0.05f * text_, name, text_, kInk);
    x += 0.8f * text_ + Overlay::text_width(name, text_) + 0.8f * text_;
  }
}

void Figure::chart(const Chart& c, const PanelRect& cell) {
  draw_chart_into(c, *overlay_, cell.x0, cell.y0, cell.x1, cell.y1, text_);
}

Image Figure::finish() {
  context_->make_current();
  overlay_->flush(width_, height_);
  return context_->read_frame();
}

}  // namespace cohesim::render
