#include "pipeline/io/ros/result_messages.hpp"

#include <algorithm>
#include <cmath>

#include "mapping/navigation.hpp"

namespace pptrack {
namespace {

constexpr float kPersonHeight = 1.7f;  // the box drawn for a person [m]

geometry_msgs::Pose FloorPose(const TrackReport& t) {
  geometry_msgs::Pose p;
  p.position.x = t.x[0];
  p.position.y = t.x[1];
  p.position.z = 0;
  // Facing the velocity; still, facing +x.
  const double yaw = std::hypot(t.x[2], t.x[3]) > 1e-3 ? std::atan2(t.x[3], t.x[2]) : 0.0;
  p.orientation.z = std::sin(yaw / 2);
  p.orientation.w = std::cos(yaw / 2);
  return p;
}

std_msgs::ColorRGBA Colour(float r, float g, float b, float a) {
  std_msgs::ColorRGBA c;
  c.r = r;
  c.g = g;
  c.b = b;
  c.a = a;
  return c;
}

}  // namespace

ros::Time RosStamp(double stamp_s) { return ros::Time(std::max(stamp_s, 1e-9)); }

ResultMessages MakeResultMessages(const RunFrame& frame, Navigator* navigator,
                                  const std::string& world_frame) {
  ResultMessages m;
  std_msgs::Header header;
  header.seq = std::uint32_t(std::max(frame.sequence, 0));
  header.stamp = RosStamp(frame.frame ? frame.frame->stamp_s : 0.0);
  header.frame_id = world_frame;
  m.people.header = header;
  visualization_msgs::Marker clear;
  clear.header = header;
  clear.action = visualization_msgs::Marker::DELETEALL;
  m.markers.markers.push_back(clear);
  if (frame.result) {
    const TrackerFrame& tracks = frame.result->tracks;
    for (const TrackReport& t : tracks.tracks) {
      if (t.state != TrackState::kConfirmed && t.state != TrackState::kOccluded) continue;
      const geometry_msgs::Pose pose = FloorPose(t);
      m.people.poses.push_back(pose);
      const bool target = t.id == tracks.target_id;
      visualization_msgs::Marker box;
      box.header = header;
      box.ns = "people";
      box.id = t.id;
      box.type = visualization_msgs::Marker::CUBE;
      box.action = visualization_msgs::Marker::ADD;
      box.pose = pose;
      box.pose.position.z = kPersonHeight / 2;
      box.scale.x = box.scale.y = 0.5;
      box.scale.z = kPersonHeight;
      box.color = target                             ? Colour(0.9f, 0.1f, 0.1f, 0.8f)
                  : t.state == TrackState::kOccluded ? Colour(0.5f, 0.5f, 0.5f, 0.5f)
                                                     : Colour(0.1f, 0.8f, 0.1f, 0.6f);
      m.markers.markers.push_back(box);
      visualization_msgs::Marker text = box;
      text.ns = "ids";
      text.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
      text.pose.position.z = kPersonHeight + 0.2;
      text.pose.orientation = geometry_msgs::Quaternion();
      text.pose.orientation.w = 1;
      text.scale.x = text.scale.y = 0;
      text.scale.z = 0.3;
      text.color = Colour(1, 1, 1, 1);
      text.text = (target ? "target " : "") + std::to_string(t.id);
      m.markers.markers.push_back(text);
      if (target) {
        geometry_msgs::PoseStamped p;
        p.header = header;
        p.pose = pose;
        m.target = p;
      }
    }
    if (tracks.target_lost && !tracks.search_points.empty()) {
      visualization_msgs::Marker points;
      points.header = header;
      points.ns = "search";
      points.id = 0;
      points.type = visualization_msgs::Marker::SPHERE_LIST;
      points.action = visualization_msgs::Marker::ADD;
      points.pose.orientation.w = 1;
      points.scale.x = points.scale.y = points.scale.z = 0.2;
      points.color = Colour(1.0f, 0.6f, 0.0f, 0.9f);
      for (const Eigen::Vector2f& s : tracks.search_points) {
        geometry_msgs::Point q;
        q.x = s.x();
        q.y = s.y();
        points.points.push_back(q);
      }
      m.markers.markers.push_back(points);
    }
  }
  if (frame.navigation) {
    geometry_msgs::Twist twist;
    twist.linear.x = frame.navigation->command.v;
    twist.angular.z = frame.navigation->command.w;
    m.cmd_vel = twist;
    if (navigator && frame.navigation->map_updated) {
      const Grid2D& floor = navigator->Floor();
      nav_msgs::OccupancyGrid g;
      g.header = header;
      g.info.map_load_time = header.stamp;
      g.info.resolution = floor.geometry.resolution;
      g.info.width = std::uint32_t(floor.geometry.width);
      g.info.height = std::uint32_t(floor.geometry.height);
      g.info.origin.position.x = floor.geometry.origin.x();
      g.info.origin.position.y = floor.geometry.origin.y();
      g.info.origin.orientation.w = 1;
      g.data.resize(floor.cells.size());
      std::transform(floor.cells.begin(), floor.cells.end(), g.data.begin(), [](Cell c) {
        return std::int8_t(c == Cell::kFree ? 0 : c == Cell::kOccupied ? 100 : -1);
      });
      m.map = std::move(g);
    }
  }
  return m;
}

}  // namespace pptrack
