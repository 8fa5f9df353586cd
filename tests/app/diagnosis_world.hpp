// A world whose answers are known, for the diagnosis statistics' tests: observables linear in k, seeds that
// scatter them, and candidate effects with known signatures.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <random>

#include "app/study/diagnosis.hpp"
#include "app/study/read_again.hpp"
#include "engine/errors.hpp"

namespace cohesim::test::diagnosis_world {

using namespace cohesim::app;

constexpr int kObs = 10, kSeeds = 3;
constexpr double kScatter = 0.004, kNoise = 0.002, kChaos = 0.001;

inline double time_of(int j) { return 0.1 * (j + 1); }
// The base model: a front velocity rising to a plateau that grows with k.
inline double base_mean(double k, int j) {
  const double t = time_of(j);
  return (0.05 + 1e-5 * k) * (1 - std::exp(-t / 0.15));
}
// Signatures per unit strength: an early bump, a late slope, a constant offset, one outside the list, a slower
// acceleration and a later bump.
inline double shape(int e, int j) {
  const double t = time_of(j);
  switch (e) {
    case 0:
      return std::exp(-std::pow((t - 0.2) / 0.1, 2));
    case 1:
      return t - 0.55;
    case 2:
      return 1.0;
    case 4:
      return -(t / 0.15) * std::exp(1 - t / 0.15);  // a slower acceleration (added mass's), -1 at 0.15 s
    case 5:
      return std::exp(-std::pow((t - 0.25) / 0.1, 2));  // the early bump 0.05 s later: nearly effect 0's
    default:
      return std::sin(6.0 * t);  // not a candidate
  }
}

struct World {
  std::mt19937_64 rng;
  std::normal_distribution<double> unit{0.0, 1.0};
  // The share of a packing's scatter common to all its observables (0: each observable scatters on its own;
  // a real packing that falls faster is faster at every time).
  double common = 0;
  // The packings' scatter at k over kScatter (1: the same everywhere; more where a blob begins to break up).
  std::function<double(double)> scatter_at = [](double) { return 1.0; };
  // The time constant of the rise at k, s (0.15 everywhere: base_mean). A k response whose shape changes with
  // k, as the blob's does where it begins to break up, is not linear between grid points.
  std::function<double(double)> tau_at;
  double noise = kNoise;  // the experiment's reading noise
  // The strength the candidates' signatures are read at: their runs are the base's plus that many times the
  // signature (and its chaos), so that per unit strength they are the same whatever it is.
  double read_strength = 1.0;
  double mean_at(double k, int j) const {
    if (!tau_at) return base_mean(k, j);
    return (0.05 + 1e-5 * k) * (1 - std::exp(-time_of(j) / tau_at(k)));
  }
  explicit World(unsigned seed, double common_share = 0) : rng(seed), common(common_share) {}
  std::vector<double> run(double k, int effect, double strength) {
    std::vector<double> v(kObs);
    const double shared =
        common > 0 ? unit(rng) : 0.0;  // drawn only when used: the other tests' streams stay as they were
    for (int j = 0; j < kObs; ++j)
      v[size_t(j)] = mean_at(k, j) + (effect >= 0 ? strength * 0.01 * shape(effect, j) : 0.0) +
                     kScatter * scatter_at(k) * (std::sqrt(common) * shared + std::sqrt(1 - common) * unit(rng));
    return v;
  }
  DiagnosisData data(const std::vector<double>& measured, std::vector<int> candidates) {
    DiagnosisData d;
    d.base.k = {2000, 3000, 4000, 5000, 6000};
    for (double k : d.base.k) {
      d.base.runs.emplace_back();
      for (int s = 0; s < kSeeds; ++s) d.base.runs.back().push_back(run(k, -1, 0));
    }
    // Each candidate's runs: the base's packings at k = 4000 with the effect, which changes how a packing
    // falls a little (kChaos) besides its signature.
    d.base.measured = measured;
    d.base.noise.assign(kObs, noise);
    for (int j = 0; j < kObs; ++j)
      d.metric.push_back("front_velocity"), d.time.push_back(time_of(j)), d.window.push_back(time_window(time_of(j)));
    for (int e : candidates) {
      DiagnosisData::Candidate c;
      c.effect = "effect" + std::to_string(e), c.strength = read_strength, c.grid_index = 2, c.max_strength = 6.0;
      for (int s = 0; s < kSeeds; ++s) {
        std::vector<double> v = d.base.runs[2][size_t(s)];
        for (int j = 0; j < kObs; ++j) v[size_t(j)] += read_strength * (0.01 * shape(e, j) + kChaos * unit(rng));
        c.runs.push_back(v);
      }
      d.candidates.push_back(c);
    }
    return d;
  }
  std::vector<double> experiment(double k, int effect, double strength) {
    std::vector<double> v = run(k, effect, strength);
    for (double& x : v) x += noise * unit(rng);
    return v;
  }
};

// The same data with every observable read `times` over (as a clip's front, centroid and area all follow the
// same packing's fall): each run's copies identical, the experiment's copies each with their own reading noise.
// An observable read three times over is not three times the evidence.
inline DiagnosisData read_over(DiagnosisData d, int times, World& w) {
  auto widen = [&](auto& v) {
    const auto one = v;
    for (int c = 1; c < times; ++c) v.insert(v.end(), one.begin(), one.end());
  };
  for (auto& at : d.base.runs)
    for (auto& run : at) widen(run);
  for (auto& c : d.candidates)
    for (auto& run : c.runs) widen(run);
  widen(d.base.measured), widen(d.base.noise), widen(d.metric), widen(d.window), widen(d.time);
  for (double& x : d.base.measured) x += kNoise * w.unit(w.rng);
  return d;
}

// An effect whose response grows as the root of its strength, amplitude(s) = a sqrt(s / s0) times the early
// bump, in 20 experiments made at `truth`: its signature read at `first` alone (the candidate's own strength),
// then at `second` as well (scalar_response: a weaker strength read as a size). The mean fitted strength of
// each, and how often the second's interval holds the truth.
// The base's runs at the candidates' grid point with the early bump at `size` (and the little chaos an effect
// adds to how a packing falls): a physical signature read at some strength.
inline std::vector<std::vector<double>> bump_runs(World& w, const DiagnosisData& d, double size) {
  std::vector<std::vector<double>> runs;
  for (int q = 0; q < kSeeds; ++q) {
    std::vector<double> v = d.base.runs[2][size_t(q)];
    for (int j = 0; j < kObs; ++j) v[size_t(j)] += size * shape(0, j) + kChaos * w.unit(w.rng);
    runs.push_back(v);
  }
  return runs;
}

// The late slope (candidate 1) as a reading: `sm` times its shape added to each run.
inline std::vector<std::vector<double>> read_with_slope(std::vector<std::vector<double>> runs, double sm) {
  for (auto& v : runs)
    for (int j = 0; j < kObs; ++j) v[size_t(j)] += sm * 0.01 * shape(1, j);
  return runs;
}

// Candidate 1 made the late slope's reading of the base's runs at 1 and at 2.5 ... 10, and that reading done
// on the bump's runs at each of `bump_reads` (its strength and runs) too: DiagnosisData::Joint.
inline void read_the_slope_on_the_bump(
    DiagnosisData& d, const std::vector<std::pair<double, std::vector<std::vector<double>>>>& bump_reads) {
  DiagnosisData::Candidate& slope = d.candidates[1];
  const std::vector<std::vector<double>> paired(d.base.runs[2].begin(), d.base.runs[2].end());
  slope.runs = read_with_slope(paired, 1);  // a reading: the base's runs read again
  for (double sm : {2.5, 5.0, 7.5, 10.0}) slope.more.push_back({sm, read_with_slope(paired, sm)});
  for (const auto& [sp, runs] : bump_reads) {
    DiagnosisData::Joint j{0, 1, sp, {{1.0, read_with_slope(runs, 1)}}};
    for (const auto& level : slope.more) j.levels.push_back({level.strength, read_with_slope(runs, level.strength)});
    d.joints.push_back(j);
  }
}

struct RootResponseFits {
  double one = 0, two = 0;
  int covered = 0;
};
inline RootResponseFits fit_a_root_response(double a, double s0, double truth, double first, double second,
                                            unsigned seed0) {
  auto amplitude = [&](double s) { return a * std::sqrt(s / s0); };
  RootResponseFits out;
  const int trials = 20;
  for (unsigned seed = 1; seed <= unsigned(trials); ++seed) {
    World w(seed0 + seed);
    std::vector<double> y = w.run(4300, -1, 0);
    for (int j = 0; j < kObs; ++j) y[size_t(j)] += amplitude(truth) * shape(0, j) + kNoise * w.unit(w.rng);
    DiagnosisData d = w.data(y, {0, 1, 2});
    DiagnosisData::Candidate& c = d.candidates[0];
    auto runs_at = [&](double s) { return bump_runs(w, d, amplitude(s)); };
    c.strength = first, c.runs = runs_at(first), c.max_strength = 20, c.scalar_response = true;
    auto fit_of = [](const DiagnosisResult& r) {
      for (const auto& f : r.which)
        if (f.effect == "effect0") return f;
      return CandidateFit{};
    };
    out.one += fit_of(diagnose(d)).strength / trials;
    c.more.push_back({second, runs_at(second)});
    const CandidateFit two = fit_of(diagnose(d));
    out.two += two.strength / trials;
    out.covered += two.low <= truth && truth <= two.high;
  }
  return out;
}

}  // namespace cohesim::test::diagnosis_world
