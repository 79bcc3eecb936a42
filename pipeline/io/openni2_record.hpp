#pragma once
#include <string>

namespace pptrack {

/// @brief What RecordOni did.
struct OniRecording {
  int frames = 0;        ///< depth frames the recorder took
  bool stopped = false;  ///< ended early by a stop (StopRequested); the file is whole
  std::string error;     ///< non-empty: what went wrong (the file holds what came before)
};

/// @brief Records an OpenNI2 device's depth and colour streams (1 mm depth, RGB888, registered
/// depth-to-colour when the device can) through openni::Recorder into an .oni file that
/// `openni2:PATH` plays back (OpenNI2's OniFile driver): `frames` depth frames, 0 for as many as
/// come until a stop (StopRequested) or the device ends. `uri` "" opens the first device.
/// Lossless (no lossy compression), so the playback's clouds equal the live ones. A device that
/// delivers nothing for `timeout_s` ends the recording with an error.
OniRecording RecordOni(const std::string& uri, const std::string& path, int frames,
                       double timeout_s = 10.0);

}  // namespace pptrack
