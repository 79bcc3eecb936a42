#include "pipeline/report/recording.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "pipeline/io/pcd_source.hpp"
#include "pipeline/io/tum_source.hpp"
#include "pipeline/report/mot_io.hpp"

namespace fs = std::filesystem;

namespace pptrack {

RecordingSummary WriteRecording(FrameSource& source, const std::string& dir,
                                const std::string& scene_json) {
  RecordingSummary s;
  std::error_code ec;
  fs::create_directories(dir, ec);
  std::ofstream poses(fs::path(dir) / "poses.txt"), gt(fs::path(dir) / "gt.csv");
  if (ec || !poses || !gt) {
    s.error = dir + ": cannot write there";
    return s;
  }
  s.opened = true;
  poses << "# T_world_camera (optical frame) per frame: t tx ty tz qx qy qz qw\n";
  gt << GroundTruthCsvHeader() << "\n";
  Frame frame;
  for (;;) {
    std::string error;
    const FrameSource::Status status = source.Next(&frame, &error);
    if (status == FrameSource::Status::kEnd) break;
    if (status == FrameSource::Status::kError) {
      s.error = error;
      return s;
    }
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%06d.pcd", frame.index);
    if (!WritePcdFile((fs::path(dir) / name).string(), *frame.cloud, &s.error)) return s;
    if (frame.T_world_camera) poses << TumPoseLine(frame.stamp_s, *frame.T_world_camera) << "\n";
    if (const auto* truth = source.truth())
      for (const auto& g : *truth) gt << GroundTruthCsvRow(g) << "\n";
    ++s.frames;
  }
  if (!scene_json.empty()) std::ofstream(fs::path(dir) / "scene.json") << scene_json << "\n";
  if (!poses.flush() || !gt.flush()) s.error = dir + ": cannot write poses.txt / gt.csv";
  return s;
}

}  // namespace pptrack
