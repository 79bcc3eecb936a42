#pragma once
/// @file A source's frames written as a recording that `pptrack track DIR --poses DIR/poses.txt`
/// and `pptrack eval --gt DIR/gt.csv` read back (`pptrack simulate`).
#include <functional>
#include <string>

#include "pipeline/source.hpp"

namespace pptrack {

/// @brief What WriteRecording did.
struct RecordingSummary {
  int frames = 0;
  bool opened = false;   ///< the directory and its text files could be created
  bool stopped = false;  ///< ended early by a stop (StopRequested); what is written is whole
  std::string error;     ///< non-empty: what could not be written (the files so far are kept)
  bool ok() const { return opened && error.empty(); }
};

/// @brief Reads `source` to its end into `dir`: frame_NNNNNN.pcd (binary compressed),
/// poses.txt (TUM lines of each frame's T_world_camera, when it has one), gt.csv (the source's
/// ground truth, GroundTruthCsvRow) and, when `scene_json` is non-empty, scene.json. Each
/// frame's lines are written with it, so a stop or a kill leaves poses.txt and gt.csv matching
/// the frames on disk.
RecordingSummary WriteRecording(FrameSource& source, const std::string& dir,
                                const std::string& scene_json);

/// @brief Where a frame goes: true, or false + *error.
using FrameWriter = std::function<bool(const Frame&, std::string* error)>;

/// @brief As above, each frame given to `write_frame` (e.g. a FrameBagWriter) instead of a PCD
/// file of its own; poses.txt, gt.csv and scene.json as above.
RecordingSummary WriteRecording(FrameSource& source, const std::string& dir,
                                const std::string& scene_json, const FrameWriter& write_frame);

}  // namespace pptrack
