#include "app/film/experiment_reading.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <sstream>

#include "app/film/filmed_run.hpp"
#include "app/film/footage_calibration.hpp"
#include "app/film/footage_series.hpp"
#include "app/film/measurement_model.hpp"
#include "app/film/run_metrics.hpp"
#include "app/film/snapshot_readings.hpp"
#include "app/film/velocity_table.hpp"
#include "app/study/ensemble.hpp"
#include "engine/errors.hpp"
#include "engine/metrics.hpp"
#include "engine/text_fields.hpp"
#include "engine/vtk_writer.hpp"
#include "render/gl_context.hpp"
#include "render/renderer.hpp"
#include "render/snapshot.hpp"

namespace fs = std::filesystem;

namespace cohesim::app {

std::vector<double> parse_grid(const std::string& text) {
  double a = 0, b = 0, c = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%lf:%lf:%lf%c", &a, &b, &c, &tail) != 3 || !(c > 0) || !(b > a) || a < 0)
    throw InputError("--k '" + text + "': expected FIRST:LAST:STEP with 0 <= FIRST < LAST and STEP > 0 (J/m^3)");
  const double n = (b - a) / c;
  if (!(n < kMaxGridPoints)) {
    char points[32];
    std::snprintf(points, sizeof points, "%.4g", n + 1);
    throw InputError("--k '" + text + "': " + points + " points, at most " + std::to_string(kMaxGridPoints) +
                     " (each point is --seeds runs)");
  }
  if (std::abs(n - std::round(n)) > 1e-6)
    throw InputError("--k '" + text + "': (LAST - FIRST) is not a whole number of steps (both ends are included)");
  std::vector<double> k;
  for (long i = 0; i <= std::lround(n); ++i) k.push_back(a + double(i) * c);
  return k;
}

std::string clip_metric_list(const std::string& separator) {
  std::string list;
  for (const auto m : kClipMetricNames) list += (list.empty() ? "" : separator) + std::string(m);
  return list;
}

bool is_clip(const std::string& path) {
  const std::string ext = fs::path(path).extension().string();
  return ext != ".csv" && ext != ".txt";
}

namespace {

// How often the runs keep a snapshot to be filmed for a clip at `fps`: every frame, or every few frames for a
// fast camera (at most 50 snapshots a second).
double clip_snapshot_every(double fps) {
  const double frame = 1.0 / fps;
  return frame * std::max(1.0, std::ceil(0.02 / frame - 1e-9));
}

// The frame rate a velocity table's runs keep snapshots at: the paper's camera, 25 fps (Table 3 was read off
// its film, v = s/t over 0.2 s).
constexpr double kTableFilmFps = 25.0;

// Whether the clip's background shows the tank empty where the blob rested before the release, so that the
// blob can be read at the release itself. The per-pixel median does when the blob has left that place (its
// rear below its resting front, or out of view) in a strict majority of the median's frames: the resting
// front's row is the one the blob covers longest, and a majority of the tank there puts the median on the
// tank whatever the polarity. Frames before the release hold it at rest, so a pre-release background never
// does.
bool background_clear_of_the_resting_blob(const BlobSeries& clip, const std::string& background, size_t release_frame) {
  if (background == "none") return true;
  if (background == "pre_release" || !clip.blob[release_frame].found || clip.background_frames.empty()) return false;
  const double resting_front = clip.blob[release_frame].front_depth_m;
  size_t left = 0, taken = 0;
  for (size_t i : clip.background_frames)
    if (i < clip.blob.size()) ++taken, left += !clip.blob[i].found || clip.blob[i].rear_depth_m > resting_front;
  return 2 * left > taken;
}

}  // namespace

Experiment table_experiment(const std::string& path, double noise, const std::string& metrics) {
  if (!metrics.empty() && metrics != "velocity") throw InputError("--metrics: a velocity table gives 'velocity' only");
  const VelocityTable t = read_table(path);
  Experiment e;
  e.kind = "table";
  for (size_t i = 0; i < t.time.size(); ++i) {
    char name[64];
    std::snprintf(name, sizeof name, "%s_velocity_at_%.3g_s", t.quantity.c_str(), t.time[i]);
    e.names.push_back(name), e.metric.push_back("velocity"), e.time.push_back(t.time[i]),
        e.measured.push_back(t.velocity[i]), e.noise.push_back(noise);
  }
  e.last_time = e.runs_until = t.time.back();
  // A table reads only metrics.csv, but its runs keep a snapshot at every frame of the film it was read from,
  // as a clip's do: a table and a clip of the same fall then ask for the same runs, and one ensemble and its
  // signatures serve both readings through the run cache (Table 3 and the benchmark's clips share theirs).
  // The snapshots cost disk: 35 MB a quick-preset run.
  e.snapshot_every = clip_snapshot_every(kTableFilmFps);
  e.read = [t](const fs::path& run) { return table_reading(read_metrics(run / "metrics.csv"), t); };
  e.read_as = [t](const fs::path& run, const Measurement& m) {
    return table_reading(read_metrics(run / "metrics.csv"), t, m);
  };
  return e;
}

Experiment repeated_drops(std::vector<Experiment> drops, const std::vector<std::string>& paths) {
  if (drops.empty()) throw InputError("no experiment to diagnose");
  if (drops.size() == 1) return std::move(drops.front());
  const Experiment& first = drops.front();
  const size_t n = first.names.size(), m = drops.size();
  for (size_t q = 1; q < m; ++q) {
    const Experiment& e = drops[q];
    if (e.kind != first.kind)
      throw InputError(paths[q] + ": a " + e.kind + ", where " + paths[0] + " is a " + first.kind +
                       " (repeated drops are read alike)");
    if (e.metric != first.metric)
      throw InputError(paths[q] + ": " + std::to_string(e.names.size()) + " observables that are not the " +
                       std::to_string(n) + " of " + paths[0] +
                       " (repeated drops are read at the same metrics and times)");
  }
  Experiment mean = first;
  mean.drops = int(m);
  for (size_t j = 0; j < n; ++j) {
    double value = 0, time = 0, noise2 = 0, shared2 = 0;
    for (const Experiment& e : drops) {
      value += e.measured[j], time += e.time[j], noise2 += e.noise[j] * e.noise[j];
      if (!e.shared_noise.empty()) shared2 += e.shared_noise[j] * e.shared_noise[j];
    }
    // The mean of m independent readings: its sd sqrt(sum sd^2) / m.
    mean.measured[j] = value / double(m), mean.time[j] = time / double(m);
    mean.noise[j] = std::sqrt(noise2) / double(m);
    if (!mean.shared_noise.empty()) mean.shared_noise[j] = std::sqrt(shared2) / double(m);
  }
  for (const Experiment& e : drops) {
    mean.last_time = std::max(mean.last_time, e.last_time), mean.runs_until = std::max(mean.runs_until, e.runs_until);
    if (e.snapshot_every > 0)
      mean.snapshot_every =
          mean.snapshot_every > 0 ? std::min(mean.snapshot_every, e.snapshot_every) : e.snapshot_every;
  }
  // A run as each drop reads it, averaged.
  auto mean_of = [n](const auto& readings) {
    std::vector<double> sum(n, 0.0);
    for (const std::vector<double>& one : readings)
      for (size_t j = 0; j < n; ++j) sum[j] += one[j] / double(readings.size());
    return sum;
  };
  std::vector<std::function<std::vector<double>(const fs::path&)>> reads;
  std::vector<std::function<std::vector<double>(const fs::path&, const Measurement&)>> reads_as;
  for (const Experiment& e : drops) reads.push_back(e.read), reads_as.push_back(e.read_as);
  mean.read = [reads, mean_of](const fs::path& run) {
    std::vector<std::vector<double>> each;
    for (const auto& read : reads) each.push_back(read(run));
    return mean_of(each);
  };
  mean.read_as = nullptr;
  if (std::all_of(reads_as.begin(), reads_as.end(), [](const auto& f) { return bool(f); }))
    mean.read_as = [reads_as, mean_of](const fs::path& run, const Measurement& how) {
      std::vector<std::vector<double>> each;
      for (const auto& read : reads_as) each.push_back(read(run, how));
      return mean_of(each);
    };
  return mean;
}

// An extent the frame's edge cuts is censored, not measured (a blob leaving the frame's bottom keeps its front at
// the last row), and a run of another packing may reach the edge where the clip does not: hence the margin of a
// tenth of the extent (the packings' scatter of an extent is a few percent of it).
bool clear_of_the_frame(const video::BlobMeasurement& b, const std::string& metric, double m_per_px) {
  const double down = std::max(2.0, 0.1 * b.height_m / m_per_px), across = std::max(2.0, 0.1 * b.width_m / m_per_px);
  const bool top = b.clear_top_px >= down, bottom = b.clear_bottom_px >= down,
             sides = b.clear_left_px >= across && b.clear_right_px >= across;
  if (metric == "front_depth") return bottom;
  if (metric == "rear_depth") return top;
  if (metric == "height") return top && bottom;
  if (metric == "width") return sides;
  return top && bottom && sides;
}

// The clip measured as `cohesim measure` does and the runs filmed through its camera and measured by the same
// code (filmed_run.hpp): the front's depth, the blob's width and height at the clip's frame nearest each 0.1 s
// from 0.1 s on (a tie goes to the earlier frame), and at the release where the background allows. The runs
// keep a snapshot at every frame (clip_snapshot_every), so a clip and a run of the same packing are read at the
// same instants: the clip is never interpolated between its frames, and a time-origin shift is interpolated
// over 1/fps, not 0.1 s.
// Noise: each metric's frame-to-frame scatter in the clip at rest before the release (reading_noise).
Experiment footage_experiment(const std::string& path, const std::string& metrics_list, const Vec3& box, double until,
                              double every_frame_until) {
  const FootageCalibration cal = resolve_calibration(path);
  video::FootageInfo info;
  const BlobSeries clip = measure_footage(path, cal, &info);
  std::vector<std::string> metrics;
  for (const std::string& m : split_list(metrics_list.empty() ? kClipMetrics : metrics_list)) {
    if (std::find(kClipMetricNames.begin(), kClipMetricNames.end(), m) == kClipMetricNames.end())
      throw InputError("--metrics: '" + m + "' (footage: " + clip_metric_list(", ") + ")");
    metrics.push_back(m);
  }
  auto value = [](const video::BlobMeasurement& b, const std::string& m) {
    return m == "front_depth"      ? b.front_depth_m
           : m == "rear_depth"     ? b.rear_depth_m
           : m == "centroid_depth" ? b.centroid_depth_m
           : m == "width"          ? b.width_m
           : m == "height"         ? b.height_m
           : m == "area"           ? b.area_m2
                                   : double(b.fragments);
  };
  // Each metric's reading noise from the clip's own frames (reading_noise), at least its rounding to pixels
  // (metric_rounding, for the blob's median area after the release): from the blob at rest before the release
  // when the clip holds 4 such frames or more, else from its fall. The third differences of the fall hold the
  // blob's own motion too (a run filmed without sensor noise reads the same front noise as with it), and that
  // motion is the packing's, in the runs' seed scatter already.
  std::vector<double> areas;
  for (size_t i = 0; i < clip.time.size(); ++i)
    if (clip.time[i] > 0 && clip.blob[i].found) areas.push_back(clip.blob[i].area_m2);
  const double area = quantile(areas, 0.5);  // 0 when the blob is never found
  std::map<std::string, double> noise, rounding;
  for (const auto& m : metrics) {
    std::vector<double> resting, falling;
    for (size_t i = 0; i < clip.time.size(); ++i)
      (clip.time[i] > 0 ? falling : resting).push_back(clip.blob[i].found ? value(clip.blob[i], m) : std::nan(""));
    rounding[m] = metric_rounding(m, cal.scale.m_per_px, area);
    noise[m] = reading_noise(resting.size() >= 4 ? resting : falling, rounding[m]);
  }
  Experiment e;
  e.kind = "footage";
  e.calibration_shrinkage = 1;
  e.snapshot_every = clip_snapshot_every(clip.fps);
  const double half_frame = 0.5 / clip.fps;
  double last_frame_time = -1;
  // At the release too (t = 0, the blob as the sampler left it: only the camera and the reading can differ
  // there), when the background is clear of the resting blob.
  const size_t release_frame =
      size_t(std::lower_bound(clip.time.begin(), clip.time.end(), -half_frame) - clip.time.begin());
  const bool at_release = release_frame < clip.time.size() && std::abs(clip.time[release_frame]) <= half_frame &&
                          background_clear_of_the_resting_blob(clip, cal.background, release_frame);
  // The frames read, in time: the release's, every frame up to every_frame_until, then the first frame from
  // half a frame before each 0.1 s on (the nearest; a tie goes to the earlier one).
  std::vector<size_t> frames;
  if (at_release) frames.push_back(release_frame);
  for (size_t i = release_frame; i < clip.time.size() && clip.time[i] <= std::min(every_frame_until, until) + 1e-9; ++i)
    if (clip.time[i] > half_frame) frames.push_back(i);
  for (int step = 1; 0.1 * step <= std::min(clip.time.back(), until) + half_frame + 1e-9; ++step) {
    const double nominal = 0.1 * step;
    const size_t i =
        size_t(std::lower_bound(clip.time.begin(), clip.time.end(), nominal - half_frame - 1e-9) - clip.time.begin());
    if (i >= clip.time.size() || clip.time[i] > nominal + half_frame + 1e-9 || clip.time[i] > until + 1e-9) continue;
    frames.push_back(i);
  }
  for (size_t i : frames) {
    if (!clip.blob[i].found || !(clip.time[i] > last_frame_time)) continue;
    const double t = clip.time[i];
    for (const auto& m : metrics) {
      if (!clear_of_the_frame(clip.blob[i], m, cal.scale.m_per_px)) continue;
      char name[64];
      std::snprintf(name, sizeof name, "%s_at_%.3g_s", m.c_str(), t);
      e.names.push_back(name), e.metric.push_back(m), e.time.push_back(t), e.series.push_back(m);
      e.measured.push_back(value(clip.blob[i], m));
      e.noise.push_back(noise[m]);
      // The pixel's rounding, a part of that noise: the runs are filmed on the same pixels, and theirs is in
      // their seed scatter.
      e.shared_noise.push_back(std::min(noise[m], rounding[m]));
    }
    e.last_time = last_frame_time = t;
  }
  if (e.names.empty())
    throw InputError(path + ": no blob found clear of the frame's edges in the clip after the release");
  e.runs_until = std::max(e.last_time, std::min(until, 0.1 * std::round(clip.time.back() / 0.1)));
  // The runs filmed through the clip's camera, or under measurement effects through the camera that really
  // filmed and read with the reading's calibration (measurement_model.hpp). At a nominal time t the state is
  // that of t + time_origin, each metric linear between the snapshots around it (a frame apart).
  e.read_as = [metric = e.metric, time = e.time, cal, box, info, value](const fs::path& run, const Measurement& m) {
    const FootageCalibration filming = filming_camera(cal, m), reading = reading_calibration(cal, m);
    // Each snapshot filmed once per camera and reading, kept beside the run (snapshot_readings.hpp); the GL
    // context is made only when one has not been.
    SnapshotReadings kept(run, filming_key(filming, reading, info.width, info.height, box));
    std::unique_ptr<render::GlContext> context;
    std::unique_ptr<render::Renderer> renderer;
    std::unique_ptr<FilmedRun> film;
    const auto snapshots = read_pvd((run / "particles.pvd").string());
    auto at_snapshot = [&](size_t i) -> const video::BlobMeasurement& {
      const auto& [when, file] = snapshots[i];
      if (const video::BlobMeasurement* b = kept.find(i, file, when)) return *b;
      if (!film) {
        try {
          context = render::make_offscreen_context(info.width, info.height);
        } catch (const render::RenderError& ex) {
          throw InputError(ex.what());
        }
        renderer = std::make_unique<render::Renderer>();
        film = std::make_unique<FilmedRun>(*context, *renderer, filming, reading, box);
      }
      return kept.add(
          i, file, when,
          film->measure(film->film(render::scene_from_vtu(read_particles_vtu((run / file).string()), box, when))));
    };
    std::vector<double> v;
    for (size_t j = 0; j < metric.size(); ++j) {
      const double t = std::max(0.0, time[j] + m.time_origin);  // before the release the blob rests as released
      size_t a = nearest_entry(snapshots, t);
      if (snapshots[a].first > t + 1e-9 && a > 0) --a;
      const bool exact = std::abs(snapshots[a].first - t) < 1e-6;
      if (!exact && (snapshots[a].first > t || a + 1 >= snapshots.size()))
        throw InputError(run.string() + ": no snapshots around t = " + std::to_string(t) + " s");
      const video::BlobMeasurement& lo = at_snapshot(a);
      if (exact) {
        v.push_back(lo.found ? value(lo, metric[j]) : std::nan(""));
        continue;
      }
      const video::BlobMeasurement& hi = at_snapshot(a + 1);
      const double f = (t - snapshots[a].first) / (snapshots[a + 1].first - snapshots[a].first);
      v.push_back(lo.found && hi.found ? (1 - f) * value(lo, metric[j]) + f * value(hi, metric[j]) : std::nan(""));
    }
    kept.save();
    return v;
  };
  e.read = [read_as = e.read_as](const fs::path& run) { return read_as(run, Measurement{}); };
  return e;
}

Experiment read_experiment(const std::string& path, const std::string& metrics, const Vec3& box, double until,
                           double noise, double every_frame_until) {
  if (!(every_frame_until >= 0)) throw InputError("--every-frame-until must be >= 0 (s)");
  if (!is_clip(path)) {
    if (every_frame_until > 0) throw InputError("--every-frame-until: " + path + " is a table, not a clip");
    return table_experiment(path, noise, metrics);
  }
  return footage_experiment(path, metrics, box, until, every_frame_until);
}

size_t nearest_grid_point(const std::vector<double>& grid, double k) {
  return size_t(std::min_element(grid.begin(), grid.end(),
                                 [&](double a, double b) { return std::abs(a - k) < std::abs(b - k); }) -
                grid.begin());
}

std::vector<Member> grid_members(const Case& base, const std::vector<double>& grid, int seeds, int seed_base,
                                 const Experiment& e) {
  std::vector<Member> members;
  // Past the last measured time by 0.1 s: room for a reading whose time origin is shifted (a diagnosis fits
  // shifts up to 5 x the time_origin effect's default 0.02 s). Kept snapshots end the run on one, so that
  // the furthest shifted reading lies between two of them (a run to 1.1 s every 0.04 s would end at 1.08 s).
  double duration = std::max(e.last_time, e.runs_until) + 0.1;
  if (e.snapshot_every > 0) duration = e.snapshot_every * std::ceil(duration / e.snapshot_every - 1e-9);
  for (double k : grid)
    for (int s = 0; s < seeds; ++s) {
      Member m;
      m.c = base;
      m.c.cohesion.k = k;
      m.c.run.seed = seed_base + s;
      m.c.run.duration = duration;
      m.c.output.snapshot_every = e.snapshot_every > 0 ? e.snapshot_every : duration;
      m.c.output.slice_every = m.c.output.field_every = duration;
      m.c.output.checkpoint_every = std::min(m.c.output.checkpoint_every, 0.1);
      validate_case(m.c);
      char tag[64];
      std::snprintf(tag, sizeof tag, "k=%g,seed=%lld", k, static_cast<long long>(m.c.run.seed));
      m.tag = tag;
      members.push_back(std::move(m));
    }
  return members;
}

}  // namespace cohesim::app
