// Fuzzing the readers of user files: the case parser (TOML text and --set overrides) and the particle CSV
// reader. Valid inputs (the shipped cases, a small particle file) take thousands of seeded random mutations:
// byte flips, insertions, deletions, duplicated lines, numbers replaced by nan, inf, 1e308, -0 or integers
// beyond 64 bits. Each input must either be refused with an InputError of one line, or read, pass the
// validation and echo back to the same case; nothing else (no other exception, no crash, no hang).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cctype>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "engine/case.hpp"
#include "engine/errors.hpp"
#include "engine/file_util.hpp"
#include "engine/memory_estimate.hpp"
#include "engine/particle_csv.hpp"
#include "engine/simulation.hpp"

using namespace cohesim;
namespace fs = std::filesystem;

namespace {

// Words separated by spaces.
std::vector<std::string> words(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

const std::vector<std::string> kNumbers = words(
    "nan inf -inf +inf 1e308 -1e308 1e309 1e-320 -0 -0.0 0 0.0 -1 1.5 9223372036854775807 -9223372036854775808 "
    "9223372036854775808 99999999999999999999 4294967296 2147483648 1e20 0x7fffffff 1_000 1e .5");
const std::vector<std::string> kTokens = {
    "=",  "[",  "]",    "[[",   "]]",     "\"",         "'",       "\n",      "#",          ".",
    ",",  "{",  "}",    "\\",   "\"\"\"", "'''",        "\\u0000", "\\n",     "true",       "false",
    "\t", "\r", "\x01", "\xff", "é",      "1979-05-27", "x = 1\n", "[run]\n", "a.b.c = 2\n"};

struct Mutator {
  std::mt19937_64 rng;
  explicit Mutator(uint64_t seed) : rng(seed) {}
  size_t below(size_t n) { return n ? size_t(rng() % n) : 0; }
  const std::string& pick(const std::vector<std::string>& v) { return v[below(v.size())]; }

  // One random edit of `s`.
  void edit(std::string& s) {
    const size_t at = below(s.size() + 1);
    switch (below(8)) {
      case 0:  // flip a bit
        if (!s.empty()) s[below(s.size())] ^= char(1u << below(8));
        break;
      case 1:  // a random byte
        s.insert(at, 1, char(below(256)));
        break;
      case 2:  // a token
        s.insert(at, pick(kTokens));
        break;
      case 3:  // delete a stretch
        s.erase(at, 1 + below(8));
        break;
      case 4: {  // duplicate a line
        const size_t b = s.rfind('\n', at == 0 ? 0 : at - 1), start = b == std::string::npos ? 0 : b + 1;
        const size_t e = s.find('\n', start);
        const std::string line = s.substr(start, e == std::string::npos ? std::string::npos : e - start + 1);
        s.insert(start, line.empty() || line.back() == '\n' ? line : line + "\n");
        break;
      }
      case 5:
      case 6: {  // a number replaced
        std::vector<std::pair<size_t, size_t>> numbers;
        for (size_t i = 0; i < s.size();) {
          if (std::isdigit(static_cast<unsigned char>(s[i]))) {
            size_t j = i;
            while (j < s.size() &&
                   (std::isalnum(static_cast<unsigned char>(s[j])) || s[j] == '.' || s[j] == '-' || s[j] == '+'))
              ++j;
            numbers.emplace_back(i, j - i);
            i = j;
          } else {
            ++i;
          }
        }
        if (numbers.empty()) break;
        const auto [pos, len] = numbers[below(numbers.size())];
        s.replace(pos, len, pick(kNumbers));
        break;
      }
      default: {  // two lines swapped
        std::vector<std::string> lines;
        std::istringstream in(s);
        for (std::string l; std::getline(in, l);) lines.push_back(l);
        if (lines.size() < 2) break;
        std::swap(lines[below(lines.size())], lines[below(lines.size())]);
        s.clear();
        for (const auto& l : lines) s += l + "\n";
      }
    }
  }
  std::string mutated(std::string s) {
    for (size_t n = 1 + below(3); n > 0; --n) edit(s);
    return s;
  }
};

// Refusals are one line.
void expect_one_line(const InputError& e, const std::string& input) {
  const std::string m = e.what();
  EXPECT_FALSE(m.empty()) << input;
  EXPECT_EQ(m.find('\n'), std::string::npos) << m << "\n--- input:\n" << input;
}

fs::path scratch() {
  const fs::path dir = fs::temp_directory_path() / ("cohesim-fuzz-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

std::vector<std::string> shipped_cases() {
  std::vector<std::string> texts;
  for (const auto& entry : fs::directory_iterator(fs::path(COHESIM_SOURCE_DIR) / "assets" / "cases"))
    if (entry.path().extension() == ".toml") texts.push_back(read_file(entry.path().string()));
  return texts;
}

constexpr const char* kParticles =
    "# a small starting file\n"
    "x_m,y_m,z_m,radius_m,density_kg_m3\n"
    "0.030,0.030,0.100,0.000265,853\n"
    "0.031,0.030,0.100,0.000265,853\n"
    "0.030,0.031,0.100,0.000265,860\n"
    "0.030,0.030,0.101,0.000255,853\n"
    "0.0315,0.0315,0.1015,0.000265,853\n";

}  // namespace

TEST(FuzzInputs, CaseTextIsReadOrRefusedInOneLine) {
  const fs::path dir = scratch();
  std::ofstream(dir / "start.csv") << kParticles;
  std::vector<std::string> bases = shipped_cases();
  ASSERT_GE(bases.size(), 7u);
  bases.push_back("particles.init = \"start.csv\"\n[fluid]\nenabled = false\n[effects.lubrication]\nenabled = true\n");
  for (const auto& b : bases) ASSERT_NO_THROW(case_from_toml_text(b, "base.toml", {}, dir.string())) << b;
  Mutator m(40);
  int accepted = 0, refused = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < 6000; ++i) {
    const std::string text = m.mutated(bases[m.below(bases.size())]);
    try {
      const Case c = case_from_toml_text(text, "fuzz.toml", {}, dir.string());
      ++accepted;
      // A case read is a valid one: its echo reads back to the same case, its memory is a finite estimate.
      const Case again = case_from_toml_text(case_to_toml(c), "echo.toml", {}, dir.string());
      EXPECT_TRUE(differing_keys(c, again).empty()) << text;
      EXPECT_TRUE(std::isfinite(estimated_run_memory(c, double(c.particles.count)))) << text;
    } catch (const InputError& e) {
      ++refused;
      expect_one_line(e, text);
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not an InputError: " << e.what() << "\n--- input:\n" << text;
    }
  }
  EXPECT_GT(accepted, 100);  // the mutations also make valid cases (a changed value, a comment)
  EXPECT_GT(refused, 1000);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 30.0);
  fs::remove_all(dir);
}

TEST(FuzzInputs, OverridesAreReadOrRefusedInOneLine) {
  const std::vector<CaseKeyInfo> keys = case_key_table();
  std::vector<std::string> values = kNumbers;
  for (const char* v : {"[1, 2, 3]", "[0, 0, -1e308]", "[1e20, 1, 1]", "\"text\"", "word", "true", "{a = 1}", "[]",
                        "\"", "[1, 2", "1 2", "\"../x\"", "\"\"", "\"a\\nb\""})
    values.push_back(v);
  Mutator m(41);
  for (int i = 0; i < 3000; ++i) {
    std::vector<CaseOverride> sets;
    std::string shown;
    for (size_t n = 1 + m.below(3); n > 0; --n) {
      const std::string text =
          keys[m.below(keys.size())].key + "=" + (m.below(4) ? m.pick(values) : m.mutated(m.pick(values)));
      shown += " --set '" + text + "'";
      try {
        sets.push_back(parse_override(text));
      } catch (const InputError& e) {
        expect_one_line(e, shown);
      }
    }
    try {
      case_from_toml_text("[particles]\ncount = 300\nblob_diameter = 0.004\nblob_height = 0.004\n", "fuzz.toml", sets);
    } catch (const InputError& e) {
      expect_one_line(e, shown);
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not an InputError: " << e.what() << " for" << shown;
    }
  }
}

TEST(FuzzInputs, ParticleFilesAreReadOrRefusedInOneLine) {
  const fs::path dir = scratch();
  const std::string path = (dir / "start.csv").string();
  const Case c = case_from_toml_text("[fluid]\nenabled = false\n", "fuzz.toml");
  Mutator m(42);
  int accepted = 0, refused = 0;
  for (int i = 0; i < 4000; ++i) {
    const std::string text = m.mutated(kParticles);
    try {
      Particles p;
      if (i % 100 == 0) {  // through a file now and then, from memory otherwise (as fast as the disk allows)
        std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
        p = read_particle_csv(path, 853.0);
      } else {
        std::istringstream in(text);
        p = read_particle_csv(in, path, 853.0);
      }
      for (size_t k = 0; k < p.size(); ++k) {  // what was read is finite and positive
        EXPECT_TRUE(std::isfinite(p.position[k].x + p.position[k].y + p.position[k].z)) << text;
        EXPECT_GT(p.radius[k], 0.0) << text;
        EXPECT_GT(p.density[k], 0.0) << text;
      }
      check_start_particles(c, p, path);  // inside the tank, resolved by the time step, no deep overlaps
      ++accepted;
    } catch (const InputError& e) {
      ++refused;
      expect_one_line(e, text);
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not an InputError: " << e.what() << "\n--- input:\n" << text;
    }
  }
  EXPECT_GT(accepted, 100);
  EXPECT_GT(refused, 1000);
  fs::remove_all(dir);
}
