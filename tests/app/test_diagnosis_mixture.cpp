// Two effects at once (MixtureFit): named together, fitted with their cross term, their intervals and packing
// sds not their tables' steps, on the world of diagnosis_world.hpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <random>

#include "app/diagnosis_world.hpp"
#include "app/study/diagnosis.hpp"
#include "app/study/read_again.hpp"
#include "engine/errors.hpp"

using namespace cohesim::app;
using namespace cohesim::test::diagnosis_world;
using cohesim::EffectInfo;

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
  // experiments): found on the tables alone they land on 0 or a step off, far below the strengths' real
  // scatter. Polished below the step it lies between half and 1.3 times the named strengths' RMS error (which holds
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
