#include "app/workflows/calibrate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/film/experiment_reading.hpp"
#include "app/study/ensemble.hpp"
#include "app/study/study_ranks.hpp"
#include "engine/errors.hpp"
#include "engine/file_util.hpp"
#include "render/chart.hpp"
#include "video/image_io.hpp"

namespace fs = std::filesystem;

namespace cohesim::app {
namespace {

void write_png(const fs::path& file, const render::Image& img) {
  video::write_png(file.string(), img.width, img.height, img.rgb.data());
}

}  // namespace

void add_calibrate_options(CLI::App& sub, CalibrateOptions& o) {
  sub.add_option("case", o.case_file, "Case file")->required();
  sub.add_option("--against", o.against,
                 "A velocity table (.csv, e.g. assets/paper/table3.csv) or a clip with its .calib.toml")
      ->required();
  sub.add_option("--k", o.k_grid, "FIRST:LAST:STEP, both ends included (J/m^3)")->capture_default_str();
  sub.add_option("--seeds", o.seeds, "Runs per k, each from its own random packing")->capture_default_str();
  sub.add_option("--seed-base", o.seed_base, "The first seed (the others follow)")->capture_default_str();
  sub.add_option(
      "--metrics", o.metrics,
      "Observables: a table's 'velocity'; a clip's from " + clip_metric_list() + " (" + kClipMetrics + " by default)");
  sub.add_option("--noise", o.noise, "A table's measurement sd (m/s)")->capture_default_str();
  sub.add_option("--every-frame-until", o.every_frame_until, kEveryFrameHelp)->capture_default_str();
  sub.add_option("--out", o.out, "Output folder (default runs/calibrate-<case name>)");
  sub.add_option("--cache", o.cache, "Run cache shared by calibrations (default runs/cache)");
  sub.add_option("--workers", o.workers,
                 "Runs at a time on each rank (default: one per core; OMP_NUM_THREADS caps the cores)");
  sub.add_option("--threads", o.threads, "Threads per run (default: the rank's cores / workers)");
  sub.add_option("--set", o.sets, "dotted.key=value on the case, e.g. --set grid.cells=[60,60,200]");
  sub.add_flag("--plan", o.plan, "Only write DIR/plan.csv and the runs' cases (one per index) for an external driver");
  sub.add_option("--only", o.only, "Only compute run INDEX of the plan into the cache (a Slurm array task)");
}

CalibrateOutcome run_calibration(const CalibrateOptions& o, const MpiWorld& world, const WorkflowControl& control) {
  std::vector<CaseOverride> overrides;
  for (const auto& s : o.sets) overrides.push_back(parse_override(s));
  const Case base = load_case(o.case_file, overrides);
  const std::vector<double> grid = parse_grid(o.k_grid);
  if (o.seeds < 1) throw InputError("--seeds must be >= 1");
  if (o.seeds > kMaxSeeds) throw InputError("--seeds must be at most " + std::to_string(kMaxSeeds));
  if (!(o.noise > 0)) throw InputError("--noise must be > 0 (m/s)");
  const Vec3 box{base.domain.size[0], base.domain.size[1], base.domain.size[2]};
  const Experiment e = read_experiment(o.against, o.metrics, box, base.run.duration, o.noise, o.every_frame_until);
  const fs::path out = o.out.empty() ? fs::path("runs") / ("calibrate-" + base.name) : fs::path(o.out);
  const std::string cache = o.cache.empty() ? (fs::path("runs") / "cache").string() : o.cache;
  // The members: every k with every seed, each run to the last measured time plus 0.1 s, keeping what the
  // analysis reads (metrics) and a checkpoint to resume from.
  std::vector<Member> members = grid_members(base, grid, o.seeds, o.seed_base, e);
  if (o.plan) {  // for an external driver: one run per index
    CalibrateOutcome planned;
    planned.kind = CalibrateOutcome::Kind::planned, planned.root = world.rank() == 0, planned.out = out;
    if (!planned.root) return planned;
    make_directories((out / "members").string());
    std::string csv = "index,tag,k_J_m3,seed,hash,case,run_dir\n";
    for (size_t i = 0; i < members.size(); ++i) {
      char name[32];
      std::snprintf(name, sizeof name, "%04zu.toml", i);
      const fs::path file = out / "members" / name;
      write_file_atomically(file.string(), case_to_toml(members[i].c));
      csv += std::to_string(i) + ",\"" + members[i].tag + "\"," + std::to_string(members[i].c.cohesion.k) + "," +
             std::to_string(members[i].c.run.seed) + "," + case_hash(members[i].c) + "," + file.string() + "," +
             member_dir(cache, members[i]) + "\n";
    }
    write_file_atomically((out / "plan.csv").string(), csv);
    planned.runs = members.size();
    return planned;
  }
  EnsembleOptions eo = control.applied_to(rank_ensemble_options(world, cache, o.workers, o.threads));
  if (o.only >= 0) {
    CalibrateOutcome one;
    one.kind = CalibrateOutcome::Kind::one_run, one.root = world.rank() == 0, one.out = out;
    if (!one.root) return one;  // one run: one rank
    if (size_t(o.only) >= members.size())
      throw InputError("--only " + std::to_string(o.only) + ": the plan has " + std::to_string(members.size()) +
                       " runs");
    eo.rank = 0, eo.ranks = 1;
    const EnsembleReport rep = run_ensemble({members[size_t(o.only)]}, eo);
    one.only = o.only, one.only_tag = members[size_t(o.only)].tag, one.only_cached = rep.hits > 0,
    one.only_dir = member_dir(cache, members[size_t(o.only)]);
    return one;
  }
  const EnsembleReport rep = run_on_ranks(world, members, eo);
  const int computed = world.sum(rep.computed + rep.resumed);
  CalibrateOutcome done;
  done.kind = CalibrateOutcome::Kind::calibrated, done.root = world.rank() == 0, done.out = out;
  if (!done.root) return done;

  // The analysis, on rank 0: every run read back from the cache.
  CalibrationData data;
  data.k = grid, data.measured = e.measured, data.noise = e.noise, data.shared_noise = e.shared_noise,
  data.series = e.series;
  data.runs.assign(grid.size(), {});
  nlohmann::json runs = nlohmann::json::array();
  std::string csv = "index,tag,k_J_m3,seed,hash";
  for (const auto& n : e.names) csv += "," + n;
  csv += "\n";
  for (size_t i = 0; i < members.size(); ++i) {
    const std::vector<double> v = e.read(fs::path(member_dir(cache, members[i])));
    data.runs[i / size_t(o.seeds)].push_back(v);
    runs.push_back({{"index", i},
                    {"tag", members[i].tag},
                    {"k", members[i].c.cohesion.k},
                    {"seed", members[i].c.run.seed},
                    {"hash", case_hash(members[i].c)},
                    {"dir", member_dir(cache, members[i])},
                    {"observables", v}});
    std::ostringstream row;
    row.precision(8);
    row << i << ",\"" << members[i].tag << "\"," << members[i].c.cohesion.k << "," << members[i].c.run.seed << ","
        << case_hash(members[i].c);
    for (double x : v) row << "," << x;
    csv += row.str() + "\n";
  }
  const CalibrationResult r = calibrate(data, e.calibration_shrinkage);

  // The plots, then every file.
  render::Chart misfit{
      "misfit against k: RMS(seed mean - measured), and the posterior", "k (J/m^3)", "RMS misfit", {}, {}, 0, 0};
  render::ChartSeries mis{"correlation method", {0.1f, 0.3f, 0.8f}, grid, r.misfit, {}, {}, false, 2.0f};
  for (size_t i = 0; i < grid.size(); ++i)
    mis.lo.push_back(std::max(0.0, r.misfit[i] - r.spread[i])), mis.hi.push_back(r.misfit[i] + r.spread[i]);
  render::ChartSeries post{"posterior (scaled)", {0.85f, 0.4f, 0.1f}, r.k_fine, {}, {}, {}, false, 1.5f};
  const double mis_max = *std::max_element(mis.hi.begin(), mis.hi.end()),
               post_max = *std::max_element(r.posterior.begin(), r.posterior.end());
  for (double p : r.posterior) post.y.push_back(p / post_max * mis_max);
  misfit.series = {mis, post};
  misfit.markers = {{r.k_low, "5%"}, {r.k_high, "95%"}, {r.k_best, "best", {0.1f, 0.5f, 0.1f}}};
  render::Chart curves{"the runs at every k (grey), the best grid k's seed mean and range (blue), the measurement",
                       "t (s)",
                       e.kind == "table" ? "velocity (m/s, downward)" : "front depth, width (m)",
                       {},
                       {},
                       0,
                       0};
  const size_t nearest = nearest_grid_point(grid, r.k_best);
  // The curves of the first metric (a table's velocities; a clip's front depth, say).
  std::vector<size_t> first;
  for (size_t j = 0; j < e.metric.size(); ++j)
    if (e.metric[j] == e.metric.front()) first.push_back(j);
  for (size_t g = 0; g < grid.size(); ++g) {
    for (const auto& seed : data.runs[g]) {
      render::ChartSeries s{"", {0.75f, 0.75f, 0.75f}, {}, {}, {}, {}, false, 1.0f};
      for (size_t j : first) s.x.push_back(e.time[j]), s.y.push_back(seed[j]);
      curves.series.push_back(s);
    }
  }
  char label[64];
  std::snprintf(label, sizeof label, "k = %g, seed mean and range", grid[nearest]);
  render::ChartSeries band{label, {0.1f, 0.3f, 0.8f}, {}, {}, {}, {}, false, 2.5f};
  for (size_t j : first) {
    double lo = 1e300, hi = -1e300, mean = 0;
    for (const auto& seed : data.runs[nearest]) lo = std::min(lo, seed[j]), hi = std::max(hi, seed[j]), mean += seed[j];
    band.x.push_back(e.time[j]), band.y.push_back(mean / double(data.runs[nearest].size())), band.lo.push_back(lo),
        band.hi.push_back(hi);
  }
  curves.series.push_back(band);
  render::ChartSeries meas{"measured", {0.8f, 0.1f, 0.1f}, {}, {}, {}, {}, true};
  for (size_t j : first) meas.x.push_back(e.time[j]), meas.y.push_back(e.measured[j]);
  curves.series.push_back(meas);
  render::Image misfit_png, curves_png;
  try {
    misfit_png = render::draw_chart(misfit, 1200, 700), curves_png = render::draw_chart(curves, 1200, 700);
  } catch (const render::RenderError& ex) {
    throw InputError(ex.what());
  }
  nlohmann::json j = {
      {"case", o.case_file},
      {"against", o.against},
      {"kind", e.kind},
      {"k_best", r.k_best},
      {"k_interval", {r.k_low, r.k_high}},
      {"credible_level", 0.9},
      {"method",
       "likelihood: y ~ N(seed mean(k), diag(noise^2) + (1 + 1/n) seed covariance(k)), flat prior on the grid, "
       "linear interpolation in k; best = posterior mode, interval = 5% and 95% quantiles, reaching at least 1.645 "
       "packing sd either side of the mode (3 seeds or more)"},
      {"k_posterior_mean", r.k_mean},
      {"k_posterior_sd", r.k_sd},
      {"k_packing_sd", r.k_packing_sd},
      {"interval_at_grid_edge", r.at_edge},
      {"correlation",
       {{"method", "the paper's: RMS(seed mean - measured) at each grid k, minimum refined by a parabola"},
        {"k_best", r.k_correlation},
        {"misfit", r.misfit},
        {"seed_spread", r.spread}}},
      {"k_grid", grid},
      {"seeds", o.seeds},
      {"observables", e.names},
      {"measured", e.measured},
      {"noise", e.noise},
      {"runs", runs},
      {"computed_now", computed}};
  make_directories(out.string());
  write_file_atomically((out / "calibration.json").string(), j.dump(2) + "\n");
  write_file_atomically((out / "runs.csv").string(), csv);
  write_png(out / "misfit.png", misfit_png);
  write_png(out / "curves.png", curves_png);
  done.result = r, done.runs = members.size(), done.grid_points = grid.size(), done.seeds = o.seeds;
  return done;
}

std::vector<std::string> calibration_summary(const CalibrateOutcome& c) {
  std::vector<std::string> lines;
  if (!c.root) return lines;
  char line[400];
  switch (c.kind) {
    case CalibrateOutcome::Kind::planned:
      std::snprintf(line, sizeof line, "%zu runs planned: %s (run one with --only INDEX, e.g. from a Slurm job array)",
                    c.runs, (c.out / "plan.csv").string().c_str());
      lines.push_back(line);
      break;
    case CalibrateOutcome::Kind::one_run:
      std::snprintf(line, sizeof line, "run %d (%s): %s %s", c.only, c.only_tag.c_str(),
                    c.only_cached ? "cached in" : "computed into", c.only_dir.c_str());
      lines.push_back(line);
      break;
    case CalibrateOutcome::Kind::calibrated: {
      const CalibrationResult& r = c.result;
      std::snprintf(line, sizeof line,
                    "k = %.0f J/m^3, 90%% interval [%.0f, %.0f]%s (likelihood, %zu runs: %zu k x %d seeds)", r.k_best,
                    r.k_low, r.k_high, r.at_edge ? " - it reaches the end of the grid: widen --k" : "", c.runs,
                    c.grid_points, c.seeds);
      lines.push_back(line);
      std::snprintf(line, sizeof line, "correlation method (the paper's): k = %.0f J/m^3", r.k_correlation);
      lines.push_back(line);
      lines.push_back(c.out.string());
      break;
    }
  }
  return lines;
}

}  // namespace cohesim::app
