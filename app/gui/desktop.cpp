#include "app/gui/desktop.hpp"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <utility>

#include "app/film/blob_map.hpp"
#include "app/film/view_set.hpp"
#include "app/gui/lessons.hpp"
#include "app/gui/plot.hpp"
#include "engine/effect.hpp"
#include "engine/errors.hpp"
#include "engine/file_util.hpp"
#include "engine/fluid_force.hpp"
#include "engine/force_model.hpp"
#include "engine/packing.hpp"
#include "engine/simulation.hpp"
#include "render/camera.hpp"
#include "video/image_io.hpp"

namespace fs = std::filesystem;

namespace cohesim::app::gui {
namespace {

const char* kViews[] = {"front", "top", "3d", "slice"};
const char* kColours[] = {"uniform", "speed", "height", "cluster", "cohesive_force"};
const render::ColourMode kColourModes[] = {render::ColourMode::uniform, render::ColourMode::speed,
                                           render::ColourMode::height, render::ColourMode::cluster,
                                           render::ColourMode::cohesive_force};
const char* kSpeeds[] = {"as fast as it computes", "1/10 of real time", "1/100 of real time", "1/1000 of real time"};
const double kSpeedLimits[] = {0.0, 0.1, 0.01, 0.001};
const ImU32 kRunColours[] = {IM_COL32(40, 110, 220, 255), IM_COL32(230, 120, 20, 255), IM_COL32(30, 160, 80, 255)};
const ImU32 kClipColour = IM_COL32(20, 20, 20, 255), kTableColour = IM_COL32(200, 30, 30, 255);

std::string preset_path(int temperature_c, bool paper, bool as_published) {
  return std::string(COHESIM_ASSETS) + "/cases/paper-" + std::to_string(temperature_c) + "C" +
         (as_published ? "-as-published" : "") + (paper ? "" : "-quick") + ".toml";
}

// The keys that turn one preset into the other: the values of `to` where it differs from `from` (the name
// aside).
std::vector<CaseOverride> preset_change(const std::string& from, const std::string& to) {
  const Case a = load_case(from), b = load_case(to);
  std::vector<CaseOverride> out;
  for (const std::string& key : differing_keys(a, b))
    if (key != "name") out.push_back({key, key_value_text(b, key)});
  return out;
}

void tooltip(const char* text) {
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", text);
}

int index_of(const char* const* names, int n, const std::string& name, const char* what) {
  for (int i = 0; i < n; ++i)
    if (name == names[i]) return i;
  std::string known;
  for (int i = 0; i < n; ++i) known += std::string(i ? ", " : "") + names[i];
  throw InputError(std::string("unknown ") + what + " '" + name + "' (" + known + ")");
}

double number(const std::string& text, const std::string& what) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end) throw InputError(what + ": '" + text + "' is not a number");
  return v;
}

// Runs that share a packing's inputs (the engine's packing cache key) start from the same packing.
std::string packing_key(const Case& c) {
  return c.init_from_csv() ? c.init_csv_path() : packing_cache_key(blob_spec_from_case(c));
}

// The front projection of a `field` m tall window following the blob, or the whole tank.
render::Camera front_view(const render::Scene& s, double field, int w, int h) {
  if (field <= 0) return render::front_camera(s.box, w, h);
  double z = s.box.z - 0.01;
  if (s.particles.size()) {
    z = 0;
    for (const Vec3& p : s.particles.position) z += p.z;
    z /= double(s.particles.size());
  }
  const double m_per_px = field / h;
  const double surface_row = std::min(0.08 * h, 0.5 * h - (s.box.z - z) / m_per_px);
  return render::calibrated_front_camera(s.box, w, h, m_per_px, surface_row);
}

ImTextureID texture_id(unsigned name) { return reinterpret_cast<ImTextureID>(static_cast<intptr_t>(name)); }

}  // namespace

Desktop::Desktop(render::GlContext& window, const std::string& case_file, bool playing)
    : window_(window), playing_(playing) {
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;
  ImGui::StyleColorsDark();
  ImGui_ImplGlfw_InitForOpenGL(static_cast<GLFWwindow*>(window.native_handle()), true);
  ImGui_ImplOpenGL3_Init("#version 330 core");
  const VelocityTable t3 = read_table(std::string(COHESIM_ASSETS) + "/paper/table3.csv");
  table_time_ = t3.time, table_velocity_ = t3.velocity;
  open_case(case_file.empty() ? preset_path(85, false, false) : case_file);
}

Desktop::~Desktop() {
  slots_.clear();  // stops the workers
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
}

void Desktop::report(const std::exception& e) { status_ = e.what(), status_error_ = true; }

// ---- state ------------------------------------------------------------------------------------------

Case Desktop::case_of(const Slot& s) const {
  Case c = base_;
  apply_overrides(c, s.overrides);
  c.cohesion.k = s.k;
  if (slots_.size() > 1) c.run.threads = 1;  // one core a run
  validate_case(c);
  return c;
}

const Particles& Desktop::packing_for(const Case& c) {
  const std::string key = packing_key(c);
  auto it = packings_.find(key);
  if (it == packings_.end()) {
    if (packings_.size() >= 6) packings_.clear();
    it = packings_.emplace(key, initial_particles(c)).first;
  }
  return it->second;
}

void Desktop::restart(Slot& s) {
  const Case c = case_of(s);  // throws before the running run is touched
  const Particles& start = packing_for(c);
  s.run.reset();
  s.run = std::make_unique<LiveRun>(c, start, playing_);
  s.run->set_speed_limit(kSpeedLimits[speed_]);
  s.drawn = ~uint64_t(0);
}

void Desktop::restart_all() {
  for (const auto& s : slots_) packing_for(case_of(s));  // throws before any run is touched
  for (auto& s : slots_) s.run.reset();                  // free the cores before the new runs start
  for (auto& s : slots_) restart(s);
  clip_key_.clear();
}

void Desktop::replace_runs(std::vector<Slot> next) {
  std::swap(slots_, next);
  try {
    for (const auto& s : slots_) packing_for(case_of(s));
  } catch (...) {
    std::swap(slots_, next);  // the old runs, untouched
    throw;
  }
  next.clear();  // the old runs stop before the new ones start
  restart_all();
}

void Desktop::rebase(const Case& c) {
  const Case previous = base_;
  base_ = c;
  try {
    restart_all();
  } catch (...) {
    base_ = previous;
    throw;
  }
}

void Desktop::open_case(const std::string& path) {
  const Case c = load_case(path);
  Slot first;
  first.k = c.cohesion.k;
  first.run = std::make_unique<LiveRun>(c, packing_for(c), playing_);
  first.run->set_speed_limit(kSpeedLimits[speed_]);
  slots_.clear();
  slots_.push_back(std::move(first));
  base_ = c;
  save_path_ = path;
  lesson_ = nullptr;
  clip_key_.clear();
}

void Desktop::save_case(const std::string& path) const {
  if (path.empty()) throw InputError("no file name to save the case to");
  write_file_atomically(path, case_to_toml(case_of(slots_.front())));
}

void Desktop::load_footage(const std::string& path) {
  auto f = std::make_unique<FootageView>(path);
  footage_ = std::move(f);
  footage_path_ = path;
  clip_target_ = std::make_unique<render::RenderTarget>(footage_->info().width, footage_->info().height);
  clip_key_.clear();
}

void Desktop::set_runs(const std::vector<double>& k) {
  if (k.empty() || k.size() > size_t(kMaxRuns)) throw InputError("one to three runs side by side");
  std::vector<Slot> next(k.size());
  for (size_t i = 0; i < k.size(); ++i) next[i].k = k[i];
  replace_runs(std::move(next));
  lesson_ = nullptr;
}

void Desktop::set_k(size_t run, double k) {
  if (run >= slots_.size()) throw InputError("there is no run " + std::to_string(run + 1));
  if (!(k >= 0)) throw InputError("k must be >= 0 J/m^3");
  slots_[run].k = k;
  restart(slots_[run]);
}

void Desktop::set_key(const std::string& key, const std::string& value) {
  Case c = base_;
  apply_overrides(c, {{key, value}});
  validate_case(c);
  if (key == "cohesion.k")
    for (auto& s : slots_) s.k = c.cohesion.k;
  rebase(c);
}

void Desktop::set_preset(int temperature_c, bool paper_resolution, bool as_published) {
  if (temperature_c != 75 && temperature_c != 80 && temperature_c != 85)
    throw InputError("temperature presets: 75, 80, 85 (C, Table 1)");
  Case c = load_case(preset_path(temperature_c, paper_resolution, as_published));
  c.run.seed = base_.run.seed;
  rebase(c);
  temperature_ = temperature_c, paper_resolution_ = paper_resolution, as_published_ = as_published;
}

void Desktop::set_seed(int64_t seed) {
  if (seed < 0) throw InputError("the seed must be >= 0");
  Case c = base_;
  c.run.seed = seed;
  rebase(c);
}

void Desktop::set_view(const std::string& name) {
  view_ = index_of(kViews, 4, name, "view");
  views_dirty_ = true;
}

void Desktop::set_colour(const std::string& name) {
  colour_ = index_of(kColours, 5, name, "colour mode");
  views_dirty_ = true;
}

void Desktop::start_lesson(const Lesson& lesson) {
  std::vector<Slot> next;
  for (const auto& r : lesson.runs) {
    Slot& s = next.emplace_back();
    s.k = base_.cohesion.k;
    std::vector<CaseOverride> overrides;
    if (!r.model.empty()) {  // the keys of that model's preset, on the current case
      const bool published = r.model == "as-published";
      overrides = preset_change(preset_path(temperature_, paper_resolution_, !published),
                                preset_path(temperature_, paper_resolution_, published));
    }
    overrides.insert(overrides.end(), r.overrides.begin(), r.overrides.end());
    for (const auto& o : overrides)
      if (o.key == "cohesion.k")
        s.k = number(o.value, "cohesion.k");
      else
        s.overrides.push_back(o);
    if (r.label.rfind("k =", 0) != 0) s.note = r.label;
  }
  replace_runs(std::move(next));
  set_view(lesson.view);
  set_colour(lesson.colour);
  field_mm_ = lesson.field_mm;
  lesson_ = &lesson;
}

void Desktop::play(bool on) {
  playing_ = on;
  for (auto& s : slots_) s.run->play(on);
}

void Desktop::wait_for_runs() {
  for (auto& s : slots_) s.run->wait_idle();
}

void Desktop::step(int intervals) {
  play(false);
  wait_for_runs();
  for (int i = 0; i < intervals; ++i)
    for (auto& s : slots_) s.run->step();
  wait_for_runs();
}

void Desktop::scrub(double t) {
  follow_ = false;
  scrub_t_ = t;
}

double Desktop::shown_time() const { return follow_ ? slots_.front().run->time() : scrub_t_; }

void Desktop::screenshot(const std::string& png) { pending_screenshot_ = png; }

void Desktop::write_screenshot(const std::string& png) {
  const render::Image img = window_.read_frame();
  video::write_png(png, img.width, img.height, img.rgb.data());
  nlohmann::json j;
  for (const auto& [name, r] : panels_) j["panels"][name] = {r.x, r.y, r.w, r.h};
  j["view"] = kViews[view_];
  for (const auto& s : slots_) {
    MetricsRow m;
    const bool measured = s.run->latest(m);
    j["runs"].push_back({{"k", s.k},
                         {"time_s", s.run->time()},
                         {"buoyancy", case_of(s).coupling.buoyancy},
                         {"u_p", measured ? -m.centroid_vz : 0.0}});
  }
  if (footage_) j["footage_frame"] = footage_->frame_at(shown_time());
  write_file_atomically(png + ".panels.json", j.dump(2) + "\n");
}

void Desktop::start_recording(const std::string& mp4) {
  const int w = window_.width() - window_.width() % 2, h = window_.height() - window_.height() % 2;
  try {
    recording_ = std::make_unique<video::VideoWriter>(mp4, w, h, 25.0);
  } catch (const std::runtime_error& e) {
    throw InputError(e.what());
  }
  video_path_ = mp4;
  next_record_time_ = slots_.front().run->time();
}

void Desktop::stop_recording() {
  if (!recording_) return;
  recording_->finish();
  status_ = "wrote " + video_path_ + " (" + std::to_string(recording_->frames()) + " frames)", status_error_ = false;
  recording_.reset();
}

// One video frame each 0.04 s of the first run's simulated time (the camera's 25 Hz).
void Desktop::record_frame() {
  if (!recording_ || slots_.front().run->time() + 1e-9 < next_record_time_) return;
  const render::Image img = window_.read_frame();
  const int w = img.width - img.width % 2, h = img.height - img.height % 2;
  std::vector<uint8_t> even(size_t(w) * size_t(h) * 3);
  for (int y = 0; y < h; ++y) std::copy_n(img.at(0, y), size_t(w) * 3, &even[size_t(y) * size_t(w) * 3]);
  // When the run got more than one frame interval ahead of the screen, the frame is repeated, so that the
  // video's time stays the simulated time.
  while (slots_.front().run->time() + 1e-9 >= next_record_time_) {
    recording_->write(even.data());
    next_record_time_ += LiveRun::kFrameInterval;
  }
}

// ---- drawing ----------------------------------------------------------------------------------------

void Desktop::draw_view(Slot& s, int width, int height) {
  if (!s.target) s.target = std::make_unique<render::RenderTarget>(width, height);
  if (s.target->width() != width || s.target->height() != height)
    s.target->resize(width, height), s.drawn = ~uint64_t(0);
  if (s.drawn == s.run->version() && !views_dirty_) return;
  render::Scene scene = s.run->scene();
  if (view_ != 3) scene.slice.reset();  // the liquid only in the slice view
  scene.colour = kColourModes[colour_];
  char caption[96];
  std::snprintf(caption, sizeof caption, "k = %.0f J/m^3", s.k);
  scene.caption = caption;
  const Vec3& box = scene.box;
  const render::Camera cam = view_ == 1   ? render::top_camera(box, width, height)
                             : view_ == 2 ? render::orbit_camera(box, azimuth_, elevation_, 0.45, width, height)
                                          : front_view(scene, field_mm_ * 1e-3, width, height);
  s.target->bind();
  renderer_.draw(scene, cam);
  render::RenderTarget::unbind();
  s.drawn = s.run->version();
}

// The run's numbers above its view: its own metrics (metrics.csv's definitions).
void Desktop::readouts(const Slot& s) const {
  MetricsRow m;
  const bool published = s.run->latest(m);
  const std::string e = s.run->error();
  if (!e.empty()) {
    ImGui::TextColored(ImVec4(1, 0.4f, 0.3f, 1), "stopped: %s", e.c_str());
    tooltip(e.c_str());
  }
  if (!published) {
    for (int i = e.empty() ? 0 : 1; i < 4; ++i) ImGui::TextUnformatted(" ");
    return;
  }
  const double weight = base_.particles.density * M_PI / 6.0 * std::pow(base_.particles.diameter, 3) * 9.81;
  ImGui::Text("t = %.3f s   u_p = %.4f m/s", m.time_s, -m.centroid_vz);
  tooltip(
      "t: simulated time since the release (s); u_p: the mass-weighted mean downward particle velocity (m/s), the "
      "paper's u_p");
  ImGui::Text("front %.1f mm deep, %.2f contacts", (base_.domain.size[2] - m.front_z) * 1e3, m.coordination);
  tooltip(
      "front: depth below the surface of the blob's lowest 1% of particle bottoms (mm); particle-particle contacts per "
      "particle");
  ImGui::Text("liquid %.3f uN (%.3f without buoyancy), weight %.3f uN", m.mean_hydro_force * 1e6,
              m.mean_hydro_force_no_buoyancy * 1e6, weight * 1e6);
  tooltip(
      "mean upward liquid force per particle (drag + pressure gradient + viscous + buoyancy, uN), and the same without "
      "the buoyancy (Table 4's hydrodynamic force in the paper's model); it equals the weight m g at steady settling");
  if (e.empty()) {
    ImGui::Text("cohesion %.2f uN per contact", m.mean_cohesive_force * 1e6);
    tooltip("mean cohesive force k A per particle-particle contact (uN); Table 4 has 2.81 uN at k = 4000 J/m^3");
  }
}

void Desktop::views_panel(const Rect& r) {
  ImGui::SetNextWindowPos(ImVec2(r.x, r.y));
  ImGui::SetNextWindowSize(ImVec2(r.w, r.h));
  ImGui::Begin("Views", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float line = ImGui::GetTextLineHeightWithSpacing();
  const int n = int(slots_.size());
  const int w = std::max(16, int((avail.x - 8.0f * float(n - 1)) / float(n))),
            h = std::max(16, int(avail.y - 5.0f * line));
  for (int i = 0; i < n; ++i) {
    Slot& s = slots_[size_t(i)];
    draw_view(s, w, h);
    if (i) ImGui::SameLine(0, 8);
    ImGui::BeginGroup();
    ImGui::TextColored(ImColor(kRunColours[i]).Value, "run %d: k = %.0f J/m^3 %s", i + 1, s.k, s.note.c_str());
    readouts(s);
    ImGui::Image(texture_id(s.target->texture()), ImVec2(float(w), float(h)), ImVec2(0, 1), ImVec2(1, 0));
    if (view_ == 2 && ImGui::IsItemHovered() && ImGui::IsMouseDragging(ImGuiMouseButton_Left)) {
      const ImVec2 d = ImGui::GetIO().MouseDelta;  // drag to turn the 3D view
      azimuth_ -= 0.4 * d.x, elevation_ = std::clamp(elevation_ + 0.4 * d.y, -85.0, 85.0);
      views_dirty_ = true;
    }
    ImGui::EndGroup();
  }
  ImGui::End();
}

void Desktop::update_footage_image() {
  const int64_t index = footage_->frame_at(shown_time());
  const Slot& first = slots_.front();
  const double t = footage_->series().time[size_t(index)];
  // The silhouette of the first run at the frame's time, when the run has got there.
  const bool silhouette = overlay_ && t >= 0 && first.run->time() + 1e-9 >= t;
  const std::string key =
      std::to_string(index) + (silhouette ? "/" + std::to_string(first.run->version() / 8) : "") + footage_path_;
  if (key == clip_key_) return;
  const video::Frame& fr = footage_->frame(index);
  const render::Scene scene = first.run->scene_at(t);
  const render::Camera cam = footage_camera(placement_of(footage_->calibration()), scene.box, fr.width, fr.height);
  render::Image shown;
  if (silhouette) {
    render::Style look;
    look.tank = false, look.annotations = false;
    clip_target_->bind();
    renderer_.draw(scene, cam, look);
    const render::Image sil = clip_target_->read();
    // In the blob map's colours, as the comparison video shows it: grey where both show the blob, red where
    // only the clip does, blue where only the run does.
    const std::vector<uint8_t> white(sil.rgb.size(), 255);
    shown = silhouettes_over(render::Image{fr.width, fr.height, fr.rgb}, blob_mask(fr.rgb, footage_->empty_tank()),
                             blob_mask(sil.rgb, white));
  } else {
    shown.width = fr.width, shown.height = fr.height, shown.rgb = fr.rgb;
  }
  // The tank and a margin of a third of its width each side.
  const double lx = scene.box.x;
  const int x0 = int(cam.project({-lx / 3, scene.box.y / 2, scene.box.z}).x()),
            x1 = int(cam.project({lx * 4 / 3, scene.box.y / 2, scene.box.z}).x());
  clip_texture_.upload(crop_columns(shown, x0, x1));
  clip_key_ = key;
}

void Desktop::footage_panel(const Rect& r) {
  ImGui::SetNextWindowPos(ImVec2(r.x, r.y));
  ImGui::SetNextWindowSize(ImVec2(r.w, r.h));
  ImGui::Begin("Footage", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  if (!footage_) {
    ImGui::TextWrapped("No clip loaded: give one in Controls > Footage (or start with --footage CLIP).");
    ImGui::End();
    return;
  }
  update_footage_image();
  float t = float(shown_time());
  ImGui::SetNextItemWidth(-1);
  if (ImGui::SliderFloat("##scrub", &t, float(footage_->first_time()), float(footage_->last_time()), "t = %.2f s"))
    scrub(t);
  tooltip("the clip's time since the release (s); dragging stops following the first run");
  ImGui::Checkbox("follow run 1", &follow_);
  tooltip("show the clip at the first run's simulated time");
  ImGui::SameLine();
  if (ImGui::Checkbox("silhouette", &overlay_)) clip_key_.clear();
  tooltip(
      "the first run drawn in orange through the clip's calibrated camera, over the clip (once the run has reached the "
      "clip's time)");
  const int64_t index = footage_->frame_at(shown_time());
  ImGui::Text("frame %lld, %.3f s into the clip", static_cast<long long>(index),
              footage_->series().time[size_t(index)] + footage_->series().release);
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float aspect = float(clip_texture_.width()) / float(std::max(1, clip_texture_.height()));
  const float h = std::min(avail.y, avail.x / aspect), w = h * aspect;
  ImGui::SetCursorPosX(ImGui::GetCursorPosX() + 0.5f * (avail.x - w));
  ImGui::Image(texture_id(clip_texture_.id()), ImVec2(w, h));
  ImGui::End();
}

void Desktop::plots_panel(const Rect& r) {
  ImGui::SetNextWindowPos(ImVec2(r.x, r.y));
  ImGui::SetNextWindowSize(ImVec2(r.w, r.h));
  ImGui::Begin("Plots", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  std::vector<PlotSeries> depth, velocity;
  double t_max = base_.run.duration;
  for (size_t i = 0; i < slots_.size(); ++i) {
    const std::vector<MetricsRow> h = slots_[i].run->history();
    const double lz = base_.domain.size[2];
    PlotSeries d{"run " + std::to_string(i + 1), kRunColours[i], {}, {}};
    PlotSeries up{
        "run " + std::to_string(i + 1) + " u_p", (kRunColours[i] & 0x00FFFFFF) | 0x90000000, {}, {}, false, 1.0f};
    PlotSeries front{"run " + std::to_string(i + 1) + " front s/t", kRunColours[i], {}, {}};
    for (const auto& m : h) {
      d.x.push_back(m.time_s), d.y.push_back((lz - m.front_z) * 1e3);
      up.x.push_back(m.time_s), up.y.push_back(-m.centroid_vz);
    }
    // The paper's reading of the film: the front's mean speed over the 0.2 s before (Table 3).
    const size_t lag = size_t(std::lround(0.2 / LiveRun::kPublishInterval));
    for (size_t j = lag; j < h.size(); ++j)
      front.x.push_back(h[j].time_s), front.y.push_back((h[j - lag].front_z - h[j].front_z) / 0.2);
    depth.push_back(std::move(d));
    velocity.push_back(std::move(up)), velocity.push_back(std::move(front));
  }
  double t_min = 0;
  if (footage_) {
    const BlobSeries& s = footage_->series();
    PlotSeries d{"clip", kClipColour, s.time, s.front_depth()};
    for (double& y : d.y) y *= 1e3;
    depth.push_back(std::move(d));
    velocity.push_back({"clip front s/t", kClipColour, s.time, s.interval_velocity()});
    t_min = std::min(0.0, s.time.front()), t_max = std::max(t_max, s.time.back());
  }
  velocity.push_back({"Table 3 (85 C)", kTableColour, table_time_, table_velocity_, true});
  PlotAxes a{"front depth below the surface (mm)", "t (s)", t_min, t_max, 0, 0, shown_time()};
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const ImVec2 size(0.5f * avail.x - 4, avail.y);
  plot("depth", a, depth, size);
  ImGui::SameLine(0, 8);
  a.title = "velocity, downward (m/s)";
  plot("velocity", a, velocity, size);
  ImGui::End();
}

void Desktop::diagnose_panel(const Rect& r) {
  ImGui::SetNextWindowPos(ImVec2(r.x, r.y));
  ImGui::SetNextWindowSize(ImVec2(r.w, r.h));
  ImGui::Begin("Diagnose", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  try {
    diagnosis_.draw();
  } catch (const std::exception& e) {
    report(e);
  }
  ImGui::End();
}

void Desktop::open_diagnosis(const std::string& file) {
  diagnosis_.open(file);
  status_ = diagnosis_.summary(), status_error_ = false;
}

void Desktop::start_diagnosis(const std::string& out, const std::string& args) {
  if (!footage_) throw InputError("diagnose: load the experiment's clip first (Controls > Footage)");
  DiagnosePanel::check(args);  // before the case is saved beside the output
  const std::string case_file = out + ".case.toml";
  fs::create_directories(fs::absolute(fs::path(case_file)).parent_path());
  save_case(case_file);
  diagnosis_.start(case_file, footage_path_, out, args);
  status_ = "diagnosing " + footage_path_ + " into " + out, status_error_ = false;
}

void Desktop::wait_for_diagnosis() {
  diagnosis_.wait();
  status_ = diagnosis_.summary(), status_error_ = false;
}

void Desktop::controls_panel(const Rect& r) {
  ImGui::SetNextWindowPos(ImVec2(r.x, r.y));
  ImGui::SetNextWindowSize(ImVec2(r.w, r.h));
  ImGui::Begin("Controls", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  ImGui::PushItemWidth(-120);
  auto attempt = [this](auto&& action) {
    try {
      status_.clear();
      action();
    } catch (const std::exception& e) {
      report(e);
    }
  };
  if (!screenshot_error_.empty()) status_ = std::exchange(screenshot_error_, ""), status_error_ = true;
  // The status line, always one line high so that the controls below never move.
  ImGui::TextColored(status_error_ ? ImVec4(1.0f, 0.45f, 0.35f, 1.0f) : ImVec4(0.5f, 0.85f, 0.5f, 1.0f), "%s",
                     status_.empty() ? " " : status_.c_str());

  if (ImGui::CollapsingHeader("Case", ImGuiTreeNodeFlags_DefaultOpen)) {
    static const char* kTemperatures[] = {"75 C", "80 C", "85 C"};
    int t = (temperature_ - 75) / 5;
    if (ImGui::Combo("temperature", &t, kTemperatures, 3))
      attempt([&] { set_preset(75 + 5 * t, paper_resolution_, as_published_); });
    tooltip(
        "the paper's Table 1 at 75, 80 or 85 C: particle diameter (m) and density (kg/m^3), dodecane density (kg/m^3) "
        "and viscosity (Pa s)");
    static const char* kResolutions[] = {"quick (2 mm cells)", "paper (1 mm cells)"};
    int res = paper_resolution_ ? 1 : 0;
    if (ImGui::Combo("resolution", &res, kResolutions, 2))
      attempt([&] { set_preset(temperature_, res == 1, as_published_); });
    tooltip(
        "quick: 30 x 30 x 100 liquid cells of 2 mm, 1.5 s; paper: 60 x 60 x 200 cells of 1 mm (Table 1), 5 s - slower");
    int seed = int(base_.run.seed);
    if (ImGui::InputInt("seed", &seed)) attempt([&] { set_seed(seed); });
    tooltip("the random packing of the blob (dimensionless); runs at the same seed start from the same packing");
    ImGui::InputText("file", &save_path_);
    tooltip("a case file (.toml): every key of `cohesim keys`, SI units");
    if (ImGui::Button("Open")) attempt([&] { open_case(save_path_); });
    tooltip("load the case file named above (one run, at its k)");
    ImGui::SameLine();
    if (ImGui::Button("Save")) attempt([&] { save_case(save_path_); });
    tooltip("write the first run's case, every key resolved, to the file named above");
  }

  if (ImGui::CollapsingHeader("Runs", ImGuiTreeNodeFlags_DefaultOpen)) {
    static const char* kModels[] = {"physical (with buoyancy)", "as published (the paper's runs: no buoyancy)"};
    int model = as_published_ ? 1 : 0;
    if (ImGui::Combo("model", &model, kModels, 2))
      attempt([&] { set_preset(temperature_, paper_resolution_, model == 1); });
    tooltip(
        "physical: the liquid's buoyancy on the particles (the experiment); as published: the paper's CFDEMcoupling "
        "model A without Archimedes and its defaults (assets/cases/paper-*-as-published.toml), whose particles fall "
        "with their full weight");
    for (size_t i = 0; i < slots_.size(); ++i) {
      ImGui::PushID(int(i));
      float k = float(slots_[i].k);
      ImGui::TextColored(ImColor(kRunColours[i]).Value, "run %zu", i + 1);
      ImGui::SameLine();
      if (ImGui::SliderFloat("k (J/m^3)", &k, 0.0f, 12000.0f, "%.0f")) attempt([&] { set_k(i, k); });
      tooltip(
          "cohesion energy density k (J/m^3) of SJKR2, F = k A; the run restarts from the same packing. Ctrl+click to "
          "type a value");
      double typed = slots_[i].k;
      ImGui::SetNextItemWidth(140);
      if (ImGui::InputDouble("##typed", &typed, 500.0, 1000.0, "%.0f", ImGuiInputTextFlags_EnterReturnsTrue))
        attempt([&] { set_k(i, typed); });
      tooltip("k typed in (J/m^3); Enter applies it, +/- steps by 500");
      if (slots_.size() > 1) {
        ImGui::SameLine();
        if (ImGui::Button("remove")) {
          std::vector<Slot> next;
          for (size_t j = 0; j < slots_.size(); ++j)
            if (j != i) next.push_back(Slot{slots_[j].note, slots_[j].overrides, slots_[j].k, nullptr, nullptr});
          attempt([&] { replace_runs(std::move(next)); });
          ImGui::PopID();
          break;
        }
        tooltip("remove this run");
      }
      ImGui::PopID();
    }
    if (slots_.size() < size_t(kMaxRuns) && ImGui::Button("add a run")) {
      std::vector<Slot> next;
      for (const auto& s : slots_) next.push_back(Slot{s.note, s.overrides, s.k, nullptr, nullptr});
      next.emplace_back().k = slots_.back().k + 1000.0;
      attempt([&] { replace_runs(std::move(next)); });
    }
    tooltip("another run side by side (up to three, like the paper's Fig. 7 at k = 4000 / 5000 / 6000 J/m^3)");
    if (ImGui::Button(playing_ ? "Pause" : "Play")) play(!playing_);
    tooltip("start or stop the simulated time of every run");
    ImGui::SameLine();
    if (ImGui::Button("Step")) attempt([&] { step(1); });
    tooltip("advance every run by 5 ms of simulated time (pauses first)");
    ImGui::SameLine();
    if (ImGui::Button("Reset")) attempt([&] { restart_all(); });
    tooltip("restart every run from the release, t = 0 s, from the same packing");
    if (ImGui::Combo("speed", &speed_, kSpeeds, 4))
      for (auto& s : slots_) s.run->set_speed_limit(kSpeedLimits[speed_]);
    tooltip(
        "at most this much simulated time per second of wall time (s/s); the quick case computes at about 1/100 of "
        "real time here");
  }

  if (ImGui::CollapsingHeader("Views", ImGuiTreeNodeFlags_DefaultOpen)) {
    if (ImGui::Combo("view", &view_, kViews, 4)) views_dirty_ = true;
    tooltip(
        "front: the x-z projection, as the camera films; top: x-y; 3d: an orbit (drag to turn); slice: the liquid "
        "speed (m/s) on the central x-z plane, particles over it");
    if (ImGui::Combo("colour", &colour_, kColours, 5)) views_dirty_ = true;
    tooltip(
        "particle colour: uniform, speed (m/s), height (m), cluster (touching particles), cohesive force (N, summed "
        "over contacts)");
    float field = float(field_mm_);
    if (ImGui::SliderFloat("field (mm)", &field, 0.0f, 200.0f, field <= 0 ? "whole tank" : "%.0f mm"))
      field_mm_ = field, views_dirty_ = true;
    tooltip("height of the front and slice views' window (mm), which follows the blob; 0: the whole tank");
  }

  if (ImGui::CollapsingHeader("Lessons", ImGuiTreeNodeFlags_DefaultOpen)) {
    for (const auto& l : lessons()) {
      if (ImGui::Selectable(l.title.c_str(), lesson_ == &l)) attempt([&] { start_lesson(l); });
      tooltip("a guided preset: sets the runs, the view and the colours, and explains what to look at");
    }
    if (lesson_) {
      ImGui::Separator();
      ImGui::TextWrapped("%s", lesson_->text.c_str());
    }
  }
  if (ImGui::CollapsingHeader("Models")) {
    ImGui::TextDisabled("the engine's force registries; a change restarts the runs");
    std::vector<const char*> drags = {"none"};
    for (const auto& d : drag_model_registry()) drags.push_back(d.name.c_str());
    int drag = 0;
    for (size_t i = 1; i < drags.size(); ++i)
      if (base_.coupling.drag == drags[i]) drag = int(i);
    if (ImGui::Combo("drag", &drag, drags.data(), int(drags.size())))
      attempt([&] { set_key("coupling.drag", std::string("\"") + drags[size_t(drag)] + "\""); });
    tooltip(drag ? drag_model_registry()[size_t(drag - 1)].doc.c_str()
                 : "no drag: the particles do not feel the liquid's velocity");
    auto switch_of = [&](const std::string& key, const std::string& name, const std::string& doc) {
      const std::string v = key_value_text(base_, key);
      if (v == "true" || v == "false") {
        bool on = v == "true";
        if (ImGui::Checkbox(name.c_str(), &on)) attempt([&] { set_key(key, on ? "true" : "false"); });
      } else if (v.find('[') == std::string::npos) {
        double x = std::strtod(v.c_str(), nullptr);
        if (ImGui::InputDouble(name.c_str(), &x, 0, 0, "%.4g", ImGuiInputTextFlags_EnterReturnsTrue)) {
          char text[32];
          std::snprintf(text, sizeof text, "%.17g", x);  // to_string would keep 6 decimals: 2.5e-6 m → 3e-6
          attempt([&] { set_key(key, text); });
        }
      } else {
        ImGui::Text("%s = %s", name.c_str(), v.c_str());
      }
      std::string unit;
      for (const auto& k : case_key_table())
        if (k.key == key) unit = k.unit;
      tooltip((doc + " (" + key + (unit.empty() ? "" : ", " + unit) + ")").c_str());
    };
    for (const auto& f : fluid_force_registry()) switch_of(f.case_key, f.name, f.doc);
    for (const auto& f : force_model_registry()) switch_of(f.case_key, f.name, f.doc);
    ImGui::Separator();
    ImGui::TextDisabled("effects the paper leaves out (cohesim effects)");
    bool measurement_heading = false;
    for (const auto& e : effect_registry()) {
      if (e.measurement && !measurement_heading) {
        ImGui::TextDisabled("measurement: the camera and the reading (cohesim synth)");
        measurement_heading = true;
      }
      ImGui::PushID(e.name.c_str());
      switch_of("effects." + e.name + ".enabled", e.name, e.what);
      ImGui::SameLine();
      ImGui::SetNextItemWidth(90);
      switch_of("effects." + e.name + ".strength", "##strength",
                "strength of " + e.name + (e.unit.empty() ? "" : " (" + e.unit + ")"));
      ImGui::PopID();
    }
  }

  if (ImGui::CollapsingHeader("Footage", ImGuiTreeNodeFlags_DefaultOpen)) {
    ImGui::InputText("clip", &footage_path_);
    tooltip(
        "a clip of the experiment (.mp4, ...) with its calibration CLIP.calib.toml beside it (mm per pixel, surface "
        "row)");
    if (ImGui::Button("Load clip")) attempt([&] { load_footage(footage_path_); });
    if (footage_) {
      ImGui::SameLine();
      ImGui::Text("release at %.2f s, %.0f fps", footage_->series().release, footage_->series().fps);
    }
  }

  if (ImGui::CollapsingHeader("Diagnose")) {
    ImGui::InputText("into", &diagnosis_out_);
    tooltip(
        "the diagnosis's folder: diagnosis.json, report.md and its plots (the case is saved beside it as "
        "FOLDER.case.toml)");
    ImGui::InputText("options", &diagnosis_args_);
    tooltip(
        "cohesim diagnose's options: --k FIRST:LAST:STEP, --seeds N, --effects all|LIST, --cache DIR, --signature-k K "
        "...");
    ImGui::BeginDisabled(!footage_ || diagnosis_.running());
    if (ImGui::Button("Diagnose against the clip")) attempt([&] { start_diagnosis(diagnosis_out_, diagnosis_args_); });
    ImGui::EndDisabled();
    if (diagnosis_.running()) {
      ImGui::SameLine();
      if (ImGui::Button("Cancel")) diagnosis_.cancel();
      tooltip(
          "stops the diagnosis: its runs under way checkpoint, and the same diagnosis again resumes from the cache");
    }
    tooltip(
        "runs the case on the k grid and the candidate effects' signatures (through the run cache), then where, which "
        "and how far");
    ImGui::InputText("diagnosis", &diagnosis_path_);
    tooltip("a diagnosis.json written by cohesim diagnose");
    ImGui::SameLine();
    if (ImGui::Button("Open")) attempt([&] { open_diagnosis(diagnosis_path_); });
  }

  if (ImGui::CollapsingHeader("Export", ImGuiTreeNodeFlags_DefaultOpen)) {
    ImGui::InputText("png", &frame_path_);
    tooltip("file for the window's picture (.png)");
    ImGui::SameLine();
    if (ImGui::Button("Save frame")) screenshot(frame_path_);
    ImGui::InputText("video", &video_path_);
    tooltip("file for a video of the window (.mp4, H.264, one frame per 0.04 s of simulated time: the camera's 25 Hz)");
    ImGui::SameLine();
    if (ImGui::Button(recording_ ? "Stop" : "Record"))
      attempt([&] { recording_ ? stop_recording() : start_recording(video_path_); });
  }

  ImGui::PopItemWidth();
  ImGui::End();
}

void Desktop::frame() {
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
  const ImVec2 size = ImGui::GetIO().DisplaySize;
  const float controls = 380.0f, views_h = std::floor(0.64f * size.y);
  const float main_w = size.x - controls;
  const float footage_w = footage_ ? std::floor(0.3f * main_w) : 0.0f;
  const float diagnose_w = diagnosis_.empty() ? 0.0f : std::floor(0.45f * main_w);
  panels_ = {{"Controls", {0, 0, controls, size.y}},
             {"Views", {controls, 0, main_w - footage_w, views_h}},
             {"Plots", {controls, views_h, main_w - diagnose_w, size.y - views_h}}};
  if (footage_) panels_["Footage"] = {controls + main_w - footage_w, 0, footage_w, views_h};
  if (diagnose_w > 0) panels_["Diagnose"] = {controls + main_w - diagnose_w, views_h, diagnose_w, size.y - views_h};
  controls_panel(panels_["Controls"]);
  views_panel(panels_["Views"]);
  if (footage_) footage_panel(panels_["Footage"]);
  plots_panel(panels_["Plots"]);
  if (diagnose_w > 0) diagnose_panel(panels_["Diagnose"]);
  views_dirty_ = false;
  ImGui::Render();
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  // The finished frame, before the buffer swap: a screenshot asked for, a video frame.
  if (!pending_screenshot_.empty()) {
    const std::string png = std::move(pending_screenshot_);
    pending_screenshot_.clear();
    try {
      write_screenshot(png);
      status_ = "wrote " + png, status_error_ = false;
    } catch (const std::exception& e) {
      screenshot_error_ = e.what();
    }
  }
  record_frame();
}

bool Desktop::run_script(const std::vector<ScriptAction>& actions, const std::string& name) {
  auto pump = [&](int frames) {
    for (int i = 0; i < frames; ++i) {
      glfwPollEvents();
      frame();
      window_.present();
    }
  };
  pump(2);
  for (const auto& a : actions) {
    const std::string where = name + ":" + std::to_string(a.line) + ": ";
    try {
      const std::string& v = a.verb;
      const std::string arg = a.args.empty() ? "" : a.args[0];
      if (v == "open")
        open_case(arg);
      else if (v == "footage")
        load_footage(arg);
      else if (v == "diagnosis")
        open_diagnosis(arg);
      else if (v == "diagnose") {
        std::string args;
        for (size_t i = 1; i < a.args.size(); ++i) args += (i > 1 ? " " : "") + a.args[i];
        start_diagnosis(arg, args);
        while (diagnosis_.running()) pump(1);
        wait_for_diagnosis();
      } else if (v == "k")
        set_k(0, number(arg, "k"));
      else if (v == "runs") {
        std::vector<double> k;
        for (const auto& s : a.args) k.push_back(number(s, "k"));
        set_runs(k);
      } else if (v == "set")
        set_key(a.args[0], a.args[1]);
      else if (v == "lesson") {
        const Lesson* l = find_lesson(arg);
        if (!l) throw InputError("unknown lesson '" + arg + "' (what-k-does, ring, drag, why-so-fast)");
        start_lesson(*l);
      } else if (v == "temperature")
        set_preset(int(number(arg, "temperature")), paper_resolution_, as_published_);
      else if (v == "resolution") {
        if (arg != "quick" && arg != "paper") throw InputError("resolution quick or paper");
        set_preset(temperature_, arg == "paper", as_published_);
      } else if (v == "model") {
        if (arg != "physical" && arg != "as-published") throw InputError("model physical or as-published");
        set_preset(temperature_, paper_resolution_, arg == "as-published");
      } else if (v == "seed")
        set_seed(int64_t(number(arg, "seed")));
      else if (v == "view")
        set_view(arg);
      else if (v == "colour")
        set_colour(arg);
      else if (v == "play")
        play(true);
      else if (v == "pause")
        play(false), wait_for_runs();
      else if (v == "step") {
        const int n = arg.empty() ? 1 : int(number(arg, "step"));
        for (int i = 0; i < n; ++i) step(1), pump(1);  // a frame each interval, as a user would see it
      } else if (v == "until") {
        const double t = number(arg, "until");
        play(true);
        auto reached = [&] {
          for (auto& s : slots_)
            if (s.run->time() + 1e-9 < t && !s.run->finished()) return false;
          return true;
        };
        while (!reached()) pump(1);
        play(false), wait_for_runs();
      } else if (v == "scrub")
        scrub(number(arg, "scrub"));
      else if (v == "overlay")
        overlay_ = arg == "on", clip_key_.clear();
      else if (v == "frames")
        pump(int(number(arg, "frames")));
      else if (v == "fps") {
        const int n = int(number(arg, "fps"));
        const bool computing = a.args.size() < 2;
        if (a.args.size() == 2 && a.args[1] != "paused") throw InputError("fps N [paused]");
        play(computing);
        if (!computing) wait_for_runs();
        const auto t0 = std::chrono::steady_clock::now();
        const double sim0 = slots_.front().run->time();
        pump(n);
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::printf(
            "gui: %-6s %d frames in %.2f s = %5.1f frames/s at %dx%d, %zu run(s) %s (%.3f s simulated meanwhile)\n",
            kViews[view_], n, wall, n / wall, window_.width(), window_.height(), slots_.size(),
            computing ? "computing" : "paused", slots_.front().run->time() - sim0);
        std::fflush(stdout);
      } else if (v == "screenshot") {
        screenshot(arg);
        pump(1);
        if (!screenshot_error_.empty()) throw InputError(std::exchange(screenshot_error_, ""));
      } else if (v == "record")
        start_recording(arg);
      else if (v == "stop")
        stop_recording();
      else if (v == "save")
        save_case(arg);
      else if (v == "quit")
        return false;
    } catch (const std::exception& e) {
      throw InputError(where + e.what());
    }
    pump(1);
  }
  return true;
}

}  // namespace cohesim::app::gui
