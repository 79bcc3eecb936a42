// `pptrack simulate --bag`, `pptrack bag info` and `track bag:` end to end (issue 20): a bag of
// the simulator's frames tracks as the simulator's own frames do.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/run_pptrack.hpp"
#include "tests/scratch_dir.hpp"

namespace pptrack {
namespace {

namespace fs = std::filesystem;
using test::CountLines;
using test::Pptrack;
using test::RunResult;

std::string TempDir(const std::string& name) { return test::ScratchDir("bag_cli_" + name); }

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// "MOTA 0.900 ... IDF1 0.947" of `pptrack eval`.
double Figure(const std::string& eval, const std::string& name) {
  const auto at = eval.find(name + " ");
  return at == std::string::npos ? -1.0 : std::stod(eval.substr(at + name.size() + 1));
}

TEST(BagCommandLine, ABagOfTheSimulatorsFramesTracksAsTheSimulatorDoes) {
  const std::string dir = TempDir("track");
  const std::string spec = "occlusion?seed=2&frames=40";
  RunResult r = Pptrack("track 'sim:" + spec + "' --out " + dir + "/direct");
  ASSERT_EQ(r.code, 0) << r.out;
  r = Pptrack("simulate occlusion --seed 2 --frames 40 --bag cloud --out " + dir + "/cloud");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(CountLines(r.out, "frames.bag (cloud)"), 1) << r.out;
  r = Pptrack("simulate occlusion --seed 2 --frames 40 --bag depth --out " + dir + "/depth");
  ASSERT_EQ(r.code, 0) << r.out;

  r = Pptrack("bag info " + dir + "/depth/frames.bag");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(CountLines(r.out, "161 messages on 5 topics"), 1) << r.out;
  EXPECT_EQ(CountLines(r.out, "/camera/depth_registered/image_raw       sensor_msgs/Image"), 1)
      << r.out;
  EXPECT_EQ(CountLines(r.out, "reads /camera/depth_registered/image_raw"), 1) << r.out;
  EXPECT_EQ(CountLines(r.out, "poses: from /tf (the first frame's camera at"), 1) << r.out;

  // The clouds are the simulator's bit for bit, the poses its own (through /tf odom →
  // base_link → the optical frame, as a robot publishes them): the same tracks.
  // Its results into a bag too (--bag-out), as the node publishes them: every frame's.
  r = Pptrack("track bag:" + dir + "/cloud/frames.bag --out " + dir + "/from_cloud --bag-out " +
              dir + "/from_cloud/results.bag");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(CountLines(r.out, "40 frames, 0 failed"), 1) << r.out;
  EXPECT_EQ(CountLines(r.out, "from_cloud/results.bag"), 1) << r.out;
  const std::string direct = ReadFile(dir + "/direct/tracks_mot.csv");
  EXPECT_GT(CountLines(direct, ","), 30);
  EXPECT_EQ(ReadFile(dir + "/from_cloud/tracks_mot.csv"), direct);
  r = Pptrack("bag info " + dir + "/from_cloud/results.bag");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(CountLines(r.out, "geometry_msgs/PoseArray" + std::string(14, ' ') + "40"), 1) << r.out;
  EXPECT_EQ(CountLines(r.out, "visualization_msgs/MarkerArray" + std::string(7, ' ') + "40"), 1)
      << r.out;

  // 16-bit depth: millimetres and the rays through the camera_info: the same scores.
  r = Pptrack("track bag:" + dir + "/depth/frames.bag --out " + dir + "/from_depth");
  ASSERT_EQ(r.code, 0) << r.out;
  const RunResult a =
      Pptrack("eval --gt " + dir + "/direct/gt.csv --tracks " + dir + "/direct/tracks_mot.csv");
  const RunResult b =
      Pptrack("eval --gt " + dir + "/direct/gt.csv --tracks " + dir + "/from_depth/tracks_mot.csv");
  ASSERT_EQ(a.code, 0) << a.out;
  ASSERT_EQ(b.code, 0) << b.out;
  EXPECT_GT(Figure(a.out, "MOTA"), 0.3) << a.out;
  EXPECT_NEAR(Figure(b.out, "MOTA"), Figure(a.out, "MOTA"), 0.03) << a.out << b.out;
  EXPECT_NEAR(Figure(b.out, "IDF1"), Figure(a.out, "IDF1"), 0.03) << a.out << b.out;
}

TEST(BagCommandLine, BadBagsExitOneWithTheReason) {
  const std::string dir = TempDir("bad");
  std::ofstream(dir + "/x.bag") << "not a bag";
  RunResult r = Pptrack("bag info " + dir + "/x.bag");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_EQ(CountLines(r.out, "x.bag: not a readable ROS bag"), 1) << r.out;
  r = Pptrack("track bag:" + dir + "/x.bag --out " + dir + "/t");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_EQ(CountLines(r.out, "x.bag: not a readable ROS bag"), 1) << r.out;
  r = Pptrack("track 'sim:normal?frames=2' --out " + dir + "/t --bag-out " + dir + "/no/r.bag");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_EQ(CountLines(r.out, "no/r.bag: cannot write a bag there"), 1) << r.out;
  r = Pptrack("simulate normal --frames 2 --bag cloud,gzip --out " + dir + "/s");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_EQ(CountLines(r.out, "'gzip' is none of lz4, bz2, none, bgr"), 1) << r.out;
  r = Pptrack("simulate normal --frames 2 --bag cloud,notf --out " + dir + "/s");
  ASSERT_EQ(r.code, 0) << r.out;
  r = Pptrack("bag info " + dir + "/s/frames.bag");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(CountLines(r.out, "poses: none (no /tf"), 1) << r.out;
  r = Pptrack("detect 'bag:" + dir + "/s/frames.bag?topic=/camera/rgb/image_raw' --json " + dir +
              "/d.jsonl");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_EQ(CountLines(r.out, "no topic /camera/rgb/image_raw in the bag"), 1) << r.out;
}

}  // namespace
}  // namespace pptrack
