// Case files: defaults, overrides, the echo, a clear error for each kind of bad input, the memory a case needs.
#include <gtest/gtest.h>

#include <string>

#include "engine/case.hpp"
#include "engine/errors.hpp"
#include "engine/material.hpp"
#include "engine/memory_estimate.hpp"

using namespace cohesim;

namespace {

std::string error_of(const std::string& toml, const std::vector<CaseOverride>& sets = {}) {
  try {
    case_from_toml_text(toml, "case.toml", sets);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Case, DefaultsAreThePapers85CCase) {
  const Case c = case_from_toml_text("", "paper.toml");
  EXPECT_EQ(c.name, "paper");
  EXPECT_EQ(c.particles.count, 6000);
  EXPECT_DOUBLE_EQ(c.particles.diameter, 530e-6);
  EXPECT_DOUBLE_EQ(c.particles.density, 853.0);
  EXPECT_DOUBLE_EQ(c.fluid.density, 700.0);
  EXPECT_DOUBLE_EQ(c.fluid.viscosity, 0.591e-3);
  EXPECT_EQ(c.grid.cells, (std::array<int64_t, 3>{60, 60, 200}));
  EXPECT_DOUBLE_EQ(c.time.dem_dt, 5e-6);
  EXPECT_DOUBLE_EQ(c.time.cfd_dt, 5e-4);
  EXPECT_EQ(c.cohesion.model, "sjkr2");
}

TEST(Case, FileValuesAndOverridesApplyInOrder) {
  const Case c = case_from_toml_text("[cohesion]\nk = 5000\n[run]\nduration = 1.5\n", "c.toml",
                                     {parse_override("cohesion.k=6000"), parse_override("gravity=[0,0,-1.76]"),
                                      parse_override("cohesion.model=sjkr"), parse_override("run.seed = 7")});
  EXPECT_DOUBLE_EQ(c.cohesion.k, 6000.0);  // --set wins over the file
  EXPECT_DOUBLE_EQ(c.run.duration, 1.5);
  EXPECT_DOUBLE_EQ(c.gravity[2], -1.76);
  EXPECT_EQ(c.cohesion.model, "sjkr");  // a bare word is a string
  EXPECT_EQ(c.run.seed, 7);
  EXPECT_TRUE(c.explicit_keys.count("cohesion.k"));
  EXPECT_FALSE(c.explicit_keys.count("contact.poisson"));
}

TEST(Case, EchoReadsBackToTheSameCase) {
  const Case a = case_from_toml_text("[contact]\nyoungs_modulus = 2.5e6\nfriction = 0.45\n[particles]\ncount = 5000\n",
                                     "a.toml", {parse_override("output.metrics_every=0.005")});
  const std::string echo = case_to_toml(a);
  const Case b = case_from_toml_text(echo, "echo.toml");
  EXPECT_TRUE(differing_keys(a, b).empty());
  EXPECT_NE(echo.find("[Pa]"), std::string::npos);  // units are documented in the echo
  EXPECT_NE(echo.find("youngs_modulus = 2500000.0"), std::string::npos);
}

TEST(Case, DifferingKeysNamesWhatChanged) {
  const Case a = case_from_toml_text("", "a.toml");
  const Case b = case_from_toml_text("[cohesion]\nk = 5000\n", "a.toml");
  EXPECT_EQ(differing_keys(a, b), std::vector<std::string>{"cohesion.k"});
}

TEST(CaseErrors, MalformedTomlGivesLineAndColumn) {
  const std::string e = error_of("[contact]\nfriction = 0.3\nrestitution = = 0.5\n");
  EXPECT_NE(e.find("case.toml:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("malformed TOML"), std::string::npos) << e;
}

TEST(CaseErrors, UnknownKeysAreNamed) {
  std::string e = error_of("[contact]\nyoungs = 1e6\n");
  EXPECT_NE(e.find("unknown key 'contact.youngs'"), std::string::npos) << e;
  EXPECT_NE(e.find("contact.youngs_modulus"), std::string::npos) << e;  // the suggestion
  EXPECT_NE(e.find("case.toml:2:"), std::string::npos) << e;
  e = error_of("[nonsense]\nvalue = 1\n");
  EXPECT_NE(e.find("unknown key 'nonsense.value'"), std::string::npos) << e;
  e = error_of("", {parse_override("run.durashun=2")});
  EXPECT_NE(e.find("unknown key 'run.durashun'"), std::string::npos) << e;
}

TEST(CaseErrors, WrongTypesAreNamed) {
  EXPECT_NE(error_of("[particles]\ncount = 6000.5\n").find("'particles.count' must be an integer"), std::string::npos);
  EXPECT_NE(error_of("[cohesion]\nk = \"high\"\n").find("'cohesion.k' must be a number"), std::string::npos);
  EXPECT_NE(error_of("gravity = [0, -9.81]\n").find("'gravity' must be an array of 3 numbers"), std::string::npos);
  EXPECT_NE(error_of("[fluid]\nenabled = 1\n").find("'fluid.enabled' must be true or false"), std::string::npos);
}

TEST(CaseErrors, NonPhysicalValuesAreRefused) {
  EXPECT_NE(error_of("[particles]\ndiameter = -1e-4\n").find("'particles.diameter'"), std::string::npos);
  EXPECT_NE(error_of("[particles]\ncount = 0\n").find("'particles.count'"), std::string::npos);
  EXPECT_NE(error_of("[contact]\nrestitution = 0\n").find("must lie in (0, 1]"), std::string::npos);
  EXPECT_NE(error_of("[contact]\nrestitution = 1.2\n").find("must lie in (0, 1]"), std::string::npos);
  EXPECT_NE(error_of("[contact]\npoisson = 0.5\n").find("'contact.poisson'"), std::string::npos);
  EXPECT_NE(error_of("[contact]\nyoungs_modulus = 0\n").find("'contact.youngs_modulus'"), std::string::npos);
  EXPECT_NE(error_of("[cohesion]\nmodel = \"jkr\"\n").find("expected none, sjkr or sjkr2"), std::string::npos);
  EXPECT_NE(error_of("[domain]\nsize = [0.06, 0.06, -0.2]\n").find("'domain.size'"), std::string::npos);
  EXPECT_NE(error_of("[run]\nduration = 0\n").find("'run.duration'"), std::string::npos);
  EXPECT_NE(error_of("[output]\nmetrics_every = 1e-7\n").find("at least one DEM step"), std::string::npos);
}

TEST(CaseErrors, TimeStepAboveTheRayleighLimitStatesTheLimit) {
  // t_R = πR√(ρ/G)/(0.1631ν + 0.8766) for the default particle and Y = 1 MPa.
  const double limit = 0.2 * rayleigh_time(265e-6, 853.0, 1e6, 0.3);
  const std::string e = error_of("[time]\ndem_dt = 1e-5\n");
  EXPECT_NE(e.find("exceeds 20% of the Rayleigh time"), std::string::npos) << e;
  char expected[32];
  std::snprintf(expected, sizeof expected, "%.4g s", limit);
  EXPECT_NE(e.find(expected), std::string::npos) << e << " / " << expected;
  EXPECT_EQ(error_of("[time]\ndem_dt = 8e-6\ncfd_dt = 4e-4\n"), "");  // just under 8.47e-6 s
}

TEST(CaseErrors, MoreParticlesThanFitTheCylinder) {
  const std::string e = error_of("[particles]\ncount = 7000\n");
  EXPECT_NE(e.find("more than fit"), std::string::npos) << e;
  EXPECT_EQ(error_of("[particles]\ncount = 6000\n"), "");
}

TEST(CaseErrors, ParticleFileRules) {
  EXPECT_NE(error_of("[particles]\ninit = \"missing.csv\"\n").find("not found"), std::string::npos);
}

TEST(CaseErrors, OverrideSyntax) {
  EXPECT_THROW(parse_override("cohesion.k"), InputError);
  EXPECT_THROW(parse_override("=5"), InputError);
  EXPECT_THROW(parse_override("cohesion.k="), InputError);
}

TEST(CaseErrors, CountsComputedFromUserValuesAreBounded) {
  // Steps of the run and of each output interval: a duration of 1e300 s once rounded to 0 steps and "completed".
  std::string e = error_of("[run]\nduration = 1e300\n");
  EXPECT_NE(e.find("key 'run.duration'"), std::string::npos) << e;
  EXPECT_NE(e.find("at most 1e+12"), std::string::npos) << e;
  for (const char* k : {"metrics_every", "snapshot_every", "slice_every", "field_every", "checkpoint_every"}) {
    e = error_of("[output]\n" + std::string(k) + " = 1e300\n");
    EXPECT_NE(e.find("key 'output." + std::string(k) + "'"), std::string::npos) << e;
    EXPECT_NE(e.find("at most 1e+18"), std::string::npos) << e;
    EXPECT_EQ(error_of("[output]\n" + std::string(k) + " = 1e9\n"), "");  // longer than the run: never again
  }
  e = error_of("[time]\ncfd_dt = 1e300\n");
  EXPECT_NE(e.find("key 'time.cfd_dt'"), std::string::npos) << e;
  EXPECT_NE(e.find("at most 1e+12"), std::string::npos) << e;
  // A run shorter than one step would make none.
  e = error_of("[run]\nduration = 1e-7\n");
  EXPECT_NE(e.find("'run.duration' = 1e-07: must be at least one DEM step"), std::string::npos) << e;
  e = error_of("[run]\nduration = 1e-4\n");
  EXPECT_NE(e.find("'run.duration' = 0.0001: must be at least one CFD step"), std::string::npos) << e;
  EXPECT_EQ(error_of("[fluid]\nenabled = false\n[particles]\ncount = 20\n[run]\nduration = 1e-4\n"), "");
  // Particles (32-bit ids) and cells (int indices).
  e = error_of("[particles]\ncount = 10000000000\n");
  EXPECT_NE(e.find("'particles.count' = 1e+10: at most 4294967295"), std::string::npos) << e;
  e = error_of("[grid]\ncells = [100000, 100000, 100000]\n");
  EXPECT_NE(e.find("'grid.cells' = 1e+15"), std::string::npos) << e;
  EXPECT_NE(e.find("at most 2147483647"), std::string::npos) << e;
}

TEST(CaseErrors, IntegersBeyondRangeSaySo) {
  // 1e20 is a float; 100000000000000000000 is no TOML value at all (it once read as "not a string").
  std::string e = error_of("", {parse_override("particles.count=1e20")});
  EXPECT_NE(e.find("'particles.count' must be an integer (at most 9223372036854775807), not 1e+20"), std::string::npos)
      << e;
  e = error_of("", {parse_override("particles.count=100000000000000000000")});
  EXPECT_NE(e.find("'100000000000000000000' is not a number TOML can hold"), std::string::npos) << e;
  EXPECT_EQ(e.find("string"), std::string::npos) << e;
  e = error_of("", {parse_override("grid.cells=[10, 10, 1e3]")});
  EXPECT_NE(e.find("'grid.cells' must be an array of 3 integers"), std::string::npos) << e;
  e = error_of("[particles]\ncount = 100000000000000000000\n");
  EXPECT_NE(e.find("case.toml:2:"), std::string::npos) << e;
  EXPECT_EQ(error_of("", {parse_override("cohesion.model=sjkr")}), "");  // a bare word is still a string
}

TEST(CaseErrors, NamesAreOneDirectoryUnderRuns) {
  for (const char* name : {"../x", "a/b", "/abs", "..", ".", "", "a\\\\b", "tab\\there", "line\\nbreak"}) {
    const std::string e = error_of("name = \"" + std::string(name) + "\"\n");
    EXPECT_NE(e.find("key 'name'"), std::string::npos) << name << ": " << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
  EXPECT_NE(error_of("name = \"" + std::string(300, 'x') + "\"\n").find("longer than 200"), std::string::npos);
  EXPECT_EQ(error_of("name = \"paper-85C v2 (k=4000)\"\n"), "");
  EXPECT_NE(error_of("", {parse_override("name=../../etc")}).find("key 'name'"), std::string::npos);
}

TEST(CaseErrors, ADirectoryIsNotACaseFile) {
  // A directory opens as an empty stream, which read as the default (paper) case.
  const std::string dir = testing::TempDir();
  try {
    load_case(dir);
    ADD_FAILURE() << "a directory was read as a case";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is a directory, not a case file"), std::string::npos) << e.what();
  }
}

TEST(CaseErrors, MessagesAreOneLineWhateverTheyEcho) {
  // A quoted key and a string value may hold newlines; the message shows them escaped.
  std::string e = error_of("\"bad\\nkey\" = 1\n");
  EXPECT_NE(e.find("bad\\nkey"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  e = error_of("[cohesion]\nmodel = \"jkr\\r\\nmore\"\n");
  EXPECT_NE(e.find("jkr\\r\\nmore"), std::string::npos) << e;
  EXPECT_EQ(e.find_first_of("\r\n"), std::string::npos) << e;
  EXPECT_EQ(std::string(InputError("a\nb\x01").what()), "a\\nb\\x01");
}

TEST(MemoryEstimate, FollowsTheLiquidsCellsAndTheParticles) {
  const Case paper = case_from_toml_text("", "paper.toml");
  const double e = estimated_run_memory(paper, 6000);
  EXPECT_GT(e, 0.35e9);  // measured: 0.51 GB resident for the paper's case
  EXPECT_LT(e, 0.8e9);
  const Case big = case_from_toml_text("domain.size = [1.0, 1.0, 2.0]\ngrid.cells = [1000, 1000, 2000]\n", "big.toml");
  EXPECT_GT(estimated_run_memory(big, 6000), 8e11);
  Case dry = big;
  dry.fluid.enabled = false;  // no liquid, no grid
  EXPECT_LT(estimated_run_memory(dry, 6000), 0.2e9);
  EXPECT_GT(estimated_run_memory(dry, 1e8), 1e11);
  const double have = available_memory();
  if (have > 0 && have < 8e11) {
    EXPECT_THROW(check_run_memory(big, 6000), InputError);
    EXPECT_THROW(check_run_memory(dry, 1e9), InputError);
  }
  if (have > 1e9) {
    EXPECT_NO_THROW(check_run_memory(paper, 6000));
  }
}
