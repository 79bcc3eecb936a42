#include "pipeline/bench/camera_speed.hpp"

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <opencv2/core/utility.hpp>
#include <vector>

#include "people/fixed_camera_detect.hpp"
#include "pipeline/io/image_sequence.hpp"
#include "pipeline/report/mot_io.hpp"
#include "pipeline/stats.hpp"
#include "pipeline/surveil/surveil_sim.hpp"
#include "pipeline/timing.hpp"

namespace pptrack {

bool MeasureCameraSpeed(const std::string& video, int hog_frames, CameraSpeedFigures* figures,
                        std::string* error) {
  auto seq = ImageSequence::Open(video, GreyScaling{}, error);
  if (!seq) return false;
  figures->opened = true;
  cv::setNumThreads(1);           // one core for both
  CameraCalibration calibration;  // the identity homography: the same work as a fitted one
  calibration.name = "video";
  CameraStation station(calibration, BlobConfig{});
  HogPeopleDetector hog;
  std::vector<double> ours, theirs;
  std::vector<CameraSighting> sightings;
  cv::Mat frame;
  for (std::size_t i = 0; i < seq->size(); ++i) {
    if (!seq->ReadColour(i, &frame, error)) return false;
    figures->width = frame.cols, figures->height = frame.rows;
    auto t0 = std::chrono::steady_clock::now();
    if (!station.Process(double(i) / 10.0, frame, &sightings, error)) return false;
    ours.push_back(MsSince(t0));
    if (int(i) < hog_frames) {
      t0 = std::chrono::steady_clock::now();
      const auto boxes = hog.Detect(frame);
      theirs.push_back(MsSince(t0));
    }
  }
  const std::vector<double> ours_first(ours.begin(), ours.begin() + std::ptrdiff_t(theirs.size()));
  figures->frames = ours.size();
  figures->hog_frames = theirs.size();
  figures->station_ms = Median(ours);
  figures->station_first_ms = Median(ours_first);
  figures->hog_ms = Median(theirs);
  return true;
}

bool EvaluateFixedCamDetectors(const std::string& mot_dir, const BlobConfig& blob_config,
                               double hog_scale, double hog_upscale, FixedCamEvalResult* result,
                               std::string* error) {
  std::map<int, std::vector<ImageBox>> truth, ignore;
  const std::filesystem::path root(mot_dir);
  if (!ReadMotChallengeBoxes((root / "gt" / "gt.txt").string(), &truth, error, &ignore))
    return false;
  auto seq = ImageSequence::Open((root / "img1").string(), GreyScaling{}, error);
  if (!seq) return false;
  BlobDetector blobs(blob_config);
  HogPeopleDetector hog(hog_scale, hog_upscale);
  const float px = float(1.0 / hog_scale);  // one pixel of HOG's frame in the frame's
  FixedCamEvalResult& r = *result;
  r.frames = seq->size();
  for (std::size_t i = 0; i < seq->size(); ++i) {
    cv::Mat bgr;
    if (!seq->ReadColour(i, &bgr, error)) return false;
    const int frame = std::atoi(std::filesystem::path(seq->file(i)).stem().string().c_str());
    const std::vector<ImageBox>& t = truth[frame];
    const std::vector<ImageBox>& no = ignore[frame];  // static people, reflections, ...
    r.people += int(t.size());
    auto t0 = std::chrono::steady_clock::now();
    r.blobs += ScoreDetections(t, blobs.Apply(bgr), 0.5, no);
    r.blob_ms += MsSince(t0);
    t0 = std::chrono::steady_clock::now();
    const std::vector<ImageBox> found = hog.Detect(bgr);
    r.hog_ms += MsSince(t0);
    r.hog += ScoreDetections(t, found, 0.5, no);
    r.hog_small += ScoreDetectionsByHeight(t, found, kSmallPersonPx * px, 128 * px, 0.5, no);
    r.hog_tall += ScoreDetectionsByHeight(t, found, 128 * px, 1e9f, 0.5, no);
  }
  return true;
}

}  // namespace pptrack
