// `openni2[:URI]`: live RGB-D input through PCL's OpenNI2Grabber (issue 8). The one translation
// unit that includes PCL's OpenNI2 headers.
#include <pcl/io/openni2/openni2_device_manager.h>
#include <pcl/io/openni2_grabber.h>

#include <filesystem>
#include <sstream>

#include "pipeline/latest_queue.hpp"
#include "pipeline/io/openni2_source.hpp"

namespace pptrack {
namespace {

class OpenNI2Source final : public FrameSource {
 public:
  OpenNI2Source(std::unique_ptr<pcl::io::OpenNI2Grabber> grabber, std::string name,
                const CameraIntrinsics& intrinsics)
      : grabber_(std::move(grabber)), name_(std::move(name)), intrinsics_(intrinsics) {
    std::function<pcl::io::OpenNI2Grabber::sig_cb_openni_point_cloud_rgba> cb =
        [this](const pcl::PointCloud<pcl::PointXYZRGBA>::ConstPtr& cloud) { OnCloud(cloud); };
    connection_ = grabber_->registerCallback(cb);
    grabber_->start();
  }
  ~OpenNI2Source() override {
    connection_.disconnect();
    try {
      grabber_->stop();
    } catch (...) {  // a device gone already: nothing to stop
    }
    queue_.Close();
  }
  Status Next(Frame* frame, std::string* error) override {
    // Waits for the sensor; a sensor that stops is noticed by WithStallTimeout (track).
    for (;;) {
      std::optional<Frame> f = queue_.Pop(std::chrono::milliseconds(200));
      if (f) {
        *frame = std::move(*f);
        frame->index = next_++;
        return Status::kFrame;
      }
      if (queue_.closed() || !grabber_->isRunning()) {
        if (next_ == 0) {
          *error = name_ + ": the device stopped before it delivered a frame";
          return Status::kError;
        }
        return Status::kEnd;
      }
    }
  }
  std::optional<std::size_t> size() const override { return std::nullopt; }
  std::string NextName() const override { return name_; }
  std::size_t dropped() const override { return queue_.dropped(); }

 private:
  // The grabber's thread: the cloud becomes a frame and replaces any frame not yet taken.
  void OnCloud(const pcl::PointCloud<pcl::PointXYZRGBA>::ConstPtr& cloud) {
    Frame f;
    f.received = std::chrono::steady_clock::now();
    f.cloud = std::make_shared<Cloud>(*cloud);  // PointT is PointXYZRGBA
    f.has_color = true;
    if (!have_intrinsics_) {  // the device's own, once it streams; else the configured ones
      double fx = 0, fy = 0, cx = 0, cy = 0;
      grabber_->getDepthCameraIntrinsics(fx, fy, cx, cy);
      if (fx > 0 && fy > 0) intrinsics_ = {float(fx), float(fy), float(cx), float(cy)};
      have_intrinsics_ = true;
    }
    f.intrinsics = intrinsics_;
    f.intrinsics.width = int(cloud->width);
    f.intrinsics.height = int(cloud->height);
    f.image = ImageFromCloud(*f.cloud, f.intrinsics);
    f.stamp_s = double(cloud->header.stamp) * 1e-6;  // PCL stamps are microseconds
    f.name = name_;
    queue_.Push(std::move(f));
  }

  std::unique_ptr<pcl::io::OpenNI2Grabber> grabber_;
  std::string name_;
  CameraIntrinsics intrinsics_;  // written and read on the grabber's thread only
  bool have_intrinsics_ = false;
  boost::signals2::connection connection_;
  LatestQueue<Frame> queue_{1};
  int next_ = 0;
};

}  // namespace

std::unique_ptr<FrameSource> OpenOpenNI2(const std::string& spec,
                                         const CameraIntrinsics& intrinsics, std::string* error) {
  const std::string uri = spec.size() > 8 ? spec.substr(8) : std::string();  // after "openni2:"
  const bool file = std::filesystem::path(uri).extension() == ".oni";
  if (file && !std::filesystem::is_regular_file(uri)) {
    *error = uri + ": no such .oni recording";
    return nullptr;
  }
  try {
    if (!file) {
      auto manager = pcl::io::openni2::OpenNI2DeviceManager::getInstance();
      const auto devices = manager->getConnectedDeviceInfos();
      std::ostringstream found;
      bool known = uri.empty() || uri[0] == '#';
      for (const auto& d : *devices) {
        found << (found.tellp() > 0 ? ", " : "") << d.uri_ << " (" << d.vendor_ << " " << d.name_
              << ")";
        known |= d.uri_ == uri;
      }
      if (devices->empty()) {
        *error = spec +
                 ": no OpenNI2 device found (OpenNI2 lists none; is the camera plugged "
                 "in and readable by this user?)";
        return nullptr;
      }
      if (!known) {
        *error = spec + ": no OpenNI2 device '" + uri + "' (found: " + found.str() + ")";
        return nullptr;
      }
    }
    auto grabber = std::make_unique<pcl::io::OpenNI2Grabber>(uri);
    if (!grabber->providesCallback<pcl::io::OpenNI2Grabber::sig_cb_openni_point_cloud_rgba>()) {
      *error = spec + ": the device gives no colour point cloud (depth + colour streams needed)";
      return nullptr;
    }
    return std::make_unique<OpenNI2Source>(std::move(grabber), spec, intrinsics);
  } catch (const std::exception& e) {  // pcl::IOException and OpenNI2's own
    *error = spec + ": OpenNI2 cannot open it (" + e.what() + ")";
    return nullptr;
  }
}

}  // namespace pptrack
