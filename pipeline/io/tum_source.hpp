#pragma once
/// @file The TUM RGB-D benchmark's layout, in which many public RGB-D recordings come: `rgb/` and
/// `depth/` PNGs listed as `timestamp filename` lines in `rgb.txt` and `depth.txt`; 16-bit depth
/// in units of 1 / 5000 m (0 = no return), registered to the colour image.
#include <memory>
#include <string>
#include <vector>

#include "pipeline/frame.hpp"

namespace pptrack {

/// @brief One line of rgb.txt / depth.txt.
struct TumImage {
  double t = 0;
  std::string file;  ///< relative to the sequence directory
};

/// @brief Reads rgb.txt or depth.txt ('#' comments); false + *error naming the line.
bool ReadTumImageList(const std::string& path, std::vector<TumImage>* images, std::string* error);

/// @brief True when `dir` holds rgb.txt and depth.txt.
bool IsTumSequence(const std::string& dir);

/// @brief A frame from a depth PNG (and the colour PNG taken at nearly the same time, when given):
/// an organized cloud of the depth image's size through `intrinsics`, which must be of that size.
bool LoadTumFrame(const std::string& depth_png, const std::string& rgb_png,
                  const CameraIntrinsics& intrinsics, double depth_factor, Frame* frame,
                  std::string* error);

/// @brief The frames of a TUM sequence: one per depth image, stamped with its time, coloured by
/// the colour image nearest in time when one lies within `max_dt_s` (the benchmark's
/// associate.py uses 0.02 s); without one the frame has no colour.
class TumSource {
 public:
  static constexpr double kDepthFactor = 5000.0;  ///< TUM: depth PNG value per metre
  static std::unique_ptr<TumSource> Open(const std::string& dir, const CameraIntrinsics& intrinsics,
                                         std::string* error, double max_dt_s = 0.02);
  std::size_t size() const { return depth_.size(); }
  std::string Name(std::size_t i) const;
  bool Read(std::size_t i, Frame* frame, std::string* error) const;

 private:
  std::string dir_;
  CameraIntrinsics intrinsics_;
  std::vector<TumImage> depth_;
  std::vector<int> rgb_of_;  // index into rgb_ per depth image, −1 none
  std::vector<TumImage> rgb_;
};

/// @brief TUM trajectory line `t tx ty tz qx qy qz qw`.
std::string TumPoseLine(double t, const Eigen::Isometry3f& T);
/// @brief Reads a TUM trajectory file (comments with '#'); false + *error naming the line.
bool ReadTumPoses(const std::string& path, std::vector<std::pair<double, Eigen::Isometry3f>>* poses,
                  std::string* error);

}  // namespace pptrack
