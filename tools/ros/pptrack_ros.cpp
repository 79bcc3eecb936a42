// The pptrack_ros node (issue 20): `pptrack track` on live ROS topics — a PointCloud2 topic (or
// a depth image with its camera_info and colour image) in,
// the people, the target, the map and the command out, through the same run loop (RunTracking).
// Parameter binding and wiring only: the input, the output and the parameters are library code
// (pipeline/io/ros/).
#include <ros/ros.h>

#include <cstdio>
#include <iostream>

#include "mapping/navigation.hpp"
#include "pipeline/io/ros/result_publisher.hpp"
#include "pipeline/io/ros/ros_params.hpp"
#include "pipeline/io/ros/topic_source.hpp"
#include "pipeline/people_tracking.hpp"
#include "pipeline/run.hpp"

int main(int argc, char** argv) {
  using namespace pptrack;
  // Redirected, stdout would be block-buffered: each line goes out as it is written.
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  ros::init(argc, argv, "pptrack");
  ros::NodeHandle nh, pnh("~");
  auto fail = [](int code, const std::string& error) {
    std::cerr << "pptrack_ros: " << error << std::endl;
    return code;
  };
  // The node's own parameters; every other private parameter is a setting (ros_params.hpp).
  TopicSourceOptions in;
  bool map = false, drive = false;
  pnh.param("cloud_topic", in.cloud_topic, in.cloud_topic);
  pnh.param("depth_topic", in.depth_topic, in.depth_topic);
  pnh.param("camera_info_topic", in.camera_info_topic, in.camera_info_topic);
  pnh.param("color_topic", in.color_topic, in.color_topic);
  pnh.param("world_frame", in.world_frame, in.world_frame);
  pnh.param("tf_wait", in.tf_wait_s, in.tf_wait_s);
  pnh.param("map", map, map);
  pnh.param("drive", drive, drive);
  Settings settings;
  std::string error;
  if (!SettingsFromRosParams(pnh,
                             {"cloud_topic", "depth_topic", "camera_info_topic", "color_topic",
                              "world_frame", "tf_wait", "map", "drive"},
                             &settings, &error))
    return fail(2, error);
  TrackingConfig cfg;
  if (!settings.Resolve(&cfg, &error)) return fail(2, InRosParamTerms(error));
  auto tracking = PeopleTracking::Create(cfg, &error);
  if (!tracking) return fail(2, error);
  std::unique_ptr<Navigator> navigator;
  if (map || drive) {
    navigator = Navigator::Create(settings.navigation, &error);
    if (!navigator) return fail(2, error);
  }
  in.intrinsics = cfg.detection.intrinsics;
  auto source = OpenTopicSource(nh, in);
  // Without a world frame the tracking's is the floor under the camera at its first frame.
  const std::string world = in.world_frame.empty() ? kFloorFrame : in.world_frame;
  auto sink = MakeResultPublisher(nh, pnh, navigator.get(), world, drive);
  ros::AsyncSpinner spinner(1);  // the subscriptions' callbacks, beside the run loop
  spinner.start();
  std::printf("pptrack_ros: tracking %s in %s%s%s\n", TopicSourceInput(in).c_str(), world.c_str(),
              navigator ? ", mapping" : "", drive ? ", driving cmd_vel" : "");
  RunOptions run;
  run.drive = false;  // the command goes out on cmd_vel, not into the source
  run.stop_requested = [] { return !ros::ok(); };
  run.log = [](const std::string& line) { std::cerr << "pptrack_ros: " << line << std::endl; };
  const RunSummary s = RunTracking(*source, *tracking, navigator.get(), {sink.get()}, run);
  spinner.stop();
  std::printf(
      "pptrack_ros: %d frames, %d failed, %zu dropped, target tracked in %d; latency median "
      "%.1f ms, p95 %.1f ms, max %.1f ms\n",
      s.frames, s.failed, s.dropped, s.target_frames, s.latency_median_ms, s.latency_p95_ms,
      s.latency_max_ms);
  return s.frames > 0 && s.failed == s.frames ? 1 : 0;
}
