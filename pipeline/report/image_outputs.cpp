#include "pipeline/report/image_outputs.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "people/mean_shift.hpp"
#include "people/thermal_detect.hpp"
#include "pipeline/stats.hpp"

namespace pptrack {
namespace {

/// The tiles side by side as one PNG; nothing when there are none.
bool WriteStrip(const std::vector<cv::Mat>& tiles, const std::string& path, std::string* error) {
  if (tiles.empty()) return true;
  cv::Mat strip;
  cv::hconcat(tiles, strip);
  errno = 0;
  if (cv::imwrite(path, strip)) return true;
  *error = WriteError(path, errno);
  return false;
}

}  // namespace

bool DetectionsCsvSink::Open(const std::string& path, std::string* error) {
  return out_.Open(path, error) &&
         out_.Write("frame,x,y,w,h,contact_u,contact_v,map_x,map_y\n", error);
}

bool DetectionsCsvSink::Add(std::size_t i, const ImageFrame&, const ImageResult& r, double,
                            std::string* error) {
  std::ostringstream rows;
  for (const ImageDetection& d : r.detections) {
    rows << i + 1 << ',' << d.box.x << ',' << d.box.y << ',' << d.box.width << ',' << d.box.height
         << ',' << d.box.cx() << ',' << d.box.y + d.box.height << ',';
    if (d.map)
      rows << d.map->x() << ',' << d.map->y();
    else
      rows << ',';
    rows << '\n';
  }
  return out_.Write(rows.str(), error);  // a frame at a time
}

bool DetectionsCsvSink::Close(std::string* error) { return out_.Close(error); }

DetectionStripSink::DetectionStripSink(std::size_t frames, std::size_t tiles)
    : every_(std::max<std::size_t>(1, frames / tiles)), tiles_(tiles) {}

bool DetectionStripSink::Add(std::size_t i, const ImageFrame& frame, const ImageResult& r, double,
                             std::string*) {
  if (i % every_ != every_ / 2 || kept_.size() >= tiles_) return true;
  cv::Mat tile = frame.image.clone();  // blobs green, contact points red
  for (const ImageDetection& d : r.detections) {
    cv::rectangle(tile, cv::Rect2f(d.box.x, d.box.y, d.box.width, d.box.height), {0, 220, 0}, 2);
    const cv::Point2f foot(d.box.cx(), d.box.y + d.box.height);
    cv::circle(tile, foot, 4, {0, 0, 255}, cv::FILLED);
    if (d.map) {
      char label[32];
      std::snprintf(label, sizeof(label), "%.1f,%.1f", d.map->x(), d.map->y());
      cv::putText(tile, label, foot + cv::Point2f(5, 12), cv::FONT_HERSHEY_SIMPLEX, 0.45,
                  {0, 0, 255}, 1);
    }
  }
  char label[48];
  std::snprintf(label, sizeof(label), "#%zu: %zu blobs", i + 1, r.detections.size());
  cv::putText(tile, label, {6, 22}, cv::FONT_HERSHEY_SIMPLEX, 0.7, {0, 220, 255}, 2);
  cv::resize(tile, tile, cv::Size(384, tile.rows * 384 / std::max(1, tile.cols)));
  kept_.push_back(tile);
  return true;
}

bool DetectionStripSink::Write(const std::string& path, std::string* error) const {
  return WriteStrip(kept_, path, error);
}

bool DetectionCountSink::Add(std::size_t, const ImageFrame&, const ImageResult& r, double plugin_ms,
                             std::string*) {
  counts_.push_back(int(r.detections.size()));
  ms_.push_back(plugin_ms);
  return true;
}

DetectionCountSink::Stats DetectionCountSink::stats() const {
  Stats s;
  if (counts_.empty()) return s;
  s.median = Median(std::vector<double>(counts_.begin(), counts_.end()));
  s.min = *std::min_element(counts_.begin(), counts_.end());
  s.max = *std::max_element(counts_.begin(), counts_.end());
  std::vector<double> jumps;
  for (std::size_t i = 1; i < counts_.size(); ++i)
    jumps.push_back(std::abs(counts_[i] - counts_[i - 1]));
  s.max_change = jumps.empty() ? 0 : int(*std::max_element(jumps.begin(), jumps.end()));
  if (!jumps.empty()) {
    double sum = 0;
    for (double j : jumps) sum += j;
    s.mean_change = sum / double(jumps.size());
  }
  s.median_ms = Median(ms_);
  return s;
}

TrackStripSink::TrackStripSink(std::size_t frames, const std::vector<ImageBox>& truth)
    : frames_(frames), tiles_(std::min<std::size_t>(8, frames)), truth_(truth) {}

bool TrackStripSink::Add(std::size_t i, const ImageFrame& frame, const ImageResult& r, double,
                         std::string*) {
  const std::size_t n = tiles_;
  const std::size_t k = kept_.size();
  if (k >= n || i != (n == 1 ? 0 : k * (frames_ - 1) / (n - 1))) return true;
  cv::Mat tile;
  if (frame.image.channels() == 1)
    cv::cvtColor(frame.image, tile, cv::COLOR_GRAY2BGR);
  else
    tile = frame.image.clone();
  auto rect = [](const ImageBox& b) { return cv::Rect2f(b.x, b.y, b.width, b.height); };
  if (i < truth_.size()) cv::rectangle(tile, rect(truth_[i]), {255, 255, 255}, 1);
  for (const ImageDetection& d : r.detections) {
    cv::rectangle(tile, rect(d.box), {0, 230, 230}, 1);
    cv::putText(tile, d.label, {int(d.box.x), int(d.box.y) - 3}, cv::FONT_HERSHEY_SIMPLEX, 0.35,
                {0, 230, 230}, 1);
  }
  char label[64];
  std::snprintf(label, sizeof(label), "#%zu %s", i + 1, r.state.c_str());
  for (const ImageTrack& t : r.tracks) {
    cv::rectangle(tile, rect(t.box), t.lost ? cv::Scalar(0, 0, 255) : cv::Scalar(0, 220, 0), 2);
    std::snprintf(label, sizeof(label), "#%zu d=%.2f", i + 1, t.distance);
  }
  cv::putText(tile, label, {4, 14}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 220, 255}, 1);
  if (!kept_.empty() && tile.size() != kept_[0].size()) cv::resize(tile, tile, kept_[0].size());
  kept_.push_back(tile);
  return true;
}

bool TrackStripSink::Write(const std::string& path, std::string* error) const {
  return WriteStrip(kept_, path, error);
}

bool WriteTrackBoxes(const std::string& path, const std::vector<ImageResult>& results,
                     const std::vector<ImageBox>& truth, TrackBoxStats* stats, std::string* error) {
  std::ostringstream csv;
  csv << "frame,x,y,w,h,distance,lost,state\n";
  TrackBoxStats s;
  double error_sum = 0;
  for (std::size_t i = 0; i < results.size(); ++i) {
    const ImageResult& r = results[i];
    csv << i + 1 << ',';
    if (r.tracks.empty()) {
      csv << ",,,,,," << r.state << '\n';
      continue;
    }
    const ImageTrack& t = r.tracks[0];
    csv << t.box.x << ',' << t.box.y << ',' << t.box.width << ',' << t.box.height << ','
        << t.distance << ',' << int(t.lost) << ',' << r.state << '\n';
    s.lost += t.lost;
    ++s.tracked;
    if (s.first_lock < 0) s.first_lock = int(i);
    if (i < truth.size() && !truth[i].empty()) {  // not scored where the target is not visible
      error_sum += BoxError(truth[i], t.box);
      s.iou_hits += IntersectionOverUnion(truth[i], t.box) >= 0.5;
    }
  }
  s.mae_px = s.tracked ? error_sum / s.tracked : 0;
  *stats = s;
  return WriteTextFile(path, csv.str(), error);
}

}  // namespace pptrack
