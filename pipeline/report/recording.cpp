#include "pipeline/report/recording.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "pipeline/files.hpp"
#include "pipeline/io/pcd_source.hpp"
#include "pipeline/io/tum_source.hpp"
#include "pipeline/report/mot_io.hpp"
#include "pipeline/stop.hpp"

namespace fs = std::filesystem;

namespace pptrack {

RecordingSummary WriteRecording(FrameSource& source, const std::string& dir,
                                const std::string& scene_json) {
  return WriteRecording(source, dir, scene_json, [&dir](const Frame& frame, std::string* error) {
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%06d.pcd", frame.index);
    return WritePcdFile((fs::path(dir) / name).string(), *frame.cloud, error);
  });
}

RecordingSummary WriteRecording(FrameSource& source, const std::string& dir,
                                const std::string& scene_json, const FrameWriter& write_frame) {
  RecordingSummary s;
  const auto lock = OutputLock::Acquire(dir, &s.error);  // makes the folder; one run in it
  if (!lock) return s;
  RecordFile poses, gt;  // a frame at a time: a stopped or killed run keeps whole lines
  if (!MakeDirectories(dir, &s.error) ||
      !poses.Open((fs::path(dir) / "poses.txt").string(), &s.error) ||
      !gt.Open((fs::path(dir) / "gt.csv").string(), &s.error) ||
      !poses.Write("# T_world_camera (optical frame) per frame: t tx ty tz qx qy qz qw\n",
                   &s.error) ||
      !gt.Write(GroundTruthCsvHeader() + "\n", &s.error))
    return s;
  s.opened = true;
  Frame frame;
  while (!(s.stopped = StopRequested())) {
    std::string error;
    const FrameSource::Status status = source.Next(&frame, &error);
    if (status == FrameSource::Status::kEnd) break;
    if (status == FrameSource::Status::kError) {
      s.error = error;
      return s;
    }
    if (!write_frame(frame, &s.error)) return s;
    if (frame.T_world_camera &&
        !poses.Write(TumPoseLine(frame.stamp_s, *frame.T_world_camera) + "\n", &s.error))
      return s;
    std::string rows;
    if (const auto* truth = source.truth())
      for (const auto& g : *truth) rows += GroundTruthCsvRow(g) + "\n";
    if (!gt.Write(rows, &s.error)) return s;
    ++s.frames;
  }
  if (!poses.Close(&s.error) || !gt.Close(&s.error)) return s;
  if (!scene_json.empty())
    WriteTextFile((fs::path(dir) / "scene.json").string(), scene_json + "\n", &s.error);
  return s;
}

}  // namespace pptrack
