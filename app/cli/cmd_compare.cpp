// `cohesim compare RUN_DIR --footage CLIP | --table FILE`. Against a table (the paper's Table 3): the run
// read the way the table was measured (its `# quantity:` line: front_interval, front_cumulative or
// centroid), on the table's times. Writes DIR/comparison.csv (time, measured, simulated, difference) and
// DIR/summary.json (mean absolute and relative difference, RMS), and prints the table.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <tuple>

#include "app/cli/commands.hpp"
#include "app/film/blob_map.hpp"
#include "app/film/comparison_figure.hpp"
#include "app/film/filmed_run.hpp"
#include "app/film/footage_series.hpp"
#include "app/film/run_metrics.hpp"
#include "app/film/velocity_table.hpp"
#include "app/film/view_set.hpp"
#include "engine/case.hpp"
#include "engine/errors.hpp"
#include "engine/file_util.hpp"
#include "engine/run_manifest.hpp"
#include "engine/vtk_writer.hpp"
#include "render/camera.hpp"
#include "render/gl_context.hpp"
#include "render/overlay.hpp"
#include "render/renderer.hpp"
#include "render/snapshot.hpp"
#include "video/video_file.hpp"

namespace fs = std::filesystem;

namespace cohesim::app {
namespace {

struct CompareOptions {
  std::string run_dir, table, footage, calib, out;
  std::string layout = "grid", size = "1920x1080";
  double speed_range = 0;  // m/s; 0: the fastest cell of the slices shown
};

// The files compare writes into its output folder.
constexpr const char* kOutputs[] = {"comparison.csv", "summary.json", "compare.mp4"};

// The output folder: new, empty, or one compare wrote before (its own files only, or what is left of them
// being written: NAME.tmpPID, NAME.part.mp4). Another folder's files are never overwritten, as `run` keeps
// a run directory (engine/run.cpp, check_directory).
fs::path output_folder(const CompareOptions& o) {
  const fs::path out = o.out.empty() ? fs::path(o.run_dir) / "comparison" : fs::path(o.out);
  std::error_code ec;
  if (!fs::exists(out, ec)) return out;
  if (!fs::is_directory(out, ec)) throw InputError("output folder " + out.string() + " is a file");
  std::error_code listing;
  for (const auto& entry : fs::directory_iterator(out, listing)) {
    const std::string name = entry.path().filename().string();
    const bool own =
        entry.is_regular_file(ec) && std::any_of(std::begin(kOutputs), std::end(kOutputs), [&](const char* f) {
          return name == f || name.rfind(std::string(f) + ".tmp", 0) == 0 || name == std::string(f) + ".part.mp4";
        });
    if (!own)
      throw InputError("output folder " + out.string() + " is not empty and holds '" + printable(name) +
                       "', which compare did not write: give a new or empty folder with --out");
  }
  if (listing) throw InputError("output folder " + out.string() + ": cannot list it (" + listing.message() + ")");
  return out;
}

// The run against a clip: the clip measured as `cohesim measure` does; the run drawn through a front camera
// set from the clip's calibration, at the clip's size, in the backlit look (dark particles on white),
// against the empty tank drawn the same way as its background, and measured by the same code at every
// frame time of the clip (the nearest stored snapshot). Writes comparison.csv, summary.json (per metric,
// overall and per 0.5-s window) and compare.mp4 (app/film/comparison_figure.hpp: the clip with the simulated
// silhouette, the simulation, the liquid slice, both front depths).
int compare_footage(const CompareOptions& o) {
  const fs::path dir(o.run_dir);
  if (!fs::is_directory(dir) || !fs::is_regular_file(dir / "particles.pvd") || !fs::is_regular_file(dir / "case.toml"))
    throw InputError(o.run_dir + " is not a run directory (no case.toml or particles.pvd)");
  const ComparisonLayout layout = parse_comparison_layout(o.layout);  // bad options before anything is written
  const auto [video_width, video_height] = parse_size(o.size);
  check_comparison_size(video_width, video_height);
  const fs::path out = output_folder(o);
  const FootageCalibration cal = resolve_calibration(o.footage, o.calib);
  video::FootageInfo info;
  const BlobSeries clip = measure_footage(o.footage, cal, &info);
  const Case c = load_case((dir / "case.toml").string());
  const Vec3 box{c.domain.size[0], c.domain.size[1], c.domain.size[2]};
  const auto snapshots = read_pvd((dir / "particles.pvd").string());
  std::vector<std::pair<double, std::string>> slices;
  if (fs::is_regular_file(dir / "liquid_slice.pvd")) slices = read_pvd((dir / "liquid_slice.pvd").string());
  if (snapshots.empty()) throw InputError(o.run_dir + "/particles.pvd lists no snapshots");
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec || !fs::is_directory(out)) throw InputError("cannot create the output folder " + out.string());

  const int w = info.width, h = info.height;
  std::unique_ptr<render::GlContext> ctx;
  try {
    ctx = render::make_offscreen_context(w, h);
  } catch (const render::RenderError& e) {
    throw InputError(e.what());
  }
  render::Renderer renderer;
  FilmedRun camera(*ctx, renderer, cal, box);
  const render::Camera& cam = camera.camera();

  // The frames compared: the clip's from the release on, while the run has snapshots.
  std::vector<size_t> frames;
  for (size_t i = 0; i < clip.time.size(); ++i)
    if (clip.time[i] >= -1e-9 && clip.time[i] <= snapshots.back().first + 1e-9) frames.push_back(i);
  if (frames.empty()) throw InputError("the clip and the run share no time after the release");
  const size_t first_clip = frames.front();
  auto scene_at = [&](size_t n) {
    return render::scene_from_vtu(read_particles_vtu((dir / snapshots[n].second).string()), box, snapshots[n].first);
  };
  // The simulation filmed and measured at each frame (the nearest snapshot, each once), before any frame is
  // drawn: the plot shows both whole curves from the first frame on.
  BlobSeries sim;
  sim.fps = clip.fps;
  {
    size_t shown = snapshots.size();
    video::BlobMeasurement blob;
    for (size_t i : frames) {
      const size_t n = nearest_entry(snapshots, clip.time[i]);
      if (n != shown) blob = camera.measure(camera.film(scene_at(n))), shown = n;
      sim.time.push_back(clip.time[i]), sim.blob.push_back(blob);
    }
  }
  // One colour range for the slice in every frame: from 0 to --range, or to the fastest cell of the slices shown.
  render::Style slice_look;
  slice_look.annotations = false, slice_look.tank = false;
  slice_look.value_range = {0.0, o.speed_range};
  if (!(o.speed_range > 0) && !slices.empty()) {
    std::vector<size_t> used;
    for (size_t i : frames)
      used.push_back(nearest_entry(slices, snapshots[nearest_entry(snapshots, clip.time[i])].first));
    std::sort(used.begin(), used.end());
    used.erase(std::unique(used.begin(), used.end()), used.end());
    for (size_t q : used) {
      const std::string& f = slices[q].second;
      for (double v : render::slice_speeds(render::slice_from_vti(read_cell_image((dir / f).string()), f)))
        slice_look.value_range.hi = std::max(slice_look.value_range.hi, v);
    }
  }
  // The background the clip's blob is segmented against for the overlay.
  const std::vector<uint8_t> empty_tank = clip_empty_tank(o.footage);
  video::Frame fr;

  ComparisonSetup setup;
  setup.layout = layout, setup.width = video_width, setup.height = video_height;
  setup.m_per_px = cal.scale.m_per_px, setup.speed = slice_look.value_range, setup.caption = caption_of(c);
  setup.time = sim.time, setup.simulated_front = sim.front_depth();
  for (size_t i : frames) setup.filmed_front.push_back(clip.blob[i].found ? clip.blob[i].front_depth_m : NAN);
  ComparisonFigure figure(setup);
  video::VideoWriter video((out / "compare.mp4").string(), setup.width, setup.height, clip.fps);
  video::Footage reader(o.footage);
  size_t shown = snapshots.size(), next = 0, drawn = 0;
  double draw_s = 0;  // composing the frames (the figure alone, not filming or encoding)
  const auto loop_start = std::chrono::steady_clock::now();
  render::Image sim_img, slice_img;
  std::vector<bool> sim_mask;
  for (size_t i = 0; i < clip.time.size() && next < frames.size(); ++i) {
    if (!reader.next(fr)) break;
    if (i != frames[next]) continue;
    ++next;
    const double t = clip.time[i];
    if (const size_t n = nearest_entry(snapshots, t); n != shown) {
      render::Scene scene = scene_at(n);
      sim_img = camera.film(scene);
      sim_mask = blob_mask(sim_img.rgb, camera.empty().rgb);
      if (!slices.empty()) {
        const std::string& f = slices[nearest_entry(slices, snapshots[n].first)].second;
        scene.slice = render::slice_from_vti(read_cell_image((dir / f).string()), f);
        ctx->make_current();
        renderer.draw(scene, cam, slice_look);
        slice_img = ctx->read_frame();
      }
      shown = n;
    }
    const render::Image frame{w, h, fr.rgb};
    const render::Image overlay = silhouettes_over(frame, blob_mask(fr.rgb, empty_tank), sim_mask);
    const auto drawing = std::chrono::steady_clock::now();
    const render::Image composed = figure.draw(t, overlay, sim_img, slice_img);
    draw_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - drawing).count(), ++drawn;
    video.write(composed.rgb.data());
  }
  const double loop_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - loop_start).count();
  // Both series on the clip's frame times from the release on.
  BlobSeries measured;
  measured.fps = clip.fps;
  for (size_t i = 0; i < sim.time.size(); ++i)
    measured.time.push_back(clip.time[first_clip + i]), measured.blob.push_back(clip.blob[first_clip + i]);
  const std::vector<double> fd = measured.front_depth(), sd = sim.front_depth();
  const std::vector<double> fv = measured.interval_velocity(), sv = sim.interval_velocity();
  std::vector<double> fwid, swid;
  for (size_t i = 0; i < sim.time.size(); ++i)
    fwid.push_back(measured.blob[i].found ? measured.blob[i].width_m : NAN),
        swid.push_back(sim.blob[i].found ? sim.blob[i].width_m : NAN);
  std::ostringstream csv;
  csv.precision(6);
  csv << "time_s,footage_front_depth_m,simulated_front_depth_m,footage_width_m,simulated_width_m,"
         "footage_front_interval_velocity_m_s,simulated_front_interval_velocity_m_s\n";
  auto num = [](double v) { return std::isfinite(v) ? std::to_string(v) : std::string(); };
  for (size_t i = 0; i < sim.time.size(); ++i)
    csv << sim.time[i] << "," << num(fd[i]) << "," << num(sd[i]) << "," << num(fwid[i]) << "," << num(swid[i]) << ","
        << num(fv[i]) << "," << num(sv[i]) << "\n";
  // Differences per metric: overall and per 0.5-s window.
  nlohmann::json summary = {
      {"run", o.run_dir}, {"footage", o.footage}, {"frames", sim.time.size()}, {"release_s", clip.release}};
  const std::pair<const char*, std::pair<const std::vector<double>*, const std::vector<double>*>> metrics[] = {
      {"front_depth_m", {&fd, &sd}}, {"width_m", {&fwid, &swid}}, {"front_interval_velocity_m_s", {&fv, &sv}}};
  std::string report;
  for (const auto& [name, series] : metrics) {
    auto stats = [&](double t0, double t1) {
      double a = 0, r = 0, q = 0;
      int n = 0;
      for (size_t i = 0; i < sim.time.size(); ++i) {
        const double f = (*series.first)[i], s = (*series.second)[i];
        if (sim.time[i] < t0 - 1e-9 || sim.time[i] >= t1 - 1e-9 || !std::isfinite(f) || !std::isfinite(s)) continue;
        a += std::fabs(s - f), r += f != 0 ? std::fabs(s - f) / std::fabs(f) : 0, q += (s - f) * (s - f), ++n;
      }
      return nlohmann::json{{"from_s", t0},
                            {"to_s", t1},
                            {"points", n},
                            {"mean_abs", n ? a / n : NAN},
                            {"mean_relative", n ? r / n : NAN},
                            {"rms", n ? std::sqrt(q / n) : NAN}};
    };
    nlohmann::json m = {{"overall", stats(0, 1e9)}, {"windows", nlohmann::json::array()}};
    for (double t0 = 0; t0 < sim.time.back() + 1e-9; t0 += 0.5) m["windows"].push_back(stats(t0, t0 + 0.5));
    summary[name] = m;
    char line[200];
    std::snprintf(line, sizeof line, "%-30s mean |difference| %.4g (%.0f%%), RMS %.4g\n", name,
                  m["overall"]["mean_abs"].get<double>(), 100 * m["overall"]["mean_relative"].get<double>(),
                  m["overall"]["rms"].get<double>());
    report += line;
  }
  video.finish();
  write_file_atomically((out / "comparison.csv").string(), csv.str());
  write_file_atomically((out / "summary.json").string(), summary.dump(2) + "\n");
  record_outputs_in_run(o.run_dir, out, {"comparison.csv", "summary.json", "compare.mp4"}, "compare");
  std::printf(
      "%s%zu frames compared, each %dx%d frame composed in %.1f ms (%.1f ms with the run filmed and the "
      "frame encoded); %s/{comparison.csv, summary.json, compare.mp4}\n",
      report.c_str(), sim.time.size(), setup.width, setup.height, drawn ? 1e3 * draw_s / double(drawn) : 0.0,
      drawn ? 1e3 * loop_s / double(drawn) : 0.0, out.string().c_str());
  return 0;
}

int compare(const CompareOptions& o) {
  if (o.table.empty() == o.footage.empty())
    throw InputError("give one of --table FILE (a measured velocity table) or --footage CLIP");
  if (!o.footage.empty()) return compare_footage(o);
  const fs::path dir(o.run_dir);
  if (!fs::is_directory(dir)) throw InputError("run directory " + o.run_dir + " does not exist");
  const fs::path out = output_folder(o);
  const Metrics m = read_metrics(dir / "metrics.csv");
  const VelocityTable t = read_table(o.table);
  const double end = m.rows.empty() ? 0.0 : m.rows.back()[0];
  for (size_t i = 0; i < t.time.size(); ++i)
    if (t.time[i] > end + 1e-9) {
      char msg[160];
      std::snprintf(msg, sizeof msg, ":%d: t = %g s lies beyond the run's end at %g s (run.duration)", t.line[i],
                    t.time[i], end);
      throw InputError(o.table + msg);
    }
  const std::vector<double> simulated = table_reading(m, t);
  std::ostringstream csv;
  csv.precision(6);
  csv << "time_s,measured_m_s,simulated_m_s,difference_m_s,relative_difference\n";
  double sum_abs = 0, sum_rel = 0, sum_sq = 0;
  std::string table = "| t (s) | measured (m/s) | cohesim (m/s) | difference |\n|---|---|---|---|\n";
  for (size_t i = 0; i < t.time.size(); ++i) {
    const double ti = t.time[i];
    const double sim = simulated[i];
    const double d = sim - t.velocity[i], rel = d / t.velocity[i];
    sum_abs += std::fabs(d), sum_rel += std::fabs(rel), sum_sq += d * d;
    csv << ti << "," << t.velocity[i] << "," << sim << "," << d << "," << rel << "\n";
    char row[128];
    std::snprintf(row, sizeof row, "| %.2f | %.4f | %.4f | %+.4f (%+.0f%%) |\n", ti, t.velocity[i], sim, d, 100 * rel);
    table += row;
  }
  const double n = double(t.time.size());
  nlohmann::json j = {{"run", o.run_dir},
                      {"table", o.table},
                      {"quantity", t.quantity},
                      {"points", t.time.size()},
                      {"mean_abs_difference_m_s", sum_abs / n},
                      {"mean_relative_difference", sum_rel / n},
                      {"rms_difference_m_s", std::sqrt(sum_sq / n)}};
  // Everything computed: only now is anything written (or printed).
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec || !fs::is_directory(out)) throw InputError("cannot create the output folder " + out.string());
  std::fputs(table.c_str(), stdout);
  write_file_atomically((out / "comparison.csv").string(), csv.str());
  write_file_atomically((out / "summary.json").string(), j.dump(2) + "\n");
  record_outputs_in_run(o.run_dir, out, {"comparison.csv", "summary.json"}, "compare");
  std::printf("\n%s, %zu points: mean |difference| %.4f m/s (%.0f%%), RMS %.4f m/s; %s\n", t.quantity.c_str(),
              t.time.size(), sum_abs / n, 100 * sum_rel / n, std::sqrt(sum_sq / n), out.string().c_str());
  return 0;
}

}  // namespace

Command add_compare_command(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "compare", "Compare a run with a clip of the experiment or a measured velocity table (e.g. the paper's Table 3)");
  auto o = std::make_shared<CompareOptions>();
  sub->add_option("run_dir", o->run_dir, "Run directory (from cohesim run)")->required();
  sub->add_option("--footage", o->footage,
                  "A clip of the experiment, calibrated (its sidecar <clip>.calib.toml or --calib)");
  sub->add_option("--calib", o->calib, "With --footage: the calibration TOML (default: the clip's sidecar)");
  sub->add_option("--table", o->table,
                  "Velocity table CSV: time_s,velocity_m_s and a '# quantity:' line (assets/paper/table3.csv)");
  sub->add_option("--layout", o->layout,
                  "With --footage: the video's panels, grid (2 x 2: the clip with the simulated silhouette, the "
                  "simulation, the liquid slice, the front depths), row (the four in a row) or overlay (the first "
                  "alone)")
      ->capture_default_str();
  sub->add_option("--size", o->size, "With --footage: the video's WIDTHxHEIGHT, both even")->capture_default_str();
  sub->add_option("--range", o->speed_range,
                  "With --footage: the top of the slice's colour range, m/s (default: the fastest cell shown)")
      ->check(CLI::PositiveNumber);
  sub->add_option(
      "--out", o->out,
      "Folder for comparison.csv and summary.json (default: RUN_DIR/comparison): new, empty, or one compare wrote");
  return [o] { return compare(*o); };
}

}  // namespace cohesim::app
