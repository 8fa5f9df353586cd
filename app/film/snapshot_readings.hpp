// A run's snapshots as one camera films them and one reading measures them, kept beside the run. Filming a
// snapshot (drawing some thousand spheres off screen, blurring, thresholding) costs far more than anything
// else a clip's diagnosis does with it, and every experiment diagnosed against the same base through the same
// camera films the same snapshots again: the base's 18 runs, the signatures and each measurement candidate's
// re-readings (a time origin re-reads the same frames at other instants). So each (run, camera, reading) keeps
// its measurements in RUN/readings/<key>.csv, one line per snapshot.
//
// The key names everything the measurement depends on: the filming camera and the reading's calibration,
// the frame's size, the tank, and the program itself (a hash of the running executable: another build may draw
// or threshold otherwise, so its readings are not reused). A snapshot is found by its index, file and time.
// Only the scalar metrics are kept (the width profile is not).
#pragma once

#include <filesystem>
#include <map>
#include <string>

#include "app/film/footage_calibration.hpp"
#include "engine/vec3.hpp"
#include "video/blob_metrics.hpp"

namespace cohesim::app {

// The key of a camera and a reading for RUN/readings/<key>.csv.
std::string filming_key(const FootageCalibration& filming, const FootageCalibration& reading, int width, int height,
                        const Vec3& box);

class SnapshotReadings {
 public:
  // The readings kept for `key` in `run` (none when there are none, or the file is unreadable). An empty key
  // keeps them in memory only.
  SnapshotReadings(const std::filesystem::path& run, const std::string& key);
  // The measurement of snapshot `index` (file `file` at time `time`), or null when none is kept.
  const video::BlobMeasurement* find(size_t index, const std::string& file, double time) const;
  // Keeps a measurement (its scalars) and returns it as kept.
  const video::BlobMeasurement& add(size_t index, const std::string& file, double time,
                                    const video::BlobMeasurement& b);
  // Writes the file again when something was added: a new file renamed over the old, so that a reading
  // interrupted or run beside another leaves a whole file (the last writer's).
  void save() const;

 private:
  struct Entry {
    std::string file;
    double time = 0;
    video::BlobMeasurement blob;
  };
  std::filesystem::path path_;
  std::map<size_t, Entry> entries_;
  bool added_ = false;
};

}  // namespace cohesim::app
