// ROS 1 bags as input (issue 20): bags written by ROS's own rosbag_storage, from the simulator's
// frames (FrameBagWriter) and message by message here, read back through `bag:`.
#include "pipeline/io/ros/bag_source.hpp"

#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "pipeline/io/ros/transform_tree.hpp"
#include "pipeline/open_source.hpp"
#include "tests/scratch_dir.hpp"

namespace pptrack {
namespace {

namespace fs = std::filesystem;

std::string TempDir(const std::string& name) { return test::ScratchDir("bag_source_" + name); }

std::unique_ptr<FrameSource> Open(const std::string& spec, std::string* error) {
  return OpenSource(spec, CameraIntrinsics{}, 30, error);
}

struct Read {
  std::vector<Frame> frames;
  std::vector<std::string> errors;
};
Read ReadAll(FrameSource& source) {
  Read r;
  for (;;) {
    Frame f;
    std::string error;
    const FrameSource::Status s = source.Next(&f, &error);
    if (s == FrameSource::Status::kEnd) break;
    if (s == FrameSource::Status::kFrame)
      r.frames.push_back(std::move(f));
    else
      r.errors.push_back(error);
  }
  return r;
}

// The simulator's frames (people, a moving camera, NaN where nothing is hit).
const std::vector<Frame>& SimFrames() {
  static const std::vector<Frame> frames = [] {
    std::string error;
    auto sim = Open("sim:normal?seed=1&frames=6", &error);
    EXPECT_TRUE(sim) << error;
    return sim ? ReadAll(*sim).frames : std::vector<Frame>{};
  }();
  return frames;
}

std::string WriteBag(const std::string& dir, const std::string& format) {
  BagFrameFormat f;
  std::string error;
  EXPECT_TRUE(ParseBagFrameFormat(format, &f, &error)) << error;
  const std::string path = dir + "/frames.bag";
  auto writer = FrameBagWriter::Open(path, f, &error);
  EXPECT_TRUE(writer) << error;
  if (!writer) return path;
  for (const Frame& frame : SimFrames()) EXPECT_TRUE(writer->Write(frame, &error)) << error;
  EXPECT_TRUE(writer->Close(&error)) << error;
  return path;
}

// Every frame of bag:PATH, as many as the source said it holds.
Read ReadBag(const std::string& path) {
  std::string error;
  auto bag = Open("bag:" + path, &error);
  EXPECT_TRUE(bag) << error;
  if (!bag) return {};
  const std::optional<std::size_t> size = bag->size();
  Read r = ReadAll(*bag);
  EXPECT_EQ(size, std::optional<std::size_t>(r.frames.size() + r.errors.size()));
  return r;
}

bool SameFloat(float a, float b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

TEST(BagSource, AnOrganizedCloudBagIsTheSimulatorsFramesPointForPoint) {
  const auto& sim = SimFrames();
  ASSERT_EQ(sim.size(), 6u);
  const Read r = ReadBag(WriteBag(TempDir("cloud"), "cloud,lz4"));
  ASSERT_TRUE(r.errors.empty()) << r.errors[0];
  ASSERT_EQ(r.frames.size(), sim.size());
  for (std::size_t k = 0; k < sim.size(); ++k) {
    const Frame& a = sim[k];
    const Frame& b = r.frames[k];
    EXPECT_EQ(b.index, int(k));
    EXPECT_NEAR(b.stamp_s, a.stamp_s, 1e-9);
    EXPECT_TRUE(b.has_color);
    ASSERT_EQ(b.cloud->width, a.cloud->width);
    ASSERT_EQ(b.cloud->height, a.cloud->height);
    EXPECT_EQ(b.intrinsics.width, 640);
    std::size_t differ = 0, finite = 0;
    for (std::size_t i = 0; i < a.cloud->size(); ++i) {
      const PointT& p = (*a.cloud)[i];
      const PointT& q = (*b.cloud)[i];
      finite += std::isfinite(p.z);
      differ += !SameFloat(p.x, q.x) || !SameFloat(p.y, q.y) || !SameFloat(p.z, q.z) ||
                p.r != q.r || p.g != q.g || p.b != q.b;
    }
    EXPECT_GT(finite, 100000u);
    EXPECT_EQ(differ, 0u) << "frame " << k;
    EXPECT_EQ(b.image.rgb, a.image.rgb) << "frame " << k;
    // The pose, through /tf odom → base_link and /tf_static base_link → the optical frame.
    ASSERT_TRUE(b.T_world_camera) << "frame " << k;
    EXPECT_TRUE(b.T_world_camera->isApprox(*a.T_world_camera, 1e-5)) << "frame " << k;
  }
}

// Depth images: z to the unit (1 mm, or exactly as 32FC1), x and y through the camera_info's
// intrinsics (the simulator's own: its rays pass through the pixel centres), colour exact.
void ExpectDepthBag(const std::string& format, double z_tolerance) {
  const auto& sim = SimFrames();
  const Read r = ReadBag(WriteBag(TempDir(format.substr(0, format.find(','))), format));
  ASSERT_TRUE(r.errors.empty()) << r.errors[0];
  ASSERT_EQ(r.frames.size(), sim.size());
  for (std::size_t k = 0; k < sim.size(); ++k) {
    const Frame& a = sim[k];
    const Frame& b = r.frames[k];
    EXPECT_NEAR(b.stamp_s, a.stamp_s, 1e-9);
    EXPECT_TRUE(b.has_color) << "the colour image within 20 ms is found";
    EXPECT_FLOAT_EQ(b.intrinsics.fx, a.intrinsics.fx);
    EXPECT_FLOAT_EQ(b.intrinsics.cy, a.intrinsics.cy);
    double worst_z = 0, worst_xy = 0;
    std::size_t missing = 0, colour = 0;
    for (std::size_t i = 0; i < a.cloud->size(); ++i) {
      const PointT& p = (*a.cloud)[i];
      const PointT& q = (*b.cloud)[i];
      if (!std::isfinite(p.z)) {
        missing += std::isfinite(q.z);
        continue;
      }
      if (!std::isfinite(q.z)) {
        ++missing;
        continue;
      }
      worst_z = std::max(worst_z, double(std::abs(p.z - q.z)));
      // x scales with z: compare at the bag's depth.
      worst_xy = std::max({worst_xy, double(std::abs(p.x / p.z - q.x / q.z)),
                           double(std::abs(p.y / p.z - q.y / q.z))});
      colour += p.r != q.r || p.g != q.g || p.b != q.b;
    }
    EXPECT_EQ(missing, 0u) << "frame " << k;
    EXPECT_LE(worst_z, z_tolerance) << "frame " << k;
    EXPECT_LE(worst_xy, 1e-5) << "frame " << k << ": x/z and y/z are the pixel's ray";
    EXPECT_EQ(colour, 0u) << "frame " << k;
  }
}

TEST(BagSource, A16BitDepthBagIsTheFramesToTheMillimetre) {
  ExpectDepthBag("depth,bz2", 0.0005 + 1e-6);
}
TEST(BagSource, AFloatDepthBagIsTheFramesExactly) { ExpectDepthBag("depth32,none,bgr", 0.0); }

// Messages written one by one, for the topic choice and the broken ones.
sensor_msgs::Image Image(const std::string& encoding, int w, int h, int bytes_per_pixel) {
  sensor_msgs::Image m;
  m.header.stamp = ros::Time(1);
  m.width = w;
  m.height = h;
  m.encoding = encoding;
  m.step = w * bytes_per_pixel;
  m.data.assign(std::size_t(m.step) * h, 0);
  return m;
}

sensor_msgs::PointCloud2 TinyCloud(double t, int w = 4, int h = 3) {
  sensor_msgs::PointCloud2 m;
  m.header.stamp = ros::Time(t);
  m.width = w;
  m.height = h;
  for (const char* n : {"x", "y", "z"}) {
    sensor_msgs::PointField f;
    f.name = n;
    f.offset = std::uint32_t(4 * m.fields.size());
    f.datatype = sensor_msgs::PointField::FLOAT32;
    f.count = 1;
    m.fields.push_back(f);
  }
  m.point_step = 12;
  m.row_step = 12 * w;
  m.data.resize(std::size_t(m.row_step) * h);
  for (int i = 0; i < w * h; ++i) {
    const float p[3] = {0.1f * i, 0.2f, 2.0f};
    std::memcpy(m.data.data() + 12 * i, p, 12);
  }
  return m;
}

TEST(TransformTree, InterpolatesComposesAndNeverExtrapolates) {
  TransformTree tf;
  Eigen::Isometry3d a = Eigen::Isometry3d::Identity(), b = a, mount = a;
  b.translation() = Eigen::Vector3d(1, 0, 0);
  b.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  mount.translation() = Eigen::Vector3d(0.2, 0, 1.0);
  tf.Add("odom", "base_link", 1.0, b, false);  // out of order
  tf.Add("odom", "base_link", 0.0, a, false);
  tf.Add("base_link", "camera", 0.0, mount, true);
  Eigen::Isometry3d T;
  std::string why;
  ASSERT_TRUE(tf.Lookup("odom", "camera", 0.5, &T, &why)) << why;
  Eigen::Isometry3d half = Eigen::Isometry3d::Identity();
  half.translation() = Eigen::Vector3d(0.5, 0, 0);
  half.linear() = Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_TRUE(T.isApprox(half * mount, 1e-12));
  ASSERT_TRUE(tf.Lookup("camera", "odom", 1.0, &T, &why)) << why;
  EXPECT_TRUE(T.isApprox((b * mount).inverse(), 1e-12));
  ASSERT_TRUE(tf.Lookup("base_link", "camera", 99.0, &T, &why)) << "a static edge holds always";
  EXPECT_TRUE(T.isApprox(mount, 1e-12));
  EXPECT_FALSE(tf.Lookup("odom", "camera", 1.5, &T, &why));
  EXPECT_NE(why.find("odom → base_link at 1.500000 s: 0.500 s after its transforms"),
            std::string::npos)
      << why;
  EXPECT_FALSE(tf.Lookup("map", "camera", 0.5, &T, &why));
  EXPECT_NE(why.find("no transform from camera to map"), std::string::npos) << why;
  EXPECT_TRUE(tf.Connects("odom", "camera"));
  EXPECT_FALSE(tf.Connects("camera", "odom"));
}

// A live node's tree keeps a bounded history: pruning drops the samples before a time but the
// last one before it, so that times after it still interpolate; static edges stay.
TEST(TransformTree, PruningKeepsWhatLaterTimesNeed) {
  TransformTree tf;
  Eigen::Isometry3d mount = Eigen::Isometry3d::Identity();
  tf.Add("base_link", "camera", 0.0, mount, true);
  for (int k = 0; k <= 10; ++k) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(k, 0, 0);
    tf.Add("odom", "base_link", k, T, false);
  }
  tf.Prune(5.5);
  Eigen::Isometry3d T;
  std::string why;
  ASSERT_TRUE(tf.Lookup("odom", "camera", 5.25, &T, &why)) << why;
  EXPECT_NEAR(T.translation().x(), 5.25, 1e-12);
  EXPECT_FALSE(tf.Lookup("odom", "camera", 4.5, &T, &why)) << "pruned";
  ASSERT_TRUE(tf.Lookup("odom", "camera", 10.0, &T, &why)) << why;
  ASSERT_TRUE(tf.Lookup("base_link", "camera", 0.0, &T, &why)) << "static edges stay";
}

TEST(BagSource, PosesComeFromTfInTheWorldFrameAskedForAndAreNoneWithoutIt) {
  const std::string dir = TempDir("tf");
  const std::string with = WriteBag(dir, "cloud,none");
  std::string error;
  EXPECT_FALSE(Open("bag:" + with + "?world=map", &error));
  EXPECT_NE(error.find("world=map: /tf does not lead from the camera's frame "
                       "'camera_rgb_optical_frame' up to map"),
            std::string::npos)
      << error;
  auto base = Open("bag:" + with + "?world=base_link", &error);  // the mount: one static edge
  ASSERT_TRUE(base) << error;
  Frame f;
  ASSERT_EQ(base->Next(&f, &error), FrameSource::Status::kFrame) << error;
  ASSERT_TRUE(f.T_world_camera);
  EXPECT_NEAR(f.T_world_camera->translation().z(), 1.0f, 1e-6);
  fs::create_directories(dir + "/notf");
  const std::string without = WriteBag(dir + "/notf", "cloud,none,notf");
  const Read r = ReadBag(without);
  ASSERT_FALSE(r.frames.empty());
  EXPECT_FALSE(r.frames[0].T_world_camera);
  EXPECT_FALSE(Open("bag:" + without + "?world=odom", &error));
  EXPECT_NE(error.find("world=odom but the bag has no /tf"), std::string::npos) << error;
  // ReadBagInfo says the same from the first frame, as `bag info` prints it.
  BagInfo info;
  ASSERT_TRUE(ReadBagInfo(with, &info, &error)) << error;
  auto odom = Open("bag:" + with, &error);
  ASSERT_TRUE(odom) << error;
  ASSERT_EQ(odom->Next(&f, &error), FrameSource::Status::kFrame) << error;
  ASSERT_TRUE(f.T_world_camera);
  EXPECT_EQ(info.poses, BagInfo::Poses::kFromTf);
  EXPECT_TRUE(info.first_camera.isApprox(f.T_world_camera->translation()));
  ASSERT_TRUE(ReadBagInfo(without, &info, &error)) << error;
  EXPECT_EQ(info.poses, BagInfo::Poses::kNone);
}

TEST(BagSource, TheTopicIsTheOnlyCloudOrNamedAndAWrongOneIsAnError) {
  const std::string dir = TempDir("topics");
  {
    rosbag::Bag b(dir + "/two.bag", rosbag::bagmode::Write);
    for (int i = 0; i < 3; ++i) {
      b.write("/front/points", ros::Time(1 + i), TinyCloud(1 + i));
      b.write("/back/points", ros::Time(1 + i), TinyCloud(1 + i, 5, 2));
    }
    b.write("/camera/ir/image", ros::Time(1), Image("mono8", 4, 3, 1));
  }
  std::string error;
  EXPECT_FALSE(Open("bag:" + dir + "/two.bag", &error));
  EXPECT_NE(error.find("several PointCloud2 topics (/back/points, /front/points)"),
            std::string::npos)
      << error;
  auto back = Open("bag:" + dir + "/two.bag?topic=/back/points", &error);
  ASSERT_TRUE(back) << error;
  const Read r = ReadAll(*back);
  ASSERT_EQ(r.frames.size(), 3u);
  EXPECT_EQ(r.frames[0].cloud->width, 5u);
  EXPECT_DOUBLE_EQ(r.frames[2].stamp_s, 3.0);
  EXPECT_FALSE(r.frames[0].has_color);
  EXPECT_FALSE(Open("bag:" + dir + "/two.bag?topic=/nosuch", &error));
  EXPECT_NE(error.find("no topic /nosuch in the bag"), std::string::npos) << error;
  EXPECT_FALSE(Open("bag:" + dir + "/two.bag?topic=/camera/ir/image", &error));
  EXPECT_NE(error.find("is a 'mono8' image; a depth image is 16UC1"), std::string::npos) << error;
  EXPECT_FALSE(Open("bag:" + dir + "/two.bag?topics=/back/points", &error));
  EXPECT_NE(error.find("unknown key 'topics'"), std::string::npos) << error;

  BagInfo info;
  ASSERT_TRUE(ReadBagInfo(dir + "/two.bag", &info, &error)) << error;
  ASSERT_EQ(info.topics.size(), 3u);
  EXPECT_EQ(info.messages, 7u);
  EXPECT_EQ(info.topics[0].topic, "/back/points");
  EXPECT_EQ(info.topics[0].messages, 3u);
  EXPECT_EQ(info.topics[1].encoding, "mono8");
  EXPECT_EQ(info.frames_topic, "");
  EXPECT_NE(info.why.find("several PointCloud2 topics"), std::string::npos);
}

// A broken message is that frame's error; the frames around it are read.
TEST(BagSource, ABrokenMessageIsItsFramesErrorAndTheOthersAreRead) {
  const std::string dir = TempDir("broken");
  {
    rosbag::Bag b(dir + "/b.bag", rosbag::bagmode::Write);
    b.write("/points", ros::Time(1), TinyCloud(1));
    sensor_msgs::PointCloud2 short_data = TinyCloud(2);
    short_data.data.resize(20);
    b.write("/points", ros::Time(2), short_data);
    sensor_msgs::PointCloud2 no_z = TinyCloud(3);
    no_z.fields.pop_back();
    b.write("/points", ros::Time(3), no_z);
    sensor_msgs::PointCloud2 all_nan = TinyCloud(4);
    for (std::size_t i = 8; i < all_nan.data.size(); i += 12) {
      const float nan = std::nanf("");
      std::memcpy(all_nan.data.data() + i, &nan, 4);
    }
    b.write("/points", ros::Time(4), all_nan);
    b.write("/points", ros::Time(5), TinyCloud(5));
  }
  std::string error;
  auto bag = Open("bag:" + dir + "/b.bag", &error);
  ASSERT_TRUE(bag) << error;
  const Read r = ReadAll(*bag);
  ASSERT_EQ(r.frames.size(), 2u);
  EXPECT_EQ(r.frames[0].index, 0);
  EXPECT_EQ(r.frames[1].index, 4);
  ASSERT_EQ(r.errors.size(), 3u);
  EXPECT_NE(r.errors[0].find("b.bag:/points#1: corrupt PointCloud2 data"), std::string::npos)
      << r.errors[0];
  EXPECT_NE(r.errors[1].find("#2: PointCloud2 lacks a float32 'z' field (fields: x y)"),
            std::string::npos)
      << r.errors[1];
  EXPECT_NE(r.errors[2].find("#3: no finite point"), std::string::npos) << r.errors[2];
}

TEST(BagSource, NoBagATruncatedOneAndOneWithoutFramesAreClearErrors) {
  const std::string dir = TempDir("bad");
  std::string error;
  EXPECT_FALSE(Open("bag:" + dir + "/nosuch.bag", &error));
  EXPECT_NE(error.find("no such bag file"), std::string::npos) << error;
  std::ofstream(dir + "/garbage.bag") << "#ROSBAG V2.0\nnot really";
  EXPECT_FALSE(Open("bag:" + dir + "/garbage.bag", &error));
  EXPECT_NE(error.find("garbage.bag: not a readable ROS bag"), std::string::npos) << error;
  const std::string whole = WriteBag(dir, "cloud,none");
  const auto size = fs::file_size(whole);
  fs::copy_file(whole, dir + "/cut.bag");
  fs::resize_file(dir + "/cut.bag", size / 2);
  EXPECT_FALSE(Open("bag:" + dir + "/cut.bag", &error));
  EXPECT_NE(error.find("cut.bag: not a readable ROS bag"), std::string::npos) << error;
  {
    rosbag::Bag b(dir + "/images.bag", rosbag::bagmode::Write);
    b.write("/mono", ros::Time(1), Image("mono8", 2, 2, 1));
  }
  EXPECT_FALSE(Open("bag:" + dir + "/images.bag", &error));
  EXPECT_NE(error.find("no sensor_msgs/PointCloud2 topic and no depth sensor_msgs/Image"),
            std::string::npos)
      << error;
}

TEST(BagSource, ADepthImageWithoutCameraInfoTakesTheIntrinsicsOfItsSizeOnly) {
  const std::string dir = TempDir("noinfo");
  {
    rosbag::Bag b(dir + "/d.bag", rosbag::bagmode::Write);
    sensor_msgs::Image d = Image("16UC1", 8, 6, 2);
    d.data[2 * 20] = 0xd0;  // 2000 mm at pixel 20
    d.data[2 * 20 + 1] = 0x07;
    b.write("/depth/image", ros::Time(1), d);
  }
  std::string error;
  EXPECT_FALSE(Open("bag:" + dir + "/d.bag", &error));
  EXPECT_NE(error.find("no camera_info for /depth/image (8x6) and the intrinsics are for 640x480"),
            std::string::npos)
      << error;
  const CameraIntrinsics k{10, 10, 3.5f, 2.5f, 8, 6};
  auto bag = OpenSource("bag:" + dir + "/d.bag", k, 30, &error);
  ASSERT_TRUE(bag) << error;
  const Read r = ReadAll(*bag);
  ASSERT_EQ(r.frames.size(), 1u);
  const PointT& p = (*r.frames[0].cloud)[20];
  EXPECT_FLOAT_EQ(p.z, 2.0f);
  EXPECT_FLOAT_EQ(p.x, (4 - 3.5f) * 2.0f / 10);  // pixel 20 = (u 4, v 2)
  EXPECT_FLOAT_EQ(p.y, (2 - 2.5f) * 2.0f / 10);
  EXPECT_FALSE(r.frames[0].has_color);
}

}  // namespace
}  // namespace pptrack
