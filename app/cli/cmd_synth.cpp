// `cohesim synth CASE --effect NAME[=S]... [--camera FILE] --out DIR`: a synthetic experiment with withheld
// effects (app/film/synthetic_experiment.hpp).
// `cohesim synth RUN_DIR --calib CLIP.calib.toml --out CLIP.mp4`: a synthetic experiment clip from a run —
// its front view through the calibration's camera, in the backlit look, through an experiment-like optical
// model (video/optics.hpp), H.264 — with the calibration copied beside it as its sidecar and the generating
// parameters in CLIP.truth.toml, which no analysis reads.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <tuple>

#include "app/cli/commands.hpp"
#include "app/film/footage_calibration.hpp"
#include "app/film/synthetic_experiment.hpp"
#include "app/film/view_set.hpp"
#include "engine/case.hpp"
#include "engine/errors.hpp"
#include "engine/file_util.hpp"
#include "engine/vtk_writer.hpp"
#include "render/snapshot.hpp"
#include "video/optics.hpp"
#include "video/video_file.hpp"

namespace fs = std::filesystem;

namespace cohesim::app {
namespace {

struct SynthOptions {
  std::string run_dir, calib, out, size = "960x540";
  double fps = 25.0, lead_in = 0.2;
  video::OpticalModel optics;
};

int synth(const SynthOptions& o) {
  const fs::path dir(o.run_dir);
  if (!fs::is_regular_file(dir / "particles.pvd") || !fs::is_regular_file(dir / "case.toml"))
    throw InputError(o.run_dir + " is not a run directory (no case.toml or particles.pvd)");
  if (fs::path(o.out).extension() != ".mp4") throw InputError("--out " + o.out + " must end in .mp4");
  const FootageCalibration cal = resolve_calibration("", o.calib);
  const auto [w, h] = parse_size(o.size);
  const Case c = load_case((dir / "case.toml").string());
  const auto snapshots = read_pvd((dir / "particles.pvd").string());
  if (snapshots.empty()) throw InputError(o.run_dir + "/particles.pvd lists no snapshots");
  const CameraPlacement cam = placement_of(cal);
  render::Style look;
  look.tank = false, look.annotations = false;
  ViewSet view({"front"}, w, h, cam, look);
  video::VideoWriter writer(o.out, w, h, o.fps);
  // A still lead-in before the release (as a camera started before the drop), then the run.
  const int lead = int(std::lround(o.lead_in * o.fps));
  const int count = lead + int(std::floor(snapshots.back().first * o.fps + 1e-9)) + 1;
  std::vector<uint8_t> frame;
  size_t shown = snapshots.size();
  for (int f = 0; f < count; ++f) {
    const double t = std::max(0.0, (f - lead) / o.fps);
    const size_t n = nearest_entry(snapshots, t);
    if (n != shown) {
      render::Scene scene =
          render::scene_from_vtu(read_particles_vtu((dir / snapshots[n].second).string()),
                                 {c.domain.size[0], c.domain.size[1], c.domain.size[2]}, snapshots[n].first);
      frame = view.draw(scene);
      shown = n;
    }
    std::vector<uint8_t> seen = frame;
    video::apply_optics(seen, w, h, o.optics, f);
    writer.write(seen.data());
  }
  writer.finish();
  // The sidecar: the calibration, with the lens's blur as the camera's calibration measured it; the truth
  // (the release among it), apart.
  const fs::path sidecar = fs::path(o.out).replace_extension(".calib.toml");
  write_file_atomically(sidecar.string(), calibration_text_with(read_file(o.calib), "blur_px", o.optics.blur_px,
                                                                "the lens's Gaussian sigma, px"));
  std::ostringstream truth;
  truth << "# How " << fs::path(o.out).filename().string() << " was made. No analysis reads this file.\n"
        << "run = \"" << o.run_dir << "\"\nrelease_time = " << lead / o.fps << "  # s into the clip\n"
        << "fps = " << o.fps << "\n[case]\nname = \"" << c.name << "\"\ncohesion_k = " << c.cohesion.k
        << "\nyoungs_modulus = " << c.contact.youngs_modulus << "\nparticle_diameter = " << c.particles.diameter
        << "\n[optics]\ngradient = " << o.optics.gradient << "\nvignette = " << o.optics.vignette
        << "\nblur_px = " << o.optics.blur_px << "\nnoise = " << o.optics.noise << "\nseed = " << o.optics.seed << "\n";
  write_file_atomically(fs::path(o.out).replace_extension(".truth.toml").string(), truth.str());
  std::printf("%s: %d frames at %g fps (%dx%d), release at %.2f s; %s\n", o.out.c_str(), count, o.fps, w, h,
              lead / o.fps, sidecar.string().c_str());
  return 0;
}

}  // namespace

Command add_synth_command(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "synth",
      "Make a synthetic experiment: from a case with withheld effects (--effect, --out DIR), or a clip from a run");
  auto o = std::make_shared<SynthOptions>();
  auto e = std::make_shared<ExperimentSpec>();
  auto input = std::make_shared<std::string>();
  auto effects = std::make_shared<std::vector<std::string>>();
  auto sets = std::make_shared<std::vector<std::string>>();
  sub->add_option("input", *input,
                  "A case file (a synthetic experiment, --out DIR) or a run directory (a clip, --out CLIP.mp4)")
      ->required();
  sub->add_option("--effect", *effects,
                  "Case mode: switch an effect on, NAME or NAME=STRENGTH (cohesim effects lists them)")
      ->type_name("NAME[=S]");
  sub->add_option("--set", *sets, "Case mode: override a case key, dotted.key=value (after the synth defaults)")
      ->type_name("KEY=VALUE");
  sub->add_option("--camera", e->camera,
                  "Case mode: the camera, a calibration TOML (default: 0.4 mm/px, surface row 20)");
  sub->add_flag("--force", e->force, "Case mode: replace DIR");
  sub->add_flag("--quiet", e->quiet, "Case mode: no progress line");
  sub->add_option("--calib", o->calib,
                  "Run mode: the camera, a calibration TOML (scale, surface row); copied beside the clip");
  sub->add_option("--out", o->out, "Case mode: the experiment's directory; run mode: the clip, .mp4")->required();
  sub->add_option("--size", o->size, "Frame size WIDTHxHEIGHT")->capture_default_str();
  sub->add_option("--fps", o->fps, "Frames per second")->capture_default_str();
  sub->add_option("--lead-in", o->lead_in, "Seconds of still blob before the release")->capture_default_str();
  sub->add_option("--gradient", o->optics.gradient, "Backlight gradient, left to right (relative)")
      ->capture_default_str();
  sub->add_option("--vignette", o->optics.vignette, "Backlight fall-off in the corners (relative)")
      ->capture_default_str();
  sub->add_option("--blur", o->optics.blur_px, "Lens blur, Gaussian sigma in pixels")->capture_default_str();
  sub->add_option("--noise", o->optics.noise, "Sensor noise, sigma in grey levels")->capture_default_str();
  auto* seed = sub->add_option("--seed", o->optics.seed,
                               "Noise seed; case mode: also the packing's and the frame jitter's (default 101)");
  sub->footer(
      "Case mode: DIR/footage.mp4, DIR/footage.mp4.calib.toml, DIR/velocity.csv, and DIR.truth.toml beside DIR.\n"
      "The run uses the paper's 1 mm grid (grid.cells = [60, 60, 200]) unless --set says otherwise.");
  return [o, e, input, effects, sets, seed] {
    if (fs::is_directory(*input)) {
      if (!effects->empty() || !sets->empty() || !e->camera.empty())
        throw InputError("--effect, --set and --camera need a case file; " + *input + " is a run directory");
      if (o->calib.empty()) throw InputError("a clip from a run needs --calib CAMERA.calib.toml");
      o->run_dir = *input;
      return synth(*o);
    }
    if (!fs::is_regular_file(*input)) throw InputError(*input + ": no such case file or run directory");
    if (!o->calib.empty()) throw InputError("--calib is for a clip from a run; a case takes --camera");
    e->case_file = *input;
    for (const auto& text : *effects) e->effects.push_back(parse_effect(text));
    for (const auto& text : *sets) e->sets.push_back(parse_override(text));
    e->out = o->out;
    std::tie(e->width, e->height) = parse_size(o->size);
    e->fps = o->fps, e->lead_in = o->lead_in, e->optics = o->optics;
    if (seed->count()) e->seed = int64_t(o->optics.seed);
    e->optics.seed = uint64_t(e->seed);
    return make_synthetic_experiment(*e);
  };
}

}  // namespace cohesim::app
