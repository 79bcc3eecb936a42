#include "pipeline/io/ros/result_publisher.hpp"

#include <ros/ros.h>

#include "pipeline/io/ros/result_messages.hpp"

namespace pptrack {
namespace {

class ResultPublisher final : public RunSink {
 public:
  ResultPublisher(ros::NodeHandle& nh, ros::NodeHandle& pnh, Navigator* navigator,
                  std::string world_frame, bool drive)
      : navigator_(navigator), world_frame_(std::move(world_frame)) {
    people_ = pnh.advertise<geometry_msgs::PoseArray>(ResultTopics::kPeople, 10);
    markers_ = pnh.advertise<visualization_msgs::MarkerArray>(ResultTopics::kMarkers, 10);
    target_ = pnh.advertise<geometry_msgs::PoseStamped>(ResultTopics::kTarget, 10);
    map_ = pnh.advertise<nav_msgs::OccupancyGrid>(ResultTopics::kMap, 1, /*latch=*/true);
    if (drive) cmd_vel_ = nh.advertise<geometry_msgs::Twist>(ResultTopics::kCmdVel, 10);
  }
  bool Add(const RunFrame& frame, std::string*) override {
    const bool posed = frame.frame && frame.frame->T_world_camera;
    const ResultMessages m =
        MakeResultMessages(frame, navigator_, posed ? world_frame_ : std::string(kFloorFrame));
    people_.publish(m.people);
    markers_.publish(m.markers);
    if (m.target) target_.publish(*m.target);
    if (m.map) map_.publish(*m.map);
    if (m.cmd_vel && cmd_vel_) cmd_vel_.publish(*m.cmd_vel);
    return true;
  }
  bool Finish(const RunSummary&, std::string*) override {
    if (cmd_vel_) cmd_vel_.publish(geometry_msgs::Twist());  // the base stops with the node
    return true;
  }

 private:
  Navigator* navigator_;
  std::string world_frame_;
  ros::Publisher people_, markers_, target_, map_, cmd_vel_;
};

}  // namespace

std::unique_ptr<RunSink> MakeResultPublisher(ros::NodeHandle& nh, ros::NodeHandle& pnh,
                                             Navigator* navigator, const std::string& world_frame,
                                             bool drive) {
  return std::make_unique<ResultPublisher>(nh, pnh, navigator, world_frame, drive);
}

}  // namespace pptrack
