#pragma once
/// @file ROS 1 bags as input (issue 20): `bag:FILE.bag[?topic=T&color=C]`, read with ROS's own
/// rosbag_storage. This header is ROS-free; only bag_source.cpp includes ROS headers.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "pipeline/source.hpp"

namespace pptrack {

/// @brief One topic of a bag, as `rosbag info` lists it.
struct BagTopic {
  std::string topic, type;
  std::size_t messages = 0;
  std::string encoding;       ///< of sensor_msgs/Image topics: their first image's, else ""
  int width = 0, height = 0;  ///< of Image, PointCloud2 and CameraInfo topics: the first message's
};

/// @brief What a bag holds and what `bag:` would read from it.
struct BagInfo {
  std::string path;
  double start_s = 0, end_s = 0;  ///< bag time of the first and last message
  std::size_t messages = 0;
  std::vector<BagTopic> topics;  ///< by name
  std::string frames_topic;      ///< the topic `bag:PATH` reads frames from ("" when none or many)
  std::string why;               ///< when frames_topic is "": why (no candidate, or which ones)
  /// Whether those frames come with camera poses, as a run reads them: from its first frame.
  enum class Poses { kUnknown, kNone, kFromTf } poses = Poses::kUnknown;
  Eigen::Vector3f first_camera{0, 0, 0};  ///< kFromTf: the first frame's camera position [m]
  std::string poses_why;                  ///< kUnknown: why the first frame did not read
};

/// @brief The topics of the bag at `path`; false + *error naming the file when it is no bag, is
/// truncated (no index) or unreadable.
bool ReadBagInfo(const std::string& path, BagInfo* info, std::string* error);

/// @brief `spec` begins with "bag:".
bool IsBagSpec(const std::string& spec);

/// @brief The frames of `bag:FILE.bag[?topic=T&color=C&world=F]`, in bag order, stamped from their
/// message headers:
/// - `sensor_msgs/PointCloud2` (organized or not, float32 x/y/z, optional rgb/rgba): one frame a
///   message; `intrinsics` project an unorganized cloud's colour image and are those of an
///   organized one (its size taken).
/// - a depth `sensor_msgs/Image` (16UC1 or mono16 in mm, 32FC1 in m): with the intrinsics of its
///   `camera_info` (the topic beside it, e.g. /camera/depth/camera_info; else `intrinsics` when
///   their size is the image's) and, when the bag has one, a registered colour image (rgb8 /
///   bgr8 of the same size: `color=`, else the only such topic) within 20 ms of it.
/// Without `topic=` the only PointCloud2 topic, else the only depth Image topic; several → an
/// error listing them. Each frame's T_world_camera from /tf and /tf_static (TransformTree) when
/// they lead from its frame_id up to `world=` (default odom, when there). nullptr + *error when
/// the bag, the topic or the world frame cannot be used.
std::unique_ptr<FrameSource> OpenBag(const std::string& spec, const CameraIntrinsics& intrinsics,
                                     std::string* error);

}  // namespace pptrack

namespace pptrack {

/// @brief How FrameBagWriter stores frames: the messages a ROS RGB-D driver publishes
/// (openni2_launch's topic names under `ns`).
struct BagFrameFormat {
  enum class Content {
    kCloud,    ///< NS/depth_registered/points: organized PointCloud2 x y z rgb (PCL's layout)
    kDepthMm,  ///< NS/depth_registered/image_raw 16UC1 (mm, rounded) + camera_info +
               ///< NS/rgb/image_raw
    kDepthM,   ///< as kDepthMm with 32FC1 depth in metres
  };
  Content content = Content::kCloud;
  std::string compression = "lz4";  ///< "lz4", "bz2" or "none" (the bag's chunks)
  bool bgr = false;                 ///< colour as bgr8 (else rgb8)
  /// The frames' poses (T_world_camera) as /tf odom → base_link and /tf_static base_link → the
  /// camera's optical frame.
  bool tf = true;
  std::string ns = "/camera";
};

/// @brief Parses "cloud", "depth" (kDepthMm) or "depth32" (kDepthM), optionally followed by
/// ",lz4" / ",bz2" / ",none", ",bgr" and ",notf"; false + *error naming the bad word.
bool ParseBagFrameFormat(const std::string& text, BagFrameFormat* format, std::string* error);

/// @brief Writes frames into a ROS 1 bag as a driver would publish them, stamped with the
/// frames' stamps (header and bag time). A bag that `bag:PATH` reads back into the same frames
/// (16UC1 to the millimetre).
class FrameBagWriter {
 public:
  ~FrameBagWriter();
  /// @brief nullptr + *error when `path` cannot be written.
  static std::unique_ptr<FrameBagWriter> Open(const std::string& path, const BagFrameFormat& format,
                                              std::string* error);
  /// @brief False + *error when the frame does not fit the format (an unorganized cloud for a
  /// depth image) or cannot be written.
  bool Write(const Frame& frame, std::string* error);
  /// @brief Writes the bag's index; false + *error when that fails. The destructor closes too.
  bool Close(std::string* error);

 private:
  FrameBagWriter();
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace pptrack
