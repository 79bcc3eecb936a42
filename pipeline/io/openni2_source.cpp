// `openni2[:URI|FILE.oni]`: live RGB-D input (issue 8) and .oni recordings through OpenNI2's
// OniFile player (issue 25), both read with OpenNI2's own API and made into points as PCL's
// OpenNI2Grabber makes them.
#include "pipeline/io/openni2_source.hpp"

#include <OpenNI.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <optional>
#include <sstream>
#include <thread>
#include <vector>

#include "pipeline/io/depth_image.hpp"
#include "pipeline/io/openni2_threads.hpp"
#include "pipeline/latest_queue.hpp"

namespace pptrack {
namespace {

/// The intrinsics PCL's grabber makes a depth stream's points with
/// (OpenNI2Grabber::convertToXYZRGBPointCloud, no calibration set): the focal length
/// OpenNI2Device::getDepthFocalLength gives (float, as it computes it, from the horizontal field
/// of view), the centre (w - 1) / 2, (h - 1) / 2. False for a stream with no resolution or field
/// of view.
bool GrabberIntrinsics(const openni::VideoStream& depth, CameraIntrinsics* k) {
  const openni::VideoMode mode = depth.getVideoMode();
  const int w = mode.getResolutionX(), h = mode.getResolutionY();
  const float hfov = depth.getHorizontalFieldOfView();
  if (w <= 0 || h <= 0 || !(hfov > 0.0f && hfov < 3.14f)) return false;
  const float f = float(w) / (2.0f * std::tan(hfov / 2.0f));
  *k = {f, f, (float(w) - 1.f) / 2.f, (float(h) - 1.f) / 2.f, w, h};
  return true;
}

/// Registered RGB888 colour at the depth image's size: the frame itself, or (as PCL's
/// ImageRGB24::fillRGB) every k-th pixel of a larger one a whole k times as large, into `rgb`;
/// else (no colour frame, another format or size) none.
ColourImageView ColourAtDepthSize(const openni::VideoFrameRef& c, int w, int h,
                                  std::vector<std::uint8_t>* rgb) {
  if (!c.isValid() || c.getVideoMode().getPixelFormat() != openni::PIXEL_FORMAT_RGB888) return {};
  const int cw = c.getWidth(), ch = c.getHeight();
  const auto* src = static_cast<const std::uint8_t*>(c.getData());
  const std::size_t stride = std::size_t(c.getStrideInBytes());
  if (cw == w && ch == h) return {src, stride};
  if (cw < w || ch < h || cw % w != 0 || ch % h != 0) return {};
  const int sx = cw / w, sy = ch / h;
  rgb->resize(3 * std::size_t(w) * std::size_t(h));
  for (int v = 0; v < h; ++v) {
    const std::uint8_t* row = src + std::size_t(v) * std::size_t(sy) * stride;
    std::uint8_t* out = rgb->data() + 3 * std::size_t(v) * std::size_t(w);
    for (int u = 0; u < w; ++u)
      std::memcpy(out + 3 * std::size_t(u), row + 3 * std::size_t(u) * std::size_t(sx), 3);
  }
  return {rgb->data(), 3 * std::size_t(w)};
}

/// The frame of an OpenNI2 depth frame (1 mm or 100 um units) and its colour frame (`c` may be
/// invalid), with the points made as PCL's grabber makes them (OpenNI2Grabber::
/// convertToXYZRGBPointCloud) through `k`, the intrinsics of the depth stream's mode; a frame of
/// another size gets its own centre. Its cloud, colour, image and the device's stamp [us]; the
/// caller sets its index and name.
Frame FrameFromOpenNI2(const openni::VideoFrameRef& d, const openni::VideoFrameRef& c,
                       const CameraIntrinsics& k, std::vector<std::uint8_t>* rgb) {
  const int w = d.getWidth(), h = d.getHeight();
  Frame f;
  f.intrinsics = k;
  f.intrinsics.width = w;
  f.intrinsics.height = h;
  if (w != k.width) {  // a depth mode other than the one set up: its own centre
    f.intrinsics.cx = (float(w) - 1.f) / 2.f;
    f.intrinsics.cy = (float(h) - 1.f) / 2.f;
  }
  const float scale =
      d.getVideoMode().getPixelFormat() == openni::PIXEL_FORMAT_DEPTH_100_UM ? 0.0001f : 0.001f;
  const ColourImageView colour = ColourAtDepthSize(c, w, h, rgb);
  f.cloud = DepthImageToCloud(
      {static_cast<const std::uint8_t*>(d.getData()), std::size_t(d.getStrideInBytes()), w, h,
       DepthImageView::Type::kU16, scale},
      colour, f.intrinsics);
  f.has_color = colour.data != nullptr;
  f.image = ImageFromCloud(*f.cloud, f.intrinsics);
  f.stamp_s = double(d.getTimestamp()) * 1e-6;
  return f;
}

std::string OpenNIExtendedError() {
  const char* e = openni::OpenNI::getExtendedError();
  return e && *e ? std::string(e) : std::string("OpenNI2 gives no reason");
}

/// OpenNI2 tells its listeners when a device goes (unplugged, its driver gone) and when its
/// state changes (ONI_DEVICE_STATE_EOF: a device whose frames ran out, e.g. the virtual camera
/// at the end of its scenario).
class DeviceListener final : public openni::OpenNI::DeviceDisconnectedListener,
                             public openni::OpenNI::DeviceStateChangedListener {
 public:
  explicit DeviceListener(std::string uri) : uri_(std::move(uri)) {
    openni::OpenNI::addDeviceDisconnectedListener(this);
    openni::OpenNI::addDeviceStateChangedListener(this);
  }
  ~DeviceListener() override {
    openni::OpenNI::removeDeviceDisconnectedListener(this);
    openni::OpenNI::removeDeviceStateChangedListener(this);
  }
  void onDeviceDisconnected(const openni::DeviceInfo* info) override {
    if (info && uri_ == info->getUri()) gone_ = true;
  }
  void onDeviceStateChanged(const openni::DeviceInfo* info, openni::DeviceState state) override {
    if (info && uri_ == info->getUri() && state == openni::DEVICE_STATE_EOF) ended_ = true;
  }
  bool gone() const { return gone_; }
  bool ended() const { return ended_; }

 private:
  std::string uri_;
  std::atomic<bool> gone_{false}, ended_{false};
};

/// A live device read through OpenNI2's own API on an OpenNI2 thread (openni2_threads.hpp; as
/// `pptrack record` reads one): the depth and colour streams set up as PCL's OpenNI2Grabber sets
/// them up (VGA at 30 frames/s where offered, mirroring off, depth registered to colour,
/// depth/colour frame sync), each frame read with OpenNI2::waitForAnyStream and readFrame, depth
/// and colour paired by time stamp as each arrives, and the points made as the grabber makes them
/// (OpenNI2Grabber::convertToXYZRGBPointCloud: 1 mm units, the focal length from the depth
/// stream's field of view, centre (w - 1) / 2, (h - 1) / 2). Into a newest-wins queue of one.
///
/// Not through the grabber itself: the grabber reads each frame in a listener on OpenNI2's
/// stream threads, and closing it is not safe while frames come. Its stop() releases the frames
/// OpenNI2 holds for depth/colour sync; a stream thread that was signalled before (it always is
/// when a callback takes longer than a frame period) then waits in readFrame for a frame that
/// never comes; OpenNI2's stream destructor waits 2 s for it, cancels it, and the cancelled
/// thread's unwinding destroys the stream a second time (ASan: double-free, 6 runs of 10 on a
/// loaded machine). Here no listener is registered: OpenNI2's stream threads call nothing, the
/// reading thread is joined before the streams stop, and they stop and close on the thread that
/// closes the source.
class OpenNI2Source final : public FrameSource {
 public:
  static std::unique_ptr<FrameSource> Open(const std::string& spec, const std::string& uri,
                                           std::string* error) {
    auto s = std::unique_ptr<OpenNI2Source>(new OpenNI2Source(spec));
    if (!s->Init(uri, error)) return nullptr;
    return s;
  }
  ~OpenNI2Source() override {
    stop_ = true;
    reader_.Join();
    queue_.Close();
    depth_.stop();
    color_.stop();
    depth_.destroy();
    color_.destroy();
    device_.close();
  }
  Status Next(Frame* frame, std::string* error) override {
    // Waits for the sensor; a sensor that stops is noticed by WithStallTimeout (track).
    for (;;) {
      // Whether the stream had ended is read before the queue: the reading thread may still be
      // making the last frame when the device reports its end, so a last frame is waited for
      // 200 ms after it.
      const bool ended = queue_.closed() || listener_->ended();
      const bool gone = listener_->gone();
      std::optional<Frame> f = queue_.Pop(std::chrono::milliseconds(gone ? 0 : ended ? 200 : 100));
      if (f) {
        *frame = std::move(*f);
        ++delivered_;
        return Status::kFrame;
      }
      if (gone) {
        *error = name_ + ": the device was unplugged (OpenNI2 reports it disconnected) after " +
                 std::to_string(delivered_) + " frames";
        return Status::kGone;
      }
      if (ended) {
        if (delivered_ == 0) {
          *error = name_ + ": the device stopped before it delivered a frame";
          return Status::kError;
        }
        return Status::kEnd;
      }
    }
  }
  std::optional<std::size_t> size() const override { return std::nullopt; }
  std::string NextName() const override { return name_; }
  /// Frames lost on the way: pushed out of the queue by newer ones, and missing from the
  /// device's own frame indices (lost before they were read).
  std::size_t dropped() const override { return queue_.dropped() + skipped_; }

 private:
  explicit OpenNI2Source(std::string name) : name_(std::move(name)) {}

  // The mode PCL's grabber picks (OpenNI2Device::getDefault*Mode): VGA at 30 frames/s, else the
  // sensor's first.
  static bool DefaultMode(const openni::SensorInfo* info, openni::VideoMode* mode) {
    if (!info || info->getSupportedVideoModes().getSize() == 0) return false;
    const auto& modes = info->getSupportedVideoModes();
    *mode = modes[0];
    for (int i = 0; i < modes.getSize(); ++i)
      if (modes[i].getResolutionX() == 640 && modes[i].getResolutionY() == 480 &&
          modes[i].getFps() == 30) {
        *mode = modes[i];
        break;
      }
    return true;
  }
  // The device a URI names as PCL's grabber reads it: empty, the first device; `#N`, the N-th
  // OpenNI2 lists; else the URI (one OpenNI2 lists, or one a driver opens on request).
  bool OpenDevice(const std::string& uri, std::string* why) {
    std::string open = uri;
    if (!uri.empty() && uri[0] == '#') {
      openni::Array<openni::DeviceInfo> devices;
      openni::OpenNI::enumerateDevices(&devices);
      const int n = std::atoi(uri.c_str() + 1);
      if (n < 1 || n > devices.getSize()) {
        *why = "there is no device " + uri + " (OpenNI2 lists " +
               std::to_string(devices.getSize()) + ")";
        return false;
      }
      open = devices[n - 1].getUri();
    }
    if (device_.open(open.empty() ? openni::ANY_DEVICE : open.c_str()) != openni::STATUS_OK) {
      *why = OpenNIExtendedError();
      return false;
    }
    return true;
  }
  bool Init(const std::string& uri, std::string* error) {
    auto fail = [&](const std::string& why) {
      *error = name_ + ": " + why;
      return false;
    };
    std::string why;
    if (!OpenDevice(uri, &why)) return fail("it does not open (" + why + ")");
    listener_ = std::make_unique<DeviceListener>(device_.getDeviceInfo().getUri());
    if (!device_.hasSensor(openni::SENSOR_DEPTH) || !device_.hasSensor(openni::SENSOR_COLOR))
      return fail("the device gives no colour point cloud (depth + colour streams needed)");
    openni::VideoMode depth_mode, color_mode;
    if (!DefaultMode(device_.getSensorInfo(openni::SENSOR_DEPTH), &depth_mode) ||
        !DefaultMode(device_.getSensorInfo(openni::SENSOR_COLOR), &color_mode))
      return fail("the device lists no depth or colour video mode");
    if (depth_.create(device_, openni::SENSOR_DEPTH) != openni::STATUS_OK ||
        color_.create(device_, openni::SENSOR_COLOR) != openni::STATUS_OK ||
        depth_.setVideoMode(depth_mode) != openni::STATUS_OK ||
        color_.setVideoMode(color_mode) != openni::STATUS_OK)
      return fail("its depth and colour streams cannot be set up (" + OpenNIExtendedError() + ")");
    // Metres from 1 mm units, as PCL's grabber makes them whatever the stream's format.
    if (depth_.getVideoMode().getPixelFormat() != openni::PIXEL_FORMAT_DEPTH_1_MM)
      return fail("the depth stream is not in 1 mm units (PCL's grabber assumes them)");
    if (!GrabberIntrinsics(depth_, &intrinsics_))
      return fail("its depth stream has no resolution or field of view");
    // A pair is one device frame when its stamps are within a third of a frame period.
    const int fps = color_.getVideoMode().getFps();
    window_us_ = fps > 0 ? std::uint64_t(1e6 / fps / 3) : 11000;
    depth_.setMirroringEnabled(false);
    color_.setMirroringEnabled(false);
    if (device_.isImageRegistrationModeSupported(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR))
      device_.setImageRegistrationMode(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR);
    if (color_.start() != openni::STATUS_OK || depth_.start() != openni::STATUS_OK)
      return fail("its streams do not start (" + OpenNIExtendedError() + ")");
    if (color_.getVideoMode().getFps() == depth_.getVideoMode().getFps())
      device_.setDepthColorSyncEnabled(true);  // where the device offers it, as PCL's grabber
    reader_ = openni2::Start([this] { Read(); });
    return true;
  }

  // The reading thread: every frame OpenNI2 has for either stream, the newest of each kept
  // until its partner comes.
  void Read() {
    openni::VideoFrameRef depth, color;
    while (!stop_) {
      openni::VideoStream* streams[] = {&depth_, &color_};
      int ready = -1;
      if (openni::OpenNI::waitForAnyStream(streams, 2, &ready, 100) != openni::STATUS_OK) continue;
      openni::VideoFrameRef f;
      if (streams[ready]->readFrame(&f) != openni::STATUS_OK || !f.isValid()) continue;
      (ready == 0 ? depth : color) = f;
      if (!depth.isValid() || !color.isValid()) continue;
      const std::uint64_t td = depth.getTimestamp(), tc = color.getTimestamp();
      if ((td > tc ? td - tc : tc - td) > window_us_) {
        // Not one frame: the older waits no longer (its partner is lost or comes later).
        (td < tc ? depth : color).release();
        continue;
      }
      MakeFrame(depth, color);
      depth.release();
      color.release();
    }
  }

  // The pair becomes a frame and replaces any frame not yet taken.
  void MakeFrame(const openni::VideoFrameRef& d, const openni::VideoFrameRef& c) {
    // The device's frame index (the depth frame's): the frame's index counts from the first
    // frame seen, so lost frames leave gaps, as in the device's own numbering.
    const long seq = long(d.getFrameIndex());
    if (first_seq_ < 0) first_seq_ = seq;
    if (seq <= last_seq_) return;  // not newer: never delivered twice
    if (last_seq_ >= 0) skipped_ += std::size_t(seq - last_seq_ - 1);
    last_seq_ = seq;
    Frame f = FrameFromOpenNI2(d, c, intrinsics_, &rgb_buffer_);
    f.received = std::chrono::steady_clock::now();
    f.index = int(seq - first_seq_);
    f.name = name_;
    queue_.Push(std::move(f));
  }

  std::string name_;
  openni::Device device_;
  openni::VideoStream depth_, color_;
  std::unique_ptr<DeviceListener> listener_;
  CameraIntrinsics intrinsics_;
  std::uint64_t window_us_ = 11000;
  LatestQueue<Frame> queue_{1};
  std::vector<std::uint8_t> rgb_buffer_;
  long first_seq_ = -1, last_seq_ = -1;
  std::atomic<std::size_t> skipped_{0};
  std::atomic<bool> stop_{false};
  openni2::Task reader_;
  int delivered_ = 0;
};

/// An .oni recording through OpenNI2's OniFile driver, read frame by frame (its player in manual
/// mode, repeat off): every frame once, as fast as the pipeline takes them. PCL's grabber plays
/// a file only at its recorded pace and repeats it for ever, so a pipeline slower than the
/// recording loses frames and a run never ends; this reads the streams itself and makes the
/// points as the grabber does (OpenNI2Grabber::convertToXYZRGBPointCloud: z from 1 mm units,
/// the focal length from the field of view, centre (w - 1) / 2, colour registered).
class OniFileSource final : public FrameSource {
 public:
  static std::unique_ptr<FrameSource> Open(const std::string& spec, const std::string& path,
                                           std::string* error) {
    auto s = std::unique_ptr<OniFileSource>(new OniFileSource(spec));
    if (!s->Init(path, error)) return nullptr;
    return s;
  }
  ~OniFileSource() override {
    depth_.stop();
    color_.stop();
    depth_.destroy();
    color_.destroy();
    device_.close();
  }
  Status Next(Frame* frame, std::string* error) override {
    Status status = Status::kEnd;
    openni2::Run([&] { status = Read(frame, error); });  // its frames waited for there
    return status;
  }
  std::optional<std::size_t> size() const override { return std::size_t(frames_); }
  std::string NextName() const override { return name_; }

 private:
  explicit OniFileSource(std::string name) : name_(std::move(name)) {}
  Status Read(Frame* frame, std::string* error) {
    if (next_ >= frames_) return Status::kEnd;
    ++next_;
    openni::VideoFrameRef d, c;
    if (!Ready(&depth_) || depth_.readFrame(&d) != openni::STATUS_OK || !d.isValid()) {
      *error = name_ + ": depth frame " + std::to_string(next_) + " of " + std::to_string(frames_) +
               " cannot be read (" + OpenNIExtendedError() + ")";
      next_ = frames_;  // a recording that breaks off ends here
      return Status::kError;
    }
    if (color_.isValid()) {
      // The colour frame of the same device frame (the recorder keeps both).
      do {
        if (!Ready(&color_) || color_.readFrame(&c) != openni::STATUS_OK || !c.isValid()) break;
      } while (c.getFrameIndex() < d.getFrameIndex() && ++color_read_ < 2 * frames_);
    }
    if (first_index_ < 0) first_index_ = d.getFrameIndex();
    Frame f = FrameFromOpenNI2(d, c, intrinsics_, &rgb_buffer_);
    f.index = d.getFrameIndex() - first_index_;
    f.name = name_;
    *frame = std::move(f);
    return Status::kFrame;
  }
  // A frame of `stream` is there to read within a second (a file that breaks off has none).
  bool Ready(openni::VideoStream* stream) {
    openni::VideoStream* streams[] = {stream};
    int index = -1;
    return openni::OpenNI::waitForAnyStream(streams, 1, &index, 1000) == openni::STATUS_OK;
  }
  bool Init(const std::string& path, std::string* error) {
    auto fail = [&](const std::string& why) {
      *error = name_ + ": OpenNI2 cannot open it (" + why + ")";
      return false;
    };
    if (openni::OpenNI::initialize() != openni::STATUS_OK) return fail(OpenNIExtendedError());
    if (device_.open(path.c_str()) != openni::STATUS_OK) return fail(OpenNIExtendedError());
    if (!device_.isFile()) return fail("not a recording");
    if (depth_.create(device_, openni::SENSOR_DEPTH) != openni::STATUS_OK)
      return fail("no depth stream in it");
    if (device_.hasSensor(openni::SENSOR_COLOR) &&
        color_.create(device_, openni::SENSOR_COLOR) != openni::STATUS_OK)
      return fail("its colour stream does not open: " + OpenNIExtendedError());
    openni::PlaybackControl* playback = device_.getPlaybackControl();
    if (!playback) return fail("no playback control");
    playback->setRepeatEnabled(false);
    playback->setSpeed(-1.0f);  // manual: a frame when it is read
    frames_ = playback->getNumberOfFrames(depth_);
    if (frames_ <= 0) return fail("it holds no depth frame");
    if (!GrabberIntrinsics(depth_, &intrinsics_))
      return fail("its depth stream has no resolution or field of view");
    if (depth_.start() != openni::STATUS_OK ||
        (color_.isValid() && color_.start() != openni::STATUS_OK))
      return fail("its streams do not start: " + OpenNIExtendedError());
    return true;
  }

  std::string name_;
  openni::Device device_;
  openni::VideoStream depth_, color_;
  CameraIntrinsics intrinsics_;
  std::vector<std::uint8_t> rgb_buffer_;  // a decimated colour image
  int frames_ = 0, next_ = 0, first_index_ = -1, color_read_ = 0;
};

}  // namespace

std::unique_ptr<FrameSource> OpenOpenNI2(const std::string& spec, std::string* error) {
  const std::string uri = spec.size() > 8 ? spec.substr(8) : std::string();  // after "openni2:"
  const bool file = std::filesystem::path(uri).extension() == ".oni";
  if (file && !std::filesystem::is_regular_file(uri)) {
    *error = uri + ": no such .oni recording";
    return nullptr;
  }
  if (file) return OniFileSource::Open(spec, uri, error);
  if (openni::OpenNI::initialize() != openni::STATUS_OK) {
    *error = spec + ": OpenNI2 does not initialise (" + OpenNIExtendedError() + ")";
    return nullptr;
  }
  openni::Array<openni::DeviceInfo> devices;
  openni::OpenNI::enumerateDevices(&devices);
  if (devices.getSize() == 0) {
    *error = spec +
             ": no OpenNI2 device found (OpenNI2 lists none; is the camera plugged in and "
             "readable by this user?)";
    return nullptr;
  }
  // A URI it does not list may still open: OpenNI2 asks its drivers (tryDevice).
  std::string inner;
  auto source = OpenNI2Source::Open(spec, uri, &inner);
  if (source) return source;
  if (!uri.empty() && uri[0] != '#') {
    std::string found;  // the devices OpenNI2 lists
    for (int i = 0; i < devices.getSize(); ++i)
      found += std::string(i ? ", " : "") + devices[i].getUri() + " (" + devices[i].getVendor() +
               " " + devices[i].getName() + ")";
    *error = spec + ": no OpenNI2 device '" + uri + "' opens (found: " + found + "): " + inner;
    return nullptr;
  }
  *error = inner;
  return nullptr;
}

}  // namespace pptrack
