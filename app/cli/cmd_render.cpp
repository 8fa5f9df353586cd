// `cohesim render RUN_DIR`: the run's stored snapshots drawn off screen (OSMesa, no display needed) as PNG
// frames, one per snapshot and view (front: x–z projection, top: x–y, 3d: orbit, slice: the liquid's speed
// on the central x–z plane with the particles over it, the paper's Fig. 9; camera: a real camera's
// placement and lens); optionally an H.264 video of the views side by side, or the paper-style montages.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <sstream>
#include <tuple>

#include "app/cli/commands.hpp"
#include "app/film/footage_calibration.hpp"
#include "app/film/view_set.hpp"
#include "engine/case.hpp"
#include "engine/errors.hpp"
#include "engine/file_util.hpp"
#include "engine/run_manifest.hpp"
#include "engine/version.hpp"
#include "engine/vtk_writer.hpp"
#include "render/figure.hpp"
#include "render/snapshot.hpp"
#include "video/image_io.hpp"
#include "video/video_file.hpp"

namespace fs = std::filesystem;

namespace cohesim::app {

namespace {

// A view's title in a figure.
std::string view_title(const std::string& view) {
  if (view == "front") return "front projection (x-z)";
  if (view == "top") return "top projection (x-y)";
  if (view == "3d") return "the tank in 3D";
  if (view == "slice") return "liquid speed, central plane";
  return "camera view";
}

struct RenderOptions {
  std::string run_dir, out, views = "front", size, colour = "uniform", video, layout = "grid";
  double range = 0;           // the colour range's top (m/s, m or N); 0: the run's largest value
  std::vector<double> times;  // s
  std::string camera_position, camera_target, caption, calib;
  double fps = 25.0, fov = 25.0;
  bool montage = false, plain = false;
};

int render_run(const RenderOptions& o) {
  const fs::path dir(o.run_dir);
  if (!fs::is_directory(dir)) throw InputError("run directory " + o.run_dir + " does not exist");
  if (!fs::is_regular_file(dir / "case.toml") || !fs::is_regular_file(dir / "particles.pvd"))
    throw InputError(o.run_dir + " is not a run directory (no case.toml or particles.pvd)");
  const std::vector<std::string> views = parse_views(o.views);
  CameraPlacement placement = parse_camera(o.camera_position, o.camera_target, o.fov);
  if (!o.calib.empty()) {
    const CameraPlacement calibrated = placement_of(resolve_calibration("", o.calib));
    placement.m_per_px = calibrated.m_per_px, placement.surface_row = calibrated.surface_row;
    placement.distance_m = calibrated.distance_m, placement.focal_px = calibrated.focal_px;
  }
  render::Style style;
  if (o.plain) style.tank = false, style.annotations = false;
  const render::ColourMode colour = parse_colour(o.colour);
  if (!(o.fps > 0) || o.fps > 1000) throw InputError("--fps must be in (0, 1000]");
  if (!o.video.empty() && fs::path(o.video).extension() != ".mp4")
    throw InputError("--video " + o.video + " must end in .mp4");
  // A figure by default: the views laid out on one canvas of --size (1920x1080), each titled, one time stamp,
  // scale bars and colour bars drawn at the canvas's text size. --plain (the frames a camera records) and
  // --montage draw each view at --size (1280x720) instead, side by side.
  const bool figure_mode = !o.plain && !o.montage;
  const auto [frame_w, frame_h] = parse_size(o.size.empty() ? (figure_mode ? "1920x1080" : "1280x720") : o.size);
  if (o.layout != "grid" && o.layout != "row") throw InputError("--layout must be grid or row, not '" + o.layout + "'");
  render::FigureGeometry geometry;
  int w = frame_w, h = frame_h;
  if (figure_mode) {
    geometry = render::figure_geometry(frame_w, frame_h, views.size(),
                                       o.layout == "row" ? render::FigureLayout::row : render::FigureLayout::grid);
    w = int(geometry.picture[0].width()), h = int(geometry.picture[0].height());
    if (w < 16 || h < 16)
      throw InputError("--size " + o.size + " is too small for " + std::to_string(views.size()) + " views laid out");
    style.annotations = false;
  }
  const std::vector<double>& times = o.times;

  // A run written by a newer cohesim may hold what this one cannot read.
  if (fs::is_regular_file(dir / "summary.json")) {
    const std::string text = read_file((dir / "summary.json").string());
    const auto at = text.find("\"cohesim_version\": \"");
    int a = 0, b = 0, d = 0, x = 0, y = 0, z = 0;
    if (at != std::string::npos && std::sscanf(text.c_str() + at + 20, "%d.%d.%d", &a, &b, &d) == 3 &&
        std::sscanf(kCohesimVersion, "%d.%d.%d", &x, &y, &z) == 3 && std::tie(a, b, d) > std::tie(x, y, z))
      throw InputError(o.run_dir + " was written by cohesim " + std::to_string(a) + "." + std::to_string(b) + "." +
                       std::to_string(d) + ", newer than this " + kCohesimVersion);
  }
  const Case c = load_case((dir / "case.toml").string());
  const Vec3 box{c.domain.size[0], c.domain.size[1], c.domain.size[2]};
  const auto snapshots = read_pvd((dir / "particles.pvd").string());
  if (snapshots.empty()) throw InputError(o.run_dir + "/particles.pvd lists no snapshots");
  // Liquid slices, when a view asks for them: the one nearest in time to each particle snapshot.
  std::vector<std::pair<double, std::string>> slices;
  ViewSet set(views, w, h, placement, style);
  if (set.wants_slice()) {
    if (!fs::is_regular_file(dir / "liquid_slice.pvd"))
      throw InputError(o.run_dir + " has no liquid slices (liquid_slice.pvd): the run had no liquid");
    slices = read_pvd((dir / "liquid_slice.pvd").string());
    if (slices.empty()) throw InputError(o.run_dir + "/liquid_slice.pvd lists no slices");
  }
  // One colour range for every frame, from 0: --range, or the largest value of the run (the slice's |u| when
  // a view shows the slice, else the particles' coloured quantity).
  const bool coloured = colour == render::ColourMode::speed || colour == render::ColourMode::height ||
                        colour == render::ColourMode::cohesive_force;
  render::Range fixed{0.0, o.range};
  if (!(o.range > 0) && set.wants_slice()) {
    for (const auto& [time, f] : slices) {
      if (!fs::is_regular_file(dir / f)) continue;  // reported when a frame needs it
      for (double v : render::slice_speeds(render::slice_from_vti(read_cell_image((dir / f).string()), f)))
        fixed.hi = std::max(fixed.hi, v);
    }
  } else if (!(o.range > 0) && coloured) {
    for (const auto& [time, f] : snapshots) {
      if (!fs::is_regular_file(dir / f)) continue;
      render::Scene scene = render::scene_from_vtu(read_particles_vtu((dir / f).string()), box, time);
      scene.colour = colour;
      render::Range r;
      render::particle_colours(scene, style, &r);
      fixed.hi = std::max(fixed.hi, r.hi);
    }
  }
  if (fixed.hi > 0) set.set_value_range(fixed);
  std::unique_ptr<render::Figure> figure;
  if (figure_mode) try {
      figure = std::make_unique<render::Figure>(frame_w, frame_h);
    } catch (const render::RenderError& e) {
      throw InputError(e.what());
    }
  render::Image composed;
  const fs::path out = o.out.empty() ? dir / "frames" : fs::path(o.out);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec || !fs::is_directory(out)) throw InputError("cannot create the output folder " + out.string());

  // What it writes inside the run directory goes into the run's manifest.
  std::vector<std::string> written;
  auto record = [&] {
    record_outputs_in_run(dir, out, written, "render");
    if (!o.video.empty())
      record_outputs_in_run(dir, fs::path(o.video).parent_path(), {fs::path(o.video).filename().string()}, "render");
  };
  // One snapshot: every view drawn, each written as DIR/<view>_<snapshot>.png; the views side by side.
  const std::string caption = o.caption.empty() ? caption_of(c) : o.caption;
  auto draw_snapshot = [&](size_t n) -> const std::vector<uint8_t>& {
    const auto& [time, file] = snapshots[n];
    if (!fs::is_regular_file(dir / file))
      throw InputError(file + ", listed in particles.pvd, is missing: the run directory is incomplete");
    render::Scene scene = render::scene_from_vtu(read_particles_vtu((dir / file).string()), box, time);
    scene.colour = colour;
    scene.caption = o.montage ? "" : caption;  // montage tiles are narrow: the time alone
    if (set.wants_slice()) {
      const std::string& f = slices[nearest_entry(slices, time)].second;
      scene.slice = render::slice_from_vti(read_cell_image((dir / f).string()), f);
    }
    std::vector<render::Image> drawn;
    const std::vector<uint8_t>& side_by_side = set.draw(scene, [&](const std::string& view, const render::Image& img) {
      char name[64];
      std::snprintf(name, sizeof name, "%s_%06zu.png", view.c_str(), n);
      video::write_png((out / name).string(), img.width, img.height, img.rgb.data());
      written.push_back(name);
      if (figure) drawn.push_back(img);
    });
    if (!figure) return side_by_side;
    figure->clear();
    const render::Rgb ink{0.08f, 0.08f, 0.08f};
    for (size_t v = 0; v < views.size(); ++v) {
      const render::PanelRect r = figure->image(drawn[v], geometry.picture[v], 1.0f);
      figure->title(view_title(views[v]), geometry.title[v]);
      const render::Camera cam = set.camera(views[v], box);
      if (cam.orthographic) figure->scale_bar(r, 1.0 / cam.pixels_per_metre(box * 0.5), ink);
      if (views[v] == "slice")
        figure->colour_bar(r, fixed, "|u| (m/s)");
      else if (coloured)
        figure->colour_bar(r, fixed,
                           colour == render::ColourMode::speed    ? "|v| (m/s)"
                           : colour == render::ColourMode::height ? "z (m)"
                                                                  : "F_coh (N)");
    }
    char stamp[64];
    std::snprintf(stamp, sizeof stamp, "t = %.2f s", time);
    figure->header(geometry.header, stamp, caption);
    composed = figure->finish();
    return composed.rgb;
  };

  if (o.montage) {
    // The paper's figures: each view at six instants in a row (Figs. 5-8: front and top projections;
    // Fig. 9: the slice), spread evenly over the run unless --times names them.
    std::vector<double> at = times;
    if (at.empty())
      for (int i = 0; i < 6; ++i) at.push_back(snapshots.back().first * i / 5.0);
    const size_t row = size_t(w) * 3, wide = row * at.size();
    std::vector<std::vector<uint8_t>> sheets(views.size(), std::vector<uint8_t>(wide * size_t(h)));
    for (size_t i = 0; i < at.size(); ++i) {
      const std::vector<uint8_t>& composite = draw_snapshot(nearest_entry(snapshots, at[i]));
      for (size_t v = 0; v < views.size(); ++v)
        for (int y = 0; y < h; ++y)
          std::copy_n(&composite[(size_t(y) * views.size() + v) * row], row, &sheets[v][size_t(y) * wide + i * row]);
    }
    for (size_t v = 0; v < views.size(); ++v) {
      const fs::path png = out / ("montage_" + views[v] + ".png");
      video::write_png(png.string(), w * int(at.size()), h, sheets[v].data());
      written.push_back(png.filename().string());
      std::printf("%s\n", png.string().c_str());
    }
    record();
    return 0;
  }
  if (o.video.empty()) {
    for (size_t n = 0; n < snapshots.size(); ++n) draw_snapshot(n);
    std::printf("%zu frames (%zu snapshots x %zu views) in %s\n", snapshots.size() * views.size(), snapshots.size(),
                views.size(), out.string().c_str());
    record();
    return 0;
  }
  // The video: one frame per 1/fps of simulated time, each showing the snapshot nearest to it.
  const int count = int(std::floor(snapshots.back().first * o.fps + 1e-9)) + 1;
  video::VideoWriter writer(o.video, figure ? frame_w : set.width(), figure ? frame_h : set.height(), o.fps);
  size_t shown = snapshots.size();
  const std::vector<uint8_t>* frame = nullptr;
  for (int f = 0; f < count; ++f) {
    const size_t n = nearest_entry(snapshots, f / o.fps);
    if (n != shown) frame = &draw_snapshot(n), shown = n;
    writer.write(frame->data());
  }
  writer.finish();
  record();
  std::printf("%s: %d frames at %g fps (%zu views %s, %dx%d); PNG frames in %s\n", o.video.c_str(), writer.frames(),
              o.fps, views.size(), figure ? "laid out" : "side by side", figure ? frame_w : set.width(),
              figure ? frame_h : set.height(), out.string().c_str());
  return 0;
}

}  // namespace

Command add_render_command(CLI::App& app) {
  auto* sub =
      app.add_subcommand("render", "Draw a run's snapshots off screen: PNG frames, a video, the paper's montages");
  auto o = std::make_shared<RenderOptions>();
  sub->add_option("run_dir", o->run_dir, "Run directory (from cohesim run)")->required();
  sub->add_option("--views", o->views,
                  "Comma-separated views: front (x-z), top (x-y), 3d, slice (liquid speed on the central x-z plane), "
                  "camera (a real camera's placement and lens)")
      ->capture_default_str();
  sub->add_option("--size", o->size,
                  "Frame size WIDTHxHEIGHT in pixels: the figure's (default 1920x1080); with --plain or --montage, "
                  "each view's (default 1280x720)");
  sub->add_option("--layout", o->layout, "The figure's views: grid or row")->capture_default_str();
  sub->add_option("--range", o->range,
                  "The top of the colour range, one for every frame (m/s, m or N; default the run's largest value)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--colour", o->colour,
                  "Particle colour: uniform, speed, height, cluster (the blob and its fragments), cohesive_force")
      ->capture_default_str();
  sub->add_option("--out", o->out, "Folder for the frames (default: RUN_DIR/frames)");
  sub->add_option("--calib", o->calib,
                  "Front and slice views through a footage calibration's camera (scale, surface row)");
  sub->add_flag("--plain", o->plain, "No tank outline, caption, scale bar or legend: frames as a camera sees them");
  sub->add_option("--caption", o->caption,
                  "Caption after the time (default: the case name and k, e.g. 'paper-85C   k = 4000 J/m^3')");
  sub->add_option("--camera-position", o->camera_position,
                  "View 'camera': where a real camera stands, x,y,z (m; default 0.03,-0.5,0.1)");
  sub->add_option("--camera-target", o->camera_target,
                  "View 'camera': the point it aims at, x,y,z (m; default 0.03,0.03,0.1)");
  sub->add_option("--fov", o->fov, "View 'camera': vertical field of view (degrees); --size is its resolution")
      ->capture_default_str();
  sub->add_option("--video", o->video,
                  "Also an H.264 .mp4, one frame per 1/fps of simulated time: the figure (with --plain, the views "
                  "side by side)");
  sub->add_option("--fps", o->fps, "Video frames per second of simulated time")->capture_default_str();
  sub->add_flag("--montage", o->montage,
                "The paper-style figures instead: each view at six instants in a row (montage_<view>.png)");
  sub->add_option("--times", o->times,
                  "With --montage: the instants, comma-separated (s); default six spread over the run")
      ->delimiter(',')
      ->check(CLI::Validator(
          [](std::string& t) -> std::string {
            char* end = nullptr;
            const double x = std::strtod(t.c_str(), &end);
            return t.empty() || *end != '\0' || !(x >= 0) ? "not a time in s: '" + t + "'" : "";
          },
          "TIME"));
  return [o] { return render_run(*o); };
}

}  // namespace cohesim::app
