#include "app/gui/diagnose_panel.hpp"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>

#include "app/gui/plot.hpp"
#include "app/study/mpi_world.hpp"
#include "app/workflows/diagnose.hpp"
#include "engine/errors.hpp"
#include "engine/file_util.hpp"
#include "video/image_io.hpp"

namespace fs = std::filesystem;

namespace cohesim::app::gui {
namespace {

ImTextureID texture_of(unsigned name) { return reinterpret_cast<ImTextureID>(static_cast<intptr_t>(name)); }

// A standardised residual as a colour: white inside ±1, to full blue at −3 and full red at +3.
ImU32 residual_colour(double z) {
  const float a = float(std::clamp((std::abs(z) - 1.0) / 2.0, 0.0, 1.0));
  return z > 0 ? IM_COL32(255, int(255 * (1 - 0.8f * a)), int(255 * (1 - 0.8f * a)), 255)
               : IM_COL32(int(255 * (1 - 0.8f * a)), int(255 * (1 - 0.6f * a)), 255, 255);
}

// A path as one argument of an option line (CLI11 splits at spaces outside quotes).
std::string quote(const std::string& s) { return "\"" + s + "\""; }

}  // namespace

DiagnosePanel::~DiagnosePanel() {
  cancel();
  if (worker_.joinable()) worker_.join();
}

void DiagnosePanel::open(const std::string& file) {
  nlohmann::json d;
  try {
    d = nlohmann::json::parse(read_file(file));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file + ": not a diagnosis (" + e.what() + ")");
  }
  for (const char* key : {"verdict", "where", "which", "how_far"})
    if (!d.contains(key)) throw InputError(file + ": not a diagnosis (no '" + key + "'; cohesim diagnose writes one)");
  d_ = std::move(d), file_ = file, has_map_ = false;
  if (d_.contains("where_image")) {
    render::Image img;
    const std::string png = (fs::path(file).parent_path() / d_["where_image"].value("file", "blob_map.png")).string();
    if (video::read_png(png, img.width, img.height, img.rgb)) map_.upload(img), has_map_ = true;
  }
}

void DiagnosePanel::check(const std::string& args) {
  if (parse_diagnose_arguments("case.toml --against clip.mp4 " + args).power)
    throw InputError("diagnose: --power is cohesim diagnose's; the report here has the power table too");
}

void DiagnosePanel::start(const std::string& case_file, const std::string& against, const std::string& out,
                          const std::string& args) {
  check(args);
  if (running()) throw InputError("a diagnosis is already running");
  if (worker_.joinable()) worker_.join();
  const DiagnoseOptions o =
      parse_diagnose_arguments(quote(case_file) + " --against " + quote(against) + " --out " + quote(out) + " " + args);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    busy_ = true, done_ = false, failure_.clear(), last_line_ = "starting the diagnosis",
    result_ = (fs::path(out) / "diagnosis.json").string();
  }
  cancel_ = false;
  worker_ = std::thread([this, o] {
    WorkflowControl control;
    control.stop = StopToken(&cancel_);
    control.log = [this](const std::string& line) {
      std::lock_guard<std::mutex> lock(mutex_);
      last_line_ = line;
    };
    std::string failure;
    try {
      const MpiWorld alone{MpiWorld::Alone{}};
      run_diagnosis(o, alone, control);
    } catch (const Interrupted&) {
      failure = "cancelled (its finished runs are cached: the same diagnosis again resumes)";
    } catch (const std::exception& e) {
      failure = one_line(e.what());
    }
    std::lock_guard<std::mutex> lock(mutex_);
    busy_ = false, done_ = true, failure_ = failure;
  });
}

void DiagnosePanel::cancel() { cancel_ = true; }

bool DiagnosePanel::running() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return busy_;
}

void DiagnosePanel::finish_if_done() {
  std::string result, failure;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!done_) return;
    done_ = false, result = result_, failure = failure_;
  }
  if (worker_.joinable()) worker_.join();
  if (!failure.empty()) throw InputError("diagnose: " + failure);
  open(result);
}

void DiagnosePanel::wait() {
  if (worker_.joinable()) worker_.join();
  finish_if_done();
}

std::string DiagnosePanel::summary() const {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (busy_) return "diagnosing: " + last_line_;
  }
  if (d_.is_null()) return "no diagnosis";
  char s[256];
  std::snprintf(s, sizeof s, "verdict: %s (k = %.0f J/m^3, p = %.3g); %zu candidates ranked",
                d_["verdict"].get<std::string>().c_str(), d_.value("k", 0.0), d_.value("p", 1.0), d_["which"].size());
  std::string out = s;
  if (!d_["which"].empty()) {
    const auto& top = d_["which"][0];
    std::snprintf(s, sizeof s, "; leading: %s %.3g [%.3g, %.3g]", top["effect"].get<std::string>().c_str(),
                  top["strength"].get<double>(), top["interval"][0].get<double>(), top["interval"][1].get<double>());
    out += s;
  }
  if (const auto it = d_.find("mixture"); it != d_.end() && it->is_object()) {  // two effects at once
    const auto& m = *it;
    std::snprintf(s, sizeof s, "; two at once: %s %.3g [%.3g, %.3g] + %s %.3g [%.3g, %.3g]%s",
                  m["effects"][0].get<std::string>().c_str(), m["strength"][0].get<double>(),
                  m["interval"][0][0].get<double>(), m["interval"][0][1].get<double>(),
                  m["effects"][1].get<std::string>().c_str(), m["strength"][1].get<double>(),
                  m["interval"][1][0].get<double>(), m["interval"][1][1].get<double>(),
                  m.value("explains", false) ? "" : " (does not explain the gap)");
    out += s;
  }
  if (d_.value("k_at_grid_end", false)) out += "; k at the grid's end: widen the grid";
  return out;
}

void DiagnosePanel::draw() {
  finish_if_done();
  ImGui::TextWrapped("%s", summary().c_str());
  if (d_.is_null()) return;
  const auto& how = d_["how_far"];
  if (ImGui::CollapsingHeader("Where: residuals before and after (sd)", ImGuiTreeNodeFlags_DefaultOpen)) {
    // One cell per observable; the top row before, the bottom row after the leading candidate.
    ImDrawList* dl = ImGui::GetWindowDrawList();
    const float line = ImGui::GetTextLineHeight(), label = 4.0f * line;
    const float cell =
        std::min(3.0f * line, (ImGui::GetContentRegionAvail().x - label) / float(std::max<size_t>(1, how.size())));
    const ImVec2 at = ImGui::GetCursorScreenPos();
    const char* rows[] = {"k alone", "with it"};
    for (int row = 0; row < 2; ++row) {
      dl->AddText(ImVec2(at.x, at.y + float(row) * (line + 4)), ImGui::GetColorU32(ImGuiCol_Text), rows[row]);
      for (size_t j = 0; j < how.size(); ++j) {
        const double z = how[j].value(row ? "after" : "before", 0.0);
        const ImVec2 lo(at.x + label + float(j) * cell, at.y + float(row) * (line + 4)),
            hi(lo.x + cell - 2, lo.y + line + 2);
        dl->AddRectFilled(lo, hi, residual_colour(z));
        if (ImGui::IsMouseHoveringRect(lo, hi))
          ImGui::SetTooltip("%s (%s): %+.2f sd", how[j].value("observable", "").c_str(),
                            how[j].value("window", "").c_str(), z);
      }
    }
    ImGui::Dummy(ImVec2(label + cell * float(how.size()), 2 * (line + 4)));
    for (const auto& w : d_["where"])
      ImGui::Text("%s, %s: %d observables, p = %.3g%s", w.value("metric", "").c_str(), w.value("window", "").c_str(),
                  w.value("observables", 0), w.value("p", 1.0), w.value("significant", false) ? "  (significant)" : "");
    if (has_map_) {
      ImGui::TextWrapped("In the image: grey both, red the experiment only, blue the simulation only.");
      const float aspect = float(map_.width()) / float(std::max(1, map_.height()));
      const float h = std::min(ImGui::GetContentRegionAvail().x / aspect, 12.0f * line);
      ImGui::Image(texture_of(map_.id()), ImVec2(h * aspect, h));
    }
  }
  if (ImGui::CollapsingHeader("Which: the candidates, ranked", ImGuiTreeNodeFlags_DefaultOpen) &&
      ImGui::BeginTable("which", 6,
                        ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV | ImGuiTableFlags_SizingStretchProp)) {
    for (const char* h : {"effect", "strength [90%]", "gap reduction", "AIC vs k alone", "explains", "detectable from"})
      ImGui::TableSetupColumn(h);
    ImGui::TableHeadersRow();
    for (const auto& f : d_["which"]) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn(), ImGui::TextUnformatted(f.value("effect", "").c_str());
      ImGui::TableNextColumn(),
          ImGui::Text("%.3g [%.3g, %.3g]%s", f.value("strength", 0.0), f["interval"][0].get<double>(),
                      f["interval"][1].get<double>(), f.value("at_range_end", false) ? " (range's end)" : "");
      if (ImGui::IsItemHovered())
        ImGui::SetTooltip("the strength's scatter over the base's packings: %.3g", f.value("packing_sd", 0.0));
      ImGui::TableNextColumn(), ImGui::Text("%.0f%%", 100 * f.value("gap_reduction", 0.0));
      ImGui::TableNextColumn(), ImGui::Text("%+.1f", f.value("criterion", 0.0));
      ImGui::TableNextColumn(), ImGui::TextUnformatted(f.value("explains", false) ? "yes" : "no");
      ImGui::TableNextColumn();
      if (f.contains("detectable") && f["detectable"].is_number())
        ImGui::Text("%.3g", f["detectable"].get<double>());
      else
        ImGui::TextUnformatted(f.contains("detectable") ? "never"
                                                        : "-");  // null: k absorbs it; absent: an older diagnosis
      if (ImGui::IsItemHovered())
        ImGui::SetTooltip(
            "the strength these data would name with 80%% probability; weaker, \"no gap\" does not rule it out");
    }
    ImGui::EndTable();
  }
  if (ImGui::CollapsingHeader("How far: before and after", ImGuiTreeNodeFlags_DefaultOpen)) {
    std::map<std::string, std::vector<PlotSeries>> by_metric;
    const std::string leading = d_["which"].empty() ? std::string("-") : d_["which"][0].value("effect", "");
    for (const auto& h : how) {
      auto& s = by_metric[h.value("metric", "value")];
      if (s.empty())
        s = {{"measured", IM_COL32(20, 20, 20, 255), {}, {}, true},
             {"k alone", IM_COL32(40, 110, 220, 255), {}, {}},
             {"with " + leading, IM_COL32(230, 120, 20, 255), {}, {}}};
      const double t = h.value("time", 0.0);
      s[0].x.push_back(t), s[0].y.push_back(h.value("measured", 0.0));
      s[1].x.push_back(t), s[1].y.push_back(h.value("predicted_before", 0.0));
      s[2].x.push_back(t), s[2].y.push_back(h.value("predicted_after", 0.0));
    }
    const float width = ImGui::GetContentRegionAvail().x;
    for (const auto& [metric, series] : by_metric) {
      const auto [lo, hi] = std::minmax_element(series[0].x.begin(), series[0].x.end());
      PlotAxes a{metric, "t (s)", 0.0, *hi + 0.05 * (*hi - std::min(0.0, *lo)), 0, 0, -1};
      plot(("how " + metric).c_str(), a, series, ImVec2(width, 11.0f * ImGui::GetTextLineHeight()));
    }
  }
}

}  // namespace cohesim::app::gui
