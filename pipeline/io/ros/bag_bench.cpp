// `pptrack bench bag`: bag: against rosbag::View + pcl::fromROSMsg on the same messages. The one
// translation unit that includes pcl_conversions (and instantiates PCL's conversion for it).
#include "pipeline/io/ros/bag_bench.hpp"

#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/PointCloud2.h>

#include <algorithm>
#include <chrono>
#include <vector>

#if PPTRACK_HAVE_PCL_CONVERSIONS
#include <pcl_conversions/pcl_conversions.h>
#endif

#include "pipeline/io/ros/bag_source.hpp"

namespace pptrack {
namespace {

using Clock = std::chrono::steady_clock;

double Ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

}  // namespace

bool MeasureBagRead(const std::string& spec, int repeats, BagReadFigures* figures,
                    std::string* error) {
  BagReadFigures f;
  std::vector<double> ours, ours_cloud, peer;
  for (int rep = 0; rep < repeats; ++rep) {
    auto source = OpenBag(spec, CameraIntrinsics{}, error);
    if (!source) return false;
    for (;;) {
      Frame frame;
      std::string frame_error;
      const auto t0 = Clock::now();
      const FrameSource::Status s = source->Next(&frame, &frame_error);
      const auto t1 = Clock::now();
      if (s == FrameSource::Status::kEnd) break;
      if (s != FrameSource::Status::kFrame) {
        *error = frame_error;
        return false;
      }
      ours.push_back(Ms(t0, t1));
      // The colour image again, alone: what `bag:` does beyond the peer's cloud.
      const auto t2 = Clock::now();
      const RgbImage image = ImageFromCloud(*frame.cloud, frame.intrinsics);
      ours_cloud.push_back(std::max(0.0, Ms(t0, t1) - Ms(t2, Clock::now())));
      if (f.topic.empty()) f.topic = frame.name.substr(0, frame.name.rfind('#'));
      (void)image;
    }
#if PPTRACK_HAVE_PCL_CONVERSIONS
    // The same topic through ROS's own API (the topic from the frames' names: PATH:TOPIC).
    const std::string path_topic = f.topic;
    const std::string topic = path_topic.substr(path_topic.rfind(":/") + 1);
    const std::string path = path_topic.substr(0, path_topic.rfind(":/"));
    try {
      rosbag::Bag bag(path, rosbag::bagmode::Read);
      rosbag::View view(bag, rosbag::TopicQuery(topic));
      for (const rosbag::MessageInstance& m : view) {
        const auto t0 = Clock::now();
        auto msg = m.instantiate<sensor_msgs::PointCloud2>();
        if (!msg) break;  // a depth image topic: no peer
        pcl::PointCloud<pcl::PointXYZRGBA> cloud;
        pcl::fromROSMsg(*msg, cloud);
        peer.push_back(Ms(t0, Clock::now()));
      }
    } catch (const std::exception& e) {
      *error = path + ": " + e.what();
      return false;
    }
#endif
  }
  f.frames = ours.size() / std::size_t(std::max(1, repeats));
  f.pptrack_ms = Median(ours);
  f.pptrack_cloud_ms = Median(ours_cloud);
  f.peer_ms = peer.empty() ? -1 : Median(peer);
  *figures = f;
  return true;
}

}  // namespace pptrack
