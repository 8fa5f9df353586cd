#include "app/film/blob_map.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>

#include "app/film/filmed_run.hpp"
#include "app/film/footage_calibration.hpp"
#include "app/film/footage_series.hpp"
#include "engine/errors.hpp"
#include "engine/vtk_writer.hpp"
#include "render/renderer.hpp"
#include "render/snapshot.hpp"

namespace fs = std::filesystem;

namespace cohesim::app {
const uint8_t kMapBoth[3] = {90, 90, 90}, kMapFilmedOnly[3] = {220, 40, 40}, kMapSimulatedOnly[3] = {40, 80, 220};

render::Rgb blob_map_colour(const uint8_t c[3]) { return {float(c[0]) / 255, float(c[1]) / 255, float(c[2]) / 255}; }

render::Image silhouettes_over(const render::Image& frame, const std::vector<bool>& filmed,
                               const std::vector<bool>& simulated) {
  const size_t n = size_t(frame.width) * size_t(frame.height);
  if (frame.rgb.size() != 3 * n || filmed.size() != n || simulated.size() != n)
    throw InputError("blob map: the frame and the two masks differ in size");
  render::Image out = frame;
  for (size_t p = 0; p < n; ++p) {
    const uint8_t* colour = filmed[p] && simulated[p] ? kMapBoth
                            : filmed[p]               ? kMapFilmedOnly
                            : simulated[p]            ? kMapSimulatedOnly
                                                      : nullptr;
    if (colour) out.rgb[3 * p] = colour[0], out.rgb[3 * p + 1] = colour[1], out.rgb[3 * p + 2] = colour[2];
  }
  return out;
}

std::vector<bool> blob_mask(const std::vector<uint8_t>& rgb, const std::vector<uint8_t>& background) {
  const size_t n = rgb.size() / 3;
  std::vector<int> dark(n);
  int largest = 0;
  for (size_t p = 0; p < n; ++p) {
    int d = 0;
    for (int c = 0; c < 3; ++c) d += int(background[3 * p + size_t(c)]) - int(rgb[3 * p + size_t(c)]);
    largest = std::max(largest, dark[p] = d / 3);
  }
  std::vector<bool> mask(n, false);
  for (size_t p = 0; p < n; ++p) mask[p] = largest > 0 && 2 * dark[p] > largest;
  return mask;
}

std::vector<uint8_t> clip_empty_tank(const std::string& clip) {
  std::unique_ptr<video::Footage> f;
  try {
    f = std::make_unique<video::Footage>(clip);
  } catch (const video::FootageError& e) {
    throw InputError(e.what());
  }
  std::vector<uint8_t> empty;
  video::Frame frame;
  while (f->next(frame)) {
    if (empty.empty()) empty.assign(frame.rgb.size(), 0);
    if (frame.rgb.size() != empty.size()) throw InputError(clip + ": its frames change size");
    for (size_t p = 0; p < empty.size(); ++p) empty[p] = std::max(empty[p], frame.rgb[p]);
  }
  return empty;
}

BlobMap blob_difference_map(const std::string& clip, const fs::path& run, const Vec3& box,
                            const std::vector<double>& times) {
  const FootageCalibration cal = resolve_calibration(clip);
  video::FootageInfo info;
  const BlobSeries series = measure_footage(clip, cal, &info);
  const int w = info.width, h = info.height;

  // The experiment's masks: the frame nearest each time, against the clip's empty tank.
  std::vector<std::vector<bool>> filmed, simulated;
  {
    const std::vector<uint8_t> empty = clip_empty_tank(clip);
    std::unique_ptr<video::Footage> f;
    try {
      f = std::make_unique<video::Footage>(clip);
    } catch (const video::FootageError& e) {
      throw InputError(e.what());
    }
    for (double t : times) {
      const size_t i = size_t(std::min_element(series.time.begin(), series.time.end(),
                                               [&](double a, double b) { return std::abs(a - t) < std::abs(b - t); }) -
                              series.time.begin());
      if (std::abs(series.time[i] - t) > 1.0 / info.fps)
        throw InputError(clip + ": no frame at " + std::to_string(t) + " s after the release");
      video::Frame fr;
      if (!f->seek(int64_t(i)) || !f->next(fr)) throw InputError(clip + ": cannot read frame " + std::to_string(i));
      filmed.push_back(blob_mask(fr.rgb, empty));
    }
  }
  // The run's masks, filmed through the clip's camera.
  std::unique_ptr<render::GlContext> context;
  try {
    context = render::make_offscreen_context(w, h);
  } catch (const render::RenderError& ex) {
    throw InputError(ex.what());
  }
  render::Renderer renderer;
  FilmedRun film(*context, renderer, cal, box);
  const auto snapshots = read_pvd((run / "particles.pvd").string());
  for (double t : times) {
    const auto& [at, file] = snapshots[nearest_entry(snapshots, t)];
    // The snapshot nearest the frame's time: a clip whose release falls between frames is read between the
    // run's snapshots (every frame from the release on), at most half a frame from one.
    if (std::abs(at - t) > 0.5 / info.fps + 1e-6)
      throw InputError(run.string() + ": no snapshot within half a frame of t = " + std::to_string(t) + " s");
    simulated.push_back(blob_mask(
        film.film(render::scene_from_vtu(read_particles_vtu((run / file).string()), box, at)).rgb, film.empty().rgb));
  }

  // The crop: every blob of either kind, with a margin.
  int x0 = w, y0 = h, x1 = -1, y1 = -1;
  for (size_t k = 0; k < times.size(); ++k)
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if (filmed[k][size_t(y * w + x)] || simulated[k][size_t(y * w + x)])
          x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  if (x1 < 0) throw InputError("blob map: no blob in the clip or the run at the times asked");
  const int margin = 10, gap = 6;
  x0 = std::max(0, x0 - margin), y0 = std::max(0, y0 - margin), x1 = std::min(w - 1, x1 + margin),
  y1 = std::min(h - 1, y1 + margin);
  const int tw = x1 - x0 + 1, th = y1 - y0 + 1, n = int(times.size());
  BlobMap map;
  map.time = times;
  map.image.width = n * tw + (n - 1) * gap, map.image.height = th;
  map.image.rgb.assign(size_t(map.image.width) * size_t(th) * 3, 255);
  for (int k = 0; k < n; ++k) {
    size_t both = 0, either = 0;
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const bool e = filmed[size_t(k)][size_t(y * w + x)], s = simulated[size_t(k)][size_t(y * w + x)];
        both += e && s, either += e || s;
        const uint8_t* colour = e && s ? kMapBoth : e ? kMapFilmedOnly : s ? kMapSimulatedOnly : nullptr;
        if (!colour) continue;
        uint8_t* px = &map.image.rgb[(size_t(y - y0) * size_t(map.image.width) + size_t(k * (tw + gap) + x - x0)) * 3];
        px[0] = colour[0], px[1] = colour[1], px[2] = colour[2];
      }
    map.mismatch.push_back(either ? double(either - both) / double(either) : 0.0);
  }
  return map;
}

}  // namespace cohesim::app
