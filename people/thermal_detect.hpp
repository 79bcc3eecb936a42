#pragma once
/// @file People in thermal images (thermal-tracking.txt §3.1): warm-region segmentation, and a
/// Haar / AdaBoost cascade through cv::CascadeClassifier; precision and recall of 2-D boxes.
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "people/camera.hpp"

namespace pptrack {

/// @brief Warm-region segmentation: a threshold relative to the frame, morphology, and a
/// person's aspect ratio and size.
struct WarmRegionConfig {
  /// A pixel is warm above mean + sigmas · standard deviation of its frame (night LWIR: people
  /// are the warm tail of the grey distribution); the default is LLVIP's best (docs/BENCHMARKS.md).
  float sigmas = 2.5f;
  int open_px = 3;    ///< opening removes speckle smaller than this [px]; 0 = none
  int close_px = 15;  ///< closing joins a body split by cooler clothing [px]; 0 = none
  /// Kept blobs: height between these fractions of the frame's height, and height / width
  /// within [min_aspect, max_aspect] (a standing or walking person is taller than wide).
  float min_height = 0.06f, max_height = 0.9f;
  float min_aspect = 1.2f, max_aspect = 5.0f;
  float min_fill = 0.25f;  ///< warm pixels / box area at least this
  bool IsValid(std::string* error) const;
};

/// @brief The warm person-like regions of an 8-bit grey frame, as boxes, largest first.
std::vector<ImageBox> DetectWarmRegions(const cv::Mat& grey, const WarmRegionConfig& config);

/// @brief The cascade detector: OpenCV's Viola–Jones implementation (§3.1.1's Haar features and
/// AdaBoost stages), on the frame scaled so that its width is at most `max_width`.
class CascadePeopleDetector {
 public:
  /// @brief nullptr + *error when `xml` is missing or not a cascade.
  static std::unique_ptr<CascadePeopleDetector> Load(const std::string& xml, std::string* error);
  std::vector<ImageBox> Detect(const cv::Mat& grey) const;
  int max_width = 640;       ///< frames wider than this are scaled down first
  double scale_step = 1.05;  ///< detectMultiScale's scaleFactor
  int min_neighbours = 2;    ///< detectMultiScale's minNeighbors
  ~CascadePeopleDetector();

 private:
  CascadePeopleDetector();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// @brief The default cascade: Debian opencv-data's haarcascade_fullbody.xml, or "" when absent.
std::string DefaultFullBodyCascade();

/// @brief Intersection over union of two boxes.
double IntersectionOverUnion(const ImageBox& a, const ImageBox& b);

/// @brief Detection counts against ground truth, boxes matched one to one (greedily, the best
/// IoU first) when their IoU is at least `min_iou`.
struct DetectionScore {
  int true_positives = 0, false_positives = 0, false_negatives = 0;
  double precision() const;  ///< 1 when nothing was detected
  double recall() const;     ///< 1 when there was nothing to find
  DetectionScore& operator+=(const DetectionScore& o);
};
/// `ignore`: regions (MOTChallenge's distractors: static people, reflections, ...) where an
/// unmatched detection with IoU >= `min_iou` is neither true nor false.
DetectionScore ScoreDetections(const std::vector<ImageBox>& truth,
                               const std::vector<ImageBox>& detected, double min_iou = 0.5,
                               const std::vector<ImageBox>& ignore = {});
/// @brief ScoreDetections for the people `min_height`..`max_height` px tall (Caltech's height
/// ranges): all boxes are matched as there, then a truth outside the band and the detection
/// matched to it are ignored, and an unmatched detection is false only when its height is in
/// the band (and it lies in no `ignore` region).
DetectionScore ScoreDetectionsByHeight(const std::vector<ImageBox>& truth,
                                       const std::vector<ImageBox>& detected, float min_height,
                                       float max_height, double min_iou = 0.5,
                                       const std::vector<ImageBox>& ignore = {});

/// @brief The boxes of one Pascal VOC annotation file (`<object>` / `<bndbox>` with xmin, ymin,
/// xmax, ymax) whose `<name>` is `label`; false + *error for an unreadable file or a box that
/// lacks a field or is not a number.
bool ReadVocBoxes(const std::string& path, const std::string& label, std::vector<ImageBox>* boxes,
                  std::string* error);

}  // namespace pptrack
