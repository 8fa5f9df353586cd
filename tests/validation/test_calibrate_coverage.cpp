// A validation, not in the test suite (about 2 minutes on 2 cores): `cohesim calibrate` on the tiny liquid
// case recovers the k of five synthetic experiments made at known k with packings the calibration does not
// use (seeds 101-105), read as Table 3 is, with noise; the 90% intervals cover the truth in at least 4 of 5,
// and they are not wider than the data justify.
//   build/tests/validation_tests
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "app/cli_helpers.hpp"
#include "app/synthetic_table.hpp"
#include "engine/file_util.hpp"
#include "fixtures/tiny_liquid.hpp"

namespace fs = std::filesystem;
using cohesim::test::read_json;
using cohesim::test::run_cli;
using cohesim::test::Scratch;
using cohesim::test::synthetic_table;

TEST(Calibrate, RecoversTheKOfSyntheticExperiments) {
  Scratch s("calibrate-recover");
  const std::string c = s.write("tiny.toml", cohesim::test::kTinyLiquidToml);
  const std::string cache = (s.dir / "cache").string();
  const std::vector<double> truths = {2600, 2900, 3200, 3500, 3800};
  int covered = 0;
  double width = 0, error = 0;
  for (size_t i = 0; i < truths.size(); ++i) {
    // The experiment: a run at the true k from a packing the calibration never uses (seed 101...).
    const fs::path truth = s.dir / ("truth" + std::to_string(i));
    char k[32];
    std::snprintf(k, sizeof k, "%g", truths[i]);
    ASSERT_EQ(run_cli("run " + c + " --set cohesion.k=" + k + " --set run.seed=" + std::to_string(101 + i) +
                      " --set run.duration=0.3 --quiet --out " + truth.string())
                  .status,
              0);
    const std::string table =
        s.write("table" + std::to_string(i) + ".csv", synthetic_table(truth, 0.3, 0.002, unsigned(i)));
    const fs::path out = s.dir / ("cal" + std::to_string(i));
    const auto r = run_cli("calibrate " + c + " --against " + table +
                           " --k 2000:4500:500 --seeds 3 --noise 0.002 --cache " + cache + " --out " + out.string());
    ASSERT_EQ(r.status, 0) << r.output;
    // The first calibration computes the 18 runs; the others find all of them in the cache.
    EXPECT_NE(r.output.find(i == 0 ? "18 members, 0 cached, 0 resumed, 18 computed"
                                   : "18 members, 18 cached, 0 resumed, 0 computed"),
              std::string::npos)
        << r.output;
    const auto j = read_json(out / "calibration.json");
    const double lo = j["k_interval"][0], hi = j["k_interval"][1], best = j["k_best"];
    std::printf("truth %.0f: k = %.0f [%.0f, %.0f], correlation %.0f\n", truths[i], best, lo, hi,
                j["correlation"]["k_best"].get<double>());
    covered += lo <= truths[i] && truths[i] <= hi;
    width += (hi - lo) / double(truths.size());
    error += std::abs(best - truths[i]) / double(truths.size());
    EXPECT_EQ(j["runs"].size(), 18u);
    EXPECT_TRUE(fs::is_regular_file(out / "misfit.png") && fs::is_regular_file(out / "curves.png"));
  }
  std::printf("%d of %zu intervals cover the truth; mean width %.0f, mean |error| %.0f J/m^3\n", covered, truths.size(),
              width, error);
  EXPECT_GE(covered, 4);
  // Not wider than the data justify: the intervals are a fraction of the grid, and not many times the errors.
  EXPECT_LT(width, 1200.0);
  EXPECT_LT(width, 8.0 * error + 500.0);
}
