// The experiment's camera and reading under the measurement-side effects (engine/measurement.hpp): the
// camera a clip was really filmed with, given the calibration it claims; the true times its frames show;
// how its own velocity table was read. `cohesim synth` makes synthetic experiments through these, and the
// same functions put the effects on a simulation that is compared with one.
#pragma once

#include <vector>

#include "app/film/footage_calibration.hpp"
#include "app/film/footage_series.hpp"
#include "app/film/velocity_table.hpp"
#include "engine/measurement.hpp"

namespace cohesim::app {

// The camera behind a claimed calibration: a length L appears as scale·L to the calibrated reading (the
// true metres per pixel are the claimed ones over the scale), and with an inverse distance > 0 a pinhole at
// that distance from the tank's mid-plane whose mid-plane scale is the true one.
FootageCalibration filming_camera(const FootageCalibration& claimed, const Measurement& m);

// The calibration the experiment's own reading used: the claimed one with its threshold bias.
FootageCalibration reading_calibration(const FootageCalibration& claimed, const Measurement& m);

// The true time after the release shown by each of `frames` frames of a clip whose release is at frame
// `lead` (frames before it show t = 0): (f − lead)/fps plus a jitter drawn from N(0, frame_jitter²) per
// frame (seeded, the same for the same seed), kept within ±0.45/fps so that frames stay in order.
std::vector<double> frame_state_times(int frames, int lead, double fps, const Measurement& m);

// A front-velocity table read from a measured series at `times` (s after the reading's release), as
// Table 3 is read: v = (d(t) − d(t − W))/W, W the interval since the previous time (or the release), or the
// measurement's velocity_window when it is set. d is the front depth, linear between frames.
VelocityTable read_front_velocity(const BlobSeries& series, const std::vector<double>& times, const Measurement& m);

}  // namespace cohesim::app
