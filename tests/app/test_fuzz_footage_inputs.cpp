// The readers of a clip's calibration sidecar (app/film/footage_calibration.hpp) and of a velocity table
// (app/film/velocity_table.hpp) under random mutations of valid files: byte flips, insertions, deletions,
// duplicated lines, numbers replaced by nan, inf, 1e308, -0 or huge integers. Each input either throws
// InputError with a one-line message or gives values inside the bounds the readers promise; never a crash,
// a hang or another exception. Seeded (COHESIM_TEST_SEED overrides), a few seconds in all.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "app/film/footage_calibration.hpp"
#include "app/film/velocity_table.hpp"
#include "engine/errors.hpp"
#include "engine/file_util.hpp"

using cohesim::InputError;

namespace {

constexpr int kMutants = 20000;  // per reader

unsigned test_seed(unsigned fallback) {
  const char* s = std::getenv("COHESIM_TEST_SEED");
  return s ? unsigned(std::atoi(s)) : fallback;
}

const char* const kNumbers[] = {"nan",
                                "-nan",
                                "inf",
                                "-inf",
                                "+inf",
                                "1e308",
                                "-1e308",
                                "1e-320",
                                "-0",
                                "-0.0",
                                "0",
                                "9223372036854775807",
                                "-9223372036854775808",
                                "99999999999999999999",
                                "4294967296",
                                "2147483648",
                                "-1",
                                "1e9",
                                "65536",
                                "0x10",
                                "1_000",
                                "3.",
                                ".5",
                                "1e",
                                "--1"};

// One random change of `text`.
std::string mutate(std::string text, std::mt19937& rng) {
  auto pick = [&](size_t n) { return n ? size_t(rng() % n) : 0; };
  switch (rng() % 7) {
    case 0:  // flip a byte
      if (!text.empty()) text[pick(text.size())] = char(rng() % 256);
      break;
    case 1: {  // insert bytes: random ones or a piece of TOML / CSV syntax
      static const std::string pieces[] = {"=",   "[",  "]", ",",  "\"", "#", "\n", "\r\n", std::string(1, '\0'),
                                           " = ", "[[", "'", "\\", "."};
      const std::string piece = rng() % 2 ? std::string(1, char(rng() % 256)) : pieces[pick(std::size(pieces))];
      text.insert(pick(text.size() + 1), piece);
      break;
    }
    case 2:  // delete a span
      if (!text.empty()) {
        const size_t at = pick(text.size());
        text.erase(at, 1 + pick(std::min<size_t>(12, text.size() - at)));
      }
      break;
    case 3: {  // duplicate a line
      std::vector<std::string> lines;
      for (size_t a = 0, b; a < text.size(); a = b + 1) {
        b = text.find('\n', a);
        if (b == std::string::npos) b = text.size();
        lines.push_back(text.substr(a, b - a));
      }
      if (lines.empty()) break;
      const size_t i = pick(lines.size());
      lines.insert(lines.begin() + long(pick(lines.size() + 1)), lines[i]);
      text.clear();
      for (const auto& l : lines) text += l + "\n";
      break;
    }
    default: {  // a number replaced by an extreme or malformed one
      std::vector<std::pair<size_t, size_t>> numbers;
      for (size_t i = 0; i < text.size();) {
        if (std::isdigit(static_cast<unsigned char>(text[i])) || text[i] == '-' || text[i] == '.') {
          size_t j = i;
          auto in_number = [&](char c) {
            return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '+';
          };
          while (j < text.size() && in_number(text[j])) ++j;
          numbers.push_back({i, j - i});
          i = j;
        } else {
          ++i;
        }
      }
      if (numbers.empty()) break;
      const auto [at, length] = numbers[pick(numbers.size())];
      text.replace(at, length, kNumbers[pick(std::size(kNumbers))]);
    }
  }
  return text;
}

// Runs `read` on thousands of mutants of the valid texts: each must throw a one-line InputError or pass `check`.
template <class Read, class Check>
void fuzz(const std::vector<std::string>& valid, unsigned seed, Read read, Check check, int& refused, int& accepted) {
  std::mt19937 rng(seed);
  for (const std::string& text : valid) ASSERT_NO_THROW(check(read(text))) << text;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < kMutants; ++i) {
    std::string text = valid[size_t(rng() % valid.size())];
    for (int m = 1 + int(rng() % 3); m > 0; --m) text = mutate(text, rng);
    try {
      check(read(text));
      ++accepted;
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_FALSE(what.empty()) << "mutant " << i << ":\n" << text;
      EXPECT_EQ(what.find('\n'), std::string::npos) << "mutant " << i << ": " << what << "\n" << text;
      EXPECT_EQ(what.find('\r'), std::string::npos) << "mutant " << i << ": " << what << "\n" << text;
      ++refused;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "mutant " << i << ": not an InputError: " << e.what() << "\n" << text;
    }
    if (::testing::Test::HasFailure()) return;  // the first offending mutant is the one to read
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 30.0);
}

}  // namespace

TEST(FuzzFootageInputs, CalibrationSidecarIsRefusedByNameOrWithinItsBounds) {
  const std::vector<std::string> valid = {
      "mm_per_px = 0.4\nsurface_row = 20\n",
      "# a camera\nmm_per_px = 0.05\nsurface_row = 112.5\nroi = [10, 20, 200, 300]\npolarity = \"dark_on_bright\"\n"
      "threshold = 40\nopen_px = 3\nmin_fragment_px = 6\nbackground = \"pre_release\"\nrelease_time = 0.2\n"
      "blur_px = 1.5\n",
      "scale_points = [[10.0, 50.0], [10.0, 350.0]]\nscale_distance_mm = 30.0\nsurface_row = 30\n"
      "background = \"none\"\n",
      "tank_width_px = 600\ntank_width_mm = 60\nsurface_row = 30\nrelease_time = -1.0\n",
      "camera = \"perspective\"\ndistance_mm = 3000\nfocal_length_px = 30000\nsurface_row = 30\n"
      "polarity = \"bright_on_dark\"\n",
  };
  // The clip the calibrations are checked against: 640 x 480 px, 81 frames at 25 fps.
  cohesim::video::FootageInfo clip;
  clip.width = 640, clip.height = 480, clip.fps = 25, clip.frames = 81, clip.duration = 3.24;
  auto read = [&](const std::string& text) {
    cohesim::app::FootageCalibration c = cohesim::app::parse_calibration(text, "fuzz.calib.toml");
    cohesim::app::check_calibration(c, clip, "fuzz.mp4");
    return c;
  };
  auto check = [&](const cohesim::app::FootageCalibration& c) {
    const auto& s = c.scale;
    EXPECT_TRUE(std::isfinite(s.m_per_px) && s.m_per_px > 0);
    EXPECT_GE(640 * s.m_per_px, cohesim::app::kFieldOfViewMin);
    EXPECT_LE(640 * s.m_per_px, cohesim::app::kFieldOfViewMax);
    EXPECT_TRUE(s.surface_row >= 0 && s.surface_row <= 480) << s.surface_row;
    if (s.roi_w || s.roi_h) {
      EXPECT_TRUE(s.roi_x >= 0 && s.roi_y >= 0 && s.roi_w > 0 && s.roi_h > 0);
      EXPECT_LE(s.roi_x + s.roi_w, 640);
      EXPECT_LE(s.roi_y + s.roi_h, 480);
    }
    EXPECT_TRUE(s.open_px >= 0 && s.open_px < 480);
    EXPECT_TRUE(s.min_fragment_px >= 1 && s.min_fragment_px <= 640 * 480);
    EXPECT_TRUE(s.threshold >= 0 && s.threshold <= 255);
    EXPECT_TRUE(std::isfinite(c.release_time) && c.release_time <= 3.24);
    EXPECT_TRUE(c.blur_px >= 0 && c.blur_px <= 20);
    EXPECT_TRUE(c.background == "median" || c.background == "pre_release" || c.background == "none");
    if (c.perspective) {
      EXPECT_TRUE(std::isfinite(c.distance_m) && c.distance_m > 0 && std::isfinite(c.focal_px) && c.focal_px > 0);
    }
  };
  int refused = 0, accepted = 0;
  fuzz(valid, test_seed(40), read, check, refused, accepted);
  // Both outcomes are exercised: most mutants are refused, a good share parse.
  EXPECT_GT(refused, kMutants / 10);
  EXPECT_GT(accepted, kMutants / 100);
}

TEST(FuzzFootageInputs, VelocityTableIsRefusedByNameOrWithinItsBounds) {
  const std::vector<std::string> valid = {
      cohesim::read_file(std::string(COHESIM_SOURCE_DIR) + "/assets/paper/table3.csv"),
      "# quantity: centroid\ntime_s,velocity_m_s\n0.5,0.03\n",
      "time_s,velocity_m_s\n0.2,0.04\n0.4,0.05\n0.6,0.06\n",
      "# quantity: front_cumulative\n\ntime_s,velocity_m_s\n0.1,-0.01\n2.5,0\n",
  };
  auto read = [](const std::string& text) { return cohesim::app::parse_table(text, "fuzz.csv"); };
  auto check = [](const cohesim::app::VelocityTable& t) {
    EXPECT_FALSE(t.time.empty());
    EXPECT_EQ(t.time.size(), t.velocity.size());
    for (size_t i = 0; i < t.time.size(); ++i) {
      EXPECT_TRUE(t.time[i] > 0 && t.time[i] <= cohesim::app::kTableTimeMax) << t.time[i];
      EXPECT_TRUE(std::fabs(t.velocity[i]) <= cohesim::app::kTableSpeedMax) << t.velocity[i];
      if (i) {
        EXPECT_GT(t.time[i], t.time[i - 1]);
      }
    }
    EXPECT_TRUE(t.quantity == "front_interval" || t.quantity == "front_cumulative" || t.quantity == "centroid");
  };
  int refused = 0, accepted = 0;
  fuzz(valid, test_seed(41), read, check, refused, accepted);
  EXPECT_GT(refused, kMutants / 10);
  EXPECT_GT(accepted, kMutants / 100);
}

namespace {

// The message of the InputError `read` throws ("" when it throws none).
template <class Read>
std::string refusal(Read read, const std::string& text) {
  try {
    read(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(FuzzFootageInputs, TheMutantsFoundAreRefusedOnOneLine) {
  // What the loops found in the readers before they were bounded: a parser's message that ran over two lines,
  // a key or value with a line break echoed as it was, rows of nan or inf taken as numbers.
  auto calibration = [](const std::string& text) { return cohesim::app::parse_calibration(text, "c.calib.toml"); };
  const std::pair<std::string, std::string> calibrations[] = {
      {"mm_per_px = in\nsurface_row = 1e\n", "c.calib.toml:1: "},
      {"mm_per_px = 0.4\nsurface_row = 20\n\"a\\nb\" = 1\n", "unknown key 'a\\nb'"},
      {"mm_per_px = 0.4\nsurface_row = 20\nbackground = \"x\\ny\"\n", "'background' = \"x\\ny\""},
      {"mm_per_px = 0.4\nsurface_row = 20\nopen_px = 9223372036854775807\n", "'open_px' = 9223372036854775807"},
      {"mm_per_px = 0.4\nsurface_row = 20\nroi = [0, 0, 4294967296, 10]\n", "'roi' w = 4294967296"},
      {"mm_per_px = 0.4\nsurface_row = 20\nthreshold = -0.5\n", "'threshold' = -0.5 must be in [0, 255]"},
      {"mm_per_px = 0.4\nsurface_row = 20\nopen_px = 3.5\n", "'open_px' must be an integer"},
      {"mm_per_px = -0\nsurface_row = 20\n", "give the scale"},
  };
  for (const auto& [text, needle] : calibrations) {
    const std::string e = refusal(calibration, text);
    EXPECT_NE(e.find(needle), std::string::npos) << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
  auto table = [](const std::string& text) { return cohesim::app::parse_table(text, "t.csv"); };
  static const char with_nul[] = "time_s,velocity_m_s\n0.2,0.05\0junk\n";
  const std::pair<std::string, std::string> tables[] = {
      {"time_s,velocity_m_s\nnan,0.05\n", "t.csv:2: time nan s is not in (0, 3600] s"},
      {"time_s,velocity_m_s\n0.2,inf\n", "t.csv:2: velocity inf m/s is not a speed within 10 m/s"},
      {"time_s,velocity_m_s\n0.2,-nan\n", "t.csv:2: velocity -nan m/s"},
      {"time_s,velocity_m_s\n0,0.05\n", "t.csv:2: time 0 s is not in (0, 3600] s"},
      {"time_s,velocity_m_s\n1e999,0.05\n", "t.csv:2: time inf s"},
      {"time_s,velocity_m_s\n0.2,1e308\n", "t.csv:2: velocity 1e+308 m/s"},
      {"time_s,velocity_m_s\n0.2,0.05\n0.2,0.05\n", "t.csv:3: times must increase"},
      {std::string(with_nul, sizeof with_nul - 1), "t.csv:2: a NUL byte"},
      {"# quantity: centroid\n# quantity: front_interval\ntime_s,velocity_m_s\n0.2,0.05\n",
       "t.csv:2: a second quantity, 'front_interval' after 'centroid'"},
      {"# quantity:\ntime_s,velocity_m_s\n0.2,0.05\n", "t.csv:1: 'quantity:' names no quantity"},
      {"# quantity: fr\x01nt\ntime_s,velocity_m_s\n0.2,0.05\n", "quantity 'fr\\x01nt'"},
  };
  for (const auto& [text, needle] : tables) {
    const std::string e = refusal(table, text);
    EXPECT_NE(e.find(needle), std::string::npos) << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
}
