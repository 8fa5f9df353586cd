// The diagnosis statistics of one candidate at a time, on a world whose answers are known
// (diagnosis_world.hpp): an experiment made with one of the candidates is attributed to it with its strength
// inside the interval and the gap closed; a null experiment has no significant gap; one made with an effect
// outside the candidates is unexplained; two parallel signatures are flagged as alike.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <map>
#include <random>

#include "app/diagnosis_world.hpp"
#include "app/study/diagnosis.hpp"
#include "app/study/diagnosis_power.hpp"
#include "app/study/read_again.hpp"
#include "engine/errors.hpp"

using namespace cohesim::app;
using namespace cohesim::test::diagnosis_world;
using cohesim::EffectInfo;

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
      null_world.read_strength =
          6;  // the signatures read at the end of the fit's range, beyond the detectable strengths
      const DiagnosisResult null_r = diagnose(null_world.data(null_world.experiment(4300, -1, 0), {0, 1, 2}));
      const auto it = std::find_if(null_r.which.begin(), null_r.which.end(),
                                   [&](const CandidateFit& f) { return f.effect == "effect" + std::to_string(truth); });
      ASSERT_NE(it, null_r.which.end());
      ASSERT_TRUE(std::isfinite(it->detectable) && it->detectable > 0) << it->detectable;
      detectable[truth] += it->detectable / trials;
      for (double times : {0.5, 1.0, 2.0}) {
        World w(world);  // the same draws: the experiment's strength only scales its signature
        w.read_strength = 6;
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

TEST(Diagnosis, ADetectableStrengthCountsTheCandidatesThatCompeteForTheGap) {
  // A later bump (effect 5) nearly copies the early one: an experiment made with the early bump is also fitted
  // well by it, and is named only where the early bump's fit beats it. The early bump's detectable strength must
  // then be larger than without the look-alike among the candidates (or never, where no strength in the range
  // wins four times in five), and an experiment made at it still named four times in five.
  const int trials = 60;
  double alone = 0, beside = 0;
  int named = 0, named_half = 0, finite = 0;
  for (unsigned seed = 1; seed <= unsigned(trials); ++seed) {
    const unsigned world = 9000 + seed * 7;
    auto detectable_of = [&](std::vector<int> candidates) {
      World w(world);
      w.read_strength = 6;
      const DiagnosisResult r = diagnose(w.data(w.experiment(4300, -1, 0), candidates));
      for (const auto& f : r.which)
        if (f.effect == "effect0") return f.detectable;
      return 0.0;
    };
    const double d0 = detectable_of({0, 1, 2}), d5 = detectable_of({0, 1, 2, 5});
    ASSERT_TRUE(std::isfinite(d0) && d0 > 0) << d0;
    if (!std::isfinite(d5)) continue;
    ++finite, alone += d0, beside += d5;
    for (double times : {0.5, 1.0}) {
      World w(world);
      w.read_strength = 6;
      DiagnosisData d = w.data(w.experiment(4300, 0, times * d5), {0, 1, 2, 5});
      for (auto& c : d.candidates) c.max_strength = 20;
      const bool right = diagnose(d).verdict == "effect0";
      (times == 1.0 ? named : named_half) += right;
    }
  }
  std::printf(
      "early bump detectable beside a later bump in %d of %d worlds: from %.2f on average there, %.2f without it; "
      "named at it %d, at half of it %d\n",
      finite, trials, beside / finite, alone / finite, named, named_half);
  ASSERT_GE(finite, trials / 2);
  // (The fourth candidate's Bonferroni share alone raises it by 3%: z_c from 2.94 to 3.02.)
  EXPECT_GT(beside, 1.1 * alone);
  // 0.8 of the worlds, within the binomial band the lone candidates' test allows.
  EXPECT_GE(named, int(0.62 * finite));
  EXPECT_LE(named, int(0.95 * finite));
  EXPECT_LE(named_half, int(0.35 * finite));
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
    World null_one(world), null_four(world);
    null_one.read_strength = null_four.read_strength =
        6;  // the signatures read at the end of the fit's range, beyond the detectable strengths
    const double detectable_one = bump(diagnose(null_one.data(null_one.experiment(4300, -1, 0), {0, 1, 2}))).detectable;
    const DiagnosisResult quiet = diagnose(of_four(null_four.data(averaged(null_four, -1, 0), {0, 1, 2})));
    quiet_four += quiet.verdict == "no significant gap";
    const double s = bump(quiet).detectable;
    ratio += s / detectable_one / trials;
    World one(world + 1), four(world + 1);
    one.read_strength = four.read_strength = 6;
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

TEST(Diagnosis, ANullExperimentBetweenGridPointsNamesNoEffect) {
  // A k response whose shape changes with k (the rise's time constant 0.07 s at k = 3000, 0.15 at 4000, 0.23
  // at 5000) is not linear between the grid points, and a null experiment at an off-grid k leaves a systematic
  // residual there that no seed scatter carries. 100 nulls at k drawn uniformly over the grid, never on a grid
  // point: at alpha = 0.01 about 1 names an effect by chance, and the interpolation's own error must keep the
  // rest quiet (at most 3).
  int named = 0, quiet = 0;
  std::mt19937_64 draw(4242);
  std::uniform_real_distribution<double> k_of(2000, 6000);
  for (unsigned seed = 1; seed <= 100; ++seed) {
    World w(9100 + seed);
    w.tau_at = [](double k) { return 0.15 + 0.12 * std::tanh((k - 4000) / 1000); };
    w.scatter_at = [](double) { return 0.25; };  // a clip's precise readings: 1 mm/s of scatter, 0.5 of noise
    w.noise = 0.0005;
    double k = k_of(draw);
    while (std::abs(k - 1000 * std::round(k / 1000)) < 20) k = k_of(draw);
    const DiagnosisResult r = diagnose(w.data(w.experiment(k, -1, 0), {0, 1, 2}));
    quiet += r.verdict == "no significant gap";
    named += r.verdict != "no significant gap" && r.verdict != "unexplained";
    if (r.verdict != "no significant gap")
      std::printf("  k %.0f: %s (p %.2g, fit k %.0f)\n", k, r.verdict.c_str(), r.p, r.k);
  }
  std::printf("100 nulls between grid points of a curved k response: %d no significant gap, %d named an effect\n",
              quiet, named);
  EXPECT_LE(named, 3);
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
  // residuals far smaller; read each under its own variances, its chi-square can be the larger, and the effect
  // would be said not to shrink the gap it closes. Read in the same units, it shrinks it in every trial.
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
  // sets an end beyond 1 it is mode ± its reach there to the last digit, not the last point of a grid ten times the
  // fit's (0.005 here) within it. An end a hair short of its reach left a truth on that reach outside (a
  // camera scale of -0.04 against -0.04000000000000001).
  int ends = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    World w(35000 + seed);
    const DiagnosisResult r = diagnose(w.data(w.experiment(4300, 0, 3), {0, 1, 2}));
    const CandidateFit& f =
        *std::find_if(r.which.begin(), r.which.end(), [](const CandidateFit& c) { return c.effect == "effect0"; });
    ASSERT_FALSE(f.reach_at.empty());
    // Held beyond the strongest read (1), never below the reach under no effect (the table's first, at 0).
    ASSERT_EQ(f.reach_at.front().first, 0.0);
    const double reach = std::max(f.reach_at.front().second, f.reach_at.back().second);
    EXPECT_GE(reach, 1.645 * f.sd_at.back().second - 1e-12);  // Student's t of the sd, above the normal's 1.645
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

TEST(DiagnosisPower, TheShareOfARealisticRangeAtOrBeyondTheDetectableStrength) {
  using cohesim::app::detectable_share;
  // One-sided [0.5, 1]: everything from 0.5 on, half from 0.75, none beyond 1 or when never detectable.
  EXPECT_DOUBLE_EQ(detectable_share(0.3, 0.5, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(detectable_share(0.75, 0.5, 1.0), 0.5);
  EXPECT_DOUBLE_EQ(detectable_share(1.2, 0.5, 1.0), 0.0);
  EXPECT_DOUBLE_EQ(detectable_share(std::numeric_limits<double>::infinity(), 0.5, 1.0), 0.0);
  // Two-sided [-0.02, 0.02]: |s| >= 0.01 is half of it; asymmetric [-0.01, 0.03] at 0.02: a quarter.
  EXPECT_DOUBLE_EQ(detectable_share(0.01, -0.02, 0.02), 0.5);
  EXPECT_DOUBLE_EQ(detectable_share(0.02, -0.01, 0.03), 0.25);
  EXPECT_DOUBLE_EQ(detectable_share(0.005, -0.01, 0.03), 1.0 - 0.01 / 0.04);
  EXPECT_DOUBLE_EQ(detectable_share(0.1, 0.0, 0.0), 0.0);  // no range
}

TEST(DiagnosisPower, AStrengthBeyondTheRangeTheFitSpansIsNeverDetectable) {
  // A mode beyond the candidate's range would be pinned at its end, and a pinned fit is never named: with the
  // range cut to half the detectable strength, that strength is infinite ("never"); the others' stay as they were.
  // Nor is a strength beyond the strongest the signature was read at claimed: the same world with its signatures
  // read at 1, below every detectable strength (2-4), detects none.
  World low(3007);
  const DiagnosisResult read_low = diagnose(low.data(low.experiment(4300, -1, 0), {0, 1, 2}));
  for (const auto& f : read_low.which) EXPECT_TRUE(std::isinf(f.detectable)) << f.effect << " " << f.detectable;
  World w(3007);
  w.read_strength = 6;
  DiagnosisData d = w.data(w.experiment(4300, -1, 0), {0, 1, 2});
  auto detectable_of = [](const DiagnosisResult& r, const std::string& effect) {
    return std::find_if(r.which.begin(), r.which.end(), [&](const CandidateFit& f) { return f.effect == effect; })
        ->detectable;
  };
  const DiagnosisResult wide = diagnose(d);
  const double s0 = detectable_of(wide, "effect0");
  ASSERT_TRUE(std::isfinite(s0) && s0 > 0) << s0;
  for (auto& c : d.candidates)
    if (c.effect == "effect0") c.max_strength = 0.5 * s0;
  const DiagnosisResult narrow = diagnose(d);
  EXPECT_TRUE(std::isinf(detectable_of(narrow, "effect0")));
  EXPECT_DOUBLE_EQ(detectable_of(narrow, "effect1"), detectable_of(wide, "effect1"));
}
