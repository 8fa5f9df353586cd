#include "engine/checkpoint.hpp"

#include <cstring>
#include <fstream>
#include <sstream>

#include "engine/binary_io.hpp"
#include "engine/checked_file.hpp"
#include "engine/errors.hpp"
#include "engine/file_util.hpp"
#include "engine/simulation.hpp"

namespace cohesim {
namespace {

// Layout: magic (8 bytes), format (u32), body length (u64), CRC-32 of the body (u32), body.
// Format 3 added the length and the CRC; format 2 had neither and is refused by name.
constexpr char kMagic[8] = {'C', 'O', 'H', 'E', 'S', 'I', 'M', 'C'};
constexpr uint32_t kVersion = 3;
constexpr size_t kHeaderBytes = sizeof kMagic + sizeof(uint32_t) + sizeof(uint64_t) + sizeof(uint32_t);

template <class T>
T read_at(const std::string& data, size_t at) {
  T v;
  std::memcpy(&v, data.data() + at, sizeof v);
  return v;
}

}  // namespace

std::string checkpoint_bytes(const std::string& body) {
  std::ostringstream header(std::ios::binary);
  BinaryWriter out(header);
  header.write(kMagic, sizeof kMagic);
  out.scalar(kVersion);
  out.scalar<uint64_t>(body.size());
  out.scalar<uint32_t>(crc32_of(body));
  return header.str() + body;
}

std::string checkpoint_body(const std::string& data, const std::string& path) {
  if (data.size() < sizeof kMagic + sizeof(uint32_t) || std::memcmp(data.data(), kMagic, sizeof kMagic) != 0)
    throw InputError(path + ": not a cohesim checkpoint");
  const auto version = read_at<uint32_t>(data, sizeof kMagic);
  if (version != kVersion)
    throw InputError(path + ": checkpoint format " + std::to_string(version) +
                     (version < kVersion ? " (written before checksums)" : "") + " is not read by this build (format " +
                     std::to_string(kVersion) + "): run the case again");
  if (data.size() < kHeaderBytes)
    throw InputError(path + ": checkpoint truncated (" + std::to_string(data.size()) + " bytes)");
  const auto length = read_at<uint64_t>(data, sizeof kMagic + 4);
  const auto crc = read_at<uint32_t>(data, sizeof kMagic + 12);
  if (length != data.size() - kHeaderBytes)
    throw InputError(path + ": checkpoint damaged (" + std::to_string(data.size() - kHeaderBytes) +
                     " bytes of body, its header says " + std::to_string(length) + ")");
  std::string body = data.substr(kHeaderBytes);
  if (crc32_of(body) != crc) throw InputError(path + ": checkpoint damaged (its CRC-32 does not match its content)");
  return body;
}

void save_checkpoint(const std::string& path, const Case& c, const Simulation& sim, const RunLoopState& state) {
  std::ostringstream buffer(std::ios::binary);
  BinaryWriter out(buffer);
  out.string(case_to_toml(c));
  out.scalar<uint8_t>(state.has_last_metrics);
  out.scalar(state.last_metrics);
  out.scalar(state.wall_seconds);
  out.scalar(state.steps_timed);
  sim.save(out);
  write_file_atomically(path, checkpoint_bytes(buffer.str()));
}

// A checkpoint continues the case it was written with: only how long it runs and on how many threads may
// change (the run directory's case.toml is a copy for the user, not what the resume trusts).
void check_checkpoint_case(const Case& c, const Case& stored, const std::string& path) {
  for (const auto& key : differing_keys(c, stored)) {
    if (key == "run.duration" || key == "run.threads" || key == "name") continue;
    throw InputError("--resume: key '" + key + "' = " + key_value_text(c, key) + " differs from the case " + path +
                     " was written with (" + key_value_text(stored, key) + ")");
  }
}

Checkpoint load_checkpoint(const std::string& path, const Case& c) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw InputError(path + ": no checkpoint to resume from");
  file.close();
  return restore_checkpoint(checkpoint_body(read_file(path), path), c, path);
}

Checkpoint restore_checkpoint(const std::string& body, const Case& c, const std::string& path) {
  std::istringstream stream(body, std::ios::binary);
  BinaryReader in(stream, path, body.size());
  std::string case_toml = in.string();
  check_checkpoint_case(c, case_from_toml_text(case_toml, path + " (its case)"), path);
  RunLoopState state;
  state.has_last_metrics = in.scalar<uint8_t>() != 0;
  state.last_metrics = in.scalar<MetricsRow>();
  state.wall_seconds = in.scalar<double>();
  state.steps_timed = in.scalar<int64_t>();
  auto sim = std::make_unique<Simulation>(c, in);
  if (stream.peek() != std::char_traits<char>::eof()) throw InputError(path + ": checkpoint has bytes after its state");
  return {std::move(case_toml), state, std::move(sim)};
}

}  // namespace cohesim
