// How an experiment is filmed and read, against how its calibration says it was: the parameters the
// measurement-side effects set (engine/effect_camera_*.cpp, effect_threshold_bias.cpp, effect_time_origin.cpp,
// effect_frame_jitter.cpp, effect_velocity_window.cpp). The identity (all defaults) is a camera exactly as
// calibrated, read as the velocity table says. `cohesim synth` films and reads a synthetic experiment through
// it; a diagnosis puts the same on a simulation to see whether it closes a gap.
#pragma once

namespace cohesim {

struct Measurement {
  // True image scale over the calibrated one: a length L in the tank appears as scale·L in the calibrated
  // units (camera_scale: 1 + strength).
  double scale = 1.0;
  // 1/distance of a pinhole camera from the tank's mid-plane, 1/m, behind a calibration that says
  // orthographic (0: orthographic). Refraction through the flat glass and liquid shortens the effective
  // distance to L_air + L_liquid/n (paraxial), which this distance stands for.
  double inverse_distance = 0.0;
  double threshold_bias = 0.0;   // grey levels added to the blob threshold of the reading
  double time_origin = 0.0;      // s: the reading's t = 0 is this late after the true release
  double frame_jitter = 0.0;     // s: standard deviation of the frames' true times about their nominal ones
  double velocity_window = 0.0;  // s: v read as Δs/Δt over this window ending at t; 0: as the table says
  unsigned long long seed = 1;   // of the frame jitter

  bool identity() const {
    return scale == 1.0 && inverse_distance == 0.0 && threshold_bias == 0.0 && time_origin == 0.0 &&
           frame_jitter == 0.0 && velocity_window == 0.0;
  }
};

}  // namespace cohesim
