#include "pipeline/io/ros/topic_source.hpp"

#include <ros/ros.h>
#include <tf2_msgs/TFMessage.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <deque>
#include <mutex>
#include <optional>
#include <thread>

#include "pipeline/io/ros/result_publisher.hpp"  // kFloorFrame
#include "pipeline/io/ros/ros_convert.hpp"
#include "pipeline/io/ros/transform_tree.hpp"
#include "pipeline/latest_queue.hpp"

namespace pptrack {
namespace {

constexpr double kTfKeep_s = 10.0;        // the /tf history kept
constexpr double kColourPair_s = 0.02;    // a depth image's colour image: stamps this close
constexpr std::size_t kColoursKept = 10;  // the colour images waiting for their depth image

// The topic beside `topic` named `leaf` (/camera/depth/image_raw → /camera/depth/camera_info).
std::string Sibling(const std::string& topic, const std::string& leaf) {
  const auto slash = topic.rfind('/');
  return (slash == std::string::npos ? std::string() : topic.substr(0, slash)) + "/" + leaf;
}

class TopicSource final : public FrameSource {
 public:
  TopicSource(ros::NodeHandle& nh, TopicSourceOptions options)
      : options_(std::move(options)), world_(FrameId(options_.world_frame)) {
    if (options_.depth_topic.empty()) {
      cloud_ = nh.subscribe(options_.cloud_topic, 1, &TopicSource::OnCloud, this);
    } else {
      if (options_.camera_info_topic.empty())
        options_.camera_info_topic = Sibling(options_.depth_topic, "camera_info");
      depth_ = nh.subscribe(options_.depth_topic, 1, &TopicSource::OnDepth, this);
      info_ = nh.subscribe(options_.camera_info_topic, 1, &TopicSource::OnInfo, this);
      if (!options_.color_topic.empty())
        colour_ = nh.subscribe(options_.color_topic, 5, &TopicSource::OnColour, this);
    }
    if (!world_.empty()) {
      tf_ = nh.subscribe("/tf", 100, &TopicSource::OnTf, this);
      tf_static_ = nh.subscribe("/tf_static", 100, &TopicSource::OnTfStatic, this);
    }
  }
  ~TopicSource() override {
    cloud_.shutdown();
    depth_.shutdown();
    info_.shutdown();
    colour_.shutdown();
    tf_.shutdown();
    tf_static_.shutdown();
    queue_.Close();
  }

  Status Next(Frame* frame, std::string* error) override {
    for (;;) {
      if (!ros::ok()) return Status::kEnd;
      std::optional<Received> r = queue_.Pop(std::chrono::milliseconds(100));
      if (!r) continue;
      if (!r->error.empty()) {
        *error = r->error;
        return Status::kError;
      }
      if (!world_.empty() && !Pose(&r->frame, r->frame_id, error)) return Status::kError;
      *frame = std::move(r->frame);
      return Status::kFrame;
    }
  }
  std::optional<std::size_t> size() const override { return std::nullopt; }
  std::string NextName() const override {
    return options_.depth_topic.empty() ? options_.cloud_topic : options_.depth_topic;
  }
  /// Frames pushed out of the queue by newer ones, those ROS dropped before (seq gaps), and
  /// depth images without a camera_info yet or without their colour image.
  std::size_t dropped() const override { return queue_.dropped() + lost_ + skipped_; }

 private:
  struct Received {
    Frame frame;
    std::string frame_id, error;
  };

  // Messages ROS dropped before their callback (a subscription queue holds one): the gaps in
  // the publisher's header.seq (a driver's, or the recorded ones `rosbag play` sends).
  void CountGaps(std::uint32_t seq) {
    if (count_ > 0 && seq > last_seq_ + 1) lost_ += seq - last_seq_ - 1;
    last_seq_ = seq;
  }
  // Into the queue: `r` made from the message with header `h`, the count_-th received.
  void Push(Received r, const std_msgs::Header& h, const std::string& name) {
    if (r.error.empty()) {
      r.frame.received = std::chrono::steady_clock::now();
      r.frame.name = name;
      r.frame_id = FrameId(h.frame_id);
    }
    r.frame.index = count_ + int(lost_);  // its place in the stream: lost ones leave gaps
    queue_.Push(std::move(r));
  }
  std::string Name(const std::string& topic, const std_msgs::Header& h) const {
    return topic + " #" + std::to_string(h.seq);
  }

  void OnCloud(const sensor_msgs::PointCloud2Ptr& m) {
    CountGaps(m->header.seq);
    Received r;
    const std::string name = Name(options_.cloud_topic, m->header);
    FrameFromPointCloud2(*m, name, options_.intrinsics, &r.frame, &r.error);
    Push(std::move(r), m->header, name);
    ++count_;
  }

  void OnInfo(const sensor_msgs::CameraInfoConstPtr& m) {
    std::lock_guard<std::mutex> lock(images_mutex_);
    std::string why;
    CameraIntrinsics k;
    if (IntrinsicsFromCameraInfo(*m, &k, &why)) {
      k_ = k;
      info_error_.clear();
    } else {
      info_error_ = options_.camera_info_topic + ": " + why;
    }
    have_info_ = true;
  }
  void OnDepth(const sensor_msgs::ImageConstPtr& m) {
    std::lock_guard<std::mutex> lock(images_mutex_);
    CountGaps(m->header.seq);
    if (!have_info_) {
      ++skipped_;
      ++count_;
      ROS_WARN_STREAM_THROTTLE(
          5, "pptrack: no " << options_.camera_info_topic << " yet: its depth images are dropped");
      return;
    }
    if (options_.color_topic.empty()) {
      MakeDepthFrame(m, nullptr);
      return;
    }
    if (pending_) {  // the depth image before: its colour image never came
      pending_.reset();
      ++skipped_;
      ++count_;
    }
    if (const auto c = PairedColour(*m))
      MakeDepthFrame(m, c);
    else
      pending_ = m;
  }
  void OnColour(const sensor_msgs::ImageConstPtr& c) {
    std::lock_guard<std::mutex> lock(images_mutex_);
    colours_.push_back(c);
    if (colours_.size() > kColoursKept) colours_.pop_front();
    if (pending_ && Paired(*pending_, *c)) {
      MakeDepthFrame(pending_, c);
      pending_.reset();
    }
  }
  static bool Paired(const sensor_msgs::Image& depth, const sensor_msgs::Image& colour) {
    return std::abs((colour.header.stamp - depth.header.stamp).toSec()) <= kColourPair_s;
  }
  sensor_msgs::ImageConstPtr PairedColour(const sensor_msgs::Image& depth) const {
    for (auto c = colours_.rbegin(); c != colours_.rend(); ++c)
      if (Paired(depth, **c)) return *c;
    return nullptr;
  }
  // The depth image's frame (colour: its paired colour image, or none) into the queue.
  void MakeDepthFrame(const sensor_msgs::ImageConstPtr& d, const sensor_msgs::ImageConstPtr& c) {
    Received r;
    const std::string name = Name(options_.depth_topic, d->header);
    if (!info_error_.empty()) {
      r.error = name + ": " + info_error_;
    } else if (c && (!IsColourEncoding(c->encoding) || c->width != d->width ||
                     c->height != d->height || !ImageProblem(*c, 3).empty())) {
      r.error = name + ": its colour image " + Name(options_.color_topic, c->header) + " is a " +
                std::to_string(c->width) + "x" + std::to_string(c->height) + " '" + c->encoding +
                "' image; it must be rgb8 or bgr8, registered to the depth image (" +
                std::to_string(d->width) + "x" + std::to_string(d->height) + ")";
    } else {
      FrameFromDepthImage(*d, c.get(), k_, name, &r.frame, &r.error);
    }
    Push(std::move(r), d->header, name);
    ++count_;
  }
  void Add(const tf2_msgs::TFMessage& m, bool is_static) {
    std::lock_guard<std::mutex> lock(tf_mutex_);
    for (const auto& t : m.transforms) {
      const double stamp = t.header.stamp.toSec();
      tree_.Add(FrameId(t.header.frame_id), FrameId(t.child_frame_id), stamp, FromRos(t.transform),
                is_static);
      latest_tf_ = std::max(latest_tf_, stamp);
    }
    tree_.Prune(latest_tf_ - kTfKeep_s);
  }
  void OnTf(const tf2_msgs::TFMessageConstPtr& m) { Add(*m, false); }
  void OnTfStatic(const tf2_msgs::TFMessageConstPtr& m) { Add(*m, true); }

  // The frame's pose in the world frame, waiting up to tf_wait_s for /tf to reach its stamp.
  // Whether the run is posed at all is settled at its first frame, once: posed when /tf leads
  // from its frame to the world frame within tf_wait_s (tf comes after the cloud), else without
  // poses for good, so that one run never mixes the two worlds.
  bool Pose(Frame* f, const std::string& frame_id, std::string* error) {
    const auto until = std::chrono::steady_clock::now() +
                       std::chrono::duration<double>(std::max(options_.tf_wait_s, 0.0));
    std::string why = "no /tf from it to " + world_;
    for (;;) {
      {
        std::lock_guard<std::mutex> lock(tf_mutex_);
        const bool connects = !tree_.empty() && tree_.Connects(world_, frame_id);
        if (connects && !posed_) posed_ = true;
        if (posed_ && *posed_ && connects) {
          Eigen::Isometry3d T;
          if (tree_.Lookup(world_, frame_id, f->stamp_s, &T, &why)) {
            f->T_world_camera = T.cast<float>();
            return true;
          }
        }
      }
      if (posed_ && !*posed_) return true;  // a run without poses
      if (std::chrono::steady_clock::now() >= until || !ros::ok()) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    if (!posed_) {  // the first frame: no /tf leads there, the run goes without poses
      posed_ = false;
      ROS_WARN_STREAM("pptrack: no /tf from " << frame_id << " to " << world_ << " within "
                                              << options_.tf_wait_s
                                              << " s: the frames have no pose (the results "
                                                 "are in "
                                              << kFloorFrame << ", the floor under the camera)");
      return true;
    }
    *error = f->name + ": no transform from " + frame_id + " to " + world_ + " at its stamp (" +
             why + ")";
    return false;
  }

  TopicSourceOptions options_;
  std::string world_;
  ros::Subscriber cloud_, depth_, info_, colour_, tf_, tf_static_;
  LatestQueue<Received> queue_{1};
  int count_ = 0;  // clouds (depth images) received
  std::uint32_t last_seq_ = 0;
  std::atomic<std::size_t> lost_{0}, skipped_{0};
  // Depth images: the camera (the newest camera_info), the colour images not yet paired, a depth
  // image waiting for its colour image.
  std::mutex images_mutex_;
  bool have_info_ = false;
  CameraIntrinsics k_;
  std::string info_error_;
  std::deque<sensor_msgs::ImageConstPtr> colours_;
  sensor_msgs::ImageConstPtr pending_;
  std::mutex tf_mutex_;
  TransformTree tree_;
  double latest_tf_ = 0;
  std::optional<bool> posed_;  // settled at the first frame (Pose)
};

}  // namespace

std::string TopicSourceInput(const TopicSourceOptions& o) {
  if (o.depth_topic.empty()) return o.cloud_topic;
  return o.depth_topic + " (camera_info " +
         (o.camera_info_topic.empty() ? Sibling(o.depth_topic, "camera_info")
                                      : o.camera_info_topic) +
         ", colour " + (o.color_topic.empty() ? std::string("none") : o.color_topic) + ")";
}

std::unique_ptr<FrameSource> OpenTopicSource(ros::NodeHandle& nh,
                                             const TopicSourceOptions& options) {
  return std::make_unique<TopicSource>(nh, options);
}

}  // namespace pptrack
