// Colour maps for particle and field colouring: a perceptually ordered map (dark blue → yellow, in the
// manner of viridis, from a few anchors) and the value range a legend shows.
#pragma once

#include <array>
#include <vector>

namespace cohesim::render {

using Rgb = std::array<float, 3>;  // 0..1

// The map at s in [0, 1] (clamped).
Rgb colour_at(double s);

// The range of values, min and max (both 0 for no values).
struct Range {
  double lo = 0.0, hi = 0.0;
};
Range range_of(const std::vector<double>& values);

}  // namespace cohesim::render
