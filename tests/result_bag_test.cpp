// Results into a ROS 1 bag (issue 20, `track --bag-out`): a tracking run on the simulator writes
// its results through OpenResultBag beside a sink that keeps what the run loop handed over, and
// the bag, read back with ROS's own rosbag::View, holds exactly those results.
#include "pipeline/io/ros/result_bag.hpp"

#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>

#include <map>

#include "mapping/navigation.hpp"
#include "pipeline/io/ros/result_messages.hpp"
#include "pipeline/people_tracking.hpp"
#include "pipeline/sim/simulator.hpp"
#include "tests/scratch_dir.hpp"

namespace pptrack {
namespace {

/// What one frame should have put into the bag.
struct Expected {
  double stamp = 0;
  std::vector<std::pair<int, Eigen::Vector2f>> people;  // confirmed and occluded tracks
  std::optional<Eigen::Vector2f> target;
  float v = 0, w = 0;
  bool map_updated = false;
  std::vector<std::int8_t> last_map;  // the floor grid at this frame, when it changed
  int search_points = 0;
};

class KeepingSink final : public RunSink {
 public:
  explicit KeepingSink(Navigator* navigator) : navigator_(navigator) {}
  bool Add(const RunFrame& f, std::string*) override {
    Expected e;
    e.stamp = f.frame->stamp_s;
    const TrackerFrame& t = f.result->tracks;
    for (const TrackReport& r : t.tracks) {
      if (r.state != TrackState::kConfirmed && r.state != TrackState::kOccluded) continue;
      e.people.emplace_back(r.id, r.x.head<2>());
      if (r.id == t.target_id) e.target = r.x.head<2>();
    }
    if (t.target_lost) e.search_points = int(t.search_points.size());
    e.v = f.navigation->command.v;
    e.w = f.navigation->command.w;
    e.map_updated = f.navigation->map_updated;
    if (e.map_updated)
      for (Cell c : navigator_->Floor().cells)
        e.last_map.push_back(c == Cell::kFree ? 0 : c == Cell::kOccupied ? 100 : -1);
    frames.push_back(std::move(e));
    return true;
  }
  std::vector<Expected> frames;

 private:
  Navigator* navigator_;
};

template <class M>
std::vector<typename M::ConstPtr> Messages(const std::string& path, const std::string& topic) {
  rosbag::Bag bag(path, rosbag::bagmode::Read);
  rosbag::View view(bag, rosbag::TopicQuery(topic));
  std::vector<typename M::ConstPtr> out;
  for (const rosbag::MessageInstance& m : view) {
    out.push_back(m.instantiate<M>());
    EXPECT_TRUE(out.back()) << topic;
    if constexpr (ros::message_traits::HasHeader<M>::value) {
      if (out.back()) {
        EXPECT_EQ(m.getTime(), out.back()->header.stamp) << topic;
      }
    }
  }
  return out;
}

TEST(ResultBag, HoldsEveryFramesPeopleTargetMapAndCommandAsTheRunGaveThem) {
  const int n = 40;
  SimOptions o;
  o.frames = n;
  o.seed = 2;
  std::string error;
  SimulatorSource source(Simulator::Create("occlusion", o, &error));
  auto tracking = PeopleTracking::Create(TrackingConfig{}, &error);
  ASSERT_TRUE(tracking) << error;
  auto navigator = Navigator::Create(NavigationConfig{}, &error);
  ASSERT_TRUE(navigator) << error;
  const std::string path = test::ScratchDir("result_bag") + "/results.bag";
  auto bag = OpenResultBag(path, navigator.get(), "odom", &error);
  ASSERT_TRUE(bag) << error;
  KeepingSink kept(navigator.get());
  const RunSummary s = RunTracking(source, *tracking, navigator.get(), {&kept, bag.get()});
  ASSERT_EQ(s.frames, n);
  ASSERT_TRUE(s.write_errors.empty()) << s.write_errors[0];
  bag.reset();

  const auto people = Messages<geometry_msgs::PoseArray>(path, "/pptrack/people");
  const auto markers = Messages<visualization_msgs::MarkerArray>(path, "/pptrack/markers");
  const auto targets = Messages<geometry_msgs::PoseStamped>(path, "/pptrack/target");
  const auto maps = Messages<nav_msgs::OccupancyGrid>(path, "/pptrack/map");
  ASSERT_EQ(people.size(), std::size_t(n));
  ASSERT_EQ(markers.size(), std::size_t(n));
  int with_people = 0, with_target = 0, map_frames = 0;
  std::size_t next_target = 0;
  for (int k = 0; k < n; ++k) {
    const Expected& e = kept.frames[std::size_t(k)];
    const geometry_msgs::PoseArray& p = *people[std::size_t(k)];
    EXPECT_EQ(p.header.frame_id, "odom");
    EXPECT_EQ(p.header.stamp, RosStamp(e.stamp)) << "frame " << k;
    ASSERT_EQ(p.poses.size(), e.people.size()) << "frame " << k;
    with_people += !e.people.empty();
    // A DELETEALL, a box and an id per person (the box's id the track's), the search points.
    const auto& m = markers[std::size_t(k)]->markers;
    ASSERT_EQ(m.size(), 1 + 2 * e.people.size() + (e.search_points > 0)) << "frame " << k;
    EXPECT_EQ(m[0].action, visualization_msgs::Marker::DELETEALL);
    for (std::size_t i = 0; i < e.people.size(); ++i) {
      EXPECT_FLOAT_EQ(float(p.poses[i].position.x), e.people[i].second.x());
      EXPECT_FLOAT_EQ(float(p.poses[i].position.y), e.people[i].second.y());
      EXPECT_EQ(m[1 + 2 * i].id, e.people[i].first);
      EXPECT_EQ(m[1 + 2 * i].type, visualization_msgs::Marker::CUBE);
      EXPECT_NE(m[2 + 2 * i].text.find(std::to_string(e.people[i].first)), std::string::npos);
    }
    if (e.target) {
      ++with_target;
      ASSERT_LT(next_target, targets.size());
      const geometry_msgs::PoseStamped& t = *targets[next_target++];
      EXPECT_EQ(t.header.stamp, RosStamp(e.stamp)) << "frame " << k;
      EXPECT_FLOAT_EQ(float(t.pose.position.x), e.target->x());
      EXPECT_FLOAT_EQ(float(t.pose.position.y), e.target->y());
    }
    if (e.map_updated) {
      ASSERT_LT(std::size_t(map_frames), maps.size());
      const nav_msgs::OccupancyGrid& g = *maps[std::size_t(map_frames++)];
      EXPECT_EQ(g.header.stamp, RosStamp(e.stamp));
      EXPECT_EQ(std::vector<std::int8_t>(g.data.begin(), g.data.end()), e.last_map)
          << "frame " << k;
      EXPECT_EQ(std::size_t(g.info.width) * g.info.height, g.data.size());
    }
  }
  EXPECT_EQ(targets.size(), next_target) << "a target pose only while a target is tracked";
  EXPECT_EQ(maps.size(), std::size_t(map_frames)) << "a map only in a frame whose map changed";
  EXPECT_GT(with_people, n / 2);
  EXPECT_GT(with_target, n / 2);
  EXPECT_GT(map_frames, 0);
  // The command of every frame, in order.
  const auto commands = [&] {
    rosbag::Bag b(path, rosbag::bagmode::Read);
    rosbag::View view(b, rosbag::TopicQuery("/cmd_vel"));
    std::vector<geometry_msgs::Twist> out;
    for (const rosbag::MessageInstance& m : view)
      out.push_back(*m.instantiate<geometry_msgs::Twist>());
    return out;
  }();
  ASSERT_EQ(commands.size(), std::size_t(n));
  bool moved = false;
  for (int k = 0; k < n; ++k) {
    EXPECT_FLOAT_EQ(float(commands[std::size_t(k)].linear.x), kept.frames[std::size_t(k)].v);
    EXPECT_FLOAT_EQ(float(commands[std::size_t(k)].angular.z), kept.frames[std::size_t(k)].w);
    moved |= kept.frames[std::size_t(k)].v != 0;
  }
  EXPECT_TRUE(moved) << "the robot follows the target: some command drives";
}

TEST(ResultBag, AFolderThatCannotHoldItIsAnErrorNamingThePath) {
  std::string error;
  EXPECT_FALSE(OpenResultBag("/nonexistent/dir/r.bag", nullptr, "odom", &error));
  EXPECT_NE(error.find("/nonexistent/dir/r.bag: cannot write a bag there"), std::string::npos)
      << error;
}

}  // namespace
}  // namespace pptrack
