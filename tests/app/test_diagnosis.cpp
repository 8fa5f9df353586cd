// The diagnosis statistics on a world whose answers are known: observables linear in k, seeds that scatter
// them, and candidate effects with known signatures. An experiment made with one of them is attributed to it
// with its strength inside the interval and the gap closed; a null experiment has no significant gap; one
// made with an effect outside the candidates is unexplained; two parallel signatures are flagged as alike.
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

using namespace cohesim::app;
using cohesim::EffectInfo;

namespace {

constexpr int kObs = 10, kSeeds = 3;
constexpr double kScatter = 0.004, kNoise = 0.002, kChaos = 0.001;

double time_of(int j) { return 0.1 * (j + 1); }
// The base model: a front velocity rising to a plateau that grows with k.
double base_mean(double k, int j) {
  const double t = time_of(j);
  return (0.05 + 1e-5 * k) * (1 - std::exp(-t / 0.15));
}
// Signatures per unit strength: an early bump, a late slope, a constant offset, and one outside the list.
double shape(int e, int j) {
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
  explicit World(unsigned seed, double common_share = 0) : rng(seed), common(common_share) {}
  std::vector<double> run(double k, int effect, double strength) {
    std::vector<double> v(kObs);
    const double shared =
        common > 0 ? unit(rng) : 0.0;  // drawn only when used: the other tests' streams stay as they were
    for (int j = 0; j < kObs; ++j)
      v[size_t(j)] = base_mean(k, j) + (effect >= 0 ? strength * 0.01 * shape(effect, j) : 0.0) +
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
    d.base.noise.assign(kObs, kNoise);
    for (int j = 0; j < kObs; ++j)
      d.metric.push_back("front_velocity"), d.time.push_back(time_of(j)), d.window.push_back(time_window(time_of(j)));
    for (int e : candidates) {
      DiagnosisData::Candidate c;
      c.effect = "effect" + std::to_string(e), c.strength = 1.0, c.grid_index = 2, c.max_strength = 6.0;
      for (int s = 0; s < kSeeds; ++s) {
        std::vector<double> v = d.base.runs[2][size_t(s)];
        for (int j = 0; j < kObs; ++j) v[size_t(j)] += 0.01 * shape(e, j) + kChaos * unit(rng);
        c.runs.push_back(v);
      }
      d.candidates.push_back(c);
    }
    return d;
  }
  std::vector<double> experiment(double k, int effect, double strength) {
    std::vector<double> v = run(k, effect, strength);
    for (double& x : v) x += kNoise * unit(rng);
    return v;
  }
};

// The same data with every observable read `times` over (as a clip's front, centroid and area all follow the
// same packing's fall): each run's copies identical, the experiment's copies each with their own reading noise.
// An observable read three times over is not three times the evidence.
DiagnosisData read_over(DiagnosisData d, int times, World& w) {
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

}  // namespace

TEST(Diagnosis, ChiSquareTailMatchesTables) {
  EXPECT_NEAR(chi2_survival(3.841459, 1), 0.05, 1e-6);
  EXPECT_NEAR(chi2_survival(18.307038, 10), 0.05, 1e-6);
  EXPECT_NEAR(chi2_survival(2.0, 2), std::exp(-1.0), 1e-12);
  EXPECT_NEAR(chi2_survival(40.0, 10), 1.7e-5, 1e-6);
}

TEST(Diagnosis, AttributesTheGapToTheEffectThatMadeIt) {
  int right = 0, covered = 0, trials = 0, gaps = 0;
  double shrink = 0;
  for (unsigned seed = 1; seed <= 20; ++seed)
    for (int truth : {0, 1, 2}) {
      World w(seed * 7 + unsigned(truth));
      // 0.04 m/s at its peak, 8 times the predictive sd; above each effect's detectable strength (about 2.0,
      // 2.4 and 3.6: AnEffectAtItsDetectableStrengthIsNamedFourTimesInFive), the constant offset's by least.
      const double strength = 4.0;
      const DiagnosisResult r = diagnose(w.data(w.experiment(4300, truth, strength), {0, 1, 2}));
      ++trials;
      gaps += r.gap;
      right += r.verdict == "effect" + std::to_string(truth);
      const CandidateFit& top = r.which.front();
      covered += top.effect == "effect" + std::to_string(truth) && top.low <= strength && strength <= top.high;
      shrink += top.gap_reduction;
      if (std::getenv("DBG")) {
        std::printf("truth %d seed %u: verdict %s p %.3g |", truth, seed, r.verdict.c_str(), r.p);
        for (const auto& f : r.which)
          std::printf(" %s s=%.2f [%.2f,%.2f] k=%.0f p=%.3g aic=%.1f;", f.effect.c_str(), f.strength, f.low, f.high,
                      f.k, f.p, f.criterion);
        std::printf("\n");
      }
    }
  EXPECT_GE(gaps, int(0.95 * trials)) << gaps << " of " << trials;
  EXPECT_GE(right, int(0.9 * trials)) << right << " of " << trials;
  EXPECT_GE(covered, int(0.8 * trials)) << covered << " of " << trials;  // a 90% interval: 54 ± 2.3 of 60
  std::printf("%d of %d gaps found, %d attributed right, %d strengths inside their interval, mean gap reduction %.2f\n",
              gaps, trials, right, covered, shrink / trials);
  EXPECT_GT(shrink / trials, 0.7);
}

TEST(Diagnosis, ATwoSidedEffectRecoversANegativeStrength) {
  // A camera's or a reading's error may have either sign: with the range opened below zero, an experiment
  // made at strength −2.5 of the early bump is attributed with its strength inside an interval below zero;
  // the one-sided fit of the same data finds no strength and explains nothing.
  int right = 0, covered = 0, one_sided = 0;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    World w(500 + seed);
    DiagnosisData d = w.data(w.experiment(4300, 0, -2.5), {0, 1});
    DiagnosisData::Candidate& bump = d.candidates[0];
    bump.min_strength = -6.0;
    const DiagnosisResult r = diagnose(d);
    right += r.verdict == "effect0";
    const CandidateFit& top = r.which.front();
    covered += top.effect == "effect0" && top.low <= -2.5 && -2.5 <= top.high && top.high < 0;
    bump.min_strength = 0;
    const DiagnosisResult r1 = diagnose(d);
    for (const auto& f : r1.which) one_sided += f.effect == "effect0" && !f.explains && f.low == 0;
  }
  std::printf("negative strength: %d of 10 attributed, %d covered; one-sided: %d of 10 at zero\n", right, covered,
              one_sided);
  EXPECT_GE(right, 9);
  EXPECT_GE(covered, 8);
  EXPECT_GE(one_sided, 9);
}

TEST(Diagnosis, SignaturesFromTwoOfTheBasesPackingsStillAttribute) {
  // --signature-seeds 2: each signature paired with the base's first two packings only. Its variance then
  // rests on one degree of freedom; the attribution and the interval must hold up all the same.
  int right = 0, covered = 0, trials = 0;
  for (unsigned seed = 1; seed <= 10; ++seed)
    for (int truth : {0, 1, 2}) {
      World w(2000 + seed * 7 + unsigned(truth));
      DiagnosisData d = w.data(w.experiment(4300, truth, 4.0), {0, 1, 2});
      for (auto& c : d.candidates) c.runs.resize(2);
      const DiagnosisResult r = diagnose(d);
      ++trials;
      right += r.verdict == "effect" + std::to_string(truth);
      const CandidateFit& top = r.which.front();
      covered += top.effect == "effect" + std::to_string(truth) && top.low <= 4.0 && 4.0 <= top.high;
      if (std::getenv("DBG")) {
        std::printf("truth %d seed %u: verdict %s p %.3g |", truth, seed, r.verdict.c_str(), r.p);
        for (const auto& f : r.which)
          std::printf(" %s s=%.2f [%.2f,%.2f] j=%.2f k=%.0f p=%.3g pi=%.3g aic=%.1f;", f.effect.c_str(), f.strength,
                      f.low, f.high, f.packing_sd, f.k, f.p, f.p_improvement, f.criterion);
        std::printf("\n");
      }
    }
  std::printf("signatures from 2 packings: %d of %d attributed right, %d covered\n", right, trials, covered);
  // The constant offset's strength scatters by about 0.9 over packings (AStrengthsPackingScatter...): 4 is 4.4
  // of that sd above 0 and clears the improvement test's 2.9 sd 93% of the time; the other two nearly always.
  EXPECT_GE(right, int(0.85 * trials));
  EXPECT_GE(covered, int(0.75 * trials));
}

TEST(Diagnosis, AnEffectAtItsDetectableStrengthIsNamedFourTimesInFive) {
  // The detectable strength is a power calculation: an experiment made at it is named with probability 0.8,
  // one at half of it rarely, one at twice it nearly always. Each world's detectable strength is read off the
  // diagnosis of its null experiment, and the same world (the same packings and noise) is then made again with
  // the effect at 0.5, 1 and 2 times it. The constant offset (effect 2) lies closest to k's own direction, so it
  // needs the most strength.
  const int trials = 60;
  std::map<int, double> detectable;
  for (int truth : {0, 1, 2}) {
    std::map<double, int> named;
    for (unsigned seed = 1; seed <= unsigned(trials); ++seed) {
      const unsigned world = 3000 + seed * 7 + unsigned(truth);
      World null_world(world);
      const DiagnosisResult null_r = diagnose(null_world.data(null_world.experiment(4300, -1, 0), {0, 1, 2}));
      const auto it = std::find_if(null_r.which.begin(), null_r.which.end(),
                                   [&](const CandidateFit& f) { return f.effect == "effect" + std::to_string(truth); });
      ASSERT_NE(it, null_r.which.end());
      ASSERT_TRUE(std::isfinite(it->detectable) && it->detectable > 0) << it->detectable;
      detectable[truth] += it->detectable / trials;
      for (double times : {0.5, 1.0, 2.0}) {
        World w(world);  // the same draws: the experiment's strength only scales its signature
        DiagnosisData d = w.data(w.experiment(4300, truth, times * it->detectable), {0, 1, 2});
        for (auto& c : d.candidates)
          c.max_strength = 20;  // twice the detectable strength is not pinned at the range's end
        const DiagnosisResult r = diagnose(d);
        named[times] += r.verdict == "effect" + std::to_string(truth);
        if (std::getenv("DBG") && r.verdict != "effect" + std::to_string(truth)) {
          std::printf("truth %d x%.1f s=%.2f: %s p %.3g k %.0f |", truth, times, times * it->detectable,
                      r.verdict.c_str(), r.p, r.k);
          for (const auto& f : r.which)
            std::printf(" %s s=%.2f [%.2f,%.2f] j=%.2f k=%.0f p=%.3g pi=%.3g aic=%.1f end=%d;", f.effect.c_str(),
                        f.strength, f.low, f.high, f.packing_sd, f.k, f.p, f.p_improvement, f.criterion,
                        int(f.at_range_end));
          std::printf("\n");
        }
      }
    }
    std::printf("effect%d: detectable from %.2f on average; named at 0.5, 1, 2 times it: %d, %d, %d of %d\n", truth,
                detectable[truth], named[0.5], named[1.0], named[2.0], trials);
    // 0.8 of 60 is 48 ± 3.1 (binomial sd); the bounds leave room for the approximations (a normal mode, the
    // packing sd's own scatter, the ranking against the other candidates).
    EXPECT_GE(named[1.0], int(0.62 * trials));
    EXPECT_LE(named[1.0], int(0.95 * trials));
    EXPECT_LE(named[0.5], int(0.35 * trials));
    EXPECT_GE(named[2.0], int(0.93 * trials));
  }
  EXPECT_GT(detectable[2], std::max(detectable[0], detectable[1]));
}

TEST(Diagnosis, RepeatedDropsNameAnEffectOneDropCannot) {
  // Four drops of one case, each its own packing read with its own noise, averaged: the experiment's packing
  // scatter and noise shrink by 2, the base's seed mean (3 seeds) does not, so the strength the data name with
  // probability 0.8 falls to sqrt((1/4 + 1/3) / (1 + 1/3)) = 0.66 of one drop's. An early bump at four drops'
  // detectable strength is named from four drops about 2 times in 3, and half as often from one; four null drops
  // stay quiet; the packing sd the diagnosis gives four drops matches the RMS of their fitted strength, and the
  // interval holds the truth.
  const int trials = 60, drops = 4;
  int named_one = 0, named_four = 0, quiet_four = 0, holds_four = 0;
  double ratio = 0, sum2 = 0, packing = 0;
  auto averaged = [&](World& w, int effect, double s) {
    std::vector<double> mean(kObs, 0.0);
    for (int q = 0; q < drops; ++q) {
      const std::vector<double> one = w.experiment(4300, effect, s);
      for (int j = 0; j < kObs; ++j) mean[size_t(j)] += one[size_t(j)] / drops;
    }
    return mean;
  };
  auto of_four = [&](DiagnosisData d) {
    d.base.drops = drops;
    for (double& x : d.base.noise) x /= std::sqrt(double(drops));
    return d;
  };
  auto bump = [](const DiagnosisResult& r) {
    return *std::find_if(r.which.begin(), r.which.end(), [](const CandidateFit& f) { return f.effect == "effect0"; });
  };
  for (unsigned seed = 1; seed <= unsigned(trials); ++seed) {
    const unsigned world = 4100 + seed * 11;
    World null_one(world);
    const double detectable_one = bump(diagnose(null_one.data(null_one.experiment(4300, -1, 0), {0, 1, 2}))).detectable;
    World null_four(world);
    const DiagnosisResult quiet = diagnose(of_four(null_four.data(averaged(null_four, -1, 0), {0, 1, 2})));
    quiet_four += quiet.verdict == "no significant gap";
    const double s = bump(quiet).detectable;
    ratio += s / detectable_one / trials;
    World one(world + 1), four(world + 1);
    named_one += diagnose(one.data(one.experiment(4300, 0, s), {0, 1, 2})).verdict == "effect0";
    const DiagnosisResult r = diagnose(of_four(four.data(averaged(four, 0, s), {0, 1, 2})));
    named_four += r.verdict == "effect0";
    const CandidateFit f = bump(r);
    if (std::getenv("DBG") && r.verdict != "effect0") {
      std::printf("s=%.2f: %s p %.3g k %.0f scale %.2f |", s, r.verdict.c_str(), r.p, r.k, r.chi2_scale);
      for (const auto& c : r.which)
        std::printf(" %s s=%.2f [%.2f,%.2f] j=%.2f p=%.3g pi=%.3g aic=%.1f;", c.effect.c_str(), c.strength, c.low,
                    c.high, c.packing_sd, c.p, c.p_improvement, c.criterion);
      std::printf("\n");
    }
    holds_four += f.low <= s && s <= f.high;
    sum2 += (f.strength - s) * (f.strength - s) / trials, packing += f.packing_sd / trials;
  }
  std::printf(
      "%d drops' detectable strength %.3f of one drop's; at it, named from %d drops %d of %d, from one drop %d; %d of "
      "%d null %d-drop "
      "experiments quiet; RMS error %.3f, packing sd %.3f, the interval holds the truth in %d\n",
      drops, ratio, drops, named_four, trials, named_one, quiet_four, trials, drops, std::sqrt(sum2), packing,
      holds_four);
  EXPECT_NEAR(ratio, std::sqrt((1.0 / drops + 1.0 / kSeeds) / (1 + 1.0 / kSeeds)), 0.06);
  // Nominally 0.8 of 60 (48 ± 3.1). Four drops' packing sd, scaled from one-drop pseudo-experiments, runs about
  // 7% above their RMS error, which the naming test divides by: about 2 in 3 are named (37 of 60 measured).
  EXPECT_GE(named_four, int(0.55 * trials));
  EXPECT_LE(named_four, int(0.95 * trials));
  EXPECT_LE(named_one, named_four - 10);
  EXPECT_GE(quiet_four, int(0.9 * trials));
  EXPECT_NEAR(packing / std::sqrt(sum2), 1.0, 0.3);
  EXPECT_GE(holds_four, int(0.82 * trials));
}

TEST(Diagnosis, NullExperimentsShowNoSignificantGap) {
  int quiet = 0;
  for (unsigned seed = 1; seed <= 40; ++seed) {
    World w(1000 + seed);
    quiet += diagnose(w.data(w.experiment(3700, -1, 0), {0, 1, 2})).verdict == "no significant gap";
  }
  std::printf("%d of 40 null experiments: no significant gap\n", quiet);
  EXPECT_GE(quiet, 36);  // at alpha = 0.01 about 0.4 of 40 would be false alarms; allow 4
}

TEST(Diagnosis, NullExperimentsStayQuietWhenAPackingShiftsEveryObservable) {
  // A packing that falls faster does so at every time: 80% of the seed scatter common to all observables.
  // The likelihood takes them as independent, so a packing's shift looks like more evidence than it is.
  int quiet = 0, named = 0;
  const int trials = 100;
  for (unsigned seed = 1; seed <= unsigned(trials); ++seed) {
    World w(6000 + seed, 0.8);
    const DiagnosisResult r = diagnose(w.data(w.experiment(3700, -1, 0), {0, 1, 2}));
    quiet += r.verdict == "no significant gap";
    named += r.verdict != "no significant gap" && r.verdict != "unexplained";
  }
  std::printf("%d of %d null experiments with a common packing shift: no significant gap; %d named an effect\n", quiet,
              trials, named);
  EXPECT_GE(quiet, int(0.9 * trials));
}

TEST(Diagnosis, AnObservableReadThreeTimesOverIsNotThreeTimesTheEvidence) {
  // Every observable read three times, as the front, the centroid and the area of a clip all follow the same
  // packing: the likelihood takes the copies as independent and a null experiment's chi-square and
  // likelihood ratio come out three times too large. The gap tests are calibrated on the base's own packings
  // read as experiments, which are read three times over too: null experiments stay quiet, and an effect at
  // 4 (above each one's detectable strength) is still named.
  int quiet = 0, named_null = 0, right = 0, effects = 0;
  const int trials = 60;
  for (unsigned seed = 1; seed <= unsigned(trials); ++seed) {
    World w(11000 + seed);
    const DiagnosisData d = read_over(w.data(w.run(3700, -1, 0), {0, 1, 2}), 3, w);
    const DiagnosisResult r = diagnose(d);
    quiet += r.verdict == "no significant gap";
    named_null += r.verdict != "no significant gap" && r.verdict != "unexplained";
    if (std::getenv("DBG") && r.verdict != "no significant gap") {
      std::printf("null %u: %s p %.3g |", seed, r.verdict.c_str(), r.p);
      for (const auto& f : r.which)
        std::printf(" %s s=%.2f j=%.2f pi=%.3g;", f.effect.c_str(), f.strength, f.packing_sd, f.p_improvement);
      std::printf("\n");
    }
  }
  for (unsigned seed = 1; seed <= 10; ++seed)
    for (int truth : {0, 1, 2}) {
      World w(12000 + seed * 7 + unsigned(truth));
      const DiagnosisResult r = diagnose(read_over(w.data(w.run(4300, truth, 4.0), {0, 1, 2}), 3, w));
      ++effects;
      right += r.verdict == "effect" + std::to_string(truth);
    }
  std::printf(
      "read three times over: %d of %d null experiments quiet (%d named an effect); %d of %d effects at 4 named "
      "right\n",
      quiet, trials, named_null, right, effects);
  EXPECT_GE(quiet, int(0.9 * trials));
  EXPECT_GE(right, int(0.8 * effects));
}

TEST(Diagnosis, AGapIsReadInTheSameUnitsBeforeAndAfter) {
  // Packings that scatter 8 times more below k = 3000 (a blob beginning to break up), an experiment at 4300
  // with a slower acceleration: fitted without it, k falls to where the scatter hides the gap, and its
  // chi-square is small for its large variances. The effect's fit, back at 4300 where they are small, has
  // residuals far smaller; read each under its own variances, its chi-square came out the larger in 5 of these
  // 20 (a mean reduction of 0.17), and the effect "did not shrink the gap" it closes.
  int shrinks = 0;
  double shrink = 0;
  const int trials = 20;
  for (unsigned seed = 1; seed <= unsigned(trials); ++seed) {
    World w(900 + seed);
    w.scatter_at = [](double k) { return 1 + 7 * std::clamp((4000 - k) / 1000, 0.0, 1.0); };
    const DiagnosisResult r = diagnose(w.data(w.experiment(4300, 4, 4.0), {0, 1, 4}));
    const CandidateFit& f =
        *std::find_if(r.which.begin(), r.which.end(), [](const CandidateFit& x) { return x.effect == "effect4"; });
    if (std::getenv("DBG"))
      std::printf("seed %u: %s, base k %.0f, effect4 %.2f at k %.0f, gap reduction %.2f\n", seed, r.verdict.c_str(),
                  r.k, f.strength, f.k, f.gap_reduction);
    shrinks += f.gap_reduction > 0, shrink += f.gap_reduction / trials;
  }
  std::printf(
      "a base k where the packings scatter most: the effect's fit shrinks the gap in %d of %d, by %.2f on average\n",
      shrinks, trials, shrink);
  EXPECT_EQ(shrinks, trials);
  EXPECT_GT(shrink, 0.7);
}

TEST(Diagnosis, AnEffectOutsideTheCandidatesIsUnexplained) {
  int unexplained = 0;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    World w(500 + seed);
    const DiagnosisResult r = diagnose(w.data(w.experiment(4000, 3, 2.0), {0, 1, 2}));
    EXPECT_TRUE(r.gap);
    unexplained += r.verdict == "unexplained";
    if (std::getenv("DBG")) {
      std::printf("out seed %u: verdict %s p %.3g chi2 %.1f |", seed, r.verdict.c_str(), r.p, r.chi2);
      for (const auto& f : r.which)
        std::printf(" %s s=%.2f [%.2f,%.2f] p=%.3g red=%.2f aic=%.1f;", f.effect.c_str(), f.strength, f.low, f.high,
                    f.p, f.gap_reduction, f.criterion);
      std::printf("\n");
    }
  }
  std::printf("%d of 10 out-of-library experiments: unexplained\n", unexplained);
  EXPECT_GE(unexplained, 9);
}

// A clip's depths: 3 metrics in the release frame (t = 0) and 27 later ones, each scattering on its own,
// falling faster with k. A reading's error (a scale) moves every one, the release frame's too, by 1 + 2t per
// unit; a physical effect (a bump at 0.3 s) leaves the release frame where it was.
DiagnosisData clip_like(std::mt19937_64& rng, double reading, bool reading_in_release_frame,
                        bool frame_read_as_release) {
  constexpr int m = 30;
  constexpr double scatter = 0.004, noise = 0.002;
  std::normal_distribution<double> unit(0.0, 1.0);
  auto t_of = [](int j) { return j < 3 ? 0.0 : 0.1 + 0.9 * (j - 3) / 26.0; };
  auto depth = [&](double k, int j) { return 0.015 + (0.01 + 2e-6 * k) * t_of(j); };
  auto scale = [&](int j) { return 0.01 * (1 + 2 * t_of(j)); };
  auto bump = [&](int j) { return 0.01 * std::exp(-std::pow((t_of(j) - 0.3) / 0.1, 2)); };
  DiagnosisData d;
  d.base.k = {2000, 3000, 4000, 5000, 6000};
  for (double k : d.base.k) {
    d.base.runs.emplace_back();
    for (int q = 0; q < 3; ++q) {
      std::vector<double> v(m);
      for (int j = 0; j < m; ++j) v[size_t(j)] = depth(k, j) + scatter * unit(rng);
      d.base.runs.back().push_back(v);
    }
  }
  d.base.noise.assign(m, noise);
  for (int j = 0; j < m; ++j) {
    const double t = frame_read_as_release || j >= 3 ? t_of(j) : 0.05;
    d.metric.push_back("front_depth"), d.time.push_back(t), d.window.push_back(time_window(t));
    d.base.measured.push_back(depth(4000, j) + scatter * unit(rng) + noise * unit(rng) +
                              (j >= 3 || reading_in_release_frame ? reading * scale(j) : 0.0));
  }
  for (const auto& [name, g] : {std::pair{std::string("scale"), std::function<double(int)>(scale)},
                                std::pair{std::string("bump"), std::function<double(int)>(bump)}}) {
    DiagnosisData::Candidate c;
    c.effect = name, c.strength = 1, c.grid_index = 2, c.max_strength = 10;
    for (const auto& run : d.base.runs[2]) {
      std::vector<double> v = run;
      for (int j = 0; j < m; ++j) v[size_t(j)] += g(j);
      c.runs.push_back(v);
    }
    d.candidates.push_back(c);
  }
  return d;
}

TEST(Diagnosis, AFitThatMovesTheReleaseFrameIsNotNamed) {
  // An experiment whose later frames moved as the reading's scale error moves them, its release frame not: a
  // physical cause outside the list that follows the scale once the blob falls. The scale fits it within the
  // noise overall, the 3 release-frame observables it misses being a tenth of them: named when they are read
  // as any others, not once they are read as the release frame. The scale error itself is named either way.
  const double s = 1.6;  // the release frame's 3 observables missed by 2 sd or so each
  // 100 experiments: the release frame's test at alpha = 0.01 over 3 observables missed by 2 sd each lets
  // about one in six through, which 20 experiments count as 2 to 4.
  const int trials = 100;
  int named[2][2] = {{0, 0}, {0, 0}};  // [read as the release frame][the scale in it too]
  for (unsigned seed = 1; seed <= unsigned(trials); ++seed)
    for (int frame = 0; frame < 2; ++frame)
      for (int in_frame = 0; in_frame < 2; ++in_frame) {
        std::mt19937_64 rng(5500 + seed);
        const DiagnosisResult r = diagnose(clip_like(rng, s, in_frame, frame));
        named[frame][in_frame] += r.verdict == "scale";
      }
  std::printf(
      "the scale at %.1f but not in the release frame: named in %d of %d, %d with it read as the release frame; in it "
      "too: %d and %d\n",
      s, named[0][0], trials, named[1][0], named[0][1], named[1][1]);
  EXPECT_GE(named[0][0], 60);
  EXPECT_LE(named[1][0], 30);
  EXPECT_GE(named[1][1], 90);
}

TEST(Diagnosis, ParallelSignaturesAreFlaggedAsAlike) {
  World w(9);
  DiagnosisData d = w.data(w.experiment(4000, 1, 1.0), {1, 2});
  // A third candidate with effect 1's signature at twice the strength per unit.
  DiagnosisData::Candidate twin = d.candidates[0];
  twin.effect = "twin";
  for (auto& run : twin.runs)
    for (int j = 0; j < kObs; ++j) run[size_t(j)] += 0.01 * shape(1, j);
  d.candidates.push_back(twin);
  const DiagnosisResult r = diagnose(d);
  bool flagged = false;
  for (const auto& a : r.alike)
    flagged = flagged || ((a.a == "effect1" && a.b == "twin") || (a.a == "twin" && a.b == "effect1"));
  EXPECT_TRUE(flagged);
  for (const auto& a : r.alike)
    EXPECT_FALSE(a.a == "effect2" || a.b == "effect2") << "a constant offset is not a slope";
}

TEST(Diagnosis, CandidatesActingThroughOneKeyAreFlaggedAlikeWhateverTheirSignatures) {
  // A library effect that acts as a density error does (buoyancy_deficit's acts_through) and a candidate of
  // the user's own that changes the density: flagged alike although their signatures (a bump and a slope
  // here) are far from parallel; the same pair without the key in common is not.
  World w(9);
  for (bool shared : {true, false}) {
    DiagnosisData d = w.data(w.experiment(4000, 1, 1.0), {0, 1});
    d.candidates[0].acts_through = {"particles.density", "fluid.density"};
    d.candidates[1].acts_through = {shared ? "particles.density" : "contact.friction"};
    const DiagnosisResult r = diagnose(d);
    bool by_keys = false;
    for (const auto& a : r.alike) by_keys = by_keys || a.by_keys;
    EXPECT_EQ(by_keys, shared);
    if (shared) {
      EXPECT_EQ(r.alike.size(), 1u);
    }
  }
}

TEST(Diagnosis, TwoFitsAsGoodAreFlaggedWithWhereTheyDiffer) {
  // The early bump withheld at 3, the candidates the bump, the late slope and a cousin: a bump as wide,
  // `shift` s later (cos 0.90-0.95 after k is projected out, below the signatures' 0.95). Where both explain
  // the gap with criteria less than 2 apart, the data cannot say which: the pair must be flagged, and the
  // observable said to separate them must be on the bumps' flanks (0.1-0.3 s), where they differ, not where
  // both are flat. Nothing else is flagged by its fit; a bump and a slope never are.
  const double shift = 0.04;
  int ties = 0, flagged = 0, wrong = 0;
  for (unsigned seed = 1; seed <= 40; ++seed) {
    World w(1000 + seed);
    DiagnosisData d = w.data(w.experiment(4300, 0, 3.0), {0, 1});
    DiagnosisData::Candidate cousin = d.candidates[0];
    cousin.effect = "cousin";
    for (auto& run : cousin.runs)
      for (int j = 0; j < kObs; ++j)
        run[size_t(j)] += 0.01 * (std::exp(-std::pow((time_of(j) - 0.2 - shift) / 0.1, 2)) - shape(0, j));
    d.candidates.push_back(cousin);
    const DiagnosisResult r = diagnose(d);
    auto fit = [&](const std::string& e) {
      return *std::find_if(r.which.begin(), r.which.end(), [&](const CandidateFit& f) { return f.effect == e; });
    };
    const CandidateFit a = fit("effect0"), c = fit("cousin");
    const bool tie = a.explains && c.explains && std::abs(a.criterion - c.criterion) < 2;
    bool by_fits = false;
    for (const auto& x : r.alike) {
      if (!x.by_fits) continue;
      ASSERT_TRUE((x.a == "effect0" && x.b == "cousin") || (x.a == "cousin" && x.b == "effect0"))
          << seed << ": " << x.a << ", " << x.b;
      by_fits = true;
      EXPECT_NEAR(x.delta_criterion, std::abs(a.criterion - c.criterion), 1e-9);
      EXPECT_LE(std::abs(x.cosine), 0.95);
      const double t = std::stod(x.separating.substr(x.separating.find(" at ") + 4));
      EXPECT_TRUE(t >= 0.1 - 1e-9 && t <= 0.3 + 1e-9) << seed << ": " << x.separating;
    }
    const bool by_signature = std::any_of(r.alike.begin(), r.alike.end(), [](const auto& x) { return !x.by_fits; });
    if (!by_signature) {  // a pair flagged by its signatures is not listed twice
      EXPECT_EQ(by_fits, tie) << seed;
    }
    ties += tie, flagged += by_fits, wrong += r.verdict == "cousin";
    if (std::getenv("DBG"))
      std::printf("seed %u: %s, effect0 %.1f (%d), cousin %.1f (%d)%s\n", seed, r.verdict.c_str(), a.criterion,
                  int(a.explains), c.criterion, int(c.explains),
                  by_fits        ? ", flagged"
                  : by_signature ? ", alike by signature"
                                 : "");
  }
  std::printf("the two bumps' fits within 2 of each other in %d of 40, flagged in %d; the cousin named %d times\n",
              ties, flagged, wrong);
  EXPECT_GE(flagged, 3) << "the bumps were always told apart: the test shows nothing";
  for (unsigned seed = 1; seed <= 10; ++seed) {
    World w(2000 + seed);
    const DiagnosisResult r = diagnose(w.data(w.experiment(4300, 0, 3.0), {0, 1}));
    for (const auto& x : r.alike) EXPECT_FALSE(x.by_fits) << seed << ": " << x.a << " and " << x.b;
  }
}

TEST(Diagnosis, RefusesInconsistentData) {
  World w(3);
  DiagnosisData d = w.data(w.experiment(4000, -1, 0), {0});
  d.metric.pop_back();
  EXPECT_THROW(diagnose(d), cohesim::InputError);
  d = w.data(w.experiment(4000, -1, 0), {0});
  d.candidates[0].grid_index = 9;
  EXPECT_THROW(diagnose(d), cohesim::InputError);
  d = w.data(w.experiment(4000, -1, 0), {0});
  d.candidates[0].runs.push_back(d.candidates[0].runs.front());  // more runs than the base has packings
  EXPECT_THROW(diagnose(d), cohesim::InputError);
}

TEST(Diagnosis, AStrengthsPackingScatterMatchesItsScatterOverExperiments) {
  // Null experiments (other packings, no effect) in two worlds: observables that scatter on their own, and
  // packings that shift all observables together (80% of their variance), where the diagonal posterior is
  // too narrow. In both, the packing sd the diagnosis estimates from its own seeds matches the RMS of the
  // fitted strength over 120 experiments, and the 90% interval holds the true 0 about 90% of the time.
  for (double common : {0.0, 0.8}) {
    std::vector<double> sum2(3, 0.0), packing(3, 0.0);
    std::vector<int> holds(3, 0);
    const int trials = 120;
    for (unsigned seed = 1; seed <= unsigned(trials); ++seed) {
      World w(9000 + seed, common);
      DiagnosisData d = w.data(w.experiment(4300, -1, 0), {0, 1, 2});
      for (auto& c : d.candidates) c.min_strength = -6.0;  // two-sided: the mode is not pinned at 0
      for (const auto& f : diagnose(d).which) {
        const size_t e = size_t(f.effect.back() - '0');
        sum2[e] += f.strength * f.strength / trials, packing[e] += f.packing_sd / trials;
        holds[e] += f.low <= 0 && 0 <= f.high;
      }
    }
    for (size_t e = 0; e < 3; ++e) {
      const double rms = std::sqrt(sum2[e]);
      std::printf(
          "common share %.1f, effect%zu: RMS of the strength %.3f, packing sd %.3f; the interval holds 0 in %d of %d\n",
          common, e, rms, packing[e], holds[e], trials);
      EXPECT_NEAR(packing[e] / rms, 1.0, 0.25) << "effect" << e << ", common share " << common;
      EXPECT_GE(holds[e], int(0.82 * trials)) << "effect" << e << ", common share " << common;  // 108 ± 3.3 of 120
    }
  }
}

TEST(Diagnosis, KsIntervalHoldsTheTrueKWithAndWithoutAnEffect) {
  // k = 4300 between grid points, in the two worlds above. A null experiment's base fit, and the fit of an
  // experiment's own effect (the early bump at 4, which k alone partly absorbs: it misses by twice as much),
  // give k with an interval that holds 4300 about 90% of the time; the packing sd of k matches the RMS of its
  // error.
  const double k_true = 4300;
  for (double common : {0.0, 0.8}) {
    int base_holds = 0, refit_holds = 0;
    double base_err2 = 0, base_packing = 0, refit_err2 = 0, refit_packing = 0, alone_err = 0;
    const int trials = 80;
    for (unsigned seed = 1; seed <= unsigned(trials); ++seed) {
      World w(12000 + seed, common);
      const DiagnosisResult null = diagnose(w.data(w.experiment(k_true, -1, 0), {0, 1, 2}));
      EXPECT_LE(null.k_low, null.k);
      EXPECT_GE(null.k_high, null.k);
      base_holds += null.k_low <= k_true && k_true <= null.k_high;
      base_err2 += std::pow(null.k - k_true, 2) / trials, base_packing += null.k_packing_sd / trials;
      const DiagnosisResult with = diagnose(w.data(w.experiment(k_true, 0, 4.0), {0, 1, 2}));
      const CandidateFit& own = *std::find_if(with.which.begin(), with.which.end(),
                                              [](const CandidateFit& f) { return f.effect == "effect0"; });
      EXPECT_LE(own.k_low, own.k);
      EXPECT_GE(own.k_high, own.k);
      refit_holds += own.k_low <= k_true && k_true <= own.k_high;
      refit_err2 += std::pow(own.k - k_true, 2) / trials, refit_packing += own.k_packing_sd / trials;
      alone_err += std::abs(with.k - k_true) / trials;
    }
    std::printf(
        "common share %.1f: null experiments' k: RMS error %.0f, packing sd %.0f, interval holds %g in %d of %d; with "
        "the bump, "
        "k refitted with it: RMS error %.0f, packing sd %.0f, holds it in %d; k alone misses by %.0f on average\n",
        common, std::sqrt(base_err2), base_packing, k_true, base_holds, trials, std::sqrt(refit_err2), refit_packing,
        refit_holds, alone_err);
    EXPECT_GE(base_holds, int(0.82 * trials)) << "common share " << common;  // 72 ± 2.7 of 80
    EXPECT_GE(refit_holds, int(0.82 * trials)) << "common share " << common;
    EXPECT_NEAR(base_packing / std::sqrt(base_err2), 1.0, 0.3) << "common share " << common;
    EXPECT_NEAR(refit_packing / std::sqrt(refit_err2), 1.0, 0.3) << "common share " << common;
    EXPECT_GT(alone_err, 1.5 * std::sqrt(refit_err2)) << "k alone absorbs the bump: the refit is what gives k back";
  }
}

TEST(Diagnosis, AStrongEffectsIntervalHoldsEachPackingsOwnResponse) {
  // Each packing responds to the effect by its own amount: the early bump times (1 + 0.3 z), z one normal
  // draw per packing, in the signature's runs and in the experiment (at 4) alike. The fitted strength then
  // scatters by about 4 x 0.3 over experiments (RMS 1.34), more than twice its scatter under no effect (0.54).
  // Floored at that alone, the interval held 4 in 31 of 60. With its floor measured at the strengths read too
  // (each seed's run with the effect read as an experiment), it holds 4 in 47: the scatter there is estimated
  // from the signature's 3 packings, so below the nominal 54.
  int holds = 0;
  double widths = 0, at_strength = 0, null_sd = 0, err2 = 0;
  const int trials = 60;
  for (unsigned seed = 1; seed <= unsigned(trials); ++seed) {
    World w(15000 + seed);
    auto packing_response = [&] { return 0.01 * (1 + 0.3 * w.unit(w.rng)); };
    std::vector<double> y = w.run(4300, -1, 0);
    const double mine = packing_response();
    for (int j = 0; j < kObs; ++j) y[size_t(j)] += 4 * mine * shape(0, j) + kNoise * w.unit(w.rng);
    DiagnosisData d = w.data(y, {0, 1, 2});
    // Its signature read at 1 and, as cohesim diagnose does near a fit beyond it, at 4: each packing's own
    // factor in both.
    DiagnosisData::Candidate& c = d.candidates[0];
    c.more.push_back({4, c.runs});
    for (size_t q = 0; q < c.runs.size(); ++q) {
      const double theirs = packing_response();
      for (int j = 0; j < kObs; ++j) {
        c.runs[q][size_t(j)] = d.base.runs[2][q][size_t(j)] + theirs * shape(0, j) + kChaos * w.unit(w.rng);
        c.more[0].runs[q][size_t(j)] = d.base.runs[2][q][size_t(j)] + 4 * theirs * shape(0, j) + kChaos * w.unit(w.rng);
      }
    }
    const DiagnosisResult r = diagnose(d);
    const CandidateFit& f =
        *std::find_if(r.which.begin(), r.which.end(), [](const CandidateFit& c) { return c.effect == "effect0"; });
    EXPECT_GE(f.interval_sd, f.packing_sd);
    holds += f.low <= 4 && 4 <= f.high;
    widths += (f.high - f.low) / trials, at_strength += f.interval_sd / trials, null_sd += f.packing_sd / trials;
    err2 += std::pow(f.strength - 4, 2) / trials;
  }
  std::printf(
      "each packing its own response: the interval holds 4 in %d of %d (mean width %.2f); the strength's RMS error "
      "%.2f, "
      "its packing sd at the strength %.2f, under no effect %.2f\n",
      holds, trials, widths, std::sqrt(err2), at_strength, null_sd);
  EXPECT_GE(holds, 44);
  EXPECT_GT(at_strength, 1.5 * null_sd);
}

TEST(Diagnosis, AnIntervalsPackingFloorReachesExactlyItsReach) {
  // The early bump at 3, its signature read at 1 alone: beyond 1 the packing sd is held, so where the floor
  // sets an end beyond 1 it is mode ± 1.645 sd to the last digit, not the last point of a grid ten times the
  // fit's (0.005 here) within it. An end a hair short of its reach left a truth on that reach outside (a
  // camera scale of -0.04 against -0.04000000000000001).
  int ends = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    World w(35000 + seed);
    const DiagnosisResult r = diagnose(w.data(w.experiment(4300, 0, 3), {0, 1, 2}));
    const CandidateFit& f =
        *std::find_if(r.which.begin(), r.which.end(), [](const CandidateFit& c) { return c.effect == "effect0"; });
    const double reach = 1.645 * f.interval_sd;
    if (f.strength + reach < 6) {
      EXPECT_GE(f.high, f.strength + reach - 1e-9) << "seed " << seed;
      ++ends;
    }
    if (f.strength - reach > 1) {
      EXPECT_LE(f.low, f.strength - reach + 1e-9) << "seed " << seed;
      ++ends;
    }
  }
  EXPECT_GT(ends, 20);
}

TEST(Diagnosis, AStrengthPinnedAtItsRangesEndExplainsNothing) {
  // The gap needs effect 0 at strength 10, its range ends at 6: the fit leans on the range's end and is
  // not named; with the range opened to 15 it is, strength inside its interval.
  int pinned = 0, named = 0;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    World w(700 + seed);
    DiagnosisData d = w.data(w.experiment(4300, 0, 10.0), {0, 1});
    const DiagnosisResult r = diagnose(d);
    for (const auto& f : r.which) pinned += f.effect == "effect0" && f.at_range_end && !f.explains;
    EXPECT_NE(r.verdict, "effect0");
    d.candidates[0].max_strength = 15;
    const DiagnosisResult open = diagnose(d);
    named += open.verdict == "effect0" && open.which.front().low <= 10 && 10 <= open.which.front().high;
  }
  EXPECT_GE(pinned, 9);
  EXPECT_GE(named, 9);
}

TEST(Diagnosis, AStrengthAtItsPhysicalEndIsAValueNotAPin) {
  // A blend weight's 1 is as far as the effect goes (Beetstra's closure alone): a gap made at 6 with the range
  // ending at 6, its physical end, is named at 6, not set aside as pinned; the same range as a search's limit
  // pins it.
  int named = 0, pinned = 0;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    World w(900 + seed);
    DiagnosisData d = w.data(w.experiment(4300, 0, 6.0), {0, 1});
    d.candidates[0].max_strength = 6;
    d.candidates[0].top_is_physical = true;
    const DiagnosisResult r = diagnose(d);
    named += r.verdict == "effect0" && !r.which.front().at_range_end && r.which.front().high >= 6 - 1e-9;
    d.candidates[0].top_is_physical = false;
    for (const auto& f : diagnose(d).which) pinned += f.effect == "effect0" && f.at_range_end;
  }
  EXPECT_GE(named, 8);
  EXPECT_GE(pinned, 4);  // the fit's mode reaches the top in about half of them (the truth is at the top)
}

TEST(Diagnosis, AnExperimentBeyondTheGridIsFlagged) {
  // k = 7500 lies beyond the grid's 2000–6000: the fit stops at its end and says so; at 4300 it does not.
  int beyond = 0, inside = 0;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    World w(800 + seed);
    beyond += diagnose(w.data(w.experiment(7500, -1, 0), {0, 1, 2})).k_at_grid_end;
    inside += !diagnose(w.data(w.experiment(4300, -1, 0), {0, 1, 2})).k_at_grid_end;
  }
  EXPECT_EQ(beyond, 10);
  EXPECT_GE(inside, 9);
}

namespace {

// An effect whose response grows as the root of its strength, amplitude(s) = a sqrt(s / s0) times the early
// bump, in 20 experiments made at `truth`: its signature read at `first` alone (the candidate's own strength),
// then at `second` as well (scalar_response: a weaker strength read as a size). The mean fitted strength of
// each, and how often the second's interval holds the truth.
// The base's runs at the candidates' grid point with the early bump at `size` (and the little chaos an effect
// adds to how a packing falls): a physical signature read at some strength.
std::vector<std::vector<double>> bump_runs(World& w, const DiagnosisData& d, double size) {
  std::vector<std::vector<double>> runs;
  for (int q = 0; q < kSeeds; ++q) {
    std::vector<double> v = d.base.runs[2][size_t(q)];
    for (int j = 0; j < kObs; ++j) v[size_t(j)] += size * shape(0, j) + kChaos * w.unit(w.rng);
    runs.push_back(v);
  }
  return runs;
}

// The late slope (candidate 1) as a reading: `sm` times its shape added to each run.
std::vector<std::vector<double>> read_with_slope(std::vector<std::vector<double>> runs, double sm) {
  for (auto& v : runs)
    for (int j = 0; j < kObs; ++j) v[size_t(j)] += sm * 0.01 * shape(1, j);
  return runs;
}

// Candidate 1 made the late slope's reading of the base's runs at 1 and at 2.5 ... 10, and that reading done
// on the bump's runs at each of `bump_reads` (its strength and runs) too: DiagnosisData::Joint.
void read_the_slope_on_the_bump(DiagnosisData& d,
                                const std::vector<std::pair<double, std::vector<std::vector<double>>>>& bump_reads) {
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
RootResponseFits fit_a_root_response(double a, double s0, double truth, double first, double second, unsigned seed0) {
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

}  // namespace

TEST(Diagnosis, AResponseReadAtTwoStrengthsIsNotScaledFromOne) {
  // 0.06 sqrt(s / 9): its signature read at 9 alone scales the experiment's response at 4 (0.04) to 6. Read
  // at 4 as well, as a size on the pattern read at 9 (scalar_response), the strength is 4 again.
  const RootResponseFits f = fit_a_root_response(0.06, 9, 4, 9, 4, 1300);
  std::printf("strength 4 read from 9 alone: %.2f on average; from 9 and 4: %.2f, %d of 20 intervals holding 4\n",
              f.one, f.two, f.covered);
  EXPECT_GT(f.one, 5.0);
  EXPECT_NEAR(f.two, 4.0, 0.5);
  EXPECT_GE(f.covered, 15);
}

TEST(Diagnosis, AFitBeyondTheStrengthsReadIsRightOnceReadThere) {
  // 0.02 sqrt(s / 4), its signature read at 4 and the experiment made at 12: extended linearly beyond 4, the
  // response at 12 (sqrt 3 times the one at 4) is reached at 4 sqrt 3, about 7. Read at 12 too (cohesim
  // diagnose runs a signature again near a fit that lay beyond the strengths read), the strength is 12 again.
  const RootResponseFits f = fit_a_root_response(0.02, 4, 12, 4, 12, 1500);
  std::printf("strength 12 read from 4 alone: %.2f on average; from 4 and 12: %.2f, %d of 20 intervals holding 12\n",
              f.one, f.two, f.covered);
  EXPECT_LT(f.one, 9.0);
  EXPECT_NEAR(f.two, 12.0, 1.0);
  EXPECT_GE(f.covered, 15);
}

TEST(Diagnosis, AResponseThatSaturatesBoundsItsStrengthFromBelow) {
  // The early bump's size 0.03 min(s, 4) / 4: flat beyond 4 (rolling resistance once it holds the contacts
  // from rolling), read at 4, 6 and 8, the experiment made at 8. Every strength from about 4 up fits it alike:
  // the interval holds 8 and 0 lies outside it, the effect named. The packings' scatter of a flat response
  // is its size's (a packing pushing the fit onto the flat part moves it far and the prediction hardly at
  // all), and the interval reaches further up than down.
  const int trials = 20;
  int named = 0, covered = 0;
  for (unsigned seed = 1; seed <= unsigned(trials); ++seed) {
    World w(1900 + seed);
    auto amplitude = [](double s) { return 0.03 * std::min(s, 4.0) / 4.0; };
    std::vector<double> y = w.run(4300, -1, 0);
    for (int j = 0; j < kObs; ++j) y[size_t(j)] += amplitude(8) * shape(0, j) + kNoise * w.unit(w.rng);
    DiagnosisData d = w.data(y, {0, 1, 2});
    DiagnosisData::Candidate& c = d.candidates[0];
    auto runs_at = [&](double s) { return bump_runs(w, d, amplitude(s)); };
    c.strength = 4, c.runs = runs_at(4), c.max_strength = 20, c.scalar_response = true;
    for (double s : {6.0, 8.0}) c.more.push_back({s, runs_at(s)});
    const DiagnosisResult r = diagnose(d);
    const CandidateFit& f =
        *std::find_if(r.which.begin(), r.which.end(), [](const CandidateFit& x) { return x.effect == "effect0"; });
    if (std::getenv("DBG"))
      std::printf("seed %u: %s; effect0 %.2f [%.2f, %.2f] packing sd %.2f\n", seed, r.verdict.c_str(), f.strength,
                  f.low, f.high, f.packing_sd);
    named += r.verdict == "effect0";
    covered += f.low <= 8 && 8 <= f.high && f.low > 0;
  }
  std::printf("a response flat beyond 4, made at 8: named in %d of %d, the interval holding 8 and not 0 in %d\n", named,
              trials, covered);
  EXPECT_GE(named, 16);
  EXPECT_GE(covered, 16);
}

TEST(Diagnosis, ASignatureIsRunAgainOnlyWhereItsFitOrIntervalPassesTheStrengthsRead) {
  // Rolling resistance's default is 0.05 (a step of 0.0125): its signature read there alone.
  const EffectInfo info{"rolling_resistance", "", "", 0.05, false};
  DiagnosisData d;
  DiagnosisData::Candidate c;
  c.effect = "rolling_resistance", c.strength = 0.05;
  d.candidates.push_back(c);
  auto again = [&](double strength, double top, bool gap = true,
                   std::function<bool(const EffectInfo&, double)> runnable = nullptr) {
    DiagnosisResult r;
    r.gap = gap;
    CandidateFit f;
    f.effect = "rolling_resistance", f.strength = strength, f.low = 0.5 * strength, f.high = top;
    r.which.push_back(f);
    const std::vector<double> s = strengths_to_read_again(
        r, d, {&info}, runnable ? runnable : [](const EffectInfo&, double) { return true; });
    return s.empty() ? 0.0 : s[0];
  };
  EXPECT_NEAR(again(0.0328, 0.07), 0.075,
              1e-12);                            // the interval past 1.25 times the strongest read: at its top, rounded
  EXPECT_EQ(again(0.0328, 0.0533), 0.0);         // within 1.25 times it
  EXPECT_NEAR(again(0.09, 0.1), 0.0875, 1e-12);  // the fit past it: at the fit, rounded
  EXPECT_NEAR(again(0.4, 0.5), 0.25, 1e-12);     // held at the fit's range, 5 times the default
  EXPECT_EQ(again(0.09, 0.1, false), 0.0);       // no gap, nothing to fit
  // What the case cannot run is stepped down from, never to a strength read.
  EXPECT_NEAR(again(0.09, 0.1, true, [](const EffectInfo&, double s) { return s < 0.08; }), 0.075, 1e-12);
  EXPECT_EQ(again(0.0328, 0.07, true, [](const EffectInfo&, double s) { return s < 0.06; }), 0.0);
  d.candidates[0].more.push_back({0.075, {}});
  EXPECT_EQ(again(0.0328, 0.07), 0.0);  // read there already
}

TEST(Diagnosis, APairNamedIsRunOnTheRestOfThePackings) {
  // Release and rolling resistance are physical (the first two candidates), the time origin a reading; the
  // release's signature run on 2 of the base's 3 packings, rolling resistance's on 3.
  DiagnosisData d;
  for (const char* name : {"release", "rolling_resistance", "time_origin"}) {
    DiagnosisData::Candidate c;
    c.effect = name, c.runs.assign(3, {});
    d.candidates.push_back(c);
  }
  d.candidates[0].runs.resize(2);
  auto more = [&](const std::string& a, const std::string& b, bool explains = true, bool gap = true) {
    DiagnosisResult r;
    r.gap = gap;
    MixtureFit m;
    m.a = a, m.b = b, m.explains = explains;
    r.mixture = m;
    return physical_to_run_on_more_packings(r, d, 2, 3);
  };
  EXPECT_EQ(more("time_origin", "release"), (std::vector<bool>{true, false}));         // either way round
  EXPECT_EQ(more("release", "rolling_resistance"), (std::vector<bool>{true, false}));  // run on all 3 already
  EXPECT_TRUE(more("rolling_resistance", "time_origin").empty());    // so is the pair's only physical one
  EXPECT_TRUE(more("time_origin", "release", false).empty());        // a pair not named
  EXPECT_TRUE(more("time_origin", "release", true, false).empty());  // no gap
  EXPECT_TRUE(physical_to_run_on_more_packings(DiagnosisResult{}, d, 2, 3).empty());  // no pair
}

TEST(Diagnosis, TwoEffectsAtOnceAreNamedTogether) {
  // An experiment with the early bump and the late slope both at 5 (their ranges opened to 10): each alone
  // leaves the other's part of the gap; fitted together they close it, both strengths inside their intervals.
  // (The single-effect experiments of AttributesTheGapToTheEffectThatMadeIt are named alone: 60 of 60.)
  int gaps = 0, named = 0, covered = 0;
  double shrink = 0;
  const int trials = 20;
  for (unsigned seed = 1; seed <= unsigned(trials); ++seed) {
    World w(1500 + seed);
    std::vector<double> y = w.experiment(4300, 0, 5.0);
    for (int j = 0; j < kObs; ++j) y[size_t(j)] += 5.0 * 0.01 * shape(1, j);
    DiagnosisData d = w.data(y, {0, 1, 2});
    for (auto& c : d.candidates) c.max_strength = 10;
    const DiagnosisResult r = diagnose(d);
    gaps += r.gap;
    if (std::getenv("DBG")) {
      std::printf("seed %u: verdict %s gap %d |", seed, r.verdict.c_str(), int(r.gap));
      for (const auto& f : r.which)
        std::printf(" %s s=%.2f [%.2f,%.2f] p=%.3g aic=%.1f;", f.effect.c_str(), f.strength, f.low, f.high, f.p,
                    f.criterion);
      if (r.mixture)
        std::printf(" pair %s %.2f [%.2f,%.2f] %s %.2f [%.2f,%.2f] p=%.3g p_improvement=%.3g aic=%.1f",
                    r.mixture->a.c_str(), r.mixture->strength_a, r.mixture->low_a, r.mixture->high_a,
                    r.mixture->b.c_str(), r.mixture->strength_b, r.mixture->low_b, r.mixture->high_b, r.mixture->p,
                    r.mixture->p_improvement, r.mixture->criterion);
      std::printf("\n");
    }
    if (!r.mixture) continue;
    const MixtureFit& m = *r.mixture;
    const bool pair = (m.a == "effect0" && m.b == "effect1") || (m.a == "effect1" && m.b == "effect0");
    const bool right = pair && r.verdict == m.a + " + " + m.b;
    named += right;
    covered += pair && m.low_a <= 5 && 5 <= m.high_a && m.low_b <= 5 && 5 <= m.high_b;
    if (right) shrink += m.gap_reduction;  // the scoreboard's: the named pair's
  }
  shrink /= std::max(1, named);
  std::printf(
      "two effects at 5: %d gaps found of %d, the pair named in %d, both strengths covered in %d, the named pair's "
      "mean gap reduction %.2f\n",
      gaps, trials, named, covered, shrink);
  EXPECT_GE(named, 16);
  EXPECT_GE(covered, 13);  // 90% intervals, both: 16 of 20 expected
  EXPECT_GT(shrink, 0.7);
}

TEST(Diagnosis, TwoEffectsThatActTogetherAreFittedWithTheirCrossTerm) {
  // The early bump (physical) and the late slope (a reading of it) at 5 each, and what the two do together
  // that neither does alone: 0.002 s_bump s_slope sin(6t) (a time origin read on a released blob shifts each
  // depth by the release speed times the shift too). Their responses added, the pair is fitted off its
  // truth; read together (DiagnosisData::Joint: the slope read on the bump's runs at 1 and 5), the cross term
  // is fitted too and both strengths are covered.
  const int trials = 20;
  int named[2] = {0, 0}, covered[2] = {0, 0};
  for (unsigned seed = 1; seed <= unsigned(trials); ++seed) {
    World w(1700 + seed);
    auto cross = [](double sp, double sm, int j) { return 0.002 * sp * sm * shape(3, j); };
    std::vector<double> y = w.experiment(4300, 0, 5.0);
    for (int j = 0; j < kObs; ++j) y[size_t(j)] += 5.0 * 0.01 * shape(1, j) + cross(5, 5, j);
    DiagnosisData d = w.data(y, {0, 1, 2});
    for (auto& c : d.candidates) c.max_strength = 10;
    DiagnosisData::Candidate &bump = d.candidates[0], &slope = d.candidates[1];
    auto with = [&](const std::vector<std::vector<double>>& runs, double sp, double sm, bool chaos) {
      std::vector<std::vector<double>> out = runs;
      for (auto& v : out)
        for (int j = 0; j < kObs; ++j)
          v[size_t(j)] += sm * 0.01 * shape(1, j) + cross(sp, sm, j) + (chaos ? kChaos * w.unit(w.rng) : 0.0);
      return out;
    };
    const std::vector<std::vector<double>> paired(d.base.runs[2].begin(), d.base.runs[2].end());
    std::vector<std::vector<double>> bump5 = paired;
    for (auto& v : bump5)
      for (int j = 0; j < kObs; ++j) v[size_t(j)] += 5 * 0.01 * shape(0, j) + kChaos * w.unit(w.rng);
    bump.more.push_back({5.0, bump5});
    slope.runs = with(paired, 0, 1, false);  // a reading: the base's runs read again
    for (double sm : {2.5, 5.0, 7.5, 10.0}) slope.more.push_back({sm, with(paired, 0, sm, false)});
    for (int joint = 0; joint < 2; ++joint) {
      if (joint)
        for (const auto& [sp, runs] : {std::pair{1.0, &bump.runs}, std::pair{5.0, &bump5}}) {
          DiagnosisData::Joint j{0, 1, sp, {{1.0, with(*runs, sp, 1, false)}}};
          for (const auto& level : slope.more)
            j.levels.push_back({level.strength, with(*runs, sp, level.strength, false)});
          d.joints.push_back(j);
        }
      const DiagnosisResult r = diagnose(d);
      if (!r.mixture) continue;
      const MixtureFit& m = *r.mixture;
      const bool pair = (m.a == "effect0" && m.b == "effect1") || (m.a == "effect1" && m.b == "effect0");
      named[joint] += pair && r.verdict == m.a + " + " + m.b;
      covered[joint] += pair && m.low_a <= 5 && 5 <= m.high_a && m.low_b <= 5 && 5 <= m.high_b;
      EXPECT_EQ(m.joint, bool(joint));
    }
  }
  std::printf(
      "two effects acting together at 5: added, the pair named in %d and both covered in %d of %d; with the cross term "
      "read, %d and %d\n",
      named[0], covered[0], trials, named[1], covered[1]);
  EXPECT_GE(named[1], 16);
  EXPECT_GE(covered[1], 13);  // 90% intervals, both: 16 of 20 expected
  EXPECT_LE(covered[0], covered[1] - 5);
}

namespace {

// An experiment with the early bump and the late slope both at `truth`, diagnosed with three candidates on
// ranges of ±`range`; and whether its verdict names those two together.
DiagnosisResult bump_and_slope(unsigned world, double truth, double range) {
  World w(world);
  std::vector<double> y = w.experiment(4300, 0, truth);
  for (int j = 0; j < kObs; ++j) y[size_t(j)] += truth * 0.01 * shape(1, j);
  DiagnosisData d = w.data(y, {0, 1, 2});
  for (auto& c : d.candidates) c.min_strength = -range, c.max_strength = range;
  return diagnose(d);
}

bool names_bump_and_slope(const DiagnosisResult& r) {
  if (!r.mixture) return false;
  const MixtureFit& m = *r.mixture;
  return ((m.a == "effect0" && m.b == "effect1") || (m.a == "effect1" && m.b == "effect0")) &&
         r.verdict == m.a + " + " + m.b;
}

}  // namespace

TEST(Diagnosis, APairsNarrowPosteriorsAreNotTheirStrengthGrids) {
  // ANarrowPosteriorsStrengthAndIntervalAreNotTheStrengthGrids for a pair: the early bump and the late slope
  // at 6.25 each on ranges of ±300, whose tables step 2.5 (6.25 halfway between two points) and whose
  // marginals are read on every other point (5), while the data fix each strength to about 1. Read on those
  // points alone (the build before) each mode landed on a table point, the strengths' RMS error 1.33, and
  // each interval spanned two marginal steps, 9.3 wide, holding the truth in 31 of 31 named. Read again
  // finer: RMS error 0.86, 3.5 wide, both holding it in 28 of 32 (90% intervals, both: 0.81 expected).
  const double truth = 6.25, range = 300;
  const int trials = 40;
  int named = 0, holds = 0;
  double err2 = 0, width = 0;
  for (unsigned seed = 1; seed <= unsigned(trials); ++seed) {
    const DiagnosisResult r = bump_and_slope(32000 + seed, truth, range);
    if (!names_bump_and_slope(r)) continue;
    const MixtureFit& m = *r.mixture;
    ++named;
    holds += m.low_a <= truth && truth <= m.high_a && m.low_b <= truth && truth <= m.high_b;
    err2 += (std::pow(m.strength_a - truth, 2) + std::pow(m.strength_b - truth, 2)) / 2;
    width += (m.high_a - m.low_a + m.high_b - m.low_b) / 2;
  }
  ASSERT_GT(named, 0);
  std::printf(
      "a pair's narrow posteriors on coarse grids: named in %d of %d, both intervals holding the truth in %d, %.2f "
      "wide on average; the strengths' RMS error %.2f\n",
      named, trials, holds, width / named, std::sqrt(err2 / named));
  EXPECT_GE(named, 26);
  EXPECT_GE(holds, 0.7 * named);
  EXPECT_LT(std::sqrt(err2 / named), 1.1);
  EXPECT_LT(width / named, 5.0);
}

TEST(Diagnosis, APairsPackingSdIsNotItsTablesStep) {
  // The same pair on ranges of ±500, its tables stepping 4.2, at 6.25 each while the data fix each to about
  // 1. The pair's packing sd is the RMS of its modes in pseudo-experiments (the base's seeds read as
  // experiments): found on the tables alone they land on 0 or a step off, and it came out 0.08 (the build
  // before). Polished below the step it is 0.71, against the named strengths' RMS error of 1.10 (which holds
  // the error of finding a pair's mode on such tables too).
  const double truth = 6.25, range = 500;
  const int trials = 30;
  int named = 0;
  double err2 = 0, packing = 0;
  for (unsigned seed = 1; seed <= unsigned(trials); ++seed) {
    const DiagnosisResult r = bump_and_slope(34000 + seed, truth, range);
    if (!names_bump_and_slope(r)) continue;
    const MixtureFit& m = *r.mixture;
    ++named;
    err2 += (std::pow(m.strength_a - truth, 2) + std::pow(m.strength_b - truth, 2)) / 2;
    packing += (m.packing_sd_a + m.packing_sd_b) / 2;
  }
  ASSERT_GE(named, trials / 2);
  std::printf("a pair on tables stepping 4.2: named in %d of %d; the strengths' RMS error %.2f, packing sd %.2f\n",
              named, trials, std::sqrt(err2 / named), packing / named);
  EXPECT_GT(packing / named / std::sqrt(err2 / named), 0.5);
  EXPECT_LT(packing / named / std::sqrt(err2 / named), 1.3);
}

TEST(Diagnosis, AnEffectWithNoResponseIsRankedNotRefused) {
  // A physical candidate whose runs are the base's own (a wall friction the blob never reaches), read at one
  // strength and at two: the diagnosis goes on, names the effect that made the gap, and says the silent one
  // can never be detected.
  World w(1700);
  DiagnosisData d = w.data(w.experiment(4300, 0, 4.0), {0, 1});
  DiagnosisData::Candidate silent;
  silent.effect = "silent", silent.strength = 1, silent.grid_index = 2, silent.max_strength = 6,
  silent.scalar_response = true;
  silent.runs = d.base.runs[2];
  d.candidates.push_back(silent);
  for (int levels : {1, 2}) {
    if (levels == 2) d.candidates.back().more.push_back({0.5, d.base.runs[2]});
    const DiagnosisResult r = diagnose(d);
    EXPECT_EQ(r.verdict, "effect0") << levels;
    for (const auto& f : r.which)
      if (f.effect == "silent") {
        EXPECT_FALSE(f.explains);
        EXPECT_FALSE(std::isfinite(f.detectable)) << f.detectable;
      }
  }
}

TEST(Diagnosis, ANarrowPosteriorsStrengthAndIntervalAreNotTheStrengthGrids) {
  // A strength range wide against what the data resolve: the early bump over ±1000, its grid stepping 8.3,
  // while ten observables fix its strength to about 0.6. Experiments at 4, halfway between the grid points 0
  // and 8.3: read on the grid alone, the mode lands on one of them, 4 off, and the interval spans about a
  // step each side of it. Read again finer around the mode, the strength's error is its scatter and the 90%
  // interval about ±1.645 of it (plus the packing floor), holding 4 in about nine experiments of ten.
  int holds = 0;
  double err2 = 0, width = 0;
  const int trials = 20;
  for (unsigned seed = 1; seed <= unsigned(trials); ++seed) {
    World w(31000 + seed);
    DiagnosisData d = w.data(w.experiment(4300, 0, 4), {0, 1});
    d.candidates[0].min_strength = -1000, d.candidates[0].max_strength = 1000;
    const DiagnosisResult r = diagnose(d);
    const CandidateFit& f =
        *std::find_if(r.which.begin(), r.which.end(), [](const CandidateFit& c) { return c.effect == "effect0"; });
    holds += f.low <= 4 && 4 <= f.high;
    err2 += std::pow(f.strength - 4, 2) / trials, width += (f.high - f.low) / trials;
  }
  std::printf(
      "a narrow posterior on a coarse grid (steps 8.3): the interval holds 4 in %d of %d, %.2f wide on average; the "
      "strength's RMS error %.2f\n",
      holds, trials, width, std::sqrt(err2));
  EXPECT_GE(holds, 15);
  EXPECT_LT(std::sqrt(err2), 1.0);
  EXPECT_LT(width, 4.0);
}

TEST(Diagnosis, ANarrowPosteriorsPackingSdIsNotItsStrengthGrids) {
  // Null experiments on the same coarse grid (the early bump over ±1000 or 0 to 1000, steps of 8.3, its
  // strength fixed to about 0.6): the packing sd is the RMS of the strength fitted in pseudo-experiments, and
  // on the grid alone those land on 0 or a step off, which makes it 0 or several times too large (here 0.000;
  // the benchmark's release had 0 in 14 of 16 diagnoses). Found below the step, it matches the RMS of the
  // two-sided strength over the experiments, on a two-sided range and on a one-sided one (mirrored below 0
  // for it).
  const int trials = 40;
  double sum2 = 0, two_sided = 0, one_sided = 0;
  for (unsigned seed = 1; seed <= unsigned(trials); ++seed) {
    for (double bottom : {-1000.0, 0.0}) {
      World w(33000 + seed);
      DiagnosisData d = w.data(w.experiment(4300, -1, 0), {0, 1});
      d.candidates[0].min_strength = bottom, d.candidates[0].max_strength = 1000;
      const DiagnosisResult r = diagnose(d);
      const CandidateFit& f =
          *std::find_if(r.which.begin(), r.which.end(), [](const CandidateFit& c) { return c.effect == "effect0"; });
      if (bottom < 0)
        sum2 += f.strength * f.strength / trials, two_sided += f.packing_sd / trials;
      else
        one_sided += f.packing_sd / trials;
    }
  }
  const double rms = std::sqrt(sum2);
  std::printf(
      "a null on a coarse grid (steps 8.3): the strength's RMS %.3f; packing sd %.3f two-sided, %.3f one-sided\n", rms,
      two_sided, one_sided);
  EXPECT_NEAR(two_sided / rms, 1.0, 0.3);
  EXPECT_NEAR(one_sided / rms, 1.0, 0.3);
}

TEST(Diagnosis, APairsIntervalHoldsEachPackingsOwnResponse) {
  // AStrongEffectsIntervalHoldsEachPackingsOwnResponse for a pair read together: the early bump (physical)
  // at 5 with each packing's own factor (1 + 0.3 z) on it, in the signature's runs and in the experiment alike,
  // and the late slope (a reading of it) at 5. The bump's strength then scatters by about 5 x 0.3 over
  // experiments, more than twice its scatter under no effect. Floored at that alone, both intervals held the
  // truth in 23 of the 36 named; with their floors measured where the two were read together too (each seed's
  // run with both read as an experiment), in 30 (90% intervals, both: 29 expected).
  const int trials = 40;
  int named = 0, holds = 0;
  double at_strength = 0, null_sd = 0;
  for (unsigned seed = 1; seed <= unsigned(trials); ++seed) {
    World w(41000 + seed);
    auto packing_response = [&] { return 0.01 * (1 + 0.3 * w.unit(w.rng)); };
    std::vector<double> y = w.run(4300, -1, 0);
    const double mine = packing_response();
    for (int j = 0; j < kObs; ++j)
      y[size_t(j)] += 5 * mine * shape(0, j) + 5 * 0.01 * shape(1, j) + kNoise * w.unit(w.rng);
    DiagnosisData d = w.data(y, {0, 1, 2});
    for (auto& c : d.candidates) c.max_strength = 10;
    DiagnosisData::Candidate& bump = d.candidates[0];
    const std::vector<std::vector<double>> paired(d.base.runs[2].begin(), d.base.runs[2].end());
    std::vector<std::vector<double>> bump5 = paired;
    for (size_t q = 0; q < paired.size(); ++q) {
      const double theirs = packing_response();
      for (int j = 0; j < kObs; ++j) {
        bump.runs[q][size_t(j)] = paired[q][size_t(j)] + theirs * shape(0, j) + kChaos * w.unit(w.rng);
        bump5[q][size_t(j)] = paired[q][size_t(j)] + 5 * theirs * shape(0, j) + kChaos * w.unit(w.rng);
      }
    }
    bump.more.push_back({5.0, bump5});
    read_the_slope_on_the_bump(d, {{1.0, bump.runs}, {5.0, bump5}});
    const DiagnosisResult r = diagnose(d);
    if (!r.mixture) continue;
    const MixtureFit& m = *r.mixture;
    if (!(m.a == "effect0" && m.b == "effect1") && !(m.a == "effect1" && m.b == "effect0")) continue;
    ++named;
    EXPECT_GE(m.interval_sd_a, m.packing_sd_a);
    EXPECT_GE(m.interval_sd_b, m.packing_sd_b);
    holds += m.low_a <= 5 && 5 <= m.high_a && m.low_b <= 5 && 5 <= m.high_b;
    const bool bump_is_a = m.a == "effect0";
    at_strength += (bump_is_a ? m.interval_sd_a : m.interval_sd_b) / trials,
        null_sd += (bump_is_a ? m.packing_sd_a : m.packing_sd_b) / trials;
  }
  std::printf(
      "a pair, each packing its own response: named in %d of %d, both intervals holding 5 in %d; the bump's packing sd "
      "at the strengths "
      "read %.2f, under no effect %.2f\n",
      named, trials, holds, at_strength, null_sd);
  EXPECT_GE(named, 32);
  EXPECT_GE(holds, 0.75 * named);
  EXPECT_GT(at_strength, 1.5 * null_sd);
}

TEST(Diagnosis, APairReadTogetherOnOneSeedKeepsItsFloorUnderNoEffect) {
  // The two read together on the first seed's runs alone: no seed can be left out of that reading, so the
  // floor is the scatter under no effect, and the pair is fitted as before.
  int named = 0;
  for (unsigned seed = 1; seed <= 5; ++seed) {
    World w(42000 + seed);
    std::vector<double> y = w.experiment(4300, 0, 5.0);
    for (int j = 0; j < kObs; ++j) y[size_t(j)] += 5.0 * 0.01 * shape(1, j);
    DiagnosisData d = w.data(y, {0, 1, 2});
    for (auto& c : d.candidates) c.max_strength = 10;
    read_the_slope_on_the_bump(d, {{1.0, {d.candidates[0].runs[0]}}});
    const DiagnosisResult r = diagnose(d);
    if (!r.mixture || !r.mixture->joint) continue;
    ++named;
    EXPECT_EQ(r.mixture->interval_sd_a, r.mixture->packing_sd_a);
    EXPECT_EQ(r.mixture->interval_sd_b, r.mixture->packing_sd_b);
  }
  EXPECT_GE(named, 3);
}
