// The files cohesim reads back are checked before they are trusted: CRC-32 against zlib's published check
// value, checkpoints refused when any byte differs, run manifests, --force removing exactly what a manifest
// lists, and mutated checkpoints and manifests (their checksums recomputed) never crashing the readers.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <string>

#include "engine/case.hpp"
#include "engine/checked_file.hpp"
#include "engine/checkpoint.hpp"
#include "engine/errors.hpp"
#include "engine/file_util.hpp"
#include "engine/run.hpp"
#include "engine/run_manifest.hpp"
#include "engine/simulation.hpp"
#include "fixtures/small_blob.hpp"
#include "fixtures/tiny_liquid.hpp"

using namespace cohesim;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("cohesim-test-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}

Case small_case(double duration, bool liquid = false) {
  Case c = case_from_toml_text(liquid ? test::kTinyLiquidToml : test::kSmallBlobToml, "small.toml");
  c.run.duration = duration;
  c.run.threads = 1;
  c.output.checkpoint_every = duration;
  return c;
}

// Runs the case into DIR and returns its checkpoint's bytes.
std::string checkpoint_of(const Case& c, const fs::path& dir) {
  RunOptions o;
  o.progress = false;
  EXPECT_EQ(run_case(c, dir.string(), o), RunStatus::completed);
  return read_file((dir / "checkpoint.bin").string());
}

void expect_one_line_error(const std::function<void()>& f, const std::string& expected = "") {
  try {
    f();
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    if (!expected.empty()) {
      EXPECT_NE(what.find(expected), std::string::npos) << what;
    }
  }
}

}  // namespace

TEST(CheckedFile, Crc32IsZlibsCheckValue) {
  // The CRC-32 of "123456789" is 0xCBF43926 (the check value of ISO 3309 / ITU-T V.42's CRC).
  EXPECT_EQ(crc32_of("123456789"), 0xCBF43926u);
  EXPECT_EQ(crc32_of("56789", crc32_of("1234")), 0xCBF43926u);  // continued over pieces
  EXPECT_EQ(crc32_of(""), 0u);
}

TEST(CheckedFile, TextCheckLineFindsEveryChange) {
  const std::string body = "x_m,y_m\n1.5,2.5\n";
  const std::string file = with_check_line(body);
  CheckedText t = check_text(file);
  ASSERT_EQ(t.status, TextCheck::ok) << t.detail;
  EXPECT_EQ(t.body, body);
  EXPECT_EQ(check_text(body).status, TextCheck::missing);
  for (size_t i = 0; i < body.size(); ++i) {
    std::string d = file;
    d[i] ^= 0x04;
    EXPECT_NE(check_text(d).status, TextCheck::ok) << "byte " << i;
  }
  EXPECT_NE(check_text("1.5,2.5\n" + file).status, TextCheck::ok);  // a line added in front
}

TEST(Checkpoint, EveryChangedByteIsRefused) {
  const fs::path dir = scratch("ck-bytes");
  const Case c = small_case(0.002);
  const std::string good = checkpoint_of(c, dir);
  const fs::path file = dir / "damaged.bin";
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 60; ++trial) {
    std::string d = good;
    const size_t at = trial < 20 ? size_t(trial) : std::uniform_int_distribution<size_t>(20, d.size() - 1)(rng);
    d[at] = char(d[at] ^ (1 << (trial % 8)));
    write_file_atomically(file.string(), d);
    expect_one_line_error([&] { load_checkpoint(file.string(), c); });
  }
  write_file_atomically(file.string(), good + "x");  // trailing bytes
  expect_one_line_error([&] { load_checkpoint(file.string(), c); }, "damaged");
  write_file_atomically(file.string(), good.substr(0, good.size() - 1));  // one byte short
  expect_one_line_error([&] { load_checkpoint(file.string(), c); }, "damaged");
  std::string old = good;  // a format-2 checkpoint: refused, naming its format
  old[8] = 2, old[9] = old[10] = old[11] = 0;
  write_file_atomically(file.string(), old);
  expect_one_line_error([&] { load_checkpoint(file.string(), c); }, "format 2");
  EXPECT_NO_THROW(load_checkpoint((dir / "checkpoint.bin").string(), c));
  fs::remove_all(dir);
}

TEST(Checkpoint, ResumeFollowsTheCheckpointNotTheEditableCaseFile) {
  const fs::path dir = scratch("ck-case");
  checkpoint_of(small_case(0.002), dir);
  // The run directory's case.toml edited to another k, and the resume read from it: refused, naming the key.
  std::string toml = read_file((dir / "case.toml").string());
  const size_t k = toml.find("\nk = ");
  ASSERT_NE(k, std::string::npos);
  toml.replace(k, toml.find('\n', k + 1) - k, "\nk = 5000.0");
  write_file_atomically((dir / "case.toml").string(), toml);
  Case edited = load_case((dir / "case.toml").string());
  edited.run.duration = 0.004;
  RunOptions o;
  o.progress = false, o.mode = DirectoryMode::resume;
  expect_one_line_error([&] { run_case(edited, dir.string(), o); }, "cohesion.k");
  fs::remove_all(dir);
}

TEST(RunManifest, ListsEveryFileTheRunWroteWithItsCrc) {
  const fs::path dir = scratch("manifest");
  checkpoint_of(small_case(0.004), dir);
  const auto m = RunManifest::load(dir);
  ASSERT_TRUE(m);
  size_t files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(dir))
    if (entry.is_regular_file() && entry.path().filename() != RunManifest::kFileName) {
      ++files;
      const std::string name = fs::relative(entry.path(), dir).generic_string();
      EXPECT_EQ(m->check(name), "") << name;
      ASSERT_TRUE(m->entries().count(name)) << name;
      EXPECT_EQ(m->entries().at(name).crc32, crc32_of(read_file(entry.path().string()))) << name;
    }
  EXPECT_EQ(files, m->entries().size());
  EXPECT_EQ(m->check_all(), "");
  // The manifest's own CRC: one changed byte in its list is refused.
  std::string text = read_file((dir / RunManifest::kFileName).string());
  text[text.find("\"bytes\": ") + 9] ^= 0x01;
  write_file_atomically((dir / RunManifest::kFileName).string(), text);
  expect_one_line_error([&] { RunManifest::load(dir); }, "manifest.json");
  fs::remove_all(dir);
}

TEST(RunManifest, ForceRemovesExactlyWhatCohesimWrote) {
  const fs::path dir = scratch("force");
  const Case c = small_case(0.002);
  checkpoint_of(c, dir);
  write_file_atomically((dir / "notes.txt").string(), "my notes\n");
  fs::create_directories(dir / "figures");
  write_file_atomically((dir / "figures/a.png").string(), "png");
  record_in_manifest(dir, {"comparison/summary.json"}, "compare");  // listed, never written: forgotten
  RunOptions o;
  o.progress = false, o.mode = DirectoryMode::replace;
  ASSERT_EQ(run_case(c, dir.string(), o), RunStatus::completed);
  EXPECT_EQ(read_file((dir / "notes.txt").string()), "my notes\n");
  EXPECT_TRUE(fs::exists(dir / "figures/a.png"));
  EXPECT_EQ(RunManifest::load(dir)->check_all(), "");
  // Without a manifest (a directory made before manifests) a file no command writes is refused, nothing lost.
  fs::remove(dir / RunManifest::kFileName);
  expect_one_line_error([&] { run_case(c, dir.string(), o); }, "which no cohesim command writes");
  EXPECT_TRUE(fs::exists(dir / "metrics.csv"));
  fs::remove(dir / "notes.txt");
  fs::remove_all(dir / "figures");
  ASSERT_EQ(run_case(c, dir.string(), o), RunStatus::completed);  // documented names only: replaced
  fs::remove_all(dir);
}

// A checkpoint's body mutated (bytes changed, cut, repeated) and framed again with a matching CRC-32 reaches
// the state reader: each either restores a state that then runs, or is refused with one line.
TEST(Fuzz, CheckpointBodiesWithTheirChecksumRecomputed) {
  for (const bool liquid : {false, true}) {
    const fs::path dir = scratch(liquid ? "fuzz-ck-liquid" : "fuzz-ck");
    Case c = small_case(0.002, liquid);
    if (liquid) c.run.duration = c.output.checkpoint_every = c.time.cfd_dt * 2;
    const std::string body = checkpoint_body(checkpoint_of(c, dir), "ck");
    std::mt19937_64 rng(liquid ? 12 : 11);
    auto pick = [&](size_t n) { return std::uniform_int_distribution<size_t>(0, n - 1)(rng); };
    int refused = 0, restored = 0;
    for (int trial = 0; trial < (liquid ? 300 : 1500); ++trial) {
      std::string b = body;
      switch (trial % 5) {
        case 0:
        case 1:
          for (int f = 0; f < 1 + trial % 3; ++f) b[pick(b.size())] ^= char(1 << pick(8));
          break;
        case 2:
          b[pick(b.size())] = char(pick(256));
          break;
        case 3:
          b.resize(pick(b.size()));
          break;
        case 4: {
          const size_t at = pick(b.size()), n = 1 + pick(16);
          b.insert(at, body.substr(pick(body.size() - 16), n));
          break;
        }
      }
      const std::string bytes = checkpoint_bytes(b);
      ASSERT_NO_THROW(checkpoint_body(bytes, "ck"));
      try {
        Checkpoint ck = restore_checkpoint(b, c, "ck");
        ++restored;
        try {
          ck.simulation->advance(liquid ? ck.simulation->coupling()->dem_steps() : 20);
        } catch (const SimulationError&) {
        }
      } catch (const InputError& e) {
        ++refused;
        EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
      }
    }
    EXPECT_GT(refused, 0);
    EXPECT_GT(restored, 0);  // a changed velocity or contact history is a state like any other
    fs::remove_all(dir);
  }
}

TEST(Fuzz, RunManifestTextNeverCrashesTheReader) {
  const fs::path dir = scratch("fuzz-manifest");
  checkpoint_of(small_case(0.002), dir);
  const std::string good = read_file((dir / RunManifest::kFileName).string());
  std::mt19937_64 rng(13);
  auto pick = [&](size_t n) { return std::uniform_int_distribution<size_t>(0, n - 1)(rng); };
  const std::vector<std::string> tokens = {"nan", "-1", "1e308", "\"..\"", "\"/etc\"", "{}", "[]", "null", "\"\""};
  for (int trial = 0; trial < 3000; ++trial) {
    std::string t = good;
    switch (trial % 4) {
      case 0:
        t[pick(t.size())] = char(pick(256));
        break;
      case 1:
        t.erase(pick(t.size()), 1 + pick(8));
        break;
      case 2:
        t.insert(pick(t.size()), tokens[pick(tokens.size())]);
        break;
      case 3:
        t.resize(pick(t.size()));
        break;
    }
    write_file_atomically((dir / RunManifest::kFileName).string(), t);
    try {
      if (auto m = RunManifest::load(dir)) m->check_all();
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    }
  }
  fs::remove_all(dir);
}

TEST(RunManifest, DocumentedNamesAreARunDirectorysOwn) {
  for (const char* name : {"case.toml", "metrics.csv", "snapshots/particles_000012.vtu", "snapshots/liquid_000001.vti",
                           "snapshots/liquid_slice_000003.vti", "comparison/compare.mp4", "frames/front_000001.png",
                           "summary.json.tmp1234", "liquid_slice.pvd"})
    EXPECT_TRUE(is_documented_run_file(name)) << name;
  for (const char* name : {"notes.txt", "snapshots/particles_x.vtu", "snapshots/mine.vtu", "snapshots/a/b.vtu",
                           "figures/a.png", "case.toml.bak", "summary.json.tmp", "snapshots/liquid_.vti"})
    EXPECT_FALSE(is_documented_run_file(name)) << name;
}
