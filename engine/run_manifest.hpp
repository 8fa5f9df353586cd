// A run directory's manifest.json: every file a cohesim command wrote into it, by its path inside the
// directory, with the command that wrote it, its length and its CRC-32. Readers check what they read back
// against it; --force removes exactly what it lists.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace cohesim {

struct ManifestEntry {
  std::string by;       // the command that wrote it ("run", "compare", ...)
  bool sealed = false;  // length and CRC-32 known; a file listed but not sealed is being written
  uint64_t bytes = 0;
  uint32_t crc32 = 0;
};

class RunManifest {
 public:
  static constexpr const char* kFileName = "manifest.json";

  explicit RunManifest(std::filesystem::path dir) : dir_(std::move(dir)) {}
  // The directory's manifest; nullopt when it has none; InputError when it is damaged.
  static std::optional<RunManifest> load(const std::filesystem::path& dir);

  // Lists NAME as written (or about to be) by BY; a new name is saved at once, so that a file is never on disk
  // unlisted. Its length and CRC-32 are taken by seal().
  void touch(const std::string& name, const std::string& by);
  void forget(const std::string& name);
  // Takes the length and CRC-32 of every touched file from the disk (a missing one is forgotten), then saves.
  void seal();
  void save() const;

  // "" when NAME is listed, sealed and on disk as sealed; otherwise what is wrong, in a few words.
  std::string check(const std::string& name) const;
  // The first file that fails its check, as "NAME: what is wrong"; "" when all pass.
  std::string check_all() const;

  const std::map<std::string, ManifestEntry>& entries() const { return entries_; }
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
  std::map<std::string, ManifestEntry> entries_;
};

// Adds files a command wrote into a run directory to its manifest (made if the directory has none).
void record_in_manifest(const std::filesystem::path& dir, const std::vector<std::string>& names, const std::string& by);

// Files written into OUT_DIR (by their names there) are added to RUN_DIR's manifest when OUT_DIR lies inside
// that run directory (compare's comparison/, render --out inside a run); elsewhere nothing is recorded.
void record_outputs_in_run(const std::filesystem::path& run_dir, const std::filesystem::path& out_dir,
                           const std::vector<std::string>& names, const std::string& by);

// Before FILE of a run directory is read back: InputError naming it when the run's manifest lists it and it
// does not match (a file the manifest does not list, or a directory without a manifest, is read as it is).
void check_run_file(const std::filesystem::path& file);

// The names a run directory is documented to hold (for directories made before manifests): its own files,
// snapshots/<series>_NNNNNN.<ext>, comparison/ and the temporary files of atomic writes.
bool is_documented_run_file(const std::string& name);

}  // namespace cohesim
