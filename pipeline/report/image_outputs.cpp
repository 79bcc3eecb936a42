#include "pipeline/report/image_outputs.hpp"

#include <algorithm>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace pptrack {

bool DetectionsCsvSink::Open(const std::string& path, std::string* error) {
  path_ = path;
  out_.open(path);
  out_ << "frame,x,y,w,h,contact_u,contact_v,map_x,map_y\n";
  if (out_) return true;
  *error = path + ": cannot write";
  return false;
}

bool DetectionsCsvSink::Add(std::size_t i, const ImageFrame&, const ImageResult& r, double,
                            std::string* error) {
  for (const ImageDetection& d : r.detections) {
    out_ << i + 1 << ',' << d.box.x << ',' << d.box.y << ',' << d.box.width << ',' << d.box.height
         << ',' << d.box.cx() << ',' << d.box.y + d.box.height << ',';
    if (d.map)
      out_ << d.map->x() << ',' << d.map->y();
    else
      out_ << ',';
    out_ << '\n';
  }
  if (out_) return true;
  *error = path_ + ": cannot write";
  return false;
}

bool DetectionsCsvSink::Close(std::string* error) {
  if (out_.flush()) return true;
  *error = path_ + ": cannot write";
  return false;
}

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
  if (kept_.empty()) return true;
  cv::Mat strip;
  cv::hconcat(kept_, strip);
  if (cv::imwrite(path, strip)) return true;
  *error = path + ": cannot write";
  return false;
}

}  // namespace pptrack
