#include "video/blob_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

namespace cohesim::video {

BlobMeasurement measure_blob(const uint8_t* rgb, int width, int height, const ImageScale& s,
                             const uint8_t* background) {
  BlobMeasurement m;
  const cv::Mat image(height, width, CV_8UC3, const_cast<uint8_t*>(rgb));
  cv::Rect roi(0, 0, width, height);
  if (s.roi_w > 0 && s.roi_h > 0) roi &= cv::Rect(s.roi_x, s.roi_y, s.roi_w, s.roi_h);
  if (roi.empty()) return m;
  cv::Mat grey;
  cv::cvtColor(image(roi), grey, cv::COLOR_RGB2GRAY);
  // Against a background: the signed difference, folded so that the blob is bright.
  cv::Mat signal;
  Polarity polarity = s.polarity;
  if (background) {
    cv::Mat bg_grey;
    cv::cvtColor(cv::Mat(height, width, CV_8UC3, const_cast<uint8_t*>(background))(roi), bg_grey, cv::COLOR_RGB2GRAY);
    cv::Mat darker, brighter;
    cv::subtract(bg_grey, grey, darker);  // saturates at 0
    cv::subtract(grey, bg_grey, brighter);
    if (polarity == Polarity::detect)
      polarity = cv::sum(darker)[0] >= cv::sum(brighter)[0] ? Polarity::dark_on_bright : Polarity::bright_on_dark;
    signal = polarity == Polarity::dark_on_bright ? darker : brighter;
  } else {
    if (polarity == Polarity::detect) {
      // The blob is the minority: with Otsu's split, the smaller class is the blob.
      cv::Mat mask;
      cv::threshold(grey, mask, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
      polarity = cv::countNonZero(mask) > int(mask.total() / 2) ? Polarity::dark_on_bright : Polarity::bright_on_dark;
    }
    signal = polarity == Polarity::dark_on_bright ? 255 - grey : grey;
  }
  m.polarity = polarity;
  cv::Mat mask;
  // A set threshold or Otsu's, plus the reading's offset.
  double threshold = s.threshold;
  if (threshold <= 0) {
    // Otsu's split, moved to half-way between its two classes' mean levels (one step of Ridler and Calvard's
    // iteration): Otsu's criterion is flat across the gap between well-separated classes, and the level
    // half-way between the blob's and the background's is where a blurred edge lies (its 50% point).
    const double otsu = cv::threshold(signal, mask, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
    const double n_above = cv::countNonZero(mask), n = double(signal.total());
    const double sum_above = cv::sum(signal & mask)[0], sum_all = cv::sum(signal)[0];
    threshold = n_above > 0 && n_above < n ? 0.5 * (sum_above / n_above + (sum_all - sum_above) / (n - n_above)) : otsu;
  }
  cv::threshold(signal, mask, threshold + s.threshold_offset, 255, cv::THRESH_BINARY);
  if (s.open_px > 1)
    cv::morphologyEx(mask, mask, cv::MORPH_OPEN, cv::getStructuringElement(cv::MORPH_RECT, {s.open_px, s.open_px}));
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  std::vector<char> keep(size_t(n), 0);
  for (int c = 1; c < n; ++c)
    if (stats.at<int>(c, cv::CC_STAT_AREA) >= s.min_fragment_px) keep[size_t(c)] = 1, ++m.fragments;
  if (m.fragments == 0) return m;
  // One pass over the kept pixels: extents, area, centroid, the per-row extent, the x distribution.
  int x_min = std::numeric_limits<int>::max(), x_max = -1, y_min = std::numeric_limits<int>::max(), y_max = -1;
  double sx = 0, sy = 0;
  long area = 0;
  std::vector<int> row_lo(size_t(roi.height), std::numeric_limits<int>::max()), row_hi(size_t(roi.height), -1);
  std::vector<int> column_lo(size_t(roi.width), std::numeric_limits<int>::max()), column_hi(size_t(roi.width), -1);
  std::vector<long> column(size_t(roi.width), 0);
  for (int y = 0; y < roi.height; ++y) {
    const int* l = labels.ptr<int>(y);
    for (int x = 0; x < roi.width; ++x) {
      if (!keep[size_t(l[x])]) continue;
      x_min = std::min(x_min, x), x_max = std::max(x_max, x), y_min = std::min(y_min, y), y_max = std::max(y_max, y);
      sx += x + 0.5, sy += y + 0.5, ++area, ++column[size_t(x)];
      row_lo[size_t(y)] = std::min(row_lo[size_t(y)], x), row_hi[size_t(y)] = std::max(row_hi[size_t(y)], x);
      column_lo[size_t(x)] = std::min(column_lo[size_t(x)], y), column_hi[size_t(x)] = y;
    }
  }
  // The outer edges to a fraction of a pixel: where the signal crosses the threshold between the outermost blob
  // pixel's centre and its outer neighbour's, linearly interpolated (a lens-blurred edge falls smoothly across a
  // pixel or two, so the crossing moves with the edge, where the last pixel above the threshold jumps a whole
  // pixel). A sharp edge (signal S inside, 0 outside, threshold S/2) crosses half-way: the pixel's outer side,
  // as before. Each extent is the outermost crossing over the rows or columns.
  const double cut = threshold + s.threshold_offset;
  auto beyond = [&](int x, int y, int dx, int dy) {  // the crossing's distance past the centre of blob pixel (x, y)
    const int nx = x + dx, ny = y + dy;
    if (nx < 0 || ny < 0 || nx >= roi.width || ny >= roi.height) return 0.5;
    const double in = signal.at<uint8_t>(y, x), out = signal.at<uint8_t>(ny, nx);
    return in > out ? std::clamp((in - cut) / (in - out), 0.0, 1.0) : 1.0;  // a neighbour as strong: its far side
  };
  double front = -1e300, rear = 1e300, left = 1e300, right = -1e300;
  for (int x = 0; x < roi.width; ++x)
    if (column_hi[size_t(x)] >= 0)
      front = std::max(front, column_hi[size_t(x)] + 0.5 + beyond(x, column_hi[size_t(x)], 0, 1)),
      rear = std::min(rear, column_lo[size_t(x)] + 0.5 - beyond(x, column_lo[size_t(x)], 0, -1));
  for (int y = 0; y < roi.height; ++y)
    if (row_hi[size_t(y)] >= 0)
      right = std::max(right, row_hi[size_t(y)] + 0.5 + beyond(row_hi[size_t(y)], y, 1, 0)),
      left = std::min(left, row_lo[size_t(y)] + 0.5 - beyond(row_lo[size_t(y)], y, -1, 0));
  const double k = s.m_per_px, ox = roi.x, oy = roi.y;
  m.found = true;
  m.clear_top_px = y_min, m.clear_bottom_px = roi.height - 1 - y_max;
  m.clear_left_px = x_min, m.clear_right_px = roi.width - 1 - x_max;
  m.front_depth_m = (oy + front - s.surface_row) * k;
  m.rear_depth_m = (oy + rear - s.surface_row) * k;
  m.centroid_depth_m = (oy + sy / double(area) - s.surface_row) * k;
  m.centroid_x_m = (ox + sx / double(area)) * k;
  m.width_m = (right - left) * k;
  m.height_m = (front - rear) * k;
  m.area_m2 = double(area) * k * k;
  // 5–95% extent of the blob's pixels along x.
  long seen = 0;
  int x5 = x_min, x95 = x_max;
  bool got5 = false;
  for (int x = x_min; x <= x_max; ++x) {
    seen += column[size_t(x)];
    if (!got5 && seen >= 0.05 * double(area)) x5 = x, got5 = true;
    if (seen >= 0.95 * double(area)) {
      x95 = x;
      break;
    }
  }
  m.width_5_95_m = (x95 - x5 + 1) * k;
  for (int y = y_min; y <= y_max; ++y)
    m.width_profile_m.push_back(row_hi[size_t(y)] >= 0 ? (row_hi[size_t(y)] - row_lo[size_t(y)] + 1) * k : 0.0);
  return m;
}

std::vector<double> interval_velocity(const std::vector<double>& depth, double fps, int frames) {
  std::vector<double> v(depth.size(), std::numeric_limits<double>::quiet_NaN());
  for (size_t i = size_t(frames); i < depth.size(); ++i)
    v[i] = (depth[i] - depth[i - size_t(frames)]) * fps / frames;  // s/t over the interval ending at i
  return v;
}

std::vector<double> smoothed_velocity(const std::vector<double>& depth, double fps, int window) {
  const size_t n = depth.size(), h = size_t(window / 2);
  std::vector<double> mean(n, std::numeric_limits<double>::quiet_NaN()), v(n, std::numeric_limits<double>::quiet_NaN());
  for (size_t i = h; i + h < n; ++i) {
    double s = 0;
    for (size_t j = i - h; j <= i + h; ++j) s += depth[j];
    mean[i] = s / double(2 * h + 1);
  }
  for (size_t i = h + 1; i + h + 1 < n; ++i) v[i] = (mean[i + 1] - mean[i - 1]) * fps / 2.0;
  return v;
}

}  // namespace cohesim::video
