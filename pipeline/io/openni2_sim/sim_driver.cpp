// The virtual OpenNI2 camera (issue 25): an OpenNI2 driver, loaded by libOpenNI2 from its driver
// repository like PrimeSense's PS1080 driver, that serves the simulator's frames as a Kinect-class
// device. Nothing in pptrack links it: the live path it feeds is OpenNI2's own (openni::Device,
// VideoStream, Recorder); the tests read it through PCL's OpenNI2Grabber too.
//
// URI: pptrack-sim://SCENARIO[?KEY=VALUE&...], the simulator's keys (seed, frames, people, size,
// real) and the device's own:
//   pace=X      real-time factor of the frame clock (1: 30 frames/s; 0.25: four times slower,
//               the stamps still 33 ms apart — a slow-motion camera for a slow consumer)
//   hfov=DEG    the horizontal field of view the device reports (default: the simulator's lens)
//   drop=K      every K-th frame is lost in the device (its index skipped, as on a busy USB bus)
//   freeze=F    at frame F the streams stop for freeze_s seconds (default 5), then go on
//   unplug=F    at frame F the device is gone: the streams end and OpenNI2 hears it disconnect
//   nodepth=F   frame F's depth image is all zeros (no sample), its colour image as usual
// After its last frame the device's state becomes ONI_DEVICE_STATE_EOF.
//
// Frames are rendered when the device opens (the renderer takes 35-55 ms a 640x480 frame, more
// than a frame period) and served from memory on the device's own thread at the scenario's pace:
// depth (1 mm or 100 um) and RGB888 from the same optical centre, so depth-to-colour registration
// is the identity, with the same frame index (from 1) and timestamp (us from the first frame).
#include <Driver/OniDriverAPI.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <functional>
#include <list>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "pipeline/sim/simulator.hpp"

// ONI_EXPORT_DRIVER uses OpenNI2's own allocation macros, which its public headers do not define.
#define XN_NEW(type, arg) new type(arg)
#define XN_DELETE(p) delete (p)

namespace pptrack {
namespace {

constexpr const char* kScheme = "pptrack-sim://";
// The device OpenNI2 lists (and `openni2` alone opens): three seconds of the normal scenario,
// rendered in about four when it opens. Any other scenario opens by its URI.
constexpr const char* kListed = "normal?seed=1&frames=90";

/// What the device does besides serving the simulator (the URI's device keys).
struct DeviceFaults {
  double pace = 1.0;
  double hfov_deg = 0.0;  // 0: the simulator's
  int drop_every = 0;
  int freeze_at = -1;
  double freeze_s = 5.0;
  int unplug_at = -1;
  int nodepth_at = -1;
};

/// One rendered frame as the sensor gives it.
struct DeviceFrame {
  std::vector<std::uint16_t> depth_mm;  // 0: no sample
  std::vector<std::uint8_t> rgb;        // RGB888, row-major
  std::uint64_t stamp_us = 0;
};

/// The URI → the simulator's spec ("sim:SCENARIO?...") and the device's keys; false + *error.
bool ParseDeviceUri(const std::string& uri, std::string* sim_spec, DeviceFaults* faults,
                    std::string* error) {
  if (uri.rfind(kScheme, 0) != 0) {
    *error = uri + ": not a " + kScheme + " URI";
    return false;
  }
  const std::string body = uri.substr(std::strlen(kScheme));
  const auto q = body.find('?');
  std::string sim_keys;
  if (q != std::string::npos) {
    std::stringstream params(body.substr(q + 1));
    for (std::string kv; std::getline(params, kv, '&');) {
      const auto eq = kv.find('=');
      const std::string key = kv.substr(0, eq);
      const std::string value = eq == std::string::npos ? "" : kv.substr(eq + 1);
      try {
        std::size_t used = 0;
        auto number = [&](double lo) {
          const double v = std::stod(value, &used);
          if (used != value.size() || !(v >= lo)) throw std::invalid_argument(value);
          return v;
        };
        if (key == "pace") {
          faults->pace = number(1e-3);
        } else if (key == "hfov") {
          faults->hfov_deg = number(1.0);
          if (faults->hfov_deg >= 179.0) throw std::invalid_argument(value);
        } else if (key == "drop") {
          faults->drop_every = int(number(2.0));
        } else if (key == "freeze") {
          faults->freeze_at = int(number(0.0));
        } else if (key == "freeze_s") {
          faults->freeze_s = number(0.0);
        } else if (key == "unplug") {
          faults->unplug_at = int(number(0.0));
        } else if (key == "nodepth") {
          faults->nodepth_at = int(number(0.0));
        } else {
          sim_keys += (sim_keys.empty() ? "" : "&") + kv;
        }
      } catch (const std::exception&) {
        *error = uri + ": bad value '" + value + "' for " + key +
                 " (pace > 0, 1 <= hfov < 179, drop >= 2, freeze/unplug/nodepth: a frame >= 0)";
        return false;
      }
    }
  }
  *sim_spec = "sim:" + body.substr(0, q) + (sim_keys.empty() ? "" : "?" + sim_keys);
  return true;
}

class SimDevice;

/// A property's value into OpenNI2's buffer of *size bytes (then the size written).
OniStatus PutProperty(const void* value, std::size_t bytes, void* data, int* size) {
  if (*size < int(bytes)) return ONI_STATUS_BAD_PARAMETER;
  std::memcpy(data, value, bytes);
  *size = int(bytes);
  return ONI_STATUS_OK;
}

/// A depth or colour stream of the device: its video mode, its properties, and the frames the
/// device's thread hands it.
class SimStream final : public oni::driver::StreamBase {
 public:
  SimStream(SimDevice* device, OniSensorType type, const CameraIntrinsics& lens, double hfov_rad)
      : device_(device), type_(type), lens_(lens), hfov_(hfov_rad) {
    mode_.resolutionX = lens.width;
    mode_.resolutionY = lens.height;
    mode_.fps = 30;
    mode_.pixelFormat =
        type == ONI_SENSOR_DEPTH ? ONI_PIXEL_FORMAT_DEPTH_1_MM : ONI_PIXEL_FORMAT_RGB888;
  }
  ~SimStream() override { stop(); }

  OniStatus start() override;
  void stop() override;
  void setPropertyChangedCallback(oni::driver::PropertyChangedCallback handler,
                                  void* cookie) override {
    StreamBase::setPropertyChangedCallback(handler, cookie);
    has_listener_ = handler != nullptr;
  }
  bool started() const { return started_; }
  OniSensorType type() const { return type_; }

  OniStatus setProperty(int id, const void* data, int size) override {
    switch (id) {
      case ONI_STREAM_PROPERTY_VIDEO_MODE: {
        if (size != int(sizeof(OniVideoMode))) return ONI_STATUS_BAD_PARAMETER;
        const auto* m = static_cast<const OniVideoMode*>(data);
        // Only the lens's own resolution at 30 frames/s: the frames are rendered once, at open.
        const bool format_ok = type_ == ONI_SENSOR_DEPTH
                                   ? (m->pixelFormat == ONI_PIXEL_FORMAT_DEPTH_1_MM ||
                                      m->pixelFormat == ONI_PIXEL_FORMAT_DEPTH_100_UM)
                                   : m->pixelFormat == ONI_PIXEL_FORMAT_RGB888;
        if (!format_ok || m->resolutionX != lens_.width || m->resolutionY != lens_.height ||
            m->fps != 30)
          return ONI_STATUS_NOT_SUPPORTED;
        {
          std::lock_guard<std::mutex> lock(mutex_);
          mode_ = *m;
        }
        Notify(id);
        Notify(ONI_STREAM_PROPERTY_MAX_VALUE);
        return ONI_STATUS_OK;
      }
      case ONI_STREAM_PROPERTY_MIRRORING: {
        if (size != int(sizeof(OniBool))) return ONI_STATUS_BAD_PARAMETER;
        mirror_ = *static_cast<const OniBool*>(data) != 0;
        Notify(id);
        return ONI_STATUS_OK;
      }
      default:
        return ONI_STATUS_NOT_SUPPORTED;
    }
  }

  OniStatus getProperty(int id, void* data, int* size) override {
    auto put = [&](const auto& value) { return PutProperty(&value, sizeof(value), data, size); };
    switch (id) {
      case ONI_STREAM_PROPERTY_VIDEO_MODE: {
        std::lock_guard<std::mutex> lock(mutex_);
        return put(mode_);
      }
      case ONI_STREAM_PROPERTY_HORIZONTAL_FOV:
        return put(float(hfov_));
      case ONI_STREAM_PROPERTY_VERTICAL_FOV:  // square pixels: the same focal length
        return put(float(2.0 * std::atan(0.5 * lens_.height / FocalLength())));
      case ONI_STREAM_PROPERTY_MIRRORING:
        return put(OniBool(mirror_ ? TRUE : FALSE));
      case ONI_STREAM_PROPERTY_MAX_VALUE:
        return put(int(Depth100um() ? 65534 : 10000));
      case ONI_STREAM_PROPERTY_MIN_VALUE:
        return put(int(0));
      case ONI_STREAM_PROPERTY_STRIDE:
        return put(int(lens_.width * (type_ == ONI_SENSOR_DEPTH ? 2 : 3)));
      case ONI_STREAM_PROPERTY_CROPPING: {
        OniCropping c{};
        c.enabled = FALSE;
        return put(c);
      }
      default:
        return ONI_STATUS_NOT_SUPPORTED;
    }
  }

  OniBool isPropertySupported(int id) override {
    switch (id) {
      case ONI_STREAM_PROPERTY_VIDEO_MODE:
      case ONI_STREAM_PROPERTY_HORIZONTAL_FOV:
      case ONI_STREAM_PROPERTY_VERTICAL_FOV:
      case ONI_STREAM_PROPERTY_MIRRORING:
      case ONI_STREAM_PROPERTY_MAX_VALUE:
      case ONI_STREAM_PROPERTY_MIN_VALUE:
      case ONI_STREAM_PROPERTY_STRIDE:
      case ONI_STREAM_PROPERTY_CROPPING:
        return TRUE;
      default:
        return FALSE;
    }
  }

  // Every property, to whoever listens (OpenNI2's Recorder writes them into the .oni, and the
  // OniFile player answers from them: a recording without the field of view crashes it).
  void notifyAllProperties() override {
    for (int id : {ONI_STREAM_PROPERTY_VIDEO_MODE, ONI_STREAM_PROPERTY_HORIZONTAL_FOV,
                   ONI_STREAM_PROPERTY_VERTICAL_FOV, ONI_STREAM_PROPERTY_MIRRORING,
                   ONI_STREAM_PROPERTY_MAX_VALUE, ONI_STREAM_PROPERTY_MIN_VALUE,
                   ONI_STREAM_PROPERTY_STRIDE, ONI_STREAM_PROPERTY_CROPPING})
      Notify(id);
  }

  /// The device's thread: frame `index` (from 1) of the device, in this stream's format.
  void Deliver(const DeviceFrame& f, int index, bool no_depth) {
    if (!started_) return;
    OniFrame* frame = getServices().acquireFrame();
    if (!frame) return;
    OniVideoMode mode;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      mode = mode_;
    }
    const int w = lens_.width, h = lens_.height;
    frame->sensorType = type_;
    frame->timestamp = f.stamp_us;
    frame->frameIndex = index;
    frame->width = w;
    frame->height = h;
    frame->videoMode = mode;
    frame->croppingEnabled = FALSE;
    frame->cropOriginX = frame->cropOriginY = 0;
    if (type_ == ONI_SENSOR_DEPTH) {
      frame->stride = w * 2;
      frame->dataSize = w * h * 2;
      auto* out = static_cast<std::uint16_t*>(frame->data);
      const bool tenth = mode.pixelFormat == ONI_PIXEL_FORMAT_DEPTH_100_UM;
      for (int v = 0; v < h; ++v)
        for (int u = 0; u < w; ++u) {
          const std::uint16_t mm = no_depth ? 0 : f.depth_mm[std::size_t(v * w + u)];
          // 100 um units: the millimetres times ten (the device measures to 1 mm).
          out[v * w + (mirror_ ? w - 1 - u : u)] =
              tenth ? std::uint16_t(std::min(65534, mm * 10)) : mm;
        }
    } else {
      frame->stride = w * 3;
      frame->dataSize = w * h * 3;
      auto* out = static_cast<std::uint8_t*>(frame->data);
      for (int v = 0; v < h; ++v)
        for (int u = 0; u < w; ++u)
          std::memcpy(out + 3 * (v * w + (mirror_ ? w - 1 - u : u)),
                      f.rgb.data() + 3 * std::size_t(v * w + u), 3);
    }
    raiseNewFrame(frame);
    getServices().releaseFrame(frame);
  }

 private:
  double FocalLength() const { return 0.5 * lens_.width / std::tan(0.5 * hfov_); }
  void Notify(int id) {
    if (!has_listener_) return;
    unsigned char value[64];
    int size = int(sizeof(value));
    if (getProperty(id, value, &size) == ONI_STATUS_OK) raisePropertyChanged(id, value, size);
  }
  bool Depth100um() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return mode_.pixelFormat == ONI_PIXEL_FORMAT_DEPTH_100_UM;
  }

  SimDevice* device_;
  OniSensorType type_;
  CameraIntrinsics lens_;
  double hfov_;
  mutable std::mutex mutex_;
  OniVideoMode mode_{};
  std::atomic<bool> started_{false}, mirror_{false};
  bool has_listener_ = false;
};

/// The device: its two sensors, the rendered frames, and the thread that serves them.
class SimDevice final : public oni::driver::DeviceBase {
 public:
  SimDevice(OniDeviceInfo info, std::vector<DeviceFrame> frames, const CameraIntrinsics& lens,
            const DeviceFaults& faults, std::function<void(const OniDeviceInfo*)> unplugged,
            std::function<void(const OniDeviceInfo*, int)> state)
      : info_(info),
        frames_(std::move(frames)),
        lens_(lens),
        faults_(faults),
        unplugged_(std::move(unplugged)),
        state_(std::move(state)) {
    hfov_ = faults.hfov_deg > 0 ? faults.hfov_deg * M_PI / 180.0
                                : 2.0 * std::atan(0.5 * lens.width / lens.fx);
    depth_modes_ = {{ONI_PIXEL_FORMAT_DEPTH_1_MM, lens.width, lens.height, 30},
                    {ONI_PIXEL_FORMAT_DEPTH_100_UM, lens.width, lens.height, 30}};
    color_modes_ = {{ONI_PIXEL_FORMAT_RGB888, lens.width, lens.height, 30}};
    sensors_[0] = {ONI_SENSOR_DEPTH, int(depth_modes_.size()), depth_modes_.data()};
    sensors_[1] = {ONI_SENSOR_COLOR, int(color_modes_.size()), color_modes_.data()};
  }
  ~SimDevice() override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      quit_ = true;
    }
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
    for (SimStream* s : streams_) delete s;  // any OpenNI2 did not destroy first
  }

  OniStatus getSensorInfoList(OniSensorInfo** sensors, int* count) override {
    *sensors = sensors_;
    *count = 2;
    return ONI_STATUS_OK;
  }

  oni::driver::StreamBase* createStream(OniSensorType type) override {
    if (type != ONI_SENSOR_DEPTH && type != ONI_SENSOR_COLOR) return nullptr;
    std::lock_guard<std::mutex> lock(mutex_);
    streams_.push_back(new SimStream(this, type, lens_, hfov_));
    return streams_.back();
  }
  void destroyStream(oni::driver::StreamBase* stream) override {
    {
      std::lock_guard<std::mutex> lock(mutex_);  // the thread delivers under this lock
      streams_.erase(std::remove(streams_.begin(), streams_.end(), stream), streams_.end());
    }
    delete stream;
  }

  OniStatus setProperty(int id, const void* data, int size) override {
    if (id == ONI_DEVICE_PROPERTY_IMAGE_REGISTRATION) {
      if (size != int(sizeof(OniImageRegistrationMode))) return ONI_STATUS_BAD_PARAMETER;
      registration_ = *static_cast<const OniImageRegistrationMode*>(data);
      return ONI_STATUS_OK;
    }
    return ONI_STATUS_NOT_SUPPORTED;
  }
  OniStatus getProperty(int id, void* data, int* size) override {
    auto put = [&](const auto& value) { return PutProperty(&value, sizeof(value), data, size); };
    switch (id) {
      case ONI_DEVICE_PROPERTY_IMAGE_REGISTRATION:
        return put(OniImageRegistrationMode(registration_.load()));
      case ONI_DEVICE_PROPERTY_SERIAL_NUMBER:
      case ONI_DEVICE_PROPERTY_FIRMWARE_VERSION: {
        const char text[] = "pptrack-sim 1";
        return PutProperty(text, sizeof(text), data, size);
      }
      default:
        return ONI_STATUS_NOT_SUPPORTED;
    }
  }
  OniBool isPropertySupported(int id) override {
    return id == ONI_DEVICE_PROPERTY_IMAGE_REGISTRATION ||
           id == ONI_DEVICE_PROPERTY_SERIAL_NUMBER || id == ONI_DEVICE_PROPERTY_FIRMWARE_VERSION;
  }
  // Depth and colour come from one optical centre: registered either way.
  OniBool isImageRegistrationModeSupported(OniImageRegistrationMode mode) override {
    return mode == ONI_IMAGE_REGISTRATION_OFF || mode == ONI_IMAGE_REGISTRATION_DEPTH_TO_COLOR;
  }

  /// A stream started: the clock runs from the first.
  void StreamStarted() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!thread_.joinable() && !gone_) thread_ = std::thread([this] { Serve(); });
    wake_.notify_all();
  }
  void StreamStopped() { wake_.notify_all(); }

 private:
  bool AnyStarted() const {
    for (const SimStream* s : streams_)
      if (s->started()) return true;
    return false;
  }

  // The device's thread: frame k at start + stamp_k / pace, delivered to every started stream
  // (depth first, as the PS1080 does), until the frames run out (then the device's state is
  // ONI_DEVICE_STATE_EOF, as a recording's at its end), the device is unplugged or closed. A
  // frame whose time came while no stream ran is not served (a camera does not wait).
  void Serve() {
    using Clock = std::chrono::steady_clock;
    std::unique_lock<std::mutex> lock(mutex_);
    // Frame 1 once every stream created has started (PCL's grabber starts colour, then depth),
    // or half a second after the first: a device warms up before it streams, too.
    wake_.wait_until(lock, Clock::now() + std::chrono::milliseconds(500), [this] {
      return quit_ || std::all_of(streams_.begin(), streams_.end(),
                                  [](const SimStream* s) { return s->started(); });
    });
    const auto start = Clock::now();
    double paused_s = 0;
    for (std::size_t k = 0; k < frames_.size() && !quit_; ++k) {
      const int index = int(k) + 1;
      if (int(k) == faults_.unplug_at) {
        gone_ = true;
        for (SimStream* s : streams_) s->stop();
        lock.unlock();
        unplugged_(&info_);
        return;
      }
      if (int(k) == faults_.freeze_at) paused_s += faults_.freeze_s;
      const auto due =
          start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
                      double(frames_[k].stamp_us) * 1e-6 / faults_.pace + paused_s));
      if (wake_.wait_until(lock, due, [this] { return quit_; })) return;
      if (faults_.drop_every > 0 && index % faults_.drop_every == 0) continue;
      if (!AnyStarted()) continue;
      const bool no_depth = int(k) == faults_.nodepth_at;
      for (SimStream* s : streams_)
        if (s->type() == ONI_SENSOR_DEPTH) s->Deliver(frames_[k], index, no_depth);
      for (SimStream* s : streams_)
        if (s->type() == ONI_SENSOR_COLOR) s->Deliver(frames_[k], index, false);
    }
    if (quit_) return;
    lock.unlock();
    state_(&info_, ONI_DEVICE_STATE_EOF);
  }

  OniDeviceInfo info_;
  std::vector<DeviceFrame> frames_;
  CameraIntrinsics lens_;
  DeviceFaults faults_;
  std::function<void(const OniDeviceInfo*)> unplugged_;
  std::function<void(const OniDeviceInfo*, int)> state_;
  double hfov_ = 1.0;
  std::vector<OniVideoMode> depth_modes_, color_modes_;
  OniSensorInfo sensors_[2];
  std::atomic<int> registration_{ONI_IMAGE_REGISTRATION_OFF};
  std::mutex mutex_;
  std::condition_variable wake_;
  std::vector<SimStream*> streams_;
  std::thread thread_;
  bool quit_ = false, gone_ = false;
};

OniStatus SimStream::start() {
  started_ = true;
  device_->StreamStarted();
  return ONI_STATUS_OK;
}

void SimStream::stop() {
  if (started_.exchange(false)) device_->StreamStopped();
}

OniDeviceInfo DeviceInfo(const std::string& uri) {
  OniDeviceInfo info{};
  std::snprintf(info.uri, sizeof(info.uri), "%s", uri.c_str());
  std::snprintf(info.vendor, sizeof(info.vendor), "pptrack");
  std::snprintf(info.name, sizeof(info.name), "virtual RGB-D camera (simulator)");
  info.usbVendorId = 0;
  info.usbProductId = 0;
  return info;
}

/// The driver: lists one device (the default scenario) and opens any valid pptrack-sim:// URI.
class SimDriver final : public oni::driver::DriverBase {
 public:
  explicit SimDriver(OniDriverServices* services) : DriverBase(services) {}

  OniStatus initialize(oni::driver::DeviceConnectedCallback connected,
                       oni::driver::DeviceDisconnectedCallback disconnected,
                       oni::driver::DeviceStateChangedCallback changed, void* cookie) override {
    const OniStatus s = DriverBase::initialize(connected, disconnected, changed, cookie);
    if (s != ONI_STATUS_OK) return s;
    Announce(std::string(kScheme) + kListed);
    return ONI_STATUS_OK;
  }

  // OpenNI2 asks every driver about a URI it does not list.
  OniStatus tryDevice(const char* uri) override {
    std::string spec, error;
    DeviceFaults faults;
    if (!ParseDeviceUri(uri, &spec, &faults, &error)) return ONI_STATUS_ERROR;
    std::string name;
    SimOptions options;
    if (!ParseSimSpec(spec, &name, &options, &error)) {
      getServices().errorLoggerAppend("%s", error.c_str());
      return ONI_STATUS_ERROR;
    }
    Announce(uri);
    return ONI_STATUS_OK;
  }

  oni::driver::DeviceBase* deviceOpen(const char* uri, const char* /*mode*/) override {
    std::string spec, name, error;
    DeviceFaults faults;
    SimOptions options;
    std::unique_ptr<Simulator> sim;
    if (ParseDeviceUri(uri, &spec, &faults, &error) && ParseSimSpec(spec, &name, &options, &error))
      sim = Simulator::Create(name, options, &error);
    if (!sim) {
      getServices().errorLoggerAppend("%s: %s", uri, error.c_str());
      return nullptr;
    }
    std::vector<DeviceFrame> frames;
    frames.reserve(std::size_t(sim->frames()));
    CameraIntrinsics lens;
    double t0 = -1;
    Frame f;
    std::vector<GroundTruth> truth;
    while (sim->Next(&f, &truth)) {
      lens = f.intrinsics;
      if (t0 < 0) t0 = f.stamp_s;
      DeviceFrame d;
      d.stamp_us = std::uint64_t(std::llround((f.stamp_s - t0) * 1e6));
      const std::size_t n = f.cloud->size();
      d.depth_mm.resize(n);
      d.rgb.resize(3 * n);
      for (std::size_t i = 0; i < n; ++i) {
        const PointT& p = (*f.cloud)[i];
        const double mm = std::round(double(p.z) * 1000.0);
        d.depth_mm[i] = std::isfinite(p.z) && mm > 0 && mm <= 10000 ? std::uint16_t(mm) : 0;
        d.rgb[3 * i] = p.r;
        d.rgb[3 * i + 1] = p.g;
        d.rgb[3 * i + 2] = p.b;
      }
      frames.push_back(std::move(d));
    }
    std::lock_guard<std::mutex> lock(mutex_);
    auto* device = new SimDevice(
        DeviceInfo(uri), std::move(frames), lens, faults,
        [this](const OniDeviceInfo* info) { deviceDisconnected(info); },
        [this](const OniDeviceInfo* info, int state) { deviceStateChanged(info, state); });
    devices_.push_back(device);
    return device;
  }

  void deviceClose(oni::driver::DeviceBase* device) override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      devices_.erase(std::remove(devices_.begin(), devices_.end(), device), devices_.end());
    }
    delete device;
  }

  void shutdown() override {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto* d : devices_) delete d;
    devices_.clear();
  }

  // Depth and colour of a frame share its index and stamp: that is the synchronisation.
  void* enableFrameSync(oni::driver::StreamBase** /*streams*/, int /*count*/) override {
    return &sync_token_;
  }
  void disableFrameSync(void* /*group*/) override {}

 private:
  // OpenNI2 keeps the pointer of what a driver announces: the infos live as long as the driver.
  void Announce(const std::string& uri) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const OniDeviceInfo& i : announced_)
      if (uri == i.uri) return;
    announced_.push_back(DeviceInfo(uri));
    deviceConnected(&announced_.back());
  }

  std::list<OniDeviceInfo> announced_;
  std::mutex mutex_;
  std::vector<oni::driver::DeviceBase*> devices_;
  int sync_token_ = 0;
};

}  // namespace
}  // namespace pptrack

ONI_EXPORT_DRIVER(pptrack::SimDriver)
