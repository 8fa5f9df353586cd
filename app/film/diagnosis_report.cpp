#include "app/film/diagnosis_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "engine/errors.hpp"
#include "engine/file_util.hpp"
#include "render/chart.hpp"
#include "video/image_io.hpp"

namespace fs = std::filesystem;

namespace cohesim::app {
namespace {

const render::Rgb kInk{0.1f, 0.1f, 0.1f}, kBase{0.1f, 0.3f, 0.8f}, kAfter{0.85f, 0.4f, 0.1f}, kBand{0.6f, 0.6f, 0.6f};

std::string number(double v) {
  char s[32];
  std::snprintf(s, sizeof s, "%.4g", v);
  return s;
}

// "After": the fit of the mixture when the verdict names one, else the leading candidate's (none: no candidate).
struct After {
  std::string name, label;  // "release + time_origin"; with strengths and k, for a legend
  const std::vector<double>*mean = nullptr, *sd = nullptr, *residual = nullptr;
};

After after_of(const DiagnosisResult& r) {
  if (r.mixture && r.mixture->explains && r.verdict == r.mixture->a + " + " + r.mixture->b) {
    const MixtureFit& x = *r.mixture;
    return {x.a + " + " + x.b,
            x.a + " " + number(x.strength_a) + " + " + x.b + " " + number(x.strength_b) + ", k = " + number(x.k),
            &x.mean, &x.sd, &x.residual};
  }
  if (r.which.empty()) return {};
  const CandidateFit& f = r.which.front();
  return {f.effect, f.effect + " " + number(f.strength) + ", k = " + number(f.k), &f.mean, &f.sd, &f.residual};
}

// Every observable's standardised residual against its time, before (base) and after (after_of).
render::Chart residual_chart(const DiagnosisReport& in) {
  const auto& e = in.experiment;
  const auto& r = in.result;
  const After best = after_of(r);
  render::Chart c{"where: standardised residuals (measured - predicted) / sd, before and after " +
                      (best.mean ? best.name : std::string("a candidate")),
                  "t (s)",
                  "residual (sd)",
                  {},
                  {},
                  0,
                  0};
  const auto [t0, t1] = std::minmax_element(e.time.begin(), e.time.end());
  c.series.push_back({"+-2 sd", kBand, {*t0, *t1}, {0.0, 0.0}, {-2.0, -2.0}, {2.0, 2.0}, false, 1.0f});
  std::map<std::string, std::vector<size_t>> by_metric;
  for (size_t j = 0; j < e.metric.size(); ++j) by_metric[e.metric[j]].push_back(j);
  // Per metric a shade: blues before, oranges after.
  const render::Rgb before_shade[] = {kBase, {0.0f, 0.6f, 0.6f}, {0.5f, 0.2f, 0.7f}},
                    after_shade[] = {kAfter, {0.8f, 0.1f, 0.1f}, {0.75f, 0.6f, 0.0f}};
  size_t shade = 0;
  for (const auto& [metric, rows] : by_metric) {
    render::ChartSeries before{metric + ", k alone", before_shade[shade % 3], {}, {}, {}, {}, true};
    render::ChartSeries after{
        metric + (best.mean ? ", with " + best.name : std::string()), after_shade[shade % 3], {}, {}, {}, {}, true};
    ++shade;
    for (size_t j : rows) {
      before.x.push_back(e.time[j]), before.y.push_back(r.residual[j]);
      if (best.mean) after.x.push_back(e.time[j]), after.y.push_back((*best.residual)[j]);
    }
    c.series.push_back(before);
    if (best.mean) c.series.push_back(after);
  }
  return c;
}

// One metric's curves: the measurement, the base prediction and the one after (after_of), with sd bands.
render::Chart curve_chart(const DiagnosisReport& in, const std::string& metric) {
  const auto& e = in.experiment;
  const auto& r = in.result;
  const After best = after_of(r);
  render::Chart c{"how far: " + metric + ", measured and predicted",
                  "t (s)",
                  metric == "velocity" ? "velocity (m/s, downward)" : metric + " (m)",
                  {},
                  {},
                  0,
                  0};
  render::ChartSeries base{"k = " + number(r.k) + " alone", kBase, {}, {}, {}, {}, false, 2.0f};
  render::ChartSeries after{best.label, kAfter, {}, {}, {}, {}, false, 2.0f};
  render::ChartSeries measured{"measured", kInk, {}, {}, {}, {}, true};
  for (size_t j = 0; j < e.metric.size(); ++j) {
    if (e.metric[j] != metric) continue;
    const double t = e.time[j];
    base.x.push_back(t), base.y.push_back(r.mean[j]), base.lo.push_back(r.mean[j] - r.sd[j]),
        base.hi.push_back(r.mean[j] + r.sd[j]);
    if (best.mean) {
      const double mu = (*best.mean)[j], sd = (*best.sd)[j];
      after.x.push_back(t), after.y.push_back(mu), after.lo.push_back(mu - sd), after.hi.push_back(mu + sd);
    }
    measured.x.push_back(t), measured.y.push_back(e.measured[j]);
  }
  c.series.push_back(base);
  if (best.mean) c.series.push_back(after);
  c.series.push_back(measured);
  return c;
}

std::string range_text(const PowerRow& row) {
  if (!row.has_range) return "none (not an effect of the library, or a model error)";
  return number(row.realistic_low) + " to " + number(row.realistic_high) + (row.unit.empty() ? "" : " " + row.unit);
}

nlohmann::json power_json(const std::vector<PowerRow>& rows) {
  nlohmann::json j = nlohmann::json::array();
  for (const PowerRow& row : rows)
    j.push_back({{"effect", row.effect},
                 {"unit", row.unit},
                 {"detectable", std::isfinite(row.detectable) ? nlohmann::json(row.detectable) : nlohmann::json()},
                 {"realistic",
                  row.has_range ? nlohmann::json::array({row.realistic_low, row.realistic_high}) : nlohmann::json()},
                 {"share_detectable", row.has_range ? nlohmann::json(row.share) : nlohmann::json()}});
  return j;
}

}  // namespace

std::string power_markdown(const std::vector<PowerRow>& rows) {
  std::ostringstream md;
  md << "| effect | detectable from | realistic range | of it detectable |\n|---|---|---|---|\n";
  for (const PowerRow& row : rows) {
    char share[32];
    std::snprintf(share, sizeof share, "%.0f%%", 100 * row.share);
    md << "| " << row.effect << " | "
       << (std::isfinite(row.detectable) ? number(row.detectable) + (row.unit.empty() ? "" : " " + row.unit)
                                         : std::string("never"))
       << " | " << range_text(row) << " | " << (row.has_range ? share : "-") << " |\n";
  }
  md << "\n*Detectable from*: the strength (either sign for a two-sided effect) these observables, with their noise "
        "and the packings' scatter, would name with 80% probability, k refitted and every other candidate fitted "
        "to the same data; *never* where no strength up to the strongest its signature was read at "
        "(--signature-strengths) is named that often: k or another candidate takes up its signature, or its "
        "scatter over the packings grows as fast as its mean. A physical effect's strength below the weakest its "
        "signature was read at is read there first (the runs listed as read again). *Of it detectable*: the share of "
        "the effect's realistic range (docs/effects.md), taken as uniform, at or beyond it; 0% means no "
        "realistic strength of it can be told from these data.\n";
  return md.str();
}

void write_power_report(const fs::path& out, const std::vector<PowerRow>& rows, const std::string& what) {
  make_directories(out.string());
  write_file_atomically((out / "power.md").string(),
                        "# What this experiment can tell\n\n" + what + "\n\n" + power_markdown(rows));
  write_file_atomically((out / "power.json").string(),
                        nlohmann::json{{"computed_from", what}, {"power", power_json(rows)}}.dump(2) + "\n");
}

void write_diagnosis_report(const fs::path& out, const DiagnosisReport& in) {
  const auto& e = in.experiment;
  const auto& d = in.data;
  const auto& r = in.result;
  const After after = after_of(r);

  // The plots first: nothing is written when they cannot be drawn.
  std::vector<std::string> metrics;
  for (const auto& m : e.metric)
    if (std::find(metrics.begin(), metrics.end(), m) == metrics.end()) metrics.push_back(m);
  std::vector<std::pair<std::string, render::Image>> plots;
  try {
    plots.emplace_back("residuals.png", render::draw_chart(residual_chart(in), 1200, 700));
    for (const auto& m : metrics)
      plots.emplace_back("curves-" + m + ".png", render::draw_chart(curve_chart(in, m), 1200, 700));
  } catch (const render::RenderError& ex) {
    throw InputError(ex.what());
  }
  if (in.map) plots.emplace_back("blob_map.png", in.map->image);

  nlohmann::json where = nlohmann::json::array(), which = nlohmann::json::array(), how_far = nlohmann::json::array();
  for (const auto& w : r.where)
    where.push_back({{"metric", w.metric},
                     {"window", w.window},
                     {"observables", w.observables},
                     {"chi2", w.chi2},
                     {"p", w.p},
                     {"significant", w.significant}});
  for (const auto& f : r.which)
    which.push_back({{"effect", f.effect},
                     {"strength", f.strength},
                     {"interval", {f.low, f.high}},
                     {"k", f.k},
                     {"k_interval", {f.k_low, f.k_high}},
                     {"k_packing_sd", f.k_packing_sd},
                     {"gap_reduction", f.gap_reduction},
                     {"criterion", f.criterion},
                     {"p_improvement", f.p_improvement},
                     {"p_after", f.p},
                     {"p_release_frame", f.p_release_frame},
                     {"explains", f.explains},
                     {"packing_sd", f.packing_sd},
                     {"interval_sd", f.interval_sd},
                     {"at_range_end", f.at_range_end},
                     // null: k alone absorbs the signature, no strength is detectable
                     {"detectable", std::isfinite(f.detectable) ? nlohmann::json(f.detectable) : nlohmann::json()},
                     {"signature", f.signature},
                     {"signature_sd", f.signature_sd}});
  for (size_t j = 0; j < e.names.size(); ++j)
    how_far.push_back({{"observable", e.names[j]},
                       {"metric", d.metric[j]},
                       {"time", d.time[j]},
                       {"window", d.window[j]},
                       {"measured", e.measured[j]},
                       {"predicted_before", r.mean[j]},
                       {"sd_before", r.sd[j]},
                       {"predicted_after", after.mean ? (*after.mean)[j] : r.mean[j]},
                       {"before", r.residual[j]},
                       {"after", after.residual ? (*after.residual)[j] : r.residual[j]}});
  nlohmann::json alike = nlohmann::json::array();
  for (const auto& a : r.alike)
    alike.push_back({{"a", a.a},
                     {"b", a.b},
                     {"cosine", a.cosine},
                     {"delta_criterion", a.delta_criterion},
                     {"because", a.by_keys   ? "they act through a case key in common"
                                 : a.by_fits ? "fits within 2 of each other's criterion"
                                             : "parallel signatures"},
                     {"separated_by", a.separating}});
  nlohmann::json user = nlohmann::json::array();
  for (const auto& [name, changes] : in.user_candidates) user.push_back({{"name", name}, {"changes", changes}});
  const std::vector<PowerRow> power = power_table(r.which);
  nlohmann::json j = {
      {"case", in.case_file},
      {"against", in.against.size() == 1 ? nlohmann::json(in.against.front()) : nlohmann::json(in.against)},
      {"drops", e.drops},
      {"kind", e.kind},
      {"k", r.k},
      {"k_interval", {r.k_low, r.k_high}},
      {"k_packing_sd", r.k_packing_sd},
      {"k_at_grid_end", r.k_at_grid_end},
      {"k_grid", d.base.k},
      {"chi2", r.chi2},
      {"chi2_scale", r.chi2_scale},
      {"p", r.p},
      {"gap", r.gap},
      {"alpha", d.alpha},
      {"where", where},
      {"which", which},
      {"how_far", how_far},
      {"alike", alike},
      {"power", power_json(power)},
      {"skipped", in.skipped},
      {"user_candidates", user},
      {"read_again", in.read_again},
      {"read_for_power", in.read_for_power},
      {"verdict", r.verdict},
      {"signature_grid_k", in.signature_k},
      {"seeds", in.seeds},
      {"signature_seeds", in.signature_seeds}};
  j["mixture"] = nullptr;
  if (const auto& x = r.mixture)
    j["mixture"] = {{"effects", {x->a, x->b}},
                    {"strength", {x->strength_a, x->strength_b}},
                    {"interval", {{x->low_a, x->high_a}, {x->low_b, x->high_b}}},
                    {"packing_sd", {x->packing_sd_a, x->packing_sd_b}},
                    {"interval_sd", {x->interval_sd_a, x->interval_sd_b}},
                    {"k", x->k},
                    {"k_interval", {x->k_low, x->k_high}},
                    {"gap_reduction", x->gap_reduction},
                    {"criterion", x->criterion},
                    {"p_improvement", x->p_improvement},
                    {"p_after", x->p},
                    {"p_release_frame", x->p_release_frame},
                    {"at_range_end", x->at_range_end},
                    {"joint", x->joint},
                    {"explains", x->explains}};
  if (in.map)
    j["where_image"] = {{"file", "blob_map.png"},
                        {"time", in.map->time},
                        {"mismatch", in.map->mismatch},
                        {"legend", "grey: both; red: the experiment only; blue: the simulation only"}};

  std::ostringstream md;
  std::string against = in.against.front();
  for (size_t q = 1; q < in.against.size(); ++q) against += ", " + in.against[q];
  if (in.against.size() > 1)
    against = std::to_string(in.against.size()) + " drops (" + against + ", diagnosed as their mean)";
  md << "# Diagnosis of " << against << " against " << in.case_file << "\n\n**Verdict: " << r.verdict << "**\n\n"
     << "Base fit: k = " << number(r.k) << " J/m^3 (90% interval [" << number(r.k_low) << ", " << number(r.k_high)
     << "], packing sd " << number(r.k_packing_sd) << "), chi2 = " << number(r.chi2) << " over " << e.names.size()
     << " observables, p = " << number(r.p) << ", every chi-square read at " << number(r.chi2_scale)
     << " times its nominal scale (as the base's own packings scatter, read as experiments)"
     << " (a gap is p < " << d.alpha << ", or a candidate's improvement beyond " << d.alpha << " / candidates)\n\n"
     << (r.k_at_grid_end ? "k (the base's or the leading candidate's) is at the grid's end: the best fit may lie "
                           "beyond it, widen --k.\n\n"
                         : "")
     << "## Where\n\n![residuals](residuals.png)\n\n| metric | window | observables | chi2 | p "
        "|\n|---|---|---|---|---|\n";
  for (const auto& w : r.where)
    md << "| " << w.metric << " | " << w.window << " | " << w.observables << " | " << number(w.chi2) << " | "
       << number(w.p) << (w.significant ? " (significant)" : "") << " |\n";
  if (in.map) {
    md << "\nIn the image (the run at k = " << number(r.k)
       << ", first seed, filmed through the clip's camera): grey where both show the blob, red where "
          "only the experiment does, blue where only the simulation does.\n\n![blob map](blob_map.png)\n\n| t (s) |";
    for (double t : in.map->time) md << " " << number(t) << " |";
    md << "\n|---|";
    for (size_t i = 0; i < in.map->time.size(); ++i) md << "---|";
    md << "\n| silhouettes differ (share of pixels) |";
    for (double m : in.map->mismatch) md << " " << number(m) << " |";
    md << "\n";
  }
  auto explains = [](bool yes, const std::string& because) -> std::string {
    return yes ? "yes" : because.empty() ? "no" : "no: " + because;
  };
  md << "\n## Which\n\n| effect | strength | 90% interval | packing sd | k [90% interval] | gap reduction | AIC vs k "
        "alone | explains | detectable from |\n"
        "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& f : r.which)
    md << "| " << f.effect << " | " << number(f.strength) << (f.at_range_end ? " (range's end)" : "") << " | ["
       << number(f.low) << ", " << number(f.high) << "] | " << number(f.packing_sd) << " | " << number(f.k) << " ["
       << number(f.k_low) << ", " << number(f.k_high) << "] | " << number(f.gap_reduction) << " | "
       << number(f.criterion) << " | " << explains(f.explains, f.not_named_because) << " | "
       << (std::isfinite(f.detectable) ? number(f.detectable) : "never") << " |\n";
  md << "\n*Detectable from*: the strength these data would name with 80% probability (either sign for a two-sided "
        "effect; never: at no strength up to the strongest read); below it, "
        "no significant gap does not mean the effect is absent.\n";
  md << "\n### What these data can tell\n\n" << power_markdown(power);
  if (const auto& x = r.mixture)
    md << "\nTwo at once, the best pair (k = " << number(x->k) << " [" << number(x->k_low) << ", " << number(x->k_high)
       << "]): " << x->a << " " << number(x->strength_a) << " [" << number(x->low_a) << ", " << number(x->high_a)
       << "] and " << x->b << " " << number(x->strength_b) << " [" << number(x->low_b) << ", " << number(x->high_b)
       << "]" << (x->joint ? " (read together: their cross term fitted too)" : "") << ", gap reduction "
       << number(x->gap_reduction) << ", AIC vs k alone " << number(x->criterion) << ", p against " << x->a << " alone "
       << number(x->p_improvement) << ": "
       << (x->explains ? std::string("it explains the gap")
                       : "it does not explain the gap (" + explains(false, x->not_named_because) + ")")
       << (x->at_range_end ? " (a strength at its range's end)" : "") << ".\n";
  for (const auto& a : r.alike)
    md << "\n"
       << a.a << " and " << a.b
       << (a.by_keys ? " act through a case key in common, so the data cannot tell them apart by cause (cos " +
                           number(a.cosine) + ")"
           : a.by_fits ? " explain the gap as well as each other (criteria " + number(a.delta_criterion) +
                             " apart; cos " + number(a.cosine) + ")"
                       : " look alike (cos " + number(a.cosine) + ")")
       << "; " << a.separating << " separates them best.\n";
  for (const auto& [name, changes] : in.user_candidates)
    md << "\n" << name << " is a change of the case, " << changes << " at strength 1.\n";
  for (const auto& s : in.read_again) md << "\n" << s << " (the diagnosis above reads it there too).\n";
  for (const auto& s : in.read_for_power) md << "\n" << s << " (for the detectable strengths alone).\n";
  for (const auto& s : in.skipped) md << "\nnot a candidate here: " << s << "\n";
  md << "\n## How far\n\n";
  for (const auto& m : metrics) md << "![" << m << "](curves-" << m << ".png)\n\n";
  md << "| observable | window | measured | k alone | " << (after.mean ? "with " + after.name : std::string("-"))
     << " | residual before | after |\n"
     << "|---|---|---|---|---|---|---|\n";
  for (size_t i = 0; i < e.names.size(); ++i)
    md << "| " << e.names[i] << " | " << d.window[i] << " | " << number(e.measured[i]) << " | " << number(r.mean[i])
       << " | " << number(after.mean ? (*after.mean)[i] : r.mean[i]) << " | " << number(r.residual[i]) << " | "
       << number(after.residual ? (*after.residual)[i] : r.residual[i]) << " |\n";

  make_directories(out.string());
  for (const auto& [name, image] : plots)
    video::write_png((out / name).string(), image.width, image.height, image.rgb.data());  // atomic
  write_file_atomically((out / "report.md").string(), md.str());
  write_file_atomically((out / "diagnosis.json").string(), j.dump(2) + "\n");
}

}  // namespace cohesim::app
