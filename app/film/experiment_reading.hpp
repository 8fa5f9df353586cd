// What an experiment measured and how the same is read off a run: the observables of a velocity table (its
// quantity at its times) or of a clip (the front's depth and the blob's width and height at its frames nearest
// every 0.1 s, the runs filmed through the clip's camera at the same instants and measured by the same code).
// `calibrate` and `diagnose` set runs against experiments through it.
#pragma once

#include <array>
#include <string_view>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "app/study/ensemble.hpp"
#include "engine/case.hpp"
#include "engine/measurement.hpp"
#include "engine/vec3.hpp"
#include "video/blob_metrics.hpp"

namespace cohesim::app {

// Points of a k grid and seeds per point, at most: each point is --seeds runs of minutes.
constexpr int kMaxGridPoints = 1000;
constexpr int kMaxSeeds = 1000;
// "FIRST:LAST:STEP" in J/m^3, both ends included (InputError otherwise).
std::vector<double> parse_grid(const std::string& text);
// The index of the grid point nearest k.
size_t nearest_grid_point(const std::vector<double>& grid, double k);
// A clip rather than a table (.csv, .txt).
bool is_clip(const std::string& path);

// What is measured: named observables at times, with their values and noise, and how to read them off a run.
struct Experiment {
  std::string kind;                        // "table" or "footage"
  std::vector<std::string> names, metric;  // per observable: its name, and what it measures ("velocity", "width"...)
  std::vector<double> time, measured, noise;
  std::vector<double> shared_noise;  // per observable, or empty: the noise's part the runs share (CalibrationData)
  // Per observable, or empty: the run of observables its seed scatter is pooled over in time
  // (CalibrationData::series): a clip's metric. A table's few velocities are not pooled.
  std::vector<std::string> series;
  // The shrinkage of the seed covariance its calibration takes (`calibrate`): 1, the diagonal alone, for a clip,
  // whose 15-33 readings outnumber the degrees of freedom of a few seeds; 0 for a table's few velocities.
  double calibration_shrinkage = 0;
  double last_time = 0;
  // The time the runs must reach (then 0.1 s more, the room for a shifted time origin), at least last_time.
  // A clip's is its end to the nearest 0.1 s, not its last observable: clips of one base whose time origins
  // differ by under 0.05 s (a late origin ends a clip 0.04 s early) then share every run.
  double runs_until = 0;
  double snapshot_every = 0;  // > 0: the runs keep particle snapshots this often (the footage's frames; a table's film)
  int drops = 1;              // the repeated drops of one case it is the mean of (repeated_drops)
  std::function<std::vector<double>(const std::filesystem::path& run_dir)> read;
  // The reading as the experiment would have made it with measurement effects (nullptr: not supported for
  // this kind of experiment).
  std::function<std::vector<double>(const std::filesystem::path& run_dir, const Measurement&)> read_as;
};

// The members of a study: the base case at every k of the grid with `seeds` seeds from `seed_base`, run to
// the experiment's runs_until plus 0.1 s, keeping what its reading needs and a checkpoint every 0.1 s.
std::vector<Member> grid_members(const Case& base, const std::vector<double>& grid, int seeds, int seed_base,
                                 const Experiment& e);

Experiment table_experiment(const std::string& path, double noise, const std::string& metrics);
// Repeated drops of one case, each read as it was measured (its own camera, frame times and noise): their
// mean, one observable per observable of each, its noise sqrt(sum of the drops' noise^2) / m, and a run read
// as each drop reads it and averaged, so that a drop whose frames fall half a frame off another's is
// predicted at its own times. The observables are named as the first drop's, at the drops' mean times.
// InputError when the drops' kinds or observables' metrics differ.
Experiment repeated_drops(std::vector<Experiment> drops, const std::vector<std::string>& paths);
// A clip's metrics when none are asked for: the blob's height beside its front and width, which the release
// moves more than the other two (the withheld-effect benchmark, docs/diagnosis.md).
inline constexpr const char* kClipMetrics = "front_depth,width,height";
// The help of calibrate's and diagnose's --every-frame-until (read_experiment).
inline constexpr const char* kEveryFrameHelp =
    "A clip read at every frame up to this time (s; e.g. 0.2, the acceleration window), every 0.1 s after";
// Every metric a clip can be read for (`--metrics`): the blob's front, rear and centroid depth below the
// surface (m), its width and height (m), its area in the image (m²) and the number of its fragments.
inline constexpr std::array<std::string_view, 7> kClipMetricNames{
    "front_depth", "rear_depth", "centroid_depth", "width", "height", "area", "fragments"};
// kClipMetricNames joined by `separator`, for help texts and errors.
std::string clip_metric_list(const std::string& separator = ",");
// Whether the clip's blob is read for `metric` at that frame: clear of the frame's edges the metric depends on
// (the front the bottom, the rear the top, the height both, the width the sides, the others every edge) by a
// tenth of the blob's extent across them and at least 2 pixels. A cut extent is censored, not measured.
bool clear_of_the_frame(const video::BlobMeasurement& b, const std::string& metric, double m_per_px);

// The clip measured as `cohesim measure` does; the runs filmed through its camera and measured by the same
// code (`metrics_list`, or kClipMetrics when empty), at the clip's frame nearest each 0.1 s from 0.1 s on (up
// to `until`), at every frame up to `every_frame_until` (0: none; the acceleration window's 0.2 s reads 5
// frames at 25 fps where the 0.1-s steps read 2) and at the release where the background shows the empty tank
// there, the runs keeping a snapshot at every frame. Noise: each metric's scatter from frame to frame in the
// clip, at rest before the release when it holds 4 frames of it (footage_series.hpp's reading_noise), at least
// its rounding to pixels (metric_rounding), which is shared with the runs. A metric is read only at frames where
// the blob is clear_of_the_frame for it.
Experiment footage_experiment(const std::string& path, const std::string& metrics_list, const Vec3& box, double until,
                              double every_frame_until = 0);
// The experiment at `path` as calibrate and diagnose read it: a clip (footage_experiment) or a velocity table
// (table_experiment, `noise` its sd). InputError when `every_frame_until` is negative, or above 0 for a table.
Experiment read_experiment(const std::string& path, const std::string& metrics, const Vec3& box, double until,
                           double noise, double every_frame_until);

}  // namespace cohesim::app
