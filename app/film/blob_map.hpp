// Where the filmed and the simulated blobs differ, in image space: at each time the clip's frame and a run
// filmed through the clip's camera, each segmented against its own background, overlaid in one tile: grey
// where both show the blob, red where only the experiment does, blue where only the simulation does. The
// tiles, cropped to the blobs with a margin, side by side in time order.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "engine/vec3.hpp"
#include "render/colour_map.hpp"
#include "render/gl_context.hpp"

namespace cohesim::app {

struct BlobMap {
  render::Image image;
  std::vector<double> time;      // s after the release, one tile each
  std::vector<double> mismatch;  // pixels in one blob only over pixels in either (0: the same silhouette)
};

// `times` must be times of the run's snapshots and inside the clip (InputError otherwise).
BlobMap blob_difference_map(const std::string& clip, const std::filesystem::path& run, const Vec3& box,
                            const std::vector<double>& times);

// A pixel's membership of a backlit (dark) blob: its grey level is below the background's by more than half
// the largest such difference in the image (sensor noise stays far below the blob's contrast).
std::vector<bool> blob_mask(const std::vector<uint8_t>& rgb, const std::vector<uint8_t>& background);

// A clip's empty tank: the brightest value each pixel takes over all its frames (the backlit tank wherever
// the blob ever leaves, which a median misses where it rests for long). InputError when it cannot be read.
std::vector<uint8_t> clip_empty_tank(const std::string& clip);

// The map's colours (RGB): both blobs, the experiment's only, the simulation's only.
extern const uint8_t kMapBoth[3], kMapFilmedOnly[3], kMapSimulatedOnly[3];
render::Rgb blob_map_colour(const uint8_t colour[3]);

// A frame with the two silhouettes over it in the map's colours (the frame itself where neither is); the masks
// one entry per pixel of the frame (InputError otherwise).
render::Image silhouettes_over(const render::Image& frame, const std::vector<bool>& filmed,
                               const std::vector<bool>& simulated);

}  // namespace cohesim::app
