#include "app/film/snapshot_readings.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>

#include "engine/errors.hpp"
#include "engine/file_util.hpp"
#include "engine/text_fields.hpp"
#include "engine/text_hash.hpp"

namespace fs = std::filesystem;

namespace cohesim::app {
namespace {

// The running program's own bytes, hashed once: "" when they cannot be read (then nothing is kept).
const std::string& program_hash() {
  static const std::string hash = [] {
    try {
      return text_hash(read_file("/proc/self/exe"));
    } catch (const std::exception&) {
      return std::string();
    }
  }();
  return hash;
}

void append_calibration(std::string& key, const char* what, const FootageCalibration& c) {
  const video::ImageScale& s = c.scale;
  char line[512];
  std::snprintf(
      line, sizeof line,
      "%s: m_per_px=%.17g surface_row=%.17g roi=%d,%d,%d,%d polarity=%d threshold=%.17g threshold_offset=%.17g "
      "min_fragment_px=%d open_px=%d perspective=%d distance_m=%.17g focal_px=%.17g blur_px=%.17g background=",
      what, s.m_per_px, s.surface_row, s.roi_x, s.roi_y, s.roi_w, s.roi_h, int(s.polarity), s.threshold,
      s.threshold_offset, s.min_fragment_px, s.open_px, int(c.perspective), c.distance_m, c.focal_px, c.blur_px);
  key += line + c.background + "\n";
}

constexpr const char* kHeader =
    "index,file,time,found,front_depth_m,rear_depth_m,centroid_depth_m,centroid_x_m,width_m,width_5_95_m,height_m,area_"
    "m2,fragments,polarity";

}  // namespace

std::string filming_key(const FootageCalibration& filming, const FootageCalibration& reading, int width, int height,
                        const Vec3& box) {
  if (program_hash().empty()) return "";
  // The release time is the clip's, not the camera's: the runs are filmed at their own times.
  std::string key = "program " + program_hash() + "\n";
  append_calibration(key, "filming", filming);
  append_calibration(key, "reading", reading);
  char line[160];
  std::snprintf(line, sizeof line, "frame %dx%d box %.17g %.17g %.17g\n", width, height, box.x, box.y, box.z);
  return text_hash(key + line);
}

SnapshotReadings::SnapshotReadings(const fs::path& run, const std::string& key) {
  if (key.empty()) return;
  path_ = run / "readings" / (key + ".csv");
  std::ifstream in(path_);
  std::string line;
  if (!in || !std::getline(in, line) || line != kHeader) return;
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = csv_cells(line);
    if (cells.size() != 14) continue;  // a damaged line is filmed again
    try {
      Entry e;
      e.file = cells[1];
      e.time = std::stod(cells[2]);
      video::BlobMeasurement& b = e.blob;
      b.found = cells[3] == "1";
      b.front_depth_m = std::stod(cells[4]), b.rear_depth_m = std::stod(cells[5]),
      b.centroid_depth_m = std::stod(cells[6]);
      b.centroid_x_m = std::stod(cells[7]), b.width_m = std::stod(cells[8]), b.width_5_95_m = std::stod(cells[9]);
      b.height_m = std::stod(cells[10]), b.area_m2 = std::stod(cells[11]), b.fragments = std::stoi(cells[12]);
      b.polarity = video::Polarity(std::stoi(cells[13]));
      entries_[size_t(std::stoul(cells[0]))] = std::move(e);
    } catch (const std::exception&) {
    }
  }
}

const video::BlobMeasurement* SnapshotReadings::find(size_t index, const std::string& file, double time) const {
  const auto it = entries_.find(index);
  if (it == entries_.end() || it->second.file != file || it->second.time != time) return nullptr;
  return &it->second.blob;
}

const video::BlobMeasurement& SnapshotReadings::add(size_t index, const std::string& file, double time,
                                                    const video::BlobMeasurement& b) {
  Entry& e = entries_[index] = Entry{file, time, b};
  e.blob.width_profile_m.clear();
  added_ = true;
  return e.blob;
}

void SnapshotReadings::save() const {
  if (!added_ || path_.empty()) return;
  std::string text = std::string(kHeader) + "\n";
  for (const auto& [index, e] : entries_) {
    if (e.file.find_first_of(",\n") != std::string::npos) continue;  // not a CSV cell: filmed again next time
    const video::BlobMeasurement& b = e.blob;
    char line[640];
    std::snprintf(line, sizeof line, "%zu,%s,%.17g,%d,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%d,%d\n", index,
                  e.file.c_str(), e.time, int(b.found), b.front_depth_m, b.rear_depth_m, b.centroid_depth_m,
                  b.centroid_x_m, b.width_m, b.width_5_95_m, b.height_m, b.area_m2, b.fragments, int(b.polarity));
    text += line;
  }
  // Only a saving: a cache that cannot be written costs the filming next time, not this reading.
  try {
    fs::create_directories(path_.parent_path());
    write_file_atomically(path_.string(), text);
  } catch (const std::exception& ex) {
    std::fprintf(stderr, "warning: the readings are not kept: %s\n", ex.what());
  }
}

}  // namespace cohesim::app
