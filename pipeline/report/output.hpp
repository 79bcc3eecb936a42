#pragma once
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "mapping/bfs.hpp"
#include "pipeline/files.hpp"
#include "pipeline/frame.hpp"
#include "pipeline/people_detector.hpp"
#include "pipeline/people_tracking.hpp"

namespace pptrack {

/// @brief One frame's result as a single-line JSON object: frame, stamp, source, ground [a,b,c,d],
/// people (camera-frame centroid, foot point, ground-plane position, height, width, confidence,
/// ρ_HOG, box) and per-stage timings [ms]. Non-finite numbers are written as null.
std::string DetectionJson(const Frame& frame, const DetectionResult& result);

/// @brief A one-line JSON error record for a frame that could not be read or processed.
std::string ErrorJson(int frame_index, const std::string& source, const std::string& error);

/// @brief One sample of the target's similarities over time (NaN where it took no detection).
struct SimilaritySample {
  double t = 0;
  float joint = 0, motion = 0, color = 0, hog = 0;
};

/// @brief The target's joint similarity and its three terms over time, as the paper's Figs. 5
/// and 7, written as a PNG. False + *error when it cannot be written.
bool WriteSimilarityPlot(const std::string& path, const std::vector<SimilaritySample>& samples,
                         std::string* error);

/// @brief Writes the frame's RGB image with each person's box and confidence drawn (green:
/// confirmed, red: rejected) to `path` (format from its extension). False + *error on failure.
bool WriteAnnotatedImage(const std::string& path, const Frame& frame, const DetectionResult& result,
                         std::string* error);

/// @brief One frame of a tracking run drawn as `track --video` draws it (boxes, ids, the target
/// and its joint similarity), written to `path` (format from its extension: the run's snapshots
/// for `pptrack report` are JPEG). False + *error on failure.
bool WriteTrackingImage(const std::string& path, const Frame& frame, const TrackingResult& r,
                        std::string* error);

/// @brief `track --video FILE`: the RGB stream with each tracked person's box and id, the target's
/// box in magenta with its joint similarity (Eq. 19), confirmed tracks green, tentative grey.
/// OpenCV's VideoWriter (FFmpeg): `.mp4` is written as MPEG-4 part 2, `.avi` as MJPEG. The file is
/// written under a temporary name and renamed by Close, so a killed run leaves no broken video
/// under the final name. Frames of another size than the first are scaled to it.
class TrackVideo {
 public:
  /// @brief nullptr + *error for an extension other than .mp4 / .avi.
  static std::unique_ptr<TrackVideo> Create(const std::string& path, double fps,
                                            std::string* error);
  ~TrackVideo();
  /// @brief Appends a frame (opens the writer at the first); false + *error when it cannot.
  bool Add(const Frame& frame, const TrackingResult& result, std::string* error);
  /// @brief Finishes the file and gives it its name; false + *error when it cannot.
  bool Close(std::string* error);
  int frames() const { return frames_; }

 private:
  struct Impl;
  TrackVideo();
  std::unique_ptr<Impl> impl_;
  std::string path_, tmp_;
  double fps_ = 30;
  int frames_ = 0;
};

/// @brief One set of points of a scatter plot, drawn in one colour (r, g, b) and joined in x order.
struct PlotSeries {
  std::string name;
  std::array<std::uint8_t, 3> rgb{0, 0, 0};
  std::vector<std::pair<double, double>> xy;
};

/// @brief One panel of a scatter plot: its title, axis labels and series.
struct PlotPanel {
  std::string title, x_label, y_label;
  std::vector<PlotSeries> series;
};

/// @brief Panels side by side as a PNG (`bench clustering`: time per frame against points and
/// against people, for both detectors). Axes start at 0. False + *error when it cannot be written.
bool WritePlotPanels(const std::string& path, const std::vector<PlotPanel>& panels,
                     std::string* error);

/// @brief map.png: the floor grid (free white, occupied black, unknown grey) with the robot's
/// (blue) and the target's (red) trajectories, the current plan (green) and the search points
/// (orange), `scale` pixels per cell, +y up.
bool WriteMapImage(const std::string& path, const Grid2D& grid,
                   const std::vector<Eigen::Vector2f>& robot,
                   const std::vector<Eigen::Vector2f>& target, const Plan& plan,
                   const std::vector<Eigen::Vector2f>& search, int scale, std::string* error);

}  // namespace pptrack
