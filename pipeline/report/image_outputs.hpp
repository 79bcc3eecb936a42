#pragma once
/// @file Result files of the image-space branches, as sinks of RunImageBranch.
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "pipeline/image_run.hpp"

namespace pptrack {

/// @brief blobs.csv (`frame,x,y,w,h,contact_u,contact_v,map_x,map_y`): every detection's box
/// [px], floor contact point [px] and map position [m] (empty when uncalibrated); frames from 1.
class DetectionsCsvSink final : public ImageSink {
 public:
  /// @brief False + *error when the file cannot be created.
  bool Open(const std::string& path, std::string* error);
  bool Add(std::size_t i, const ImageFrame& frame, const ImageResult& result, double plugin_ms,
           std::string* error) override;
  /// @brief Flushes; false + *error when anything could not be written.
  bool Close(std::string* error);

 private:
  std::string path_;
  std::ofstream out_;
};

/// @brief strip.png: up to `tiles` frames spread over `frames`, each with its detections' boxes
/// (green), contact points (red) and map positions, side by side at 384 px wide.
class DetectionStripSink final : public ImageSink {
 public:
  DetectionStripSink(std::size_t frames, std::size_t tiles = 8);
  bool Add(std::size_t i, const ImageFrame& frame, const ImageResult& result, double plugin_ms,
           std::string* error) override;
  /// @brief Writes the strip (nothing when no frame was kept); false + *error when it cannot.
  bool Write(const std::string& path, std::string* error) const;

 private:
  std::size_t every_, tiles_;
  std::vector<cv::Mat> kept_;
};

}  // namespace pptrack
