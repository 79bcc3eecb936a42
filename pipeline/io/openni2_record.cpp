// `pptrack record`: an OpenNI2 device's streams into an .oni file, through OpenNI2's own
// Recorder (issue 25). OpenNI2 directly, not PCL's grabber: the grabber hands out clouds, the
// recorder needs the streams.
#include "pipeline/io/openni2_record.hpp"

#include <OpenNI.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <thread>

#include "pipeline/io/openni2_threads.hpp"
#include "pipeline/stop.hpp"

namespace pptrack {
namespace {

std::string OpenNIError(const std::string& what) {
  const char* e = openni::OpenNI::getExtendedError();
  return what + (e && *e ? std::string(" (OpenNI2: ") + e + ")" : std::string());
}

// The device's 640x480 (or first) mode at 30 frames/s in `format`, when it has one.
bool PickMode(const openni::SensorInfo* info, openni::PixelFormat format, openni::VideoMode* out) {
  if (!info) return false;
  bool found = false;
  const auto& modes = info->getSupportedVideoModes();
  for (int i = 0; i < modes.getSize(); ++i) {
    const openni::VideoMode& m = modes[i];
    if (m.getPixelFormat() != format || m.getFps() != 30) continue;
    if (!found || (m.getResolutionX() == 640 && m.getResolutionY() == 480)) *out = m;
    found = true;
  }
  return found;
}

// Until the file at `path` is non-empty and has kept its size for three polls 10 ms apart
// (at most 2 s): the recorder's thread has written what it was sent.
void WaitUntilWritten(const std::string& path) {
  std::error_code ec;
  std::uintmax_t last = 0;
  int same = 0;
  for (int i = 0; i < 200 && same < 3; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    const std::uintmax_t size = std::filesystem::file_size(path, ec);
    same = (!ec && size > 0 && size == last) ? same + 1 : 0;
    last = ec ? 0 : size;
  }
}

// The depth frames of the recording at `path`, as OpenNI2's player counts them; 0 when it
// does not open.
int DepthFramesIn(const std::string& path) {
  openni::Device file;
  if (file.open(path.c_str()) != openni::STATUS_OK) return 0;
  int n = 0;
  openni::VideoStream depth;
  if (file.getPlaybackControl() && depth.create(file, openni::SENSOR_DEPTH) == openni::STATUS_OK) {
    n = file.getPlaybackControl()->getNumberOfFrames(depth);
    depth.destroy();
  }
  file.close();
  return n;
}

// RecordOni on the calling thread.
OniRecording RecordOniHere(const std::string& uri, const std::string& path, int frames,
                           double timeout_s) {
  OniRecording r;
  if (openni::OpenNI::initialize() != openni::STATUS_OK) {
    r.error = OpenNIError("OpenNI2 does not start");
    return r;
  }
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  openni::Device device;
  openni::VideoStream depth, color;
  openni::Recorder recorder;
  bool recording = false;
  int seen = 0;  // depth frames this thread read: at most what the device gave
  auto finish = [&] {
    if (recorder.isValid()) {
      recorder.stop();
      recorder.destroy();  // its thread writes what it holds, then the file's seek tables
    }
    depth.stop();
    color.stop();
    depth.destroy();
    color.destroy();
    device.close();
    if (!recording) return r;
    // What the file holds, not what this thread saw: the count the user is told.
    r.frames = DepthFramesIn(path);
    if (r.error.empty() && !r.stopped && r.frames < seen)
      r.error = path + ": the recorder took " + std::to_string(r.frames) + " of the " +
                std::to_string(seen) + " depth frames read from the device";
    return r;
  };
  const std::string name =
      uri.empty() ? "the first OpenNI2 device" : "OpenNI2 device '" + uri + "'";
  if (device.open(uri.empty() ? openni::ANY_DEVICE : uri.c_str()) != openni::STATUS_OK) {
    r.error = OpenNIError(name + " does not open");
    return r;
  }
  openni::VideoMode depth_mode, color_mode;
  if (!PickMode(device.getSensorInfo(openni::SENSOR_DEPTH), openni::PIXEL_FORMAT_DEPTH_1_MM,
                &depth_mode) ||
      !PickMode(device.getSensorInfo(openni::SENSOR_COLOR), openni::PIXEL_FORMAT_RGB888,
                &color_mode)) {
    r.error = name + " has no 1 mm depth and RGB888 colour streams at 30 frames/s";
    return finish();
  }
  if (depth.create(device, openni::SENSOR_DEPTH) != openni::STATUS_OK ||
      color.create(device, openni::SENSOR_COLOR) != openni::STATUS_OK ||
      depth.setVideoMode(depth_mode) != openni::STATUS_OK ||
      color.setVideoMode(color_mode) != openni::STATUS_OK) {
    r.error = OpenNIError(name + ": its depth and colour streams cannot be set up");
    return finish();
  }
  depth.setMirroringEnabled(false);
  color.setMirroringEnabled(false);
  if (device.isImageRegistrationModeSupported(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR))
    device.setImageRegistrationMode(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR);
  if (recorder.create(path.c_str()) != openni::STATUS_OK ||
      recorder.attach(depth, false) != openni::STATUS_OK ||
      recorder.attach(color, false) != openni::STATUS_OK) {
    r.error = OpenNIError(path + ": cannot record into it");
    return finish();
  }
  recording = true;
  // The recorder takes frames only once its own thread has handled the start (OpenNI2's
  // Recorder::record drops them before), so it starts first, and the streams once the file has
  // stopped growing: the header, the streams' records and the start's are written.
  if (recorder.start() != openni::STATUS_OK) {
    r.error = OpenNIError(path + ": the recorder does not start");
    return finish();
  }
  WaitUntilWritten(path);
  if (depth.start() != openni::STATUS_OK || color.start() != openni::STATUS_OK) {
    r.error = OpenNIError(name + ": its streams do not start");
    return finish();
  }
  // The recorder takes every frame on OpenNI2's thread; this thread follows the frames'
  // indices (not their count: two frames between two reads are both in the file) to know when
  // to stop: once the depth stream has given `frames` and the colour stream the same frame.
  int first_index = -1, last_depth = -1, last_color = -1;
  double waited_s = 0;
  auto done = [&] { return frames > 0 && r.frames >= frames && last_color >= last_depth; };
  while (!done()) {
    if (StopRequested()) {
      r.stopped = true;
      break;
    }
    openni::VideoStream* streams[] = {&depth, &color};
    int ready = -1;
    if (openni::OpenNI::waitForAnyStream(streams, 2, &ready, 100) != openni::STATUS_OK) {
      waited_s += 0.1;
      if (waited_s >= timeout_s) {
        r.error = name + ": no frame for " + std::to_string(int(timeout_s)) +
                  " s (the device stopped or was unplugged) after " + std::to_string(r.frames) +
                  " frames";
        break;
      }
      continue;
    }
    waited_s = 0;
    openni::VideoFrameRef f;
    if (streams[ready]->readFrame(&f) != openni::STATUS_OK) continue;
    if (ready == 1) {
      last_color = std::max(last_color, f.getFrameIndex());
      continue;
    }
    if (frames > 0 && r.frames >= frames) continue;  // waiting for the colour frame only
    ++seen;
    if (first_index < 0) first_index = f.getFrameIndex();
    last_depth = std::max(last_depth, f.getFrameIndex());
    r.frames = last_depth - first_index + 1;
  }
  return finish();
}

}  // namespace

OniRecording RecordOni(const std::string& uri, const std::string& path, int frames,
                       double timeout_s) {
  OniRecording r;
  // Its frames waited for on an OpenNI2 thread (openni2_threads.hpp).
  openni2::Run([&] { r = RecordOniHere(uri, path, frames, timeout_s); });
  return r;
}

}  // namespace pptrack
