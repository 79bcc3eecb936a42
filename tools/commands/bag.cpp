// `pptrack bag info`: what a ROS 1 bag holds and what `bag:FILE` reads from it (issue 20).
#include <cstdio>
#include <iostream>

#include "tools/cli_common.hpp"
#if PPTRACK_HAVE_ROS
#include "pipeline/io/ros/bag_bench.hpp"
#include "pipeline/io/ros/bag_source.hpp"
#endif

namespace pptrack::cli {
namespace {

constexpr const char* kNoRos =
    ": this pptrack was built without ROS (scripts/setup installs Debian's ROS packages; then "
    "rebuild)\n";

int RunBagInfo(const std::string& path) {
#if PPTRACK_HAVE_ROS
  BagInfo info;
  std::string error;
  if (!ReadBagInfo(path, &info, &error)) {
    std::cerr << "pptrack bag info: " << error << "\n";
    return 1;
  }
  std::printf("%s: %zu messages on %zu topics, %.3f s (bag time %.3f to %.3f)\n", path.c_str(),
              info.messages, info.topics.size(), info.end_s - info.start_s, info.start_s,
              info.end_s);
  for (const BagTopic& t : info.topics) {
    std::string detail;
    if (t.width > 0) detail = std::to_string(t.width) + "x" + std::to_string(t.height);
    if (!t.encoding.empty()) detail += " " + t.encoding;
    std::printf("  %-40s %-32s %6zu  %s\n", t.topic.c_str(), t.type.c_str(), t.messages,
                detail.c_str());
  }
  if (!info.frames_topic.empty()) {
    std::printf("frames: bag:%s reads %s\n", path.c_str(), info.frames_topic.c_str());
    switch (info.poses) {
      case BagInfo::Poses::kFromTf:
        std::printf("poses: from /tf (the first frame's camera at %.2f, %.2f, %.2f m)\n",
                    info.first_camera.x(), info.first_camera.y(), info.first_camera.z());
        break;
      case BagInfo::Poses::kNone:
        std::printf(
            "poses: none (no /tf from the camera's frame to odom: --poses, world=, or the "
            "floor frame)\n");
        break;
      case BagInfo::Poses::kUnknown:
        std::printf("poses: unknown (its first frame does not read: %s)\n", info.poses_why.c_str());
        break;
    }
  } else
    std::printf("frames: bag:%s reads none without ?topic=: %s\n", path.c_str(), info.why.c_str());
  return 0;
#else
  std::cerr << "pptrack bag info: " << path << kNoRos;
  return 1;
#endif
}

int RunBagBench(const std::string& spec, int repeats) {
#if PPTRACK_HAVE_ROS
  BagReadFigures f;
  std::string error;
  if (!MeasureBagRead(spec, repeats, &f, &error)) {
    std::cerr << "pptrack bench bag: " << error << "\n";
    return 1;
  }
  std::printf("%s: %zu frames, %d repeats, median ms per frame (one thread)\n", f.topic.c_str(),
              f.frames, repeats);
  std::printf("  bag: (message, checks, cloud, colour image)  %.2f\n", f.pptrack_ms);
  std::printf("  bag: without the colour image               %.2f\n", f.pptrack_cloud_ms);
  if (f.peer_ms >= 0)
    std::printf("  rosbag::View + pcl::fromROSMsg (the cloud)   %.2f   ratio %.2f\n", f.peer_ms,
                f.pptrack_cloud_ms / f.peer_ms);
  else
    std::printf("  rosbag::View + pcl::fromROSMsg: not measured (%s)\n",
                f.topic.find("points") != std::string::npos ? "built without pcl_conversions"
                                                            : "not a PointCloud2 topic");
  return 0;
#else
  std::cerr << "pptrack bench bag: " << spec << kNoRos;
  (void)repeats;
  return 1;
#endif
}

}  // namespace

void AddBagBench(CLI::App* bench, int* exit_code) {
  auto spec = std::make_shared<std::string>();
  auto repeats = std::make_shared<int>(3);
  CLI::App* cmd = bench->add_subcommand(
      "bag", "bag: read time per frame beside rosbag::View + pcl::fromROSMsg on the same bag");
  cmd->add_option("input", *spec, "bag:FILE.bag[?topic=T]")->required();
  cmd->add_option("--repeats", *repeats, "reads of the whole topic by each reader")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->callback([spec, repeats, exit_code] { *exit_code = RunBagBench(*spec, *repeats); });
}

void AddBagCommand(CLI::App* app, int* exit_code) {
  CLI::App* bag = app->add_subcommand("bag", "ROS 1 bags (input as bag:FILE.bag)");
  bag->require_subcommand(1);
  auto path = std::make_shared<std::string>();
  CLI::App* info = bag->add_subcommand("info", "A bag's topics, types and message counts");
  info->add_option("file", *path, "the .bag file")->required();
  info->callback([path, exit_code] { *exit_code = RunBagInfo(*path); });
}

}  // namespace pptrack::cli
