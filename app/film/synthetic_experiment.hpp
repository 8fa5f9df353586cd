// A synthetic experiment with effects the analysis is not told about: `cohesim synth CASE --effect
// NAME[=STRENGTH]... [--camera FILE] --out DIR`.
//
//   DIR/footage.mp4              the run filmed through the experiment's camera and optics (H.264)
//   DIR/footage.mp4.calib.toml   the calibration the experiment claims (scale, surface row, release time)
//   DIR/velocity.csv             the front velocity read from the clip as Table 3 was (time_s,velocity_m_s)
//   DIR.truth.toml               beside DIR, never in it: the effects, their strengths, the resolved case
//
// The run is made at another resolution than an analysis would use (the paper's 1 mm grid unless --set
// grid.cells says otherwise) and from another packing seed, so that no analysis can lean on the
// simulator's own numerical artefacts. Physical effects act on the run; measurement effects on the camera
// (scale, perspective), the frames' times (jitter) and the sidecar's release (time origin), and on how
// velocity.csv was read (threshold bias, velocity window): app/film/measurement_model.hpp.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engine/case.hpp"
#include "video/optics.hpp"

namespace cohesim::app {

struct ExperimentSpec {
  std::string case_file;
  std::vector<CaseOverride> sets;                                      // after the synth defaults
  std::vector<std::pair<std::string, std::optional<double>>> effects;  // name, strength (default: the registry's)
  std::string camera;  // a calibration TOML; "" the sample experiment's camera (0.4 mm/px, surface row 20)
  std::string out;
  int width = 960, height = 540;
  double fps = 25.0, lead_in = 0.2;
  int64_t seed = 101;  // of the packing, the sensor noise and the frame jitter
  video::OpticalModel optics;
  bool force = false, quiet = false;
};

// "name" or "name=strength" (InputError naming an unknown effect or a bad number).
std::pair<std::string, std::optional<double>> parse_effect(const std::string& text);

// The case the experiment is run with: the synth defaults, the effects switched on, then the --set keys.
Case experiment_case(const ExperimentSpec& spec);

// Makes the experiment (InputError for bad input before anything is written; DIR is replaced only with
// --force). Returns the process status.
int make_synthetic_experiment(const ExperimentSpec& spec);

}  // namespace cohesim::app
