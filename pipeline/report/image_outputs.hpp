#pragma once
/// @file Result files of the image-space branches, as sinks of RunImageBranch.
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "pipeline/files.hpp"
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
  RecordFile out_;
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

/// @brief Detections and plugin time per frame, and how stable the count is from frame to frame.
class DetectionCountSink final : public ImageSink {
 public:
  bool Add(std::size_t i, const ImageFrame& frame, const ImageResult& result, double plugin_ms,
           std::string* error) override;
  struct Stats {
    double median = 0;  ///< detections per frame
    int min = 0, max = 0;
    double mean_change = 0;  ///< |count - previous count|, mean over the frames
    int max_change = 0;
    double median_ms = 0;  ///< the plugin's time per frame
  };
  /// @brief All zero when no frame was seen.
  Stats stats() const;

 private:
  std::vector<int> counts_;
  std::vector<double> ms_;
};

/// @brief The thermal branch's strip.png: up to 8 frames evenly spread over `frames`, the track's
/// box in green (red once lost), the truth in white, while searching the people found in yellow
/// with their pose's name.
class TrackStripSink final : public ImageSink {
 public:
  /// @brief `truth`: the sequence's boxes, one per frame, or empty (kept by reference).
  TrackStripSink(std::size_t frames, const std::vector<ImageBox>& truth);
  bool Add(std::size_t i, const ImageFrame& frame, const ImageResult& result, double plugin_ms,
           std::string* error) override;
  bool Write(const std::string& path, std::string* error) const;

 private:
  std::size_t frames_, tiles_;
  const std::vector<ImageBox>& truth_;
  std::vector<cv::Mat> kept_;
};

/// @brief What a single-target image track did, against the truth when there is one.
struct TrackBoxStats {
  int tracked = 0, lost = 0;
  int first_lock = -1;  ///< first frame with a track (from 0), -1: never
  double mae_px = 0;    ///< mean Eq. (31) error over the tracked frames
  int iou_hits = 0;     ///< tracked frames with IoU >= 0.5
};

/// @brief boxes.csv (`frame,x,y,w,h,distance,lost,state`, frames from 1; the box fields empty
/// while no track is held) of `results`, and its stats against `truth` (empty: none).
bool WriteTrackBoxes(const std::string& path, const std::vector<ImageResult>& results,
                     const std::vector<ImageBox>& truth, TrackBoxStats* stats, std::string* error);

}  // namespace pptrack
