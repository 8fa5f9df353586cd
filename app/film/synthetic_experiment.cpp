#include "app/film/synthetic_experiment.hpp"

#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <map>
#include <sstream>

#include "app/film/filmed_run.hpp"
#include "app/film/footage_calibration.hpp"
#include "app/film/footage_series.hpp"
#include "app/film/measurement_model.hpp"
#include "engine/effect.hpp"
#include "engine/errors.hpp"
#include "engine/file_util.hpp"
#include "engine/measurement.hpp"
#include "engine/packing.hpp"
#include "engine/run.hpp"
#include "engine/simulation.hpp"
#include "render/gl_context.hpp"
#include "render/renderer.hpp"
#include "render/snapshot.hpp"
#include "video/video_file.hpp"

namespace fs = std::filesystem;

namespace cohesim::app {
namespace {

std::string number(double v) {  // the shortest text that reads back as v
  char text[40];
  const auto end = std::to_chars(text, text + sizeof text, v).ptr;
  return std::string(text, end);
}

std::vector<double> table_times(double duration) {
  std::vector<double> t;
  for (int k = 1; k <= int(std::floor(duration / 0.2 + 1e-9)); ++k) t.push_back(k / 5.0);  // Table 3's: every 0.2 s
  return t;
}

}  // namespace

std::pair<std::string, std::optional<double>> parse_effect(const std::string& text) {
  const size_t eq = text.find('=');
  const std::string name = text.substr(0, eq);
  if (!find_effect(name))
    throw InputError("--effect " + text + ": unknown effect '" + name + "' (cohesim effects lists them)");
  if (eq == std::string::npos) return {name, std::nullopt};
  const std::string value = text.substr(eq + 1);
  char* end = nullptr;
  const double v = std::strtod(value.c_str(), &end);
  if (value.empty() || *end != '\0' || !std::isfinite(v))
    throw InputError("--effect " + text + ": the strength '" + value + "' is not a number");
  return {name, v};
}

Case experiment_case(const ExperimentSpec& spec) {
  std::vector<CaseOverride> o = {{"grid.cells", "[60, 60, 200]"}, {"run.seed", std::to_string(spec.seed)}};
  for (const auto& [name, strength] : spec.effects) {
    o.push_back({"effects." + name + ".enabled", "true"});
    if (strength) o.push_back({"effects." + name + ".strength", number(*strength)});
  }
  o.insert(o.end(), spec.sets.begin(), spec.sets.end());
  // The run only needs its metrics: the frames are filmed live.
  for (const char* k : {"output.snapshot_every", "output.slice_every", "output.field_every", "output.checkpoint_every"})
    o.push_back({k, "1e9"});
  return load_case(spec.case_file, o);
}

int make_synthetic_experiment(const ExperimentSpec& spec) {
  // Everything is checked before anything is written.
  if (!(spec.fps > 0.0) || spec.fps > 1000.0) throw InputError("--fps must be in (0, 1000]");
  if (spec.width % 2 || spec.height % 2 || spec.width < 16 || spec.height < 16)
    throw InputError("--size must be even and at least 16x16");
  if (!(spec.lead_in >= 0.0)) throw InputError("--lead-in must be >= 0");
  const Case c = experiment_case(spec);
  Measurement m = measurement_of(c);
  m.seed = uint64_t(spec.seed);
  FootageCalibration nominal;  // the camera the experiment claims
  if (spec.camera.empty())
    nominal.scale.m_per_px = 4e-4, nominal.scale.surface_row = 20.0;
  else
    nominal = read_calibration(spec.camera);
  if (nominal.perspective && m.inverse_distance > 0.0)
    throw InputError("--effect camera_perspective: the camera (" + spec.camera + ") is already a perspective one");
  std::string out = spec.out;
  while (out.size() > 1 && out.back() == '/') out.pop_back();
  if (out.empty()) throw InputError("--out DIR is required");
  const fs::path dir(out), truth_path(out + ".truth.toml");
  if (fs::exists(dir) && !(fs::is_directory(dir) && fs::is_empty(dir)) && !spec.force)
    throw InputError("--out " + out + " exists and is not empty (use --force to replace it)");

  // Film the run live, each frame at its true time (jitter), through the true camera.
  FootageCalibration camera = filming_camera(nominal, m);
  camera.blur_px = 0;  // the optical model below blurs (--blur), whatever the camera file claims
  const Vec3 box{c.domain.size[0], c.domain.size[1], c.domain.size[2]};
  auto context = render::make_offscreen_context(spec.width, spec.height);
  render::Renderer renderer;
  FilmedRun film(*context, renderer, camera, box);
  const int lead = int(std::lround(spec.lead_in * spec.fps));
  const int frames = lead + int(std::floor(c.run.duration * spec.fps + 1e-9)) + 1;
  const std::vector<double> state_time = frame_state_times(frames, lead, spec.fps, m);
  const double every = c.time.cfd_dt;
  std::multimap<int64_t, int> due;  // callback index → frames shown then
  for (int f = 0; f < frames; ++f) due.emplace(std::llround(state_time[size_t(f)] / every), f);

  const fs::path staging = dir.string() + ".making";
  fs::remove_all(staging);
  make_directories(staging.string());
  const fs::path run_dir = fs::path(cache_directory()) / "synth-runs" /
                           (std::to_string(::getpid()) + "-" + std::to_string(std::time(nullptr)));
  std::map<int, std::vector<uint8_t>> ready;
  int written = 0;
  {
    video::VideoWriter writer((staging / "footage.mp4").string(), spec.width, spec.height, spec.fps);
    RunOptions options;
    options.mode = DirectoryMode::replace;
    options.progress = !spec.quiet;
    options.frame_every = every;
    options.on_frame = [&](const Simulation& sim, double t) {
      const auto [lo, hi] = due.equal_range(std::llround(t / every));
      if (lo == hi) return;
      const render::Image& frame = film.film(render::snapshot_of(sim));
      for (auto it = lo; it != hi; ++it) {
        std::vector<uint8_t> seen = frame.rgb;
        video::apply_optics(seen, spec.width, spec.height, spec.optics, it->second);
        ready[it->second] = std::move(seen);
      }
      while (!ready.empty() && ready.begin()->first == written)
        writer.write(ready.begin()->second.data()), ready.erase(ready.begin()), ++written;
    };
    const RunStatus status = run_case(c, run_dir.string(), options);
    fs::remove_all(run_dir);
    if (status == RunStatus::interrupted) {
      fs::remove_all(staging);
      std::fprintf(stderr, "cohesim: interrupted; nothing written\n");
      return 130;
    }
    if (written != frames)
      throw SimulationError("synth: " + std::to_string(written) + " of " + std::to_string(frames) +
                            " frames were filmed");
    writer.finish();
  }

  // The sidecar: what the experiment claims, with the release where its reading put it (time origin), and
  // the lens's blur as its camera's calibration measured it (the optics are the camera's, not an effect).
  const double release = lead / spec.fps + m.time_origin;
  const std::string claimed =
      spec.camera.empty()
          ? "# The camera of a synthetic experiment: orthographic, the liquid surface on image row 20.\n"
            "mm_per_px = 0.4\nsurface_row = 20\n"
          : read_file(spec.camera);
  const std::string calib =
      calibration_text_with(calibration_text_with(claimed, "release_time", release, "s into the clip"), "blur_px",
                            spec.optics.blur_px, "the lens's Gaussian sigma, px");
  const fs::path clip = staging / "footage.mp4";
  write_file_atomically((staging / "footage.mp4.calib.toml").string(), calib);

  // velocity.csv: the clip read as the experiment read it.
  const FootageCalibration reading =
      reading_calibration(read_calibration((staging / "footage.mp4.calib.toml").string()), m);
  const BlobSeries series = measure_footage(clip.string(), reading);
  const VelocityTable table = read_front_velocity(series, table_times(c.run.duration), m);
  std::ostringstream csv;
  csv << "# A synthetic experiment (cohesim synth): the front velocity read from footage.mp4 as the paper's Table 3,\n"
         "# v = s/t per 0.2-s interval at 25 frames/s, positive downward.\n# quantity: "
         "front_interval\ntime_s,velocity_m_s\n";
  char row[64];
  for (size_t i = 0; i < table.time.size(); ++i) {
    std::snprintf(row, sizeof row, "%g,%.4g\n", table.time[i], table.velocity[i]);  // 0.1 mm/s, as a reading
    csv << row;
  }
  write_file_atomically((staging / "velocity.csv").string(), csv.str());

  // The truth, beside DIR.
  std::ostringstream truth;
  truth << "# How " << dir.filename().string()
        << "/ was made. No analysis reads this file: it is the answer a diagnosis should find.\n"
        << "case_file = \"" << spec.case_file << "\"\nseed = " << spec.seed
        << "\nrelease_time = " << number(lead / spec.fps)
        << "  # s into the clip: the true release\nfps = " << number(spec.fps) << "\ncamera = \"" << spec.camera
        << "\"\n";
  truth << "effects = [";
  const auto active = active_effects(c);
  for (size_t i = 0; i < active.size(); ++i) truth << (i ? ", " : "") << '"' << active[i].info->name << '"';
  truth << "]\n";
  for (const auto& [info, setting] : active) {
    truth << "[effect." << info->name << "]\nstrength = " << number(setting->strength) << "\n";
    for (const auto& [key, value] : setting->options) truth << key << " = " << number(value) << "\n";
  }
  truth << "[measurement]\nscale = " << number(m.scale) << "\ninverse_distance = " << number(m.inverse_distance)
        << "\nthreshold_bias = " << number(m.threshold_bias) << "\ntime_origin = " << number(m.time_origin)
        << "\nframe_jitter = " << number(m.frame_jitter) << "\nvelocity_window = " << number(m.velocity_window) << "\n"
        << "[optics]\ngradient = " << number(spec.optics.gradient) << "\nvignette = " << number(spec.optics.vignette)
        << "\nblur_px = " << number(spec.optics.blur_px) << "\nnoise = " << number(spec.optics.noise)
        << "\nseed = " << spec.optics.seed << "\n[run]\ncase = '''\n"
        << case_to_toml(c) << "'''\n";

  // Into place: DIR replaced only now that everything is made.
  fs::remove_all(dir);
  fs::rename(staging, dir);
  write_file_atomically(truth_path.string(), truth.str());
  std::printf("%s: %d frames at %g fps (%dx%d), %zu velocities; effects:", out.c_str(), frames, spec.fps, spec.width,
              spec.height, table.time.size());
  for (const auto& a : active) std::printf(" %s=%g", a.info->name.c_str(), a.setting->strength);
  std::printf("%s; the truth in %s\n", active.empty() ? " none" : "", truth_path.string().c_str());
  return 0;
}

}  // namespace cohesim::app
