// `cohesim render RUN_DIR`: the run's particle snapshots drawn off screen (OSMesa, no display needed) as PNG
// frames, one per snapshot and view: front (x–z projection), top (x–y), 3d (orbit), slice (the liquid's
// speed on the central x–z plane with arrows, the particles over it: the paper's Fig. 9).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>

#include "app/commands.hpp"
#include "engine/case.hpp"
#include "engine/errors.hpp"
#include "engine/vtk_writer.hpp"
#include "render/camera.hpp"
#include "render/gl_context.hpp"
#include "render/renderer.hpp"
#include "video/image_io.hpp"
#include "video/video_file.hpp"

namespace fs = std::filesystem;

namespace cohesim::app {
namespace {

struct RenderOptions {
  std::string run_dir, out, views = "front", size = "1280x720", colour = "uniform", video, times;
  std::string camera_position, camera_target;
  double fps = 25.0, fov = 25.0;
  bool montage = false;
};

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::stringstream in(s);
  for (std::string p; std::getline(in, p, sep);)
    if (!p.empty()) parts.push_back(p);
  return parts;
}

// A real camera's placement: position and aim (m, tank coordinates), vertical field of view (°).
struct CameraPlacement {
  Vec3 position{0.03, -0.5, 0.1}, target{0.03, 0.03, 0.1};
  double fov_deg = 25.0;
};

Vec3 parse_point(const std::string& option, const std::string& s) {
  Vec3 p;
  char tail = 0;
  if (std::sscanf(s.c_str(), "%lf,%lf,%lf%c", &p.x, &p.y, &p.z, &tail) != 3)
    throw InputError(option + " " + s + " is not x,y,z (m)");
  return p;
}

render::Camera camera_for(const std::string& view, const Vec3& box, int w, int h, const CameraPlacement& cam) {
  if (view == "front" || view == "slice") return render::front_camera(box, w, h);
  if (view == "top") return render::top_camera(box, w, h);
  if (view == "camera") return render::look_at_camera(cam.position, cam.target, {0, 0, 1}, cam.fov_deg, w, h);
  // 3d: the whole tank in a 30° field of view, from 30° azimuth and 20° elevation.
  const double extent = std::max({box.x, box.y, box.z});
  return render::orbit_camera(box, -60.0, 20.0, 2.2 * extent, w, h);
}

render::Scene scene_from(const VtuData& d, const Vec3& box, double time, render::ColourMode colour) {
  render::Scene s;
  s.box = box, s.time = time, s.colour = colour;
  s.particles.position = d.points;
  const std::vector<double>* r = d.find("radius");
  if (!r || r->size() != d.points.size()) throw InputError("snapshot without a radius per particle");
  s.particles.radius = *r;
  if (const std::vector<double>* v = d.find("velocity"); v && v->size() == 3 * d.points.size())
    for (size_t i = 0; i < d.points.size(); ++i) s.particles.velocity.push_back({(*v)[3 * i], (*v)[3 * i + 1], (*v)[3 * i + 2]});
  return s;
}

int render_run(const RenderOptions& o) {
  const fs::path dir(o.run_dir);
  if (!fs::is_directory(dir)) throw InputError("run directory " + o.run_dir + " does not exist");
  if (!fs::is_regular_file(dir / "case.toml") || !fs::is_regular_file(dir / "particles.pvd"))
    throw InputError(o.run_dir + " is not a run directory (no case.toml or particles.pvd)");
  const std::vector<std::string> views = split(o.views, ',');
  if (views.empty()) throw InputError("--views is empty");
  for (const std::string& v : views)
    if (v != "front" && v != "top" && v != "3d" && v != "slice" && v != "camera")
      throw InputError("unknown view '" + v + "' (front, top, 3d, slice, camera)");
  CameraPlacement placement;
  if (!o.camera_position.empty()) placement.position = parse_point("--camera-position", o.camera_position);
  if (!o.camera_target.empty()) placement.target = parse_point("--camera-target", o.camera_target);
  if (!(o.fov > 0 && o.fov < 170)) throw InputError("--fov must be in (0, 170) degrees");
  placement.fov_deg = o.fov;
  if (!(o.fps > 0) || o.fps > 1000) throw InputError("--fps must be in (0, 1000]");
  if (!o.video.empty() && fs::path(o.video).extension() != ".mp4") throw InputError("--video " + o.video + " must end in .mp4");
  int w = 0, h = 0;
  if (std::sscanf(o.size.c_str(), "%dx%d", &w, &h) != 2 || w <= 0 || h <= 0)
    throw InputError("--size " + o.size + " is not WIDTHxHEIGHT with both above 0");
  static const std::map<std::string, render::ColourMode> colours = {{"uniform", render::ColourMode::uniform},
                                                                    {"speed", render::ColourMode::speed},
                                                                    {"height", render::ColourMode::height}};
  if (!colours.count(o.colour)) throw InputError("unknown colour mode '" + o.colour + "' (uniform, speed, height)");

  const Case c = load_case((dir / "case.toml").string());
  const Vec3 box{c.domain.size[0], c.domain.size[1], c.domain.size[2]};
  const auto snapshots = read_pvd((dir / "particles.pvd").string());
  if (snapshots.empty()) throw InputError(o.run_dir + "/particles.pvd lists no snapshots");
  const fs::path out = o.out.empty() ? dir / "frames" : fs::path(o.out);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec || !fs::is_directory(out)) throw InputError("cannot create the output folder " + out.string());

  // Liquid slices, when the view asks for them: the one nearest in time to each particle snapshot.
  std::vector<std::pair<double, std::string>> slices;
  if (std::find(views.begin(), views.end(), "slice") != views.end()) {
    if (!fs::is_regular_file(dir / "liquid_slice.pvd"))
      throw InputError(o.run_dir + " has no liquid slices (liquid_slice.pvd): the run had no liquid");
    slices = read_pvd((dir / "liquid_slice.pvd").string());
    if (slices.empty()) throw InputError(o.run_dir + "/liquid_slice.pvd lists no slices");
  }
  auto slice_at = [&](double t) {
    const auto best = std::min_element(slices.begin(), slices.end(), [&](const auto& a, const auto& b) {
      return std::fabs(a.first - t) < std::fabs(b.first - t);
    });
    const CellImage img = read_cell_image((dir / best->second).string());
    const std::vector<double>* u = img.data.find("velocity");
    const size_t n = size_t(img.cells[0]) * size_t(img.cells[2]);
    if (!u || u->size() != 3 * n || img.cells[1] != 0) throw InputError(best->second + ": not an x-z velocity slice");
    render::LiquidSlice s;
    s.origin = img.origin, s.dx = img.spacing.x, s.dz = img.spacing.z, s.nx = img.cells[0], s.nz = img.cells[2];
    for (size_t i = 0; i < n; ++i) s.velocity.push_back({(*u)[3 * i], (*u)[3 * i + 1], (*u)[3 * i + 2]});
    return s;
  };
  char caption[96];
  std::snprintf(caption, sizeof caption, "%s   k = %g J/m^3", c.name.c_str(), c.cohesion.k);

  std::unique_ptr<render::GlContext> ctx;
  try {
    ctx = render::make_offscreen_context(w, h);
  } catch (const render::RenderError& e) {
    throw InputError(e.what());
  }
  render::Renderer renderer;
  // The views of one snapshot, side by side in one RGB image (the video frame); each view also a PNG.
  std::vector<uint8_t> composite(size_t(w) * views.size() * size_t(h) * 3);
  auto render_snapshot = [&](size_t n) {
    const auto& [time, file] = snapshots[n];
    render::Scene scene = scene_from(read_particles_vtu((dir / file).string()), box, time, colours.at(o.colour));
    scene.caption = o.montage ? "" : caption;  // montage tiles are narrow: the time alone
    for (size_t v = 0; v < views.size(); ++v) {
      if (views[v] == "slice") scene.slice = slice_at(time);
      renderer.draw(scene, camera_for(views[v], box, w, h, placement));
      scene.slice.reset();
      const render::Image img = ctx->read_frame();
      char name[64];
      std::snprintf(name, sizeof name, "%s_%06zu.png", views[v].c_str(), n);
      video::write_png((out / name).string(), img.width, img.height, img.rgb.data());
      const size_t row = size_t(w) * 3, wide = row * views.size();
      for (int y = 0; y < h; ++y) std::copy_n(&img.rgb[size_t(y) * row], row, &composite[size_t(y) * wide + v * row]);
    }
  };
  auto nearest = [&](double t) {
    size_t n = 0;
    for (size_t s = 1; s < snapshots.size(); ++s)
      if (std::fabs(snapshots[s].first - t) < std::fabs(snapshots[n].first - t)) n = s;
    return n;
  };
  if (o.montage) {
    // The paper's figures: each view at six instants in a row (Figs. 5-8: front and top projections;
    // Fig. 9: the slice), spread evenly over the run unless --times names them.
    std::vector<double> times;
    for (const std::string& t : split(o.times, ',')) {
      char* end = nullptr;
      times.push_back(std::strtod(t.c_str(), &end));
      if (*end != '\0' || times.back() < 0) throw InputError("--times " + o.times + ": not a list of times in s");
    }
    if (times.empty())
      for (int i = 0; i < 6; ++i) times.push_back(snapshots.back().first * i / 5.0);
    const size_t row = size_t(w) * 3, wide = row * times.size();
    std::vector<std::vector<uint8_t>> sheets(views.size(), std::vector<uint8_t>(wide * size_t(h)));
    for (size_t i = 0; i < times.size(); ++i) {
      render_snapshot(nearest(times[i]));
      for (size_t v = 0; v < views.size(); ++v)
        for (int y = 0; y < h; ++y)
          std::copy_n(&composite[(size_t(y) * views.size() + v) * row], row, &sheets[v][size_t(y) * wide + i * row]);
    }
    for (size_t v = 0; v < views.size(); ++v) {
      const fs::path png = out / ("montage_" + views[v] + ".png");
      video::write_png(png.string(), w * int(times.size()), h, sheets[v].data());
      std::printf("%s\n", png.string().c_str());
    }
    return 0;
  }
  if (o.video.empty()) {
    for (size_t n = 0; n < snapshots.size(); ++n) render_snapshot(n);
    std::printf("%zu frames (%zu snapshots x %zu views) in %s\n", snapshots.size() * views.size(), snapshots.size(),
                views.size(), out.string().c_str());
    return 0;
  }
  // The video: one frame per 1/fps of simulated time, each showing the snapshot nearest to it.
  const double duration = snapshots.back().first;
  const int count = int(std::floor(duration * o.fps + 1e-9)) + 1;
  video::VideoWriter writer(o.video, w * int(views.size()), h, o.fps);
  size_t shown = snapshots.size();
  for (int f = 0; f < count; ++f) {
    const size_t n = nearest(f / o.fps);
    if (n != shown) render_snapshot(n), shown = n;
    writer.write(composite.data());
  }
  writer.finish();
  std::printf("%s: %d frames at %g fps (%zu views side by side, %dx%d); PNG frames in %s\n", o.video.c_str(),
              writer.frames(), o.fps, views.size(), w * int(views.size()), h, out.string().c_str());
  return 0;
}

}  // namespace

Command add_render_command(CLI::App& app) {
  auto* sub = app.add_subcommand("render", "Draw a run's snapshots off screen as PNG frames (no display needed)");
  auto o = std::make_shared<RenderOptions>();
  sub->add_option("run_dir", o->run_dir, "Run directory (from cohesim run)")->required();
  sub->add_option("--views", o->views, "Comma-separated views: front (x-z), top (x-y), 3d, slice (liquid speed on the central x-z plane), camera (a real camera's placement and lens)")->capture_default_str();
  sub->add_option("--size", o->size, "Frame size WIDTHxHEIGHT in pixels")->capture_default_str();
  sub->add_option("--colour", o->colour, "Particle colour: uniform, speed, height")->capture_default_str();
  sub->add_option("--out", o->out, "Folder for the frames (default: RUN_DIR/frames)");
  sub->add_option("--camera-position", o->camera_position, "View 'camera': where a real camera stands, x,y,z (m; default 0.03,-0.5,0.1)");
  sub->add_option("--camera-target", o->camera_target, "View 'camera': the point it aims at, x,y,z (m; default 0.03,0.03,0.1)");
  sub->add_option("--fov", o->fov, "View 'camera': vertical field of view (degrees); --size is its resolution")->capture_default_str();
  sub->add_option("--video", o->video, "Also an H.264 .mp4: the views side by side, one frame per 1/fps of simulated time");
  sub->add_option("--fps", o->fps, "Video frames per second of simulated time")->capture_default_str();
  sub->add_flag("--montage", o->montage, "The paper-style figures instead: each view at six instants in a row (montage_<view>.png)");
  sub->add_option("--times", o->times, "With --montage: the instants, comma-separated (s); default six spread over the run");
  return [o] { return render_run(*o); };
}

}  // namespace cohesim::app
