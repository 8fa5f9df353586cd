// A physical signature read at more strengths than its default, and run again where its fit lies beyond them
// (app/study/read_again.hpp), on the world of diagnosis_world.hpp.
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
#include "app/study/read_again.hpp"
#include "engine/errors.hpp"

using namespace cohesim::app;
using namespace cohesim::test::diagnosis_world;
using cohesim::EffectInfo;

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

namespace {
// Rolling resistance's signature read at its default alone, 0.05 (a step of 0.0125), and a case that runs anything.
const EffectInfo kRollingResistance{"rolling_resistance", "", "", 0.05, false};
DiagnosisData rolling_resistance_read_at_default() {
  DiagnosisData d;
  DiagnosisData::Candidate c;
  c.effect = "rolling_resistance", c.strength = 0.05;
  d.candidates.push_back(c);
  return d;
}
bool any_runnable(const EffectInfo&, double) { return true; }
}  // namespace

TEST(Diagnosis, ASignatureIsRunAgainOnlyWhereItsFitLiesOutsideTheStrengthsRead) {
  DiagnosisData d = rolling_resistance_read_at_default();
  auto again = [&](double strength, double top, bool gap = true,
                   std::function<bool(const EffectInfo&, double)> runnable = nullptr) {
    DiagnosisResult r;
    r.gap = gap;
    CandidateFit f;
    f.effect = "rolling_resistance", f.strength = strength, f.low = 0.5 * strength, f.high = top;
    r.which.push_back(f);
    const std::vector<double> s =
        strengths_to_read_again(r, d, {&kRollingResistance}, runnable ? runnable : any_runnable);
    return s.empty() ? 0.0 : s[0];
  };
  EXPECT_NEAR(again(0.0328, 0.07), 0.075,
              1e-12);                            // the interval past 1.25 times the strongest read: at its top, rounded
  EXPECT_EQ(again(0.0328, 0.0533), 0.0);         // within 1.25 times it
  EXPECT_NEAR(again(0.09, 0.1), 0.0875, 1e-12);  // the fit past it: at the fit, rounded
  EXPECT_NEAR(again(0.4, 0.5), 0.25, 1e-12);     // held at the fit's range, 5 times the default
  EXPECT_EQ(again(0.09, 0.1, false), 0.0);       // no gap, nothing to fit
  EXPECT_NEAR(again(0.02, 0.03), 0.025, 1e-12);  // below half the weakest read: at the fit, rounded
  EXPECT_NEAR(again(0.004, 0.01), 0.0125, 1e-12);  // there at least one step
  // What the case cannot run is stepped down from, never to a strength read.
  EXPECT_NEAR(again(0.09, 0.1, true, [](const EffectInfo&, double s) { return s < 0.08; }), 0.075, 1e-12);
  EXPECT_EQ(again(0.0328, 0.07, true, [](const EffectInfo&, double s) { return s < 0.06; }), 0.0);
  d.candidates[0].more.push_back({0.075, {}});
  EXPECT_EQ(again(0.0328, 0.07), 0.0);  // read there already
}

TEST(Diagnosis, ASignatureIsReadAgainWhereItsDetectableStrengthLiesBelowTheStrengthsRead) {
  // A detectable strength below the strength read is claimed from the response scaled down linearly: the
  // signature is read there, rounded to the step, gap or none.
  DiagnosisData d = rolling_resistance_read_at_default();
  auto again = [&](double detectable, std::function<bool(const EffectInfo&, double)> runnable = nullptr) {
    DiagnosisResult r;
    r.gap = false;
    CandidateFit f;
    f.effect = "rolling_resistance", f.detectable = detectable;
    r.which.push_back(f);
    const std::vector<double> s =
        strengths_to_read_for_power(r, d, {&kRollingResistance}, runnable ? runnable : any_runnable);
    return s.empty() ? 0.0 : s[0];
  };
  EXPECT_NEAR(again(0.02), 0.025, 1e-12);    // at the detectable strength, rounded
  EXPECT_NEAR(again(0.04), 0.0375, 1e-12);   // rounded down
  EXPECT_NEAR(again(0.004), 0.0125, 1e-12);  // at least one step
  EXPECT_EQ(again(0.048), 0.0);              // rounds to the strength read
  EXPECT_EQ(again(0.08), 0.0);               // beyond it: the strongest read caps the claim instead
  EXPECT_EQ(again(std::numeric_limits<double>::infinity()), 0.0);  // never detectable: nothing to check
  EXPECT_EQ(again(0.02, [](const EffectInfo&, double s) { return s > 0.03; }), 0.0);  // not runnable there
  d.candidates[0].more.push_back({0.025, {}});
  EXPECT_EQ(again(0.02), 0.0);               // read there already
  EXPECT_NEAR(again(0.004), 0.0125, 1e-12);  // and below that too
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
