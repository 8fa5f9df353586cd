// The frames of `cohesim compare --footage`, laid out for people (render/figure.hpp): the clip with the
// simulated silhouette over it in the blob map's colours, the simulation filmed through the clip's camera, the
// liquid's speed on the central plane with one colour range for the whole video, and both front depths against
// time with a marker at the frame's time. The clip, the simulation and the slice are all at the clip's size
// and drawn into cells of one size, so one depth is one pixel row in all three.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "render/colour_map.hpp"
#include "render/figure.hpp"
#include "render/gl_context.hpp"

namespace cohesim::app {

enum class ComparisonLayout { grid, row, overlay };
// "grid", "row" or "overlay" (InputError naming the value otherwise).
ComparisonLayout parse_comparison_layout(const std::string& name);
// A video's size: both even (H.264's 4:2:0), at least 64 (InputError otherwise).
void check_comparison_size(int width, int height);

struct ComparisonSetup {
  ComparisonLayout layout = ComparisonLayout::grid;
  int width = 1920, height = 1080;
  double m_per_px = 0;  // the clip's scale, from its calibration
  render::Range speed;  // the slice's colour range, the same in every frame
  std::string caption;  // the case and its k
  // Both front depths over the whole comparison (m; NaN where no blob), for the plot.
  std::vector<double> time, filmed_front, simulated_front;
};

class ComparisonFigure {
 public:
  explicit ComparisonFigure(ComparisonSetup setup);  // InputError when no canvas of that size can be made
  // The frame at t: `overlay` the clip's frame with the silhouettes (silhouettes_over), `simulation` the run
  // filmed, `slice` the liquid drawn through the same camera (empty: the panel says there is none).
  render::Image draw(double t, const render::Image& overlay, const render::Image& simulation,
                     const render::Image& slice);
  const render::FigureGeometry& geometry() const { return geometry_; }
  // Where the slice's colour bar and its labels are (a strip at the slice panel's right; empty in `overlay`).
  render::PanelRect colour_bar_strip() const;

 private:
  ComparisonSetup setup_;
  render::FigureGeometry geometry_;
  std::unique_ptr<render::Figure> figure_;
};

}  // namespace cohesim::app
