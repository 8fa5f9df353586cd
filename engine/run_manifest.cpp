#include "engine/run_manifest.hpp"

#include <cinttypes>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <set>

#include "engine/checked_file.hpp"
#include "engine/errors.hpp"
#include "engine/file_util.hpp"

namespace fs = std::filesystem;

namespace cohesim {
namespace {

constexpr const char* kFormat = "cohesim-run-manifest";
constexpr int kVersion = 1;

std::string hex32(uint32_t v) {
  char buf[9];
  std::snprintf(buf, sizeof buf, "%08" PRIx32, v);
  return buf;
}

// A name inside the directory: relative, without "..", not the manifest itself.
bool inside(const std::string& name) {
  if (name.empty() || name[0] == '/' || name == RunManifest::kFileName) return false;
  for (const auto& part : fs::path(name))
    if (part == "..") return false;
  return true;
}

}  // namespace

std::optional<RunManifest> RunManifest::load(const fs::path& dir) {
  const fs::path file = dir / kFileName;
  if (!fs::exists(file)) return std::nullopt;
  const std::string where = file.string();
  RunManifest m(dir);
  try {
    const auto j = nlohmann::json::parse(read_file(where));
    if (j.value("format", "") != kFormat || j.value("version", 0) != kVersion)
      throw InputError(where + ": not a cohesim run manifest of version " + std::to_string(kVersion));
    const auto& files = j.at("files");
    // The manifest's own check: the CRC-32 of its file list as written.
    if (j.at("crc32").get<std::string>() != hex32(crc32_of(files.dump())))
      throw InputError(where + ": damaged (its CRC-32 does not match its list)");
    for (const auto& [name, e] : files.items()) {
      if (!inside(name)) throw InputError(where + ": lists '" + name + "', outside the run directory");
      ManifestEntry entry;
      entry.by = e.at("by").get<std::string>();
      entry.sealed = e.contains("crc32");
      if (entry.sealed) {
        entry.bytes = e.at("bytes").get<uint64_t>();
        entry.crc32 = uint32_t(std::stoul(e.at("crc32").get<std::string>(), nullptr, 16));
      }
      m.entries_[name] = entry;
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(where + ": damaged (" + std::string(e.what()).substr(0, 80) + ")");
  } catch (const std::logic_error&) {  // std::stoul
    throw InputError(where + ": damaged (a CRC-32 that is not hexadecimal)");
  }
  return m;
}

void RunManifest::touch(const std::string& name, const std::string& by) {
  if (!inside(name)) throw InputError("run manifest: '" + name + "' is not inside the run directory");
  auto [it, added] = entries_.try_emplace(name);
  it->second.by = by;
  it->second.sealed = false;
  if (added) save();
}

void RunManifest::forget(const std::string& name) { entries_.erase(name); }

void RunManifest::seal() {
  for (auto it = entries_.begin(); it != entries_.end();) {
    ManifestEntry& e = it->second;
    if (!e.sealed) {
      const fs::path file = dir_ / it->first;
      if (!fs::is_regular_file(file)) {
        it = entries_.erase(it);
        continue;
      }
      e.crc32 = crc32_of_file(file.string(), &e.bytes);
      e.sealed = true;
    }
    ++it;
  }
  save();
}

void RunManifest::save() const {
  nlohmann::json files = nlohmann::json::object();
  for (const auto& [name, e] : entries_) {
    nlohmann::json j = {{"by", e.by}};
    if (e.sealed) j["bytes"] = e.bytes, j["crc32"] = hex32(e.crc32);
    files[name] = j;
  }
  const nlohmann::json doc = {
      {"format", kFormat}, {"version", kVersion}, {"files", files}, {"crc32", hex32(crc32_of(files.dump()))}};
  write_file_atomically((dir_ / kFileName).string(), doc.dump(1) + "\n");
}

std::string RunManifest::check(const std::string& name) const {
  const auto it = entries_.find(name);
  if (it == entries_.end()) return "not in the run's manifest";
  if (!it->second.sealed) return "listed as being written (its run is still going, or was stopped while writing it)";
  const fs::path file = dir_ / name;
  if (!fs::is_regular_file(file)) return "missing";
  std::error_code ec;
  const auto size = fs::file_size(file, ec);
  if (ec || size != it->second.bytes)
    return std::to_string(ec ? 0 : size) + " bytes where the manifest says " + std::to_string(it->second.bytes);
  if (crc32_of_file(file.string()) != it->second.crc32) return "its CRC-32 differs from the manifest's";
  return "";
}

std::string RunManifest::check_all() const {
  for (const auto& [name, e] : entries_)
    if (std::string why = check(name); !why.empty()) return name + ": " + why;
  return "";
}

void record_in_manifest(const fs::path& dir, const std::vector<std::string>& names, const std::string& by) {
  RunManifest m = RunManifest::load(dir).value_or(RunManifest(dir));
  for (const auto& name : names) m.touch(name, by);
  m.seal();
}

void record_outputs_in_run(const fs::path& run_dir, const fs::path& out_dir, const std::vector<std::string>& names,
                           const std::string& by) {
  std::error_code ec;
  const fs::path run = fs::weakly_canonical(run_dir, ec), out = fs::weakly_canonical(out_dir, ec);
  if (ec || !fs::is_regular_file(run / "case.toml")) return;
  const fs::path inner = out.lexically_relative(run);
  if (inner.empty() || *inner.begin() == "..") return;
  std::vector<std::string> relative;
  for (const auto& name : names) relative.push_back((inner / name).lexically_normal().generic_string());
  record_in_manifest(run, relative, by);
}

void check_run_file(const fs::path& file) {
  fs::path dir = file.parent_path();
  std::string name = file.filename().string();
  if (dir.filename() == "snapshots" || dir.filename() == "comparison")
    name = dir.filename().string() + "/" + name, dir = dir.parent_path();
  if (dir.empty()) dir = ".";
  const auto m = RunManifest::load(dir);
  if (!m || !m->entries().count(name)) return;
  if (const std::string why = m->check(name); !why.empty())
    throw InputError(file.string() + ": " + why + " (checked against " + (dir / RunManifest::kFileName).string() + ")");
}

bool is_documented_run_file(const std::string& name_in) {
  std::string name = name_in;
  // An atomic write's temporary: NAME.tmpPID.
  if (const size_t t = name.rfind(".tmp");
      t != std::string::npos && t + 4 < name.size() && name.find_first_not_of("0123456789", t + 4) == std::string::npos)
    name.resize(t);
  static const std::set<std::string> files = {"case.toml",
                                              "metrics.csv",
                                              "summary.json",
                                              "checkpoint.bin",
                                              "initial_particles.csv",
                                              "render.mp4",
                                              "particles.pvd",
                                              "liquid_slice.pvd",
                                              "liquid.pvd",
                                              "manifest.json",
                                              "snapshots",
                                              "comparison",
                                              "frames"};
  if (files.count(name)) return true;
  const size_t slash = name.find('/');
  if (slash == std::string::npos || name.find('/', slash + 1) != std::string::npos) return false;
  const std::string folder = name.substr(0, slash), file = name.substr(slash + 1);
  if (file.empty()) return false;
  if (folder == "comparison" || folder == "frames") return true;
  if (folder != "snapshots") return false;
  // snapshots/<series>_NNNNNN.<ext>
  auto series = [&](const std::string& stem, const std::string& ext) {
    if (file.size() <= stem.size() + 1 + ext.size() || file.compare(0, stem.size() + 1, stem + "_") != 0 ||
        file.compare(file.size() - ext.size(), ext.size(), ext) != 0)
      return false;
    const std::string digits = file.substr(stem.size() + 1, file.size() - stem.size() - 1 - ext.size());
    return !digits.empty() && digits.find_first_not_of("0123456789") == std::string::npos;
  };
  return series("particles", ".vtu") || series("liquid_slice", ".vti") || series("liquid", ".vti");
}

}  // namespace cohesim
