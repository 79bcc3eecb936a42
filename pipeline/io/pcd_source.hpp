#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <pcl/PCLPointCloud2.h>

#include "pipeline/frame.hpp"

namespace pptrack {

/// @brief Reads one PCD file into a frame, checking it first: the file exists, its header parses,
/// it has float x, y, z fields, its data is complete (not truncated), and it holds at least one
/// finite point. False with a one-line *error naming the file and the problem otherwise.
bool LoadPcdFrame(const std::string& path, const CameraIntrinsics& intrinsics, Frame* frame,
                  std::string* error);

/// @brief A frame from a point cloud in PCL's serialized form (what a PCD body, a ROS
/// `sensor_msgs/PointCloud2` hold), checked as a PCD file's body is: float32 x, y, z fields,
/// at least one point, every field inside a point, the bytes the points need, one finite point.
/// An organized cloud keeps `intrinsics` but takes its size. Colour when it has an `rgb` or
/// `rgba` field. False + *error "NAME: ..." (`format` names the container in it: "PCD").
bool FrameFromCloudBlob(const pcl::PCLPointCloud2& blob, const std::string& name,
                        const std::string& format, const CameraIntrinsics& intrinsics,
                        Frame* frame, std::string* error);

/// @brief Writes `cloud` as a binary-compressed PCD file (the format `pptrack simulate` and
/// `pptrack sample` write); false + *error naming the file when it cannot.
bool WritePcdFile(const std::string& path, const Cloud& cloud, std::string* error);

/// @brief Seconds since the epoch (UTC) of a PCL grabber file name such as
/// `frame_20121214T142255.814212.pcd`; nullopt when the name holds no such time.
std::optional<double> StampFromGrabberName(const std::string& filename);

/// @brief Frames from one PCD file or from a directory of PCD files in name order.
class PcdSource {
 public:
  /// @brief nullptr and *error when `path` is neither a readable file nor a directory with .pcd
  /// files. `fps` gives stamps (index / fps) to files whose names carry none.
  static std::unique_ptr<PcdSource> Open(const std::string& path,
                                         const CameraIntrinsics& intrinsics, double fps,
                                         std::string* error);

  std::size_t size() const { return files_.size(); }
  const std::vector<std::string>& files() const { return files_; }
  std::string Name(std::size_t i) const { return files_[i]; }
  /// @brief Loads frame i; false with *error when that file cannot be used.
  bool Read(std::size_t i, Frame* frame, std::string* error) const;

 private:
  std::vector<std::string> files_;
  CameraIntrinsics intrinsics_;
  double fps_ = 30.0;
};

}  // namespace pptrack
