#pragma once
/// @file One real camera at its own resolution (`pptrack bench surveil`): the camera station
/// (MOG2 blobs, contact points, Eq. 4 colour models) on every frame, and OpenCV's HOG people
/// detector on the first frames, the same frames, on one core.
#include <cstddef>
#include <string>

#include "people/fixed_camera_detect.hpp"
#include "people/thermal_detect.hpp"

namespace pptrack {

struct CameraSpeedFigures {
  bool opened = false;  ///< the video could be opened (else the figures were skipped)
  std::size_t frames = 0, hog_frames = 0;
  int width = 0, height = 0;
  double station_ms = 0;        ///< median over every frame
  double station_first_ms = 0;  ///< median over the frames HOG was timed on
  double hog_ms = 0;            ///< OpenCV's HOG people detector, median
};

/// @brief false + *error when `video` cannot be opened or read.
bool MeasureCameraSpeed(const std::string& video, int hog_frames, CameraSpeedFigures* figures,
                        std::string* error);

constexpr float kSmallPersonPx = 60;  ///< the shortest people HOG is asked to find (issue 24)

/// @brief MOG2 blobs and OpenCV's HOG people detector (on the frame scaled by `hog_scale`, its
/// pyramid up to `hog_upscale`: HogPeopleDetector) scored against a MOT sequence's pedestrians
/// (`mot_dir`/img1, `mot_dir`/gt/gt.txt) at IoU >= 0.5, a detection on one of its distractors
/// (static people, reflections, ...) neither true nor false, as MOTChallenge scores; times summed
/// over the frames [ms] (`pptrack fixedcam eval`).
struct FixedCamEvalResult {
  std::size_t frames = 0;
  int people = 0;
  DetectionScore blobs, hog;
  /// HOG's score on the people under and over its 128-px window (kSmallPersonPx..128, 128.. px
  /// tall in the frame HOG sees, i.e. scaled by `hog_scale`): ScoreDetectionsByHeight.
  DetectionScore hog_small, hog_tall;
  double blob_ms = 0, hog_ms = 0;
};
bool EvaluateFixedCamDetectors(const std::string& mot_dir, const BlobConfig& blobs,
                               double hog_scale, double hog_upscale, FixedCamEvalResult* result,
                               std::string* error);

}  // namespace pptrack
