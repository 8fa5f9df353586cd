#include "app/workflows/diagnose.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <memory>
#include <sstream>

#include "app/film/blob_map.hpp"
#include "app/film/diagnosis_report.hpp"
#include "app/film/experiment_reading.hpp"
#include "app/study/calibration.hpp"
#include "app/study/ensemble.hpp"
#include "app/study/read_again.hpp"
#include "app/study/study_ranks.hpp"
#include "app/workflows/rank_protocol.hpp"
#include "engine/effect.hpp"
#include "engine/errors.hpp"
#include "engine/run.hpp"
#include "engine/text_fields.hpp"

namespace fs = std::filesystem;

namespace cohesim::app {
namespace {

std::string shown(double x) {
  char s[32];
  std::snprintf(s, sizeof s, "%g", x);
  return s;
}

std::vector<const EffectInfo*> candidate_effects(const std::string& list) {
  std::vector<const EffectInfo*> out;
  if (list == "all") {
    for (const auto& e : effect_registry())
      if (!e.named_only) out.push_back(&e);
    return out;
  }
  for (const std::string& name : split_list(list)) {
    const EffectInfo* e = find_effect(name);
    if (!e) throw InputError("--effects: unknown effect '" + name + "' (cohesim effects lists them)");
    out.push_back(e);
  }
  if (out.empty()) throw InputError("--effects: no effect named");
  return out;
}

// A candidate of the user's own: a change of the case's keys, "NAME:KEY=VALUE[,KEY=VALUE...]" (the bath 5 C
// cooler: "bath-80C:fluid.density=704,fluid.viscosity=0.618e-3"). Its signature is run as a physical one's,
// the change applied to the signature's packings; strength 1 is the change as given, and the fit ranges over
// [-5, 5] (the same step the other way is as likely a cause). k is fitted, and the run's keys pair it with the
// base, so neither can be changed.
struct UserCandidate {
  std::string name;
  std::vector<CaseOverride> changes;
  std::string written;  // the changes as given, for the report
};

// A candidate's strength unit as printed after a value: " s", or nothing for a dimensionless one; a
// --candidate's strength is a fraction of its change.
std::string unit_suffix(const std::string& effect) {
  const EffectInfo* info = find_effect(effect);
  const std::string unit = info ? info->unit : "x the change";
  return unit.empty() || unit == "-" ? std::string() : " " + unit;
}

UserCandidate parse_user_candidate(const std::string& text) {
  const size_t colon = text.find(':');
  const std::string where = "--candidate '" + text + "'";
  if (colon == std::string::npos || colon == 0) throw InputError(where + ": expected NAME:KEY=VALUE[,KEY=VALUE...]");
  UserCandidate u{text.substr(0, colon), {}, text.substr(colon + 1)};
  for (char ch : u.name)
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '-' && ch != '_' && ch != '.')
      throw InputError(where + ": a name of letters, digits, '-', '_' and '.', not '" + u.name + "'");
  if (find_effect(u.name))
    throw InputError(where + ": '" + u.name +
                     "' is an effect of the library (cohesim effects); name the change otherwise");
  // The changes, split at the commas outside brackets (grid.cells=[20,20,60] is one).
  std::vector<std::string> items(1);
  int depth = 0;
  for (char ch : u.written) {
    depth += ch == '[' ? 1 : ch == ']' ? -1 : 0;
    if (ch == ',' && depth == 0)
      items.emplace_back();
    else
      items.back() += ch;
  }
  for (const std::string& item : items) {
    CaseOverride c = parse_override(item);
    if (c.key == "cohesion.k" || c.key.rfind("run.", 0) == 0 || c.key.rfind("output.", 0) == 0 ||
        c.key.rfind("effects.", 0) == 0)
      throw InputError(
          where + ": '" + c.key +
          "' cannot be a candidate's change (k is fitted; run, output and effects keys pair its runs with the base's)");
    u.changes.push_back(std::move(c));
  }
  if (u.changes.empty()) throw InputError(where + ": no KEY=VALUE change");
  return u;
}

// The rounds of running a physical signature again near its fit: the second catches a fit that moved on.
constexpr int kReadAgainRounds = 2;

// What rank 0 asks every rank to run next: per physical candidate, a strength to run its signature again at
}  // namespace

DiagnoseOutcome run_diagnosis(const DiagnoseOptions& o, const MpiWorld& world, const WorkflowControl& control) {
  std::vector<CaseOverride> overrides;
  for (const auto& s : o.sets) overrides.push_back(parse_override(s));
  const Case base = load_case(o.case_file, overrides);
  std::vector<double> grid = parse_grid(o.k_grid);
  if (o.seeds < 2) throw InputError("--seeds must be >= 2 (the seed scatter is part of the test)");
  if (o.seeds > kMaxSeeds) throw InputError("--seeds must be at most " + std::to_string(kMaxSeeds));
  const int signature_seeds = o.signature_seeds > 0 ? o.signature_seeds : o.seeds;
  if (o.signature_seeds < 0 || signature_seeds > o.seeds || signature_seeds < 2)
    throw InputError("--signature-seeds must be from 2 to --seeds (the signature's own scatter enters the model)");
  // The strengths a physical signature is run at, as fractions of the effect's default: the response's size
  // is read at each (DiagnosisData::Candidate::more, scalar_response) instead of scaled from one alone.
  std::vector<double> fractions = o.signature_strengths;
  for (double f : fractions)
    if (!(f > 0) || !(f <= 5))
      throw InputError("--signature-strengths: fractions of each effect's default strength, in (0, 5], not '" +
                       shown(f) + "'");
  std::sort(fractions.begin(), fractions.end());
  fractions.erase(std::unique(fractions.begin(), fractions.end()), fractions.end());
  if (fractions.empty()) throw InputError("--signature-strengths: no strength given");
  if (!(o.noise > 0)) throw InputError("--noise must be > 0 (m/s)");
  if (!(o.alpha > 0 && o.alpha < 1)) throw InputError("--alpha must be in (0, 1)");
  if (o.signature_k > 0 &&
      std::none_of(grid.begin(), grid.end(), [&](double k) { return std::abs(k - o.signature_k) < 1e-6 * k; }))
    throw InputError("--signature-k must be a point of the k grid");
  // --power: the grid cut to the power point and its neighbours.
  double power_k = 0;
  if (o.power) {
    power_k = o.signature_k > 0 ? o.signature_k : grid[grid.size() / 2];
    const size_t i = nearest_grid_point(grid, power_k), lo = i > 0 ? i - 1 : 0, hi = std::min(grid.size() - 1, i + 1);
    power_k = grid[i];
    grid = std::vector<double>(grid.begin() + std::ptrdiff_t(lo), grid.begin() + std::ptrdiff_t(hi) + 1);
    if (grid.size() < 2) throw InputError("--power: the k grid needs 2 points or more (k's own direction)");
  }
  const auto candidates = candidate_effects(o.effects);
  std::vector<UserCandidate> user;
  for (const auto& text : o.candidates) {
    user.push_back(parse_user_candidate(text));
    for (size_t i = 0; i + 1 < user.size(); ++i)
      if (user[i].name == user.back().name) throw InputError("--candidate: '" + user.back().name + "' is named twice");
    Case changed = base;  // a bad key or value fails here, before any run
    apply_overrides(changed, user.back().changes);
    validate_case(changed);
    if (case_hash(changed) == case_hash(base))
      throw InputError("--candidate '" + text + "': its changes leave the case as it is");
  }
  const Vec3 box{base.domain.size[0], base.domain.size[1], base.domain.size[2]};
  std::vector<Experiment> drops;
  for (const std::string& path : o.against)
    drops.push_back(read_experiment(path, o.metrics, box, base.run.duration, o.noise, o.every_frame_until));
  const Experiment e = repeated_drops(std::move(drops), o.against);
  const fs::path out = o.out.empty() ? fs::path("runs") / ("diagnose-" + base.name) : fs::path(o.out);
  const std::string cache = o.cache.empty() ? (fs::path("runs") / "cache").string() : o.cache;
  const EnsembleOptions eo = control.applied_to(rank_ensemble_options(world, cache, o.workers, o.threads));
  auto run_all = [&](const char* what, const std::vector<Member>& members) { run_on_ranks(world, members, eo, what); };

  if (o.extend_k < 0) throw InputError("--extend-k must be >= 0 (grid points added at either end)");
  // 1. The base ensemble and its calibrated k.
  std::vector<Member> members;
  DiagnosisData d;
  d.alpha = o.alpha;
  d.base.measured = e.measured, d.base.noise = e.noise, d.base.shared_noise = e.shared_noise, d.base.series = e.series,
  d.base.drops = e.drops;
  CalibrationResult cal;
  std::map<double, std::vector<std::vector<double>>> read_at_k;  // a grid point's readings, read once
  auto run_the_base = [&] {
    members = grid_members(base, grid, o.seeds, o.seed_base, e);
    run_all("base", members);
    d.base.k = grid;
    d.base.runs.assign(grid.size(), {});
    for (size_t i = 0; i < grid.size(); ++i) {
      auto& readings = read_at_k[grid[i]];
      for (size_t s = readings.size(); s < size_t(o.seeds); ++s)
        readings.push_back(e.read(fs::path(member_dir(cache, members[i * size_t(o.seeds) + s]))));
      d.base.runs[i] = readings;
    }
    if (o.power) {
      // The measurement's values are not read: the base's own seed mean at the power point stands in for them.
      const auto& runs = d.base.runs[nearest_grid_point(grid, power_k)];
      std::vector<double> mean(d.base.measured.size(), 0.0);
      for (const auto& run : runs)
        for (size_t j = 0; j < mean.size(); ++j) mean[j] += run.at(j) / double(runs.size());
      d.base.measured = mean;
    }
    cal = calibrate(d.base, e.calibration_shrinkage);
  };
  run_the_base();
  // A k whose interval the grid cuts is not fitted: the grid grows by its end step there, up to --extend-k
  // points a side, while k's interval (floored at its packing scatter) reaches that end, k stays positive
  // and the case accepts it. Every rank grows it alike: the base's calibration is the same on each.
  std::vector<std::string> grid_grown;
  for (int added_low = 0, added_high = 0; !o.power;) {
    const double step_low = grid[1] - grid[0], step_high = grid.back() - grid[grid.size() - 2];
    const bool low = added_low < o.extend_k && cal.k_low <= grid.front() + 1e-9 * step_low && grid.front() > step_low;
    const bool high = added_high < o.extend_k && cal.k_high >= grid.back() - 1e-9 * step_high;
    if (!low && !high) break;
    const std::vector<double> was = grid;
    if (low) grid.insert(grid.begin(), grid.front() - step_low), ++added_low;
    if (high) grid.push_back(grid.back() + step_high), ++added_high;
    try {
      grid_members(base, {grid.front(), grid.back()}, 1, o.seed_base, e);
    } catch (const InputError&) {
      grid = was;  // the case refuses a k there: the grid stays as it was
      break;
    }
    char line[200];
    std::snprintf(line, sizeof line, "k grid grown to %g-%g J/m^3: k's interval [%g, %g] reached its end", grid.front(),
                  grid.back(), cal.k_low, cal.k_high);
    grid_grown.push_back(line);
    run_the_base();
  }
  // The signatures' grid point: the one nearest the calibrated k, or the one asked for, which lets every
  // experiment diagnosed against this base share the same signature runs.
  const double k_sig = o.power ? power_k : o.signature_k > 0 ? o.signature_k : cal.k_best;
  const size_t at = nearest_grid_point(grid, k_sig);
  for (size_t j = 0; j < e.time.size(); ++j)
    d.metric.push_back(e.metric[j]), d.time.push_back(e.time[j]), d.window.push_back(time_window(e.time[j]));

  // 2. The candidates' signatures at that k, paired with its seeds.
  std::vector<std::string> skipped;
  std::vector<Member> signature_runs;
  std::vector<std::pair<const EffectInfo*, size_t>> physical;  // effect, first member index
  // The signature's packings, the base's at that grid point (the first `signature_seeds`, or from `first` to
  // `last`), with `changes` applied.
  auto paired_runs = [&](const std::vector<CaseOverride>& changes, const std::string& tag, int first = 0,
                         int last = 0) {
    std::vector<Member> runs;
    for (int s = first; s < (last > 0 ? last : signature_seeds); ++s) {
      Member m = members[at * size_t(o.seeds) + size_t(s)];
      apply_overrides(m.c, changes);
      validate_case(m.c);
      m.tag += "," + tag;
      runs.push_back(std::move(m));
    }
    return runs;
  };
  // Per physical candidate, the strengths its signature is run at: the default's fractions, within its
  // physical top; the default itself with the effect's own key untouched, so that its runs are those of a
  // diagnosis without --signature-strengths.
  auto strengths_of = [&](const EffectInfo& eff) {
    std::vector<double> s;
    for (double f : fractions) {
      const double at =
          eff.max_strength > 0 ? std::min(eff.max_strength, f * eff.default_strength) : f * eff.default_strength;
      if (s.empty() || std::abs(at - s.back()) > 1e-9 * std::abs(at)) s.push_back(at);
    }
    return s;
  };
  // A physical signature's runs at one strength; the default's with the effect's own key untouched.
  auto level_runs = [&](const EffectInfo& eff, double strength, int first = 0, int last = 0) {
    std::vector<CaseOverride> changes{{"effects." + eff.name + ".enabled", "true"}};
    std::string tag = eff.name;
    if (std::abs(strength - eff.default_strength) > 1e-9 * std::abs(eff.default_strength)) {
      char text[32], shown[32];
      std::snprintf(text, sizeof text, "%.17g", strength);
      std::snprintf(shown, sizeof shown, "%g", strength);
      changes.push_back({"effects." + eff.name + ".strength", text});
      tag += std::string("@") + shown;
    }
    return paired_runs(changes, tag, first, last);
  };
  // Whether the case accepts the effect at that strength (its checks, as a run would make them).
  auto runnable = [&](const EffectInfo& eff, double strength) {
    try {
      level_runs(eff, strength);
      return true;
    } catch (const InputError&) {
      return false;
    }
  };
  for (const EffectInfo* eff : candidates) {
    if (eff->measurement) continue;
    std::vector<Member> runs;
    try {
      for (double at : strengths_of(*eff)) {
        const std::vector<Member> level = level_runs(*eff, at);
        runs.insert(runs.end(), level.begin(), level.end());
      }
    } catch (const InputError& ex) {
      skipped.push_back(eff->name + ": " + ex.what());
      continue;
    }
    physical.push_back({eff, signature_runs.size()});
    signature_runs.insert(signature_runs.end(), runs.begin(), runs.end());
  }
  std::vector<size_t> user_first;  // per user candidate, its first signature run
  for (const UserCandidate& u : user) {
    user_first.push_back(signature_runs.size());
    const std::vector<Member> runs = paired_runs(u.changes, "candidate " + u.name);
    signature_runs.insert(signature_runs.end(), runs.begin(), runs.end());
  }
  run_all("signatures", signature_runs);
  // Rank 0 reads the runs and diagnoses; every rank runs what it asks for next (3. below), told to them all
  // (told_to_ranks), until it asks for nothing. Should rank 0 fail before, it asks for nothing.
  std::vector<const EffectInfo*> physical_effects;
  std::vector<std::vector<double>> strengths_run;  // per physical candidate, every strength its signature was run at
  for (const auto& p : physical) physical_effects.push_back(p.first), strengths_run.push_back(strengths_of(*p.first));
  auto runs_asked = [&](const Asked& asked) {
    std::vector<Member> runs;
    for (size_t q = 0; q < asked.again.size(); ++q)
      if (asked.again[q] > 0) {
        const std::vector<Member> level = level_runs(*physical_effects[q], asked.again[q]);
        runs.insert(runs.end(), level.begin(), level.end());
        strengths_run[q].push_back(asked.again[q]);
      }
    for (size_t q = 0; q < asked.more_packings.size(); ++q)
      if (asked.more_packings[q])
        for (double at : strengths_run[q]) {
          const std::vector<Member> level = level_runs(*physical_effects[q], at, signature_seeds, o.seeds);
          runs.insert(runs.end(), level.begin(), level.end());
        }
    return runs;
  };
  if (world.rank() != 0) {
    for (;;) {
      const Asked asked = told_to_ranks(world, {}, physical_effects);
      if (asked.empty()) return DiagnoseOutcome{false, out, {}, grid, e.names.size(), o.power, {}, power_k};
      run_all(asked.again.empty() ? "signatures on more packings" : "signatures read again", runs_asked(asked));
    }
  }
  bool others_left = false;
  auto telling_the_others_on_failure = [&](const auto& step) {
    try {
      step();
    } catch (...) {
      if (!others_left) told_to_ranks(world, {}, physical_effects);
      throw;
    }
  };
  // How the experiment's reading would have read a run with a measurement effect at `strength`.
  auto measurement_at = [&](const EffectInfo& eff, double strength) {
    Case with = base;
    char text[32];
    std::snprintf(text, sizeof text, "%.17g", strength);
    apply_overrides(with, {{"effects." + eff.name + ".enabled", "true"}, {"effects." + eff.name + ".strength", text}});
    return measurement_of(with);
  };
  DiagnosisResult r;
  telling_the_others_on_failure([&] {
    auto read_signature = [&](DiagnosisData::Candidate& c, size_t first) {
      for (int s = 0; s < signature_seeds; ++s)
        c.runs.push_back(e.read(fs::path(member_dir(cache, signature_runs[first + size_t(s)]))));
    };
    for (const auto& [eff, first] : physical) {
      DiagnosisData::Candidate c;
      c.effect = eff->name, c.grid_index = at, c.max_strength = eff->max_strength, c.acts_through = eff->acts_through;
      c.top_is_physical = eff->max_strength > 0;
      c.scalar_response = true;
      // The level nearest the default is the candidate's own (its signature per unit strength is reported and
      // compared); the others are further strengths read.
      const std::vector<double> levels = strengths_of(*eff);
      size_t own = 0;
      for (size_t q = 1; q < levels.size(); ++q)
        if (std::abs(levels[q] - eff->default_strength) < std::abs(levels[own] - eff->default_strength)) own = q;
      for (size_t q = 0; q < levels.size(); ++q) {
        DiagnosisData::Candidate::Level level{levels[q], {}};
        for (int s = 0; s < signature_seeds; ++s)
          level.runs.push_back(
              e.read(fs::path(member_dir(cache, signature_runs[first + q * size_t(signature_seeds) + size_t(s)]))));
        if (q == own)
          c.strength = level.strength, c.runs = std::move(level.runs);
        else
          c.more.push_back(std::move(level));
      }
      // The fit spans no further than the case accepts (a lubrication's reach ends at half the neighbour skin):
      // then its top is the strongest strength the case accepts, by bisection from the strongest read.
      if (c.max_strength <= 0 && !runnable(*eff, c.highest())) {
        double lo = levels.back(), hi = c.highest();
        for (int it = 0; it < 40; ++it) (runnable(*eff, 0.5 * (lo + hi)) ? lo : hi) = 0.5 * (lo + hi);
        c.max_strength = lo;
      }
      // A physical effect of either sign (buoyancy_deficit): the fit reaches as far the other way.
      if (eff->two_sided) c.min_strength = -(c.max_strength > 0 ? c.max_strength : 5 * c.strength);
      d.candidates.push_back(c);
    }
    for (size_t u = 0; u < user.size(); ++u) {
      DiagnosisData::Candidate c;
      c.effect = user[u].name, c.strength = 1, c.grid_index = at, c.min_strength = -5, c.max_strength = 5;
      for (const CaseOverride& change : user[u].changes) c.acts_through.push_back(change.key);
      read_signature(c, user_first[u]);
      d.candidates.push_back(c);
    }
    for (const EffectInfo* eff : candidates) {
      if (!eff->measurement) continue;
      // What a measurement effect cannot be here: jitter only scatters the readings; a table has no frames to
      // threshold or to see in perspective; a clip's observables are depths and sizes, not a velocity's window.
      const char* why = !e.read_as                               ? "this experiment's reading cannot be redone"
                        : !eff->shifts_mean                      ? "adds scatter, not a shift of the mean"
                        : eff->needs_frames && e.kind == "table" ? "needs the frames, a table has none"
                        : eff->velocity_reading && e.kind == "footage"
                            ? "a velocity's reading, the clip's observables are depths and sizes"
                            : nullptr;
      if (why) {
        skipped.push_back(eff->name + ": " + why);
        continue;
      }
      DiagnosisData::Candidate c;
      c.effect = eff->name, c.strength = eff->default_strength, c.grid_index = at;
      c.min_strength = eff->two_sided ? -5 * eff->default_strength : 0.0;
      c.max_strength = eff->max_strength;
      // A window of the v = s/t reading longer than the table's shortest interval would reach past the reading
      // before: the table's spacing bounds it.
      if (eff->bounded_by_table_spacing) {
        double step = e.time.front();
        for (size_t j = 1; j < e.time.size(); ++j) step = std::min(step, e.time[j] - e.time[j - 1]);
        c.max_strength = std::min(5 * eff->default_strength, step);
      }
      auto read_at = [&](double strength) {
        const Measurement ms = measurement_at(*eff, strength);
        std::vector<std::vector<double>> runs;
        for (int s = 0; s < o.seeds; ++s)
          runs.push_back(e.read_as(fs::path(member_dir(cache, members[at * size_t(o.seeds) + size_t(s)])), ms));
        return runs;
      };
      c.runs = read_at(c.strength);
      // Re-read at more strengths, out to the range's ends, and of either sign where the range has both: every
      // half of the default out to 3 of it, then 4 and 5. A reading's response is not linear over the range (a
      // time shift moves along a fall curved by the blob's acceleration, v Δt + a Δt²/2, which read only at 1,
      // 2.5 and 5 was interpolated up to a quarter of a pixel off; a window's effect vanishes at the table's
      // spacing), and these readings cost only the filming.
      std::vector<double> levels;
      for (double f : {0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0}) {
        levels.push_back(std::min(c.highest(), f * c.strength));  // 1.0: the default itself, read already
        if (c.lowest() < 0) levels.push_back(std::max(c.lowest(), -f * c.strength));
      }
      std::sort(levels.begin(), levels.end());
      levels.erase(std::unique(levels.begin(), levels.end()), levels.end());
      for (double level : levels)
        if (std::abs(level - c.strength) > 1e-9 * c.strength) c.more.push_back({level, read_at(level)});
      d.candidates.push_back(c);
    }

    // 3. The diagnosis.
    r = diagnose(d);
  });
  // A physical candidate whose fit lies beyond every strength its signature was run at (the response extended
  // linearly past its last read) is run again near its fit, and the diagnosis made again with that strength
  // read too: a release twice its default's moves the blob less than twice as far.
  std::vector<std::string> read_again_at = grid_grown;
  // The runs asked for, run on every rank; rank 0 reads them back in the order runs_asked gives them. A run
  // that fails throws on every rank (run_on_ranks), and the others leave with it: no one is left to tell.
  auto run_asked = [&](const Asked& asked) {
    const std::vector<Member> runs = runs_asked(asked);
    told_to_ranks(world, asked, physical_effects);
    try {
      run_all(asked.again.empty() ? "signatures on more packings" : "signatures read again", runs);
    } catch (...) {
      others_left = true;
      throw;
    }
    return runs;
  };
  // The runs of a read-again ask (`asked.again`, per physical candidate) added as further strengths read, each
  // with a line for the report from `why` (the candidate, the strength): and the diagnosis made again.
  std::vector<std::string> read_for_power;
  auto read_levels_into = [&](DiagnosisData& into, DiagnosisResult& result, std::vector<std::string>& lines,
                              const Asked& asked,
                              const std::function<std::string(const DiagnosisData::Candidate&, double)>& why) {
    const std::vector<Member> runs = run_asked(asked);
    size_t next = 0;
    for (size_t q = 0; q < asked.again.size(); ++q) {
      if (!(asked.again[q] > 0)) continue;
      DiagnosisData::Candidate& c = into.candidates[q];
      lines.push_back(why(c, asked.again[q]));
      DiagnosisData::Candidate::Level level{asked.again[q], {}};
      for (int s = 0; s < signature_seeds; ++s) level.runs.push_back(e.read(fs::path(member_dir(cache, runs[next++]))));
      c.more.push_back(std::move(level));
    }
    result = diagnose(into);
  };
  auto read_levels = [&](const Asked& asked,
                         const std::function<std::string(const DiagnosisData::Candidate&, double)>& why) {
    read_levels_into(d, r, read_again_at, asked, why);
  };
  // A detectable strength below every strength its signature was read at rests on the response scaled down
  // linearly to 0: the signature is read there too and the detectable strengths found again
  // (strengths_to_read_for_power). Into a copy of the data: these reads set the power table and never a name,
  // which stays that of the reads the diagnosis asks for near its own fits.
  DiagnosisData d_power = d;
  DiagnosisResult r_power = r;
  const std::vector<std::vector<double>> strengths_run_before_power = strengths_run;
  telling_the_others_on_failure([&] {
    for (int round = 0; round < kReadAgainRounds; ++round) {
      Asked asked;
      asked.again = strengths_to_read_for_power(r_power, d_power, physical_effects, runnable);
      if (asked.empty()) break;
      read_levels_into(d_power, r_power, read_for_power, asked, [&](const DiagnosisData::Candidate& c, double at) {
        const CandidateFit& was = *std::find_if(r_power.which.begin(), r_power.which.end(),
                                                [&](const CandidateFit& f) { return f.effect == c.effect; });
        char line[200];
        std::snprintf(line, sizeof line, "%s read again at %g%s: detectable from %g, below the strengths read",
                      c.effect.c_str(), at, unit_suffix(c.effect).c_str(), was.detectable);
        return std::string(line);
      });
    }
  });
  strengths_run = strengths_run_before_power;  // the diagnosis's own reads (more packings go by them)
  // Each candidate's detectable strength, the power reads' (the later reads near a fit leave it as it is).
  auto with_power_detectable = [&](DiagnosisResult& into) {
    for (CandidateFit& f : into.which)
      for (const CandidateFit& p : r_power.which)
        if (p.effect == f.effect) f.detectable = p.detectable;
  };
  if (o.power) {
    with_power_detectable(r);
    others_left = true;
    told_to_ranks(world, {}, physical_effects);
    DiagnoseOutcome outcome{true, out, r, grid, e.names.size(), true, power_table(r.which), power_k};
    char what[400];
    std::snprintf(what, sizeof what,
                  "For %zu observables of %s with their noise, at k = %g J/m^3 (the base at k = %g to %g, %d packings "
                  "each, and the signatures there: the experiment's own values are not read), against %s.",
                  e.names.size(), o.against.front().c_str(), power_k, grid.front(), grid.back(), o.seeds,
                  o.case_file.c_str());
    write_power_report(out, outcome.power, what);
    return outcome;
  }
  auto index_of = [&](const std::string& effect) {
    return size_t(
        std::find_if(d.candidates.begin(), d.candidates.end(), [&](const auto& c) { return c.effect == effect; }) -
        d.candidates.begin());
  };
  // A mixture of a physical and a measurement candidate: the measurement read on the physical's signature runs
  // at every strength each was read at (only filming), and the diagnosis made again with the two's cross term
  // (DiagnosisData::Joint). Again should the pair named then be another such pair.
  auto read_the_pair_together = [&] {
    for (int round = 0; round < 2 && r.mixture && !r.mixture->joint; ++round) {
      const size_t ia = index_of(r.mixture->a), ib = index_of(r.mixture->b);
      const EffectInfo *ea = find_effect(r.mixture->a), *eb = find_effect(r.mixture->b);
      if (!ea || !eb || ea->measurement == eb->measurement) break;  // a candidate of the user's own, or two of one kind
      const size_t p = ea->measurement ? ib : ia, q = ea->measurement ? ia : ib;
      const EffectInfo &phys = *physical_effects[p], &meas = ea->measurement ? *ea : *eb;
      const int packings = int(d.candidates[p].runs.size());
      size_t readings = 0;
      for (double sp : d.candidates[p].strengths_read()) {
        const std::vector<Member> runs = level_runs(phys, sp, 0, packings);
        DiagnosisData::Joint joint{p, q, sp, {}};
        for (double sm : d.candidates[q].strengths_read()) {
          const Measurement ms = measurement_at(meas, sm);
          DiagnosisData::Candidate::Level level{sm, {}};
          for (const Member& m : runs) level.runs.push_back(e.read_as(fs::path(member_dir(cache, m)), ms)), ++readings;
          joint.levels.push_back(std::move(level));
        }
        d.joints.push_back(std::move(joint));
      }
      read_again_at.push_back(meas.name + " read on " + phys.name + "'s runs (" + std::to_string(readings) +
                              " readings): the pair fitted with its cross term");
      r = diagnose(d);
    }
  };
  telling_the_others_on_failure([&] {
    for (int round = 0; round < kReadAgainRounds; ++round) {
      Asked asked;
      asked.again = strengths_to_read_again(r, d, physical_effects, runnable);
      if (asked.empty()) break;
      read_levels(asked, [&](const DiagnosisData::Candidate& c, double at) {
        const CandidateFit& was =
            *std::find_if(r.which.begin(), r.which.end(), [&](const CandidateFit& f) { return f.effect == c.effect; });
        char line[200];
        std::snprintf(line, sizeof line, "%s run again at %g%s: fitted %g [%g, %g], %s the strengths read",
                      c.effect.c_str(), at, unit_suffix(c.effect).c_str(), was.strength, was.low, was.high,
                      at < c.weakest_read() ? "below" : "beyond");
        return std::string(line);
      });
    }
    read_the_pair_together();
    // The pair named, its physical members run on the rest of the base's packings at every strength they were
    // read at (physical_to_run_on_more_packings), their joint readings read on those too; and diagnosed again.
    Asked asked;
    asked.more_packings = physical_to_run_on_more_packings(r, d, physical_effects.size(), size_t(o.seeds));
    if (asked.empty()) return;
    const std::vector<Member> runs = run_asked(asked);
    size_t next = 0;
    for (size_t q = 0; q < asked.more_packings.size(); ++q) {
      if (!asked.more_packings[q]) continue;
      DiagnosisData::Candidate& c = d.candidates[q];
      for (double at : strengths_run[q]) {
        auto& level = c.runs_at(at);
        for (int s = signature_seeds; s < o.seeds; ++s) {
          const fs::path dir = member_dir(cache, runs[next++]);
          level.push_back(e.read(dir));
          for (DiagnosisData::Joint& joint : d.joints) {
            if (joint.physical != q || joint.physical_strength != at) continue;
            const EffectInfo& meas = *find_effect(d.candidates[joint.measurement].effect);
            for (auto& reading : joint.levels)
              reading.runs.push_back(e.read_as(dir, measurement_at(meas, reading.strength)));
          }
        }
      }
      read_again_at.push_back(c.effect + " run on " + std::to_string(o.seeds - signature_seeds) + " more packing" +
                              (o.seeds - signature_seeds > 1 ? "s" : "") + " at " +
                              std::to_string(strengths_run[q].size()) + " strength" +
                              (strengths_run[q].size() > 1 ? "s" : "") +
                              ": a member of the pair named, fixed only by what differs between its two signatures");
    }
    r = diagnose(d);
    read_the_pair_together();
  });
  others_left = true;
  told_to_ranks(world, {}, physical_effects);

  // 4. Its files.
  // For a clip, where the silhouettes differ: the run at the grid k nearest the base's, first seed.
  std::unique_ptr<BlobMap> map;
  if (e.kind == "footage") {
    const size_t near = nearest_grid_point(grid, r.k);
    std::vector<double> times;
    for (double t : e.time)
      if (times.empty() || std::abs(times.back() - t) > 1e-9) times.push_back(t);
    map = std::make_unique<BlobMap>(
        blob_difference_map(o.against.front(), member_dir(cache, members[near * size_t(o.seeds)]), box, times));
  }
  std::vector<std::pair<std::string, std::string>> user_listed;
  for (const UserCandidate& u : user) user_listed.emplace_back(u.name, u.written);
  with_power_detectable(r);
  write_diagnosis_report(out, {o.case_file, o.against, e, d, r, skipped, user_listed, read_again_at, read_for_power,
                               grid[at], o.seeds, signature_seeds, map.get()});
  return DiagnoseOutcome{true, out, r, grid, e.names.size(), false, power_table(r.which), 0};
}

std::vector<std::string> diagnosis_summary(const DiagnoseOutcome& outcome) {
  std::vector<std::string> lines;
  if (!outcome.root) return lines;
  if (outcome.power_only) {
    char head[160];
    std::snprintf(head, sizeof head,
                  "what this experiment can tell at k = %g J/m^3 (detectable from, 80%% power):", outcome.power_k);
    lines.push_back(head);
    for (const PowerRow& row : outcome.power) {
      char one[300];
      const std::string unit = row.unit.empty() ? "" : " " + row.unit;
      if (std::isfinite(row.detectable))
        std::snprintf(one, sizeof one, "  %-20s %.3g%s", row.effect.c_str(), row.detectable, unit.c_str());
      else
        std::snprintf(one, sizeof one, "  %-20s never", row.effect.c_str());
      std::string text = one;
      if (row.has_range) {
        std::snprintf(one, sizeof one, "; realistic %g to %g%s, %.0f%% of it detectable", row.realistic_low,
                      row.realistic_high, unit.c_str(), 100 * row.share);
        text += one;
      }
      lines.push_back(text);
    }
    lines.push_back(outcome.out.string());
    return lines;
  }
  const DiagnosisResult& r = outcome.result;
  const std::vector<double>& grid = outcome.grid;
  const CandidateFit* best = r.which.empty() ? nullptr : &r.which.front();
  char line[400];
  std::snprintf(line, sizeof line, "verdict: %s (k = %.0f [%.0f, %.0f] J/m^3, p = %.3g over %zu observables)",
                r.verdict.c_str(), r.k, r.k_low, r.k_high, r.p, outcome.observables);
  lines.push_back(line);
  if (best && r.gap) {
    std::snprintf(line, sizeof line, "leading candidate: %s, strength %g [%g, %g]%s, gap reduced by %.0f%%",
                  best->effect.c_str(), best->strength, best->low, best->high, unit_suffix(best->effect).c_str(),
                  100 * best->gap_reduction);
    lines.push_back(line);
  }
  if (!r.gap && !r.which.empty()) {
    // "No gap" rules out only what these data could have seen.
    std::string list;
    for (const auto& f : r.which) {
      char one[200];
      if (std::isfinite(f.detectable))
        std::snprintf(one, sizeof one, "%s%s %.3g%s", list.empty() ? "" : ", ", f.effect.c_str(), f.detectable,
                      unit_suffix(f.effect).c_str());
      else
        std::snprintf(one, sizeof one, "%s%s never", list.empty() ? "" : ", ", f.effect.c_str());
      list += one;
    }
    lines.push_back("not ruled out below the strengths these data would detect (80% of the time): " + list);
  }
  if (r.k_at_grid_end) {
    std::snprintf(line, sizeof line,
                  "warning: k is at the grid's end (%g to %g J/m^3): the best fit may lie beyond it, widen --k",
                  grid.front(), grid.back());
    lines.push_back(line);
  }
  lines.push_back(outcome.out.string());
  return lines;
}

void add_diagnose_options(CLI::App& sub, DiagnoseOptions& o) {
  sub.add_option("case", o.case_file, "The base case (TOML)")->required();
  sub.add_option("--against", o.against,
                 "A velocity table (CSV, Table 3's format) or a clip with its calibration; again for each repeated "
                 "drop of the case")
      ->required()
      ->expected(1)
      ->take_all();
  sub.add_option("--effects", o.effects, "Candidates: all, or a comma-separated list (cohesim effects)")
      ->capture_default_str();
  sub.add_option("--k", o.k_grid, "Grid of k: FIRST:LAST:STEP, J/m^3")->capture_default_str();
  sub.add_option("--seeds", o.seeds, "Packings per grid point (>= 2)")->capture_default_str();
  sub.add_option("--seed-base", o.seed_base, "The base's first packing seed (the others follow; the signatures' too)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub.add_option("--extend-k", o.extend_k,
                 "Grid points the k grid may grow by at either end, where k's interval reaches it (0: as given)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub.add_option("--noise", o.noise, "A table's measurement sd, m/s")->capture_default_str();
  sub.add_option("--metrics", o.metrics,
                 "A clip's metrics, from " + clip_metric_list() + " (" + kClipMetrics + " by default)");
  sub.add_option("--every-frame-until", o.every_frame_until, kEveryFrameHelp)->capture_default_str();
  sub.add_option("--alpha", o.alpha, "Significance level of a gap")->capture_default_str();
  sub.add_option("--signature-seeds", o.signature_seeds,
                 "Packings per physical signature, the first of --seeds (default: all)");
  // Each fraction checked as given, so that the message names the item that is wrong.
  const CLI::Validator fraction(
      [](std::string& item) -> std::string {
        char* end = nullptr;
        const double f = std::strtod(item.c_str(), &end);
        if (item.empty() || *end != '\0' || !(f > 0) || !(f <= 5))
          return "fractions of each effect's default strength, in (0, 5], not '" + item + "'";
        return {};
      },
      "FRACTION in (0, 5]");
  sub.add_option("--signature-strengths", o.signature_strengths,
                 "Strengths each physical signature is run at, as fractions of the effect's default (default 1; e.g. "
                 "0.25,1: twice the runs)")
      ->delimiter(',')
      ->check(fraction);
  sub.add_option("--signature-k", o.signature_k,
                 "Grid k of the signature runs (default: the grid point nearest the calibrated k)");
  sub.add_flag("--power", o.power,
               "Only what this experiment could tell: each candidate's detectable strength beside its realistic "
               "range, from the base at --signature-k (or the grid's middle) and its neighbours, before the rest of "
               "the grid is run");
  sub.add_option("--set", o.sets, "Override a key of the base case")->type_name("KEY=VALUE");
  sub.add_option("--candidate", o.candidates,
                 "A candidate of your own: a change of the case (strength 1: the change as given)")
      ->type_name("NAME:KEY=VALUE[,KEY=VALUE]");
  sub.add_option("--out", o.out, "Output directory (default runs/diagnose-<case>)");
  sub.add_option("--cache", o.cache, "Run cache (default runs/cache), shared with calibrate");
  sub.add_option("--workers", o.workers, "Runs at a time (0: one per core; OMP_NUM_THREADS caps the cores)")
      ->capture_default_str();
  sub.add_option("--threads", o.threads, "Threads per run (0: cores / workers)")->capture_default_str();
}

DiagnoseOptions parse_diagnose_arguments(const std::string& arguments) {
  DiagnoseOptions o;
  CLI::App parser{"diagnose"};
  add_diagnose_options(parser, o);
  try {
    parser.parse(arguments, false);
  } catch (const CLI::ParseError& e) {
    throw InputError(std::string("diagnose options: ") + e.what());
  }
  return o;
}

}  // namespace cohesim::app
