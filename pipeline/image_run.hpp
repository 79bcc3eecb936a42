#pragma once
/// @file The frame loop of the image-space branches (thermal, fixed cameras): frames from a
/// source through a plugin into sinks, as RunTracking is for the RGB-D pipeline.
#include <cstddef>
#include <string>
#include <vector>

#include "pipeline/image_plugin.hpp"

namespace pptrack {

/// @brief Frames of an image-space sensor by index (an image sequence, a video).
class ImageSource {
 public:
  virtual ~ImageSource() = default;
  virtual std::size_t size() const = 0;
  /// @brief Frame i, its stamp set; false + *error naming the frame when it cannot be read.
  virtual bool Read(std::size_t i, ImageFrame* frame, std::string* error) = 0;
};

/// @brief Where an image branch's results go (a CSV, a strip of images, a tally).
class ImageSink {
 public:
  virtual ~ImageSink() = default;
  /// @brief Frame i and what the plugin made of it in `plugin_ms` [ms]; false + *error ends the
  /// run.
  virtual bool Add(std::size_t i, const ImageFrame& frame, const ImageResult& result,
                   double plugin_ms, std::string* error) = 0;
};

/// @brief What a run of an image branch did.
struct ImageRunSummary {
  enum class Failure {
    kNone,    ///< every frame went through
    kRead,    ///< frame `failed_at` could not be read
    kPlugin,  ///< the plugin refused frame `failed_at`
    kSink,    ///< a sink failed on frame `failed_at`
  };
  std::size_t frames = 0;  ///< frames through the plugin and every sink
  double plugin_ms = 0;    ///< the plugin's wall time over them [ms]
  Failure failure = Failure::kNone;
  std::size_t failed_at = 0;
  std::string error;
  bool stopped = false;  ///< ended early by a stop (StopRequested): the frames before are whole
  bool ok() const { return failure == Failure::kNone; }
};

/// @brief Frames 0 .. min(max_frames, size) − 1 (max_frames 0: all) of `source` through
/// `plugin` and into every sink, in order; the first failure or a stop (StopRequested) ends
/// the run (the frames before it are in the sinks).
ImageRunSummary RunImageBranch(ImageSource& source, ImagePlugin& plugin,
                               const std::vector<ImageSink*>& sinks, std::size_t max_frames = 0);

/// @brief Keeps every frame's result (for tools that evaluate a whole run at the end).
class ImageResults final : public ImageSink {
 public:
  bool Add(std::size_t, const ImageFrame&, const ImageResult& r, double, std::string*) override {
    results.push_back(r);
    return true;
  }
  std::vector<ImageResult> results;
};

}  // namespace pptrack
