#include "pipeline/io/ros/topic_source.hpp"

#include <ros/ros.h>
#include <tf2_msgs/TFMessage.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <optional>
#include <thread>

#include "pipeline/io/ros/ros_convert.hpp"
#include "pipeline/io/ros/transform_tree.hpp"
#include "pipeline/latest_queue.hpp"

namespace pptrack {
namespace {

constexpr double kTfKeep_s = 10.0;  // the /tf history kept

class TopicSource final : public FrameSource {
 public:
  TopicSource(ros::NodeHandle& nh, TopicSourceOptions options)
      : options_(std::move(options)), world_(FrameId(options_.world_frame)) {
    cloud_ = nh.subscribe(options_.cloud_topic, 1, &TopicSource::OnCloud, this);
    if (!world_.empty()) {
      tf_ = nh.subscribe("/tf", 100, &TopicSource::OnTf, this);
      tf_static_ = nh.subscribe("/tf_static", 100, &TopicSource::OnTfStatic, this);
    }
  }
  ~TopicSource() override {
    cloud_.shutdown();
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
  std::string NextName() const override { return options_.cloud_topic; }
  /// Clouds pushed out of the queue by newer ones, and those ROS dropped before (seq gaps).
  std::size_t dropped() const override { return queue_.dropped() + lost_; }

 private:
  struct Received {
    Frame frame;
    std::string frame_id, error;
  };

  void OnCloud(const sensor_msgs::PointCloud2Ptr& m) {
    // Clouds ROS dropped before this callback (its subscription queue holds one): the gaps in
    // the publisher's header.seq (a driver's, or the recorded ones `rosbag play` sends).
    const std::uint32_t seq = m->header.seq;
    if (count_ > 0 && seq > last_seq_ + 1) lost_ += seq - last_seq_ - 1;
    last_seq_ = seq;
    Received r;
    const std::string name = options_.cloud_topic + " #" + std::to_string(m->header.seq);
    if (FrameFromPointCloud2(*m, name, options_.intrinsics, &r.frame, &r.error)) {
      r.frame.received = std::chrono::steady_clock::now();
      r.frame.index = count_ + int(lost_);  // its place in the stream: lost ones leave gaps
      r.frame.name = name;
      r.frame_id = FrameId(m->header.frame_id);
    }
    ++count_;
    queue_.Push(std::move(r));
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
                                              << " s: the clouds have no pose (the world is the "
                                                 "floor under the camera)");
      return true;
    }
    *error = f->name + ": no transform from " + frame_id + " to " + world_ + " at its stamp (" +
             why + ")";
    return false;
  }

  TopicSourceOptions options_;
  std::string world_;
  ros::Subscriber cloud_, tf_, tf_static_;
  LatestQueue<Received> queue_{1};
  int count_ = 0;  // clouds received
  std::uint32_t last_seq_ = 0;
  std::atomic<std::size_t> lost_{0};
  std::mutex tf_mutex_;
  TransformTree tree_;
  double latest_tf_ = 0;
  std::optional<bool> posed_;  // settled at the first frame (Pose)
};

}  // namespace

std::unique_ptr<FrameSource> OpenTopicSource(ros::NodeHandle& nh,
                                             const TopicSourceOptions& options) {
  return std::make_unique<TopicSource>(nh, options);
}

}  // namespace pptrack
