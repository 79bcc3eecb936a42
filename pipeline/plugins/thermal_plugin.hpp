#pragma once
/// @file The thermal branch as an image-space plugin: the flow of thermal-tracking.txt Fig. 3 —
/// detect people, lock on to the one showing a known pose (or a given box, or the first person
/// found), take its multi-feature histogram as the target model, and track it by mean shift;
/// search again once it has been lost for a while.
#include <memory>
#include <string>

#include "people/mean_shift.hpp"
#include "people/pose.hpp"
#include "people/thermal_detect.hpp"
#include "pipeline/image_plugin.hpp"

namespace pptrack {

/// @brief How the target is chosen.
enum class LockOn {
  kGivenBox,        ///< `box` in the first frame
  kFirstDetection,  ///< the largest warm region of the first frame that has one
  kPose,            ///< the first person whose silhouette shows `pose` (§3.2)
};

struct ThermalPluginConfig {
  MeanShiftConfig tracker;
  /// Warm regions as §3.1, but wider ones kept: a person holding the arms out ("T") is about
  /// as wide as tall (min_aspect 0.9; on LLVIP this costs 0.03 of precision, 0.672 → 0.644).
  WarmRegionConfig warm = [] {
    WarmRegionConfig w;
    w.min_aspect = 0.9f;
    return w;
  }();
  LockOn lock_on = LockOn::kFirstDetection;
  std::string pose;  ///< kPose: the class name to lock on to ("T", ...)
  ImageBox box;      ///< kGivenBox
  /// The tracker's box on lock-on: the detection's height, this fraction of it wide, centred on
  /// the silhouette (§4.2's boxes: head to feet, the torso's width; arms are not the target).
  float torso_fraction = 0.25f;
  int lost_frames = 5;  ///< this many lost frames in a row: back to searching
  bool IsValid(std::string* error) const;
};

class ThermalPlugin : public ImagePlugin {
 public:
  /// `poses` must outlive the plugin and is needed for LockOn::kPose; `cascade`, when given,
  /// adds its detections to the warm regions' while searching.
  ThermalPlugin(const ThermalPluginConfig& config, const PoseModel* poses,
                std::unique_ptr<CascadePeopleDetector> cascade = nullptr);
  std::string name() const override { return "thermal"; }
  bool locked() const { return locked_; }
  int lock_count() const { return lock_count_; }

 protected:
  bool DoProcess(const ImageFrame& frame, ImageResult* result, std::string* error) override;

 private:
  bool Lock(const cv::Mat& grey, const ImageBox& box, ImageResult* result, std::string* error);
  ThermalPluginConfig config_;
  const PoseModel* poses_;
  std::unique_ptr<CascadePeopleDetector> cascade_;
  MeanShiftTracker tracker_;
  bool locked_ = false;
  bool first_frame_ = true;
  int lost_run_ = 0, lock_count_ = 0;
};

}  // namespace pptrack
