#include "app/film/comparison_figure.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "app/film/blob_map.hpp"
#include "engine/errors.hpp"
#include "render/overlay.hpp"

namespace cohesim::app {

ComparisonLayout parse_comparison_layout(const std::string& name) {
  if (name == "grid") return ComparisonLayout::grid;
  if (name == "row") return ComparisonLayout::row;
  if (name == "overlay") return ComparisonLayout::overlay;
  throw InputError("--layout must be grid, row or overlay, not '" + name + "'");
}

void check_comparison_size(int width, int height) {
  if (width < 64 || height < 64 || width % 2 || height % 2)
    throw InputError("--size must be even and at least 64x64, not " + std::to_string(width) + "x" +
                     std::to_string(height));
}

ComparisonFigure::ComparisonFigure(ComparisonSetup setup) : setup_(std::move(setup)) {
  check_comparison_size(setup_.width, setup_.height);
  const size_t panels = setup_.layout == ComparisonLayout::overlay ? 1 : 4;
  geometry_ = render::figure_geometry(
      setup_.width, setup_.height, panels,
      setup_.layout == ComparisonLayout::row ? render::FigureLayout::row : render::FigureLayout::grid);
  try {
    figure_ = std::make_unique<render::Figure>(setup_.width, setup_.height);
  } catch (const render::RenderError& e) {
    throw InputError(e.what());
  }
}

render::PanelRect ComparisonFigure::colour_bar_strip() const {
  if (geometry_.picture.size() < 3) return {};
  const render::PanelRect& p = geometry_.picture[2];
  return {p.x1 - 5.5f * geometry_.text, p.y0, p.x1, p.y1};
}

render::Image ComparisonFigure::draw(double t, const render::Image& overlay, const render::Image& simulation,
                                     const render::Image& slice) {
  render::Figure& f = *figure_;
  const render::FigureGeometry& g = geometry_;
  const render::Rgb ink{0.08f, 0.08f, 0.08f};
  f.clear();
  // The spatial panels (all at the clip's size) at one scale, the largest at which each fits its cell: one
  // depth is then one canvas row in every panel of a row, and one length the same on every scale bar.
  const render::PanelRect strip = colour_bar_strip();
  render::PanelRect slice_cell = g.picture.size() >= 3 ? g.picture[2] : g.picture[0];
  if (g.picture.size() >= 3) slice_cell.x1 = strip.x0;
  float scale = 1e30f;
  for (const render::PanelRect& cell : g.picture.size() >= 3
                                           ? std::vector<render::PanelRect>{g.picture[0], g.picture[1], slice_cell}
                                           : std::vector<render::PanelRect>{g.picture[0]})
    scale = std::min({scale, cell.width() / float(overlay.width), cell.height() / float(overlay.height)});
  auto spatial = [&](const render::Image& image, const render::PanelRect& cell) {
    const render::PanelRect r = f.image(image, cell, scale);
    if (image.width > 0) f.scale_bar(r, setup_.m_per_px / double(scale), ink);
    return r;
  };
  const render::PanelRect on_clip = spatial(overlay, g.picture[0]);
  // A panel's title, or its short form where the long one does not fit the band (a row of four).
  auto title = [&](const std::string& long_form, const std::string& short_form, size_t p) {
    const bool fits = render::Overlay::text_width(long_form, g.text) < g.title[p].width() - g.text;
    f.title(fits ? long_form : short_form, g.title[p]);
  };
  title("experiment, with the simulated silhouette over it", "experiment + simulation", 0);
  f.legend(on_clip, {{blob_map_colour(kMapBoth), "both"},
                     {blob_map_colour(kMapFilmedOnly), "experiment only"},
                     {blob_map_colour(kMapSimulatedOnly), "simulation only"}});
  if (g.picture.size() >= 4) {
    spatial(simulation, g.picture[1]);
    title("simulation, through the clip's camera", "simulation", 1);
    if (slice.width > 0) {
      spatial(slice, slice_cell);
      f.colour_bar(strip, setup_.speed, "|u| (m/s)");
    } else {
      f.text("no liquid slice in this run", slice_cell.x0 + g.text, slice_cell.y0 + g.text, ink);
    }
    title("liquid speed, central plane", "liquid speed", 2);
    render::Chart plot;
    plot.x_label = "time after the release (s)", plot.y_label = "front depth (mm)";
    std::vector<double> filmed_mm, simulated_mm;
    double top = 0;
    for (size_t i = 0; i < setup_.time.size(); ++i) {
      filmed_mm.push_back(1e3 * setup_.filmed_front[i]), simulated_mm.push_back(1e3 * setup_.simulated_front[i]);
      for (double v : {filmed_mm.back(), simulated_mm.back()})
        if (std::isfinite(v)) top = std::max(top, v);
    }
    plot.series.push_back({"experiment", {0.05f, 0.05f, 0.05f}, setup_.time, filmed_mm, {}, {}, false, 2.5f});
    plot.series.push_back({"simulation", {0.13f, 0.4f, 0.85f}, setup_.time, simulated_mm, {}, {}, false, 2.5f});
    plot.markers.push_back({t, "", {0.85f, 0.15f, 0.15f}});
    plot.y_min = 0, plot.y_max = std::max(1.0, 1.1 * top);
    plot.x_min = 0, plot.x_max = setup_.time.empty() ? 1.0 : std::max(setup_.time.back(), 1e-3);
    f.chart(plot, g.picture[3]);
    title("front depth", "front depth", 3);
  }
  char stamp[64];
  std::snprintf(stamp, sizeof stamp, "t = %.2f s after the release", t);
  f.header(g.header, stamp, setup_.caption);
  return f.finish();
}

}  // namespace cohesim::app
