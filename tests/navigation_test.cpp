// The navigator: the stop check keeps the robot out of walls and unknown space whatever the
// follow controller asks for.
#include "mapping/navigation.hpp"

#include <gtest/gtest.h>

#include "pipeline/sim/sim_render.hpp"

namespace pptrack {
namespace {

/// One frame for the navigator: a wall seen `wall_ahead_m` in front of a robot at the origin
/// facing +x, and the target at `target_x` on the x axis.
TrackingResult Seen(double t, float wall_ahead_m, float target_x) {
  TrackingResult r;
  const Eigen::Isometry3f T = CameraOnBase(Eigen::Isometry3f::Identity(), 1.0f, 0.0f);
  r.T_world_camera = T;
  r.detection.filtered = pcl::make_shared<Cloud>();
  const Eigen::Isometry3f inv = T.inverse();
  for (float y = -1.5f; y <= 1.5f; y += 0.05f)
    for (float z = 0.1f; z <= 2.0f; z += 0.05f) {
      PointT p;
      p.getVector3fMap() = inv * Eigen::Vector3f(wall_ahead_m, y, z);
      r.detection.filtered->push_back(p);
    }
  r.tracks.t = t;
  TrackReport target;
  target.id = 1;
  target.is_target = true;
  target.state = TrackState::kConfirmed;
  target.x << target_x, 0.0f, 0.0f, 0.0f;
  r.tracks.tracks.push_back(target);
  r.tracks.target_id = 1;
  return r;
}

TEST(Navigator, DoesNotBackIntoUnknownSpace) {
  NavigationConfig cfg;
  cfg.map_every = 1;
  cfg.control.follow_distance_m = 3.0f;
  Navigator nav(cfg);
  // The target 1.5 m ahead, closer than the 3 m follow distance: the controller wants to back
  // off, but nothing behind the robot has been seen.
  for (int k = 0; k < 60; ++k) {
    const NavigationStep s = nav.Step(Seen(k / 30.0, 4.0f, 1.5f));
    EXPECT_GE(s.command.v, 0.0f) << k;
    EXPECT_EQ(s.command.mode, DriveMode::kFollow);
  }
  EXPECT_TRUE(nav.ClearAhead(BasePose{}, 1.0f)) << "the rays cleared the floor in front";
  EXPECT_FALSE(nav.ClearAhead(BasePose{}, -1.0f));
}

TEST(Navigator, StopsShortOfAWallBetweenItAndTheTarget) {
  NavigationConfig cfg;
  cfg.map_every = 1;
  Navigator nav(cfg);
  float v_max = 0;
  for (int k = 0; k < 60; ++k) {  // the target far ahead, a wall 0.5 m ahead
    const NavigationStep s = nav.Step(Seen(k / 30.0, 0.5f, 5.0f));
    v_max = std::max(v_max, s.command.v);
  }
  EXPECT_LE(v_max, 0.0f) << "never drives towards the wall";
  // The same with the wall 3 m away: it drives.
  Navigator open(cfg);
  v_max = 0;
  for (int k = 0; k < 60; ++k)
    v_max = std::max(v_max, open.Step(Seen(k / 30.0, 6.0f, 5.0f)).command.v);
  EXPECT_GT(v_max, 0.3f);
}

TEST(Navigator, GoesToAHandOffPlaceWithoutATarget) {
  NavigationConfig cfg;
  cfg.map_every = 1;
  Navigator nav(cfg);
  nav.GoTo({2.0f, 0.0f});  // in front, on the floor the rays clear
  NavigationStep s;
  float v_max = 0;
  for (int k = 0; k < 60; ++k) {
    TrackingResult r = Seen(k / 30.0, 4.0f, 0.0f);
    r.tracks.tracks.clear();  // nobody in view
    r.tracks.target_id = -1;
    s = nav.Step(r);
    EXPECT_EQ(s.command.mode, DriveMode::kGoto) << k << ": " << s.command.reason;
    v_max = std::max(v_max, s.command.v);
  }
  ASSERT_TRUE(s.plan.reachable) << s.plan.reason;
  EXPECT_LT((s.plan.points.back() - Eigen::Vector2f(2.0f, 0.0f)).norm(), 0.05f);
  EXPECT_GT(v_max, 0.3f);
}

TEST(Navigator, SearchPointsAreLookedAtFromWhereAPersonThereIsSeenWhole) {
  NavigationConfig cfg;
  cfg.map_every = 1;
  auto lost = [](double t, std::vector<Eigen::Vector2f> points) {
    TrackingResult r = Seen(t, 6.0f, 0.0f);
    r.tracks.tracks[0].state = TrackState::kLost;
    r.tracks.target_lost = true;
    r.tracks.search_points = std::move(points);
    return r;
  };
  // A point 1.6 m to the left is within the view distance: turned to, not driven to.
  Navigator near(cfg);
  NavigationStep s;
  float w_max = 0;
  for (int k = 0; k < 30; ++k) {
    s = near.Step(lost(k / 30.0, {{0.5f, 1.5f}}));
    EXPECT_EQ(s.command.mode, DriveMode::kSearch) << k;
    EXPECT_EQ(s.command.v, 0.0f) << k;
    w_max = std::max(w_max, s.command.w);
  }
  EXPECT_GT(w_max, 0.3f) << "turns left towards it";
  EXPECT_NE(s.command.reason.find("looking at it"), std::string::npos) << s.command.reason;
  // A point 4.5 m ahead is driven towards, until it is 2.5 m away.
  Navigator far(cfg);
  float v_max = 0;
  for (int k = 0; k < 30; ++k) {
    s = far.Step(lost(k / 30.0, {{4.5f, 0.0f}}));
    v_max = std::max(v_max, s.command.v);
  }
  ASSERT_TRUE(s.plan.reachable) << s.plan.reason;
  const float left = (s.plan.points.back() - Eigen::Vector2f(4.5f, 0.0f)).norm();
  EXPECT_NEAR(left, cfg.search_view_distance_m, 0.1f);
  EXPECT_GT(v_max, 0.2f);
}

TEST(Navigator, NoTargetMeansStop) {
  Navigator nav(NavigationConfig{});
  TrackingResult r;
  r.tracks.t = 0;
  const NavigationStep s = nav.Step(r);
  EXPECT_EQ(s.command.mode, DriveMode::kStop);
  EXPECT_EQ(s.command.v, 0.0f);
  EXPECT_NE(s.command.reason.find("no target"), std::string::npos) << s.command.reason;
  std::string error;
  NavigationConfig bad;
  bad.control.action_frames = 0;
  EXPECT_FALSE(Navigator::Create(bad, &error));
  EXPECT_NE(error.find("action_frames"), std::string::npos) << error;
}

}  // namespace
}  // namespace pptrack
