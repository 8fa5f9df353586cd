// The measurement-side effects, each checked for its exact effect on a synthetic frame or reading: the scale
// error magnifies every length, the perspective magnifies what is nearer the lens by L/(L − y), a threshold
// bias moves a blurred edge to where its profile crosses the new level, jitter and the time origin move the
// times frames show, and the velocity window reads v = a (t − W/2) off a constant acceleration.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "app/film/filmed_run.hpp"
#include "app/film/measurement_model.hpp"
#include "app/film/synthetic_experiment.hpp"
#include "engine/case.hpp"
#include "engine/errors.hpp"
#include "render/gl_context.hpp"
#include "render/renderer.hpp"
#include "video/blob_metrics.hpp"

using namespace cohesim;

namespace {

// A flat disc of particles in the plane y = y0 (facing the camera), radius 3 mm, centred at depth 8 mm.
render::Scene flat_disc(double y0) {
  render::Scene scene;
  scene.box = {0.06, 0.06, 0.2};
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  while (scene.particles.size() < 1200) {
    const double x = u(rng), z = u(rng);
    if (x * x + z * z > 1.0) continue;
    scene.particles.position.push_back({0.03 + 0.003 * x, y0, 0.192 + 0.003 * z});
    scene.particles.radius.push_back(1.5e-4);
  }
  return scene;
}

video::BlobMeasurement film_and_read(const app::FootageCalibration& camera, const app::FootageCalibration& reading,
                                     const render::Scene& scene) {
  auto ctx = render::make_offscreen_context(600, 800);
  render::Renderer renderer;
  app::FilmedRun film(*ctx, renderer, camera, scene.box);
  app::FilmedRun reader(*ctx, renderer, reading, scene.box);
  return reader.measure(film.film(scene));
}

app::FootageCalibration camera_at(double m_per_px) {
  app::FootageCalibration c;
  c.scale.m_per_px = m_per_px, c.scale.surface_row = 20;
  c.scale.open_px = 0, c.scale.min_fragment_px = 2;
  c.background = "none";
  return c;
}

}  // namespace

TEST(MeasurementEffects, CameraScaleMagnifiesEveryLength) {
  const app::FootageCalibration nominal = camera_at(2e-5);  // 0.02 mm a pixel: the disc is 300 px across
  Measurement m;
  m.scale = 1.05;
  const render::Scene disc = flat_disc(0.03);
  const video::BlobMeasurement exact = film_and_read(nominal, nominal, disc);
  const video::BlobMeasurement scaled = film_and_read(app::filming_camera(nominal, m), nominal, disc);
  ASSERT_TRUE(exact.found && scaled.found);
  EXPECT_NEAR(scaled.width_m / exact.width_m, 1.05, 2.0 * 2e-5 / exact.width_m);  // 2 px
  EXPECT_NEAR(scaled.front_depth_m / exact.front_depth_m, 1.05, 2.0 * 2e-5 / exact.front_depth_m);
  EXPECT_NEAR(scaled.area_m2 / exact.area_m2, 1.05 * 1.05, 0.005);
}

TEST(MeasurementEffects, PerspectiveMagnifiesWhatIsNearerTheLens) {
  const app::FootageCalibration nominal = camera_at(2e-5);
  Measurement m;
  m.inverse_distance = 2.0;  // a lens 0.5 m from the mid-plane, on the −y side (the front view)
  const app::FootageCalibration lens = app::filming_camera(nominal, m);
  ASSERT_TRUE(lens.perspective);
  const double mid = film_and_read(nominal, nominal, flat_disc(0.03)).width_m;
  const double on_mid_plane = film_and_read(lens, nominal, flat_disc(0.03)).width_m;
  const double nearer = film_and_read(lens, nominal, flat_disc(0.02)).width_m;  // 10 mm nearer the lens
  std::printf("widths: orthographic %.6g, perspective %.6g, nearer %.6g m\n", mid, on_mid_plane, nearer);
  EXPECT_NEAR(on_mid_plane / mid, 1.0, 2.0 * 2e-5 / mid);
  EXPECT_NEAR(nearer / on_mid_plane, 0.5 / (0.5 - 0.01), 2.0 * 2e-5 / mid);  // L/(L − y) = 1.0204
}

TEST(MeasurementEffects, ThresholdBiasMovesABlurredEdgeToWhereItsProfileCrossesTheLevel) {
  // A dark disc of contrast C on a bright backlight, its edge blurred by a Gaussian of σ px: grey level
  // bg − C Φ((R − r)/σ). Cut at T + b, it measures the radius R − σ Φ⁻¹((T + b)/C).
  const int w = 400, h = 400;
  const double radius = 120.0, sigma = 3.0, bg = 230.0, contrast = 200.0;
  std::vector<uint8_t> rgb(size_t(w * h * 3));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double r = std::hypot(x + 0.5 - 200.0, y + 0.5 - 200.0);
      const double level = bg - contrast * 0.5 * std::erfc(-(radius - r) / (sigma * std::sqrt(2.0)));
      for (int c = 0; c < 3; ++c) rgb[size_t((y * w + x) * 3 + c)] = uint8_t(std::lround(level));
    }
  auto inverse_phi = [](double p) {  // by bisection on Φ
    double lo = -10, hi = 10;
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (lo + hi);
      (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  };
  video::ImageScale s;
  s.m_per_px = 1.0, s.surface_row = 0, s.open_px = 0, s.polarity = video::Polarity::dark_on_bright;
  s.threshold = 100.0;  // of the contrast, 255 − grey
  for (double bias : {-40.0, 0.0, 40.0, 80.0}) {
    Measurement m;
    m.threshold_bias = bias;
    app::FootageCalibration cal;
    cal.scale = s;
    const video::ImageScale read = app::reading_calibration(cal, m).scale;
    const video::BlobMeasurement b = video::measure_blob(rgb.data(), w, h, read);
    ASSERT_TRUE(b.found);
    // The signal is 255 − grey = (255 − bg) + C Φ: it crosses T + b where Φ = (T + b − (255 − bg))/C.
    const double expected = radius + sigma * inverse_phi(1.0 - (s.threshold + bias - (255.0 - bg)) / contrast);
    EXPECT_NEAR(std::sqrt(b.area_m2 / std::numbers::pi), expected, 0.15) << "bias " << bias;
  }
}

TEST(MeasurementEffects, FramesShowTheirJitteredTimes) {
  Measurement m;
  const std::vector<double> plain = app::frame_state_times(60, 5, 25.0, m);
  for (int f = 0; f < 60; ++f) EXPECT_DOUBLE_EQ(plain[size_t(f)], f < 5 ? 0.0 : (f - 5) / 25.0);
  m.frame_jitter = 0.004, m.seed = 7;
  const std::vector<double> t = app::frame_state_times(4005, 5, 25.0, m);
  double sum = 0, sum2 = 0;
  for (int f = 5; f < 4005; ++f) {
    const double e = t[size_t(f)] - (f - 5) / 25.0;
    if (f > 6) sum += e, sum2 += e * e;
    EXPECT_LE(std::abs(e), 0.45 / 25.0 + 1e-12);
  }
  EXPECT_NEAR(sum / 3998, 0.0, 3 * 0.004 / std::sqrt(3998.0));
  EXPECT_NEAR(std::sqrt(sum2 / 3998), 0.004, 0.0002);
  EXPECT_EQ(app::frame_state_times(4005, 5, 25.0, m), t);  // seeded
}

TEST(MeasurementEffects, VelocityWindowReadsAConstantAccelerationAtItsMiddle) {
  // A front at d = ½ a t², filmed at 25 fps: v over a window W ending at t is a (t − W/2); Table 3's
  // reading (per 0.2-s interval) is a (t − 0.1).
  app::BlobSeries s;
  const double a = 0.3;
  for (int f = 0; f <= 30; ++f) {
    video::BlobMeasurement b;
    b.found = true, b.front_depth_m = 0.5 * a * (f / 25.0) * (f / 25.0);
    s.time.push_back(f / 25.0), s.blob.push_back(b);
  }
  const std::vector<double> times = {0.2, 0.4, 0.6, 0.8, 1.0};
  Measurement m;
  const app::VelocityTable interval = app::read_front_velocity(s, times, m);
  m.velocity_window = 0.12;
  const app::VelocityTable windowed = app::read_front_velocity(s, times, m);
  for (size_t i = 0; i < times.size(); ++i) {
    EXPECT_NEAR(interval.velocity[i], a * (times[i] - 0.1), 1e-12);
    EXPECT_NEAR(windowed.velocity[i], a * (times[i] - 0.06), 1e-12);
  }
}

TEST(MeasurementEffects, TheCaseSwitchesThemAndSynthRunsOnThePapersGrid) {
  app::ExperimentSpec spec;
  spec.case_file = COHESIM_SOURCE_DIR "/assets/cases/paper-85C-quick.toml";
  spec.effects = {app::parse_effect("camera_scale=0.03"), app::parse_effect("velocity_window"),
                  app::parse_effect("added_mass")};
  const Case c = app::experiment_case(spec);
  EXPECT_EQ(c.grid.cells, (std::array<int64_t, 3>{60, 60, 200}));  // not the quick preset's 2 mm grid
  EXPECT_EQ(c.run.seed, 101);
  const Measurement m = measurement_of(c);
  EXPECT_DOUBLE_EQ(m.scale, 1.03);
  EXPECT_DOUBLE_EQ(m.velocity_window, find_effect("velocity_window")->default_strength);
  EXPECT_TRUE(measurement_of(Case{}).identity());
  ASSERT_NE(c.effect("added_mass"), nullptr);
  EXPECT_THROW(app::parse_effect("added_mas=0.5"), InputError);
  EXPECT_THROW(app::parse_effect("added_mass=half"), InputError);
}
