#include "engine/checkpoint.hpp"

#include <cstring>
#include <fstream>
#include <sstream>

#include "engine/binary_io.hpp"
#include "engine/errors.hpp"
#include "engine/file_util.hpp"
#include "engine/simulation.hpp"

namespace cohesim {
namespace {

constexpr char kMagic[8] = {'C', 'O', 'H', 'E', 'S', 'I', 'M', 'C'};
constexpr uint32_t kVersion = 2;

}  // namespace

void save_checkpoint(const std::string& path, const Case& c, const Simulation& sim, const RunLoopState& state) {
  std::ostringstream buffer(std::ios::binary);
  BinaryWriter out(buffer);
  buffer.write(kMagic, sizeof kMagic);
  out.scalar(kVersion);
  out.string(case_to_toml(c));
  out.scalar<uint8_t>(state.has_last_metrics);
  out.scalar(state.last_metrics);
  out.scalar(state.wall_seconds);
  out.scalar(state.steps_timed);
  sim.save(out);
  write_file_atomically(path, buffer.str());
}

Checkpoint load_checkpoint(const std::string& path, const Case& c) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw InputError(path + ": no checkpoint to resume from");
  char magic[sizeof kMagic];
  file.read(magic, sizeof magic);
  if (!file || std::memcmp(magic, kMagic, sizeof magic) != 0) throw InputError(path + ": not a cohesim checkpoint");
  BinaryReader in(file, path);
  const auto version = in.scalar<uint32_t>();
  if (version != kVersion)
    throw InputError(path + ": checkpoint format " + std::to_string(version) + " is not supported (this build reads " +
                     std::to_string(kVersion) + ")");
  std::string case_toml = in.string();
  RunLoopState state;
  state.has_last_metrics = in.scalar<uint8_t>() != 0;
  state.last_metrics = in.scalar<MetricsRow>();
  state.wall_seconds = in.scalar<double>();
  state.steps_timed = in.scalar<int64_t>();
  auto sim = std::make_unique<Simulation>(c, in);
  return {std::move(case_toml), state, std::move(sim)};
}

}  // namespace cohesim
