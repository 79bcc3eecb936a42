// The pptrack_ros node end to end (issue 20): a real roscore on a free port of 127.0.0.1, a bag
// of the simulator's clouds and /tf played by `rosbag play`, the node started by its launch file
// (tools/ros/launch) tracking them, and this test subscribed to what it publishes, checked against
// the simulator's ground truth. Every process it starts is stopped; every wait is bounded.
#include <fcntl.h>
#include <geometry_msgs/PoseArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "pipeline/io/ros/ros_params.hpp"
#include "tests/mqtt_broker.hpp"  // FreePort
#include "tests/run_pptrack.hpp"
#include "tests/scratch_dir.hpp"

extern char** environ;

namespace pptrack {
namespace {

using Clock = std::chrono::steady_clock;

/// A process in its own process group, stopped (SIGINT, then SIGKILL after `grace`) with the
/// group when it goes out of scope; its stdout and stderr into `log`.
class Child {
 public:
  Child(const std::vector<std::string>& argv, const std::string& log) {
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    posix_spawn_file_actions_t files;
    posix_spawn_file_actions_init(&files);
    posix_spawn_file_actions_addopen(&files, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&files, 1, 2);
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
    posix_spawnattr_setpgroup(&attr, 0);
    if (posix_spawnp(&pid_, args[0], &files, &attr, args.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&files);
    posix_spawnattr_destroy(&attr);
  }
  ~Child() { Stop(); }
  bool running() const { return pid_ > 0; }
  /// Waits up to `limit` for it to exit by itself: its exit code, or -1 (still running).
  int Wait(std::chrono::seconds limit) {
    const auto until = Clock::now() + limit;
    while (pid_ > 0 && Clock::now() < until) {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return -1;
  }
  /// SIGINT to its group, SIGKILL after 10 s: its exit code (as Wait).
  int Stop() {
    if (pid_ <= 0) return -1;
    kill(-pid_, SIGINT);
    const pid_t pid = pid_;
    int code = Wait(std::chrono::seconds(10));
    if (code == -1) {
      kill(-pid, SIGKILL);
      int status = 0;
      waitpid(pid, &status, 0);
      pid_ = -1;
      code = 128 + SIGKILL;
    }
    return code;
  }

 private:
  pid_t pid_ = -1;
};

bool OnPath(const std::string& program) {
  return test::Shell("command -v " + program + " > /dev/null 2>&1").code == 0;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// gt.csv: the people's floor positions by stamp.
std::map<double, std::vector<Eigen::Vector2f>> GroundTruth(const std::string& path) {
  std::map<double, std::vector<Eigen::Vector2f>> gt;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // frame,t,id,x,y,...
  while (std::getline(in, line)) {
    std::stringstream s(line);
    std::string frame, t, id, x, y;
    std::getline(s, frame, ',');
    std::getline(s, t, ',');
    std::getline(s, id, ',');
    std::getline(s, x, ',');
    std::getline(s, y, ',');
    gt[std::round(std::stod(t) * 1000) / 1000].emplace_back(std::stof(x), std::stof(y));
  }
  return gt;
}

float Nearest(const std::vector<Eigen::Vector2f>& people, const Eigen::Vector2f& p) {
  float best = 1e9f;
  for (const auto& q : people) best = std::min(best, (q - p).norm());
  return best;
}

/// What the node published on a bag of the simulator's frames, and the simulator's truth.
struct NodeRun {
  std::string dir, log;
  std::map<double, std::vector<Eigen::Vector2f>> gt;
  std::vector<geometry_msgs::PoseArray> people;
  std::vector<geometry_msgs::PoseStamped> targets;
};

/// Simulates `frames` frames (normal, seed 1) into a bag (`simulate --bag bag_format`), starts
/// roscore, the node by its launch file with `launch_args`, plays the bag at half speed (a
/// loaded machine still takes most frames: the node keeps the newest), and records what the
/// node published. `while_up` runs before roscore stops.
void RunNode(const std::string& name, int frames, const std::string& bag_format,
             const std::vector<std::string>& launch_args, NodeRun* run,
             const std::function<void(const std::string& dir)>& while_up = {}) {
  const std::string dir = run->dir = test::ScratchDir(name);
  test::RunResult r = test::Pptrack("simulate normal --seed 1 --frames " + std::to_string(frames) +
                                    " --bag " + bag_format + " --out " + dir + "/sim");
  ASSERT_EQ(r.code, 0) << r.out;
  run->gt = GroundTruth(dir + "/sim/gt.csv");

  // Only loopback, a port of its own, a ROS_HOME of its own (roscore's logs).
  const int port = FreePort();
  setenv("ROS_MASTER_URI", ("http://127.0.0.1:" + std::to_string(port)).c_str(), 1);
  setenv("ROS_IP", "127.0.0.1", 1);
  setenv("ROS_HOME", (dir + "/ros_home").c_str(), 1);
  Child roscore({"roscore", "-p", std::to_string(port)}, dir + "/roscore.log");
  ASSERT_TRUE(roscore.running());
  int argc = 0;
  ros::init(argc, nullptr, "pptrack_ros_test", ros::init_options::NoSigintHandler);
  auto until = Clock::now() + std::chrono::seconds(30);
  while (!ros::master::check() && Clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ASSERT_TRUE(ros::master::check()) << "roscore did not come up:\n"
                                    << ReadFile(dir + "/roscore.log");
  {
    ros::NodeHandle nh;
    std::mutex m;
    ros::Subscriber a = nh.subscribe<geometry_msgs::PoseArray>(
        "/pptrack/people", 100, [&](const geometry_msgs::PoseArray::ConstPtr& p) {
          std::lock_guard<std::mutex> lock(m);
          run->people.push_back(*p);
        });
    ros::Subscriber b = nh.subscribe<geometry_msgs::PoseStamped>(
        "/pptrack/target", 100, [&](const geometry_msgs::PoseStamped::ConstPtr& p) {
          std::lock_guard<std::mutex> lock(m);
          run->targets.push_back(*p);
        });
    ros::AsyncSpinner spinner(1);
    spinner.start();

    // The node as a user starts it: its launch file, from the build tree's ROS package.
    setenv("ROS_PACKAGE_PATH", PPTRACK_ROS_PACKAGE_PATH, 1);
    std::vector<std::string> launch = {"roslaunch", "pptrack", "pptrack.launch", "rviz:=false"};
    launch.insert(launch.end(), launch_args.begin(), launch_args.end());
    Child node(launch, dir + "/node.log");
    until = Clock::now() + std::chrono::seconds(30);
    while ((a.getNumPublishers() == 0 || b.getNumPublishers() == 0) && Clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    ASSERT_GT(a.getNumPublishers(), 0u) << ReadFile(dir + "/node.log");
    Child play({"rosbag", "play", "-q", "--rate", "0.5", dir + "/sim/frames.bag"},
               dir + "/play.log");
    ASSERT_EQ(play.Wait(std::chrono::seconds(120)), 0) << ReadFile(dir + "/play.log");
    std::this_thread::sleep_for(std::chrono::seconds(2));  // the last frame's results
    EXPECT_EQ(node.Stop(), 0) << ReadFile(dir + "/node.log");
    spinner.stop();
    run->log = ReadFile(dir + "/node.log");
  }
  if (while_up) while_up(dir);
  ros::shutdown();
  EXPECT_EQ(roscore.Stop(), 0);
}

/// In odom, which /tf makes the simulator's world: the people published stand where the
/// simulated people are (the median within 0.3 m; 9 in 10 within 1 m: a track coasting through
/// an occlusion drifts), the target too. A wrong frame would put them metres away.
void ExpectPeopleAndTargetOnTheTruth(const NodeRun& run) {
  ASSERT_GE(run.people.size(), 40u) << run.log;
  auto check = [&](const std::vector<std::pair<ros::Time, geometry_msgs::Point>>& published,
                   const std::string& what) {
    std::vector<float> d;
    for (const auto& [stamp, p] : published) {
      const auto it = run.gt.find(std::round(stamp.toSec() * 1000) / 1000);
      ASSERT_NE(it, run.gt.end()) << "a stamp the simulator gave: " << stamp.toSec();
      d.push_back(Nearest(it->second, {float(p.x), float(p.y)}));
    }
    ASSERT_FALSE(d.empty()) << what;
    std::string all;
    for (float x : d) all += " " + std::to_string(x).substr(0, 4);
    const int within = int(std::count_if(d.begin(), d.end(), [](float x) { return x < 1.0f; }));
    std::nth_element(d.begin(), d.begin() + long(d.size() / 2), d.end());
    EXPECT_LT(d[d.size() / 2], 0.3f) << what << ", distances:" << all;
    EXPECT_GE(within, 0.9 * double(d.size())) << what << ", distances:" << all;
  };
  std::vector<std::pair<ros::Time, geometry_msgs::Point>> person, target;
  for (const auto& p : run.people) {
    EXPECT_EQ(p.header.frame_id, "odom");
    for (const auto& q : p.poses) person.emplace_back(p.header.stamp, q.position);
  }
  EXPECT_GE(person.size(), run.people.size() / 2) << "people in most frames";
  check(person, "the people");
  ASSERT_GE(run.targets.size(), 30u) << run.log;
  for (const auto& t : run.targets) target.emplace_back(t.header.stamp, t.pose.position);
  check(target, "the target");
}

bool HaveRos() { return OnPath("roscore") && OnPath("rosbag"); }
constexpr const char* kNoRos =
    "roscore and rosbag are not installed (scripts/setup: ros-core, "
    "python3-rosbag)";

TEST(RosNode, TracksABagPlayedByRosbagAndPublishesThePeopleAndTheTarget) {
  if (!HaveRos()) GTEST_SKIP() << kNoRos;
  NodeRun run;
  // A private parameter that is no setting, or a value a setting cannot take: exit 2, named.
  auto bad_parameters = [](const std::string& dir) {
    const std::string bin = std::string(PPTRACK_ROS_PACKAGE_PATH) + "/pptrack/pptrack_ros";
    Child bad({bin, "__name:=bad", "_no_such:=1"}, dir + "/bad.log");
    EXPECT_EQ(bad.Wait(std::chrono::seconds(30)), 2);
    EXPECT_EQ(test::CountLines(ReadFile(dir + "/bad.log"),
                               "parameter /bad/no_such: no setting 'no-such' of pptrack"),
              1)
        << ReadFile(dir + "/bad.log");
    Child bad_value({bin, "__name:=bad_value", "_voxel:=-1"}, dir + "/bad_value.log");
    EXPECT_EQ(bad_value.Wait(std::chrono::seconds(30)), 2);
    EXPECT_EQ(test::CountLines(ReadFile(dir + "/bad_value.log"),
                               "pptrack_ros: ~voxel: must be a number > 0"),
              1)
        << ReadFile(dir + "/bad_value.log");
  };
  ASSERT_NO_FATAL_FAILURE(RunNode("ros_node", 60, "cloud", {}, &run, bad_parameters));
  EXPECT_EQ(
      test::CountLines(run.log, "pptrack_ros: tracking /camera/depth_registered/points in odom"), 1)
      << run.log;
  EXPECT_EQ(test::CountLines(run.log, " 0 failed"), 1) << run.log;
  ExpectPeopleAndTargetOnTheTruth(run);
}

// The depth input a Kinect driver publishes beside its cloud: 16UC1 depth in mm, its
// camera_info and the registered rgb8 image, paired by stamp: the same people and target.
TEST(RosNode, TracksDepthImagesWithTheirCameraInfoAndColourImage) {
  if (!HaveRos()) GTEST_SKIP() << kNoRos;
  NodeRun run;
  ASSERT_NO_FATAL_FAILURE(RunNode(
      "ros_node_depth", 60, "depth",
      {"depth_topic:=/camera/depth_registered/image_raw", "color_topic:=/camera/rgb/image_raw"},
      &run));
  EXPECT_EQ(test::CountLines(run.log,
                             "pptrack_ros: tracking /camera/depth_registered/image_raw "
                             "(camera_info /camera/depth_registered/camera_info, colour "
                             "/camera/rgb/image_raw) in odom"),
            1)
      << run.log;
  EXPECT_EQ(test::CountLines(run.log, " 0 failed"), 1) << run.log;
  ExpectPeopleAndTargetOnTheTruth(run);
}

// Clouds with no /tf to the world frame: the node says so once and publishes in pptrack_floor,
// the floor under the camera, not in the world frame it was given (odom), where they would stand
// somewhere else.
TEST(RosNode, PublishesInTheFloorFrameWhenNoTfLeadsToTheWorldFrame) {
  if (!HaveRos()) GTEST_SKIP() << kNoRos;
  NodeRun run;
  ASSERT_NO_FATAL_FAILURE(RunNode("ros_node_notf", 30, "cloud,notf", {}, &run));
  EXPECT_EQ(test::CountLines(run.log, "the results are in pptrack_floor"), 1) << run.log;
  EXPECT_EQ(test::CountLines(run.log, " 0 failed"), 1) << run.log;
  ASSERT_GE(run.people.size(), 15u) << run.log;
  std::size_t people = 0;
  for (const auto& p : run.people) {
    EXPECT_EQ(p.header.frame_id, "pptrack_floor");
    people += p.poses.size();
  }
  EXPECT_GE(people, run.people.size() / 2) << "people in most frames";
  for (const auto& t : run.targets) EXPECT_EQ(t.header.frame_id, "pptrack_floor");
}

// The settings' errors name `pptrack track`'s flags; the node's name its parameters.
TEST(RosParams, SettingErrorsNameTheNodesParameters) {
  EXPECT_EQ(InRosParamTerms("--voxel: must be a number > 0"), "~voxel: must be a number > 0");
  EXPECT_EQ(InRosParamTerms("--classifier pcl needs --svm FILE"),
            "~classifier pcl needs ~svm FILE");
  EXPECT_EQ(InRosParamTerms("--voxel 0.5: --cluster-tolerance 2: too big (give a smaller --voxel)"),
            "~voxel 0.5: ~cluster_tolerance 2: too big (give a smaller ~voxel)");
  EXPECT_EQ(InRosParamTerms("a -- b, x--y, --, --9"), "a -- b, x--y, --, --9");
}

}  // namespace
}  // namespace pptrack
