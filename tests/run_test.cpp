// The run loop in-process: a scripted source, a recording sink, and the track output files.
#include "pipeline/run.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <climits>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>

#include "mapping/navigation.hpp"
#include "pipeline/image_run.hpp"
#include "pipeline/people_tracking.hpp"
#include "pipeline/report/mot_io.hpp"
#include "pipeline/report/track_outputs.hpp"
#include "pipeline/sim/simulator.hpp"

namespace pptrack {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

/// The simulator's frames, with scripted failures: status_at[k] replaces the k-th call's result.
class ScriptedSource final : public FrameSource {
 public:
  ScriptedSource(const std::string& scenario, int frames, std::map<int, Status> status_at = {})
      : status_at_(std::move(status_at)) {
    SimOptions o;
    o.frames = frames;
    std::string error;
    sim_ = std::make_unique<SimulatorSource>(Simulator::Create(scenario, o, &error));
  }
  Status Next(Frame* frame, std::string* error) override {
    const int k = calls_++;
    if (const auto it = status_at_.find(k); it != status_at_.end()) {
      *error = "scripted failure at call " + std::to_string(k);
      return it->second;
    }
    return sim_->Next(frame, error);
  }
  std::optional<std::size_t> size() const override { return sim_->size(); }
  std::string NextName() const override { return sim_->NextName(); }
  const std::vector<GroundTruth>* truth() const override { return sim_->truth(); }
  bool Drive(double v, double w) override {
    drives.emplace_back(v, w);
    return sim_->Drive(v, w);
  }
  std::vector<std::pair<double, double>> drives;

 private:
  std::unique_ptr<SimulatorSource> sim_;
  std::map<int, Status> status_at_;
  int calls_ = 0;
};

/// Records what the loop hands over.
class RecordingSink final : public RunSink {
 public:
  bool Add(const RunFrame& f, std::string* error) override {
    indices.push_back(f.frame->index);
    sequences.push_back(f.sequence);
    confirmed.emplace_back();
    for (const auto& t : f.result->tracks.tracks)
      if (t.state == TrackState::kConfirmed || t.state == TrackState::kOccluded)
        confirmed.back().push_back(t.id);
    had_truth += f.truth != nullptr;
    had_navigation += f.navigation != nullptr;
    poses.push_back(f.result->T_world_camera);
    added_at.push_back(Clock::now());
    if (fail_at >= 0 && f.frame->index == fail_at) {
      *error = "recording sink failed on purpose";
      return false;
    }
    return true;
  }
  bool Failed(int sequence, const std::string& why, std::string*) override {
    failures.emplace_back(sequence, why);
    return true;
  }
  bool Finish(const RunSummary& s, std::string*) override {
    ++finished;
    finished_frames = s.frames;
    return true;
  }
  bool StopRequested() const override {
    return stop_after >= 0 && int(indices.size()) >= stop_after;
  }
  std::vector<int> indices, sequences;
  std::vector<std::vector<int>> confirmed;
  std::vector<std::pair<int, std::string>> failures;
  std::vector<Eigen::Isometry3f> poses;
  std::vector<Clock::time_point> added_at;
  int had_truth = 0, had_navigation = 0, finished = 0, finished_frames = -1;
  int fail_at = -1, stop_after = -1;
};

std::unique_ptr<PeopleTracking> Tracking() {
  TrackingConfig cfg;
  std::string error;
  auto t = PeopleTracking::Create(cfg, &error);
  EXPECT_TRUE(t) << error;
  return t;
}

TEST(RunTracking, EveryFrameReachesEverySinkOnceAndFinishOnce) {
  ScriptedSource source("normal", 20);
  auto tracking = Tracking();
  RecordingSink a, b;
  const RunSummary s = RunTracking(source, *tracking, nullptr, {&a, &b});
  EXPECT_EQ(s.frames, 20);
  EXPECT_EQ(s.failed, 0);
  EXPECT_FALSE(s.stopped || s.sink_stopped || s.live);
  EXPECT_TRUE(s.stalled.empty());
  for (const RecordingSink* r : {&a, &b}) {
    ASSERT_EQ(r->indices.size(), 20u);
    for (int k = 0; k < 20; ++k) EXPECT_EQ(r->indices[std::size_t(k)], k);
    EXPECT_EQ(r->had_truth, 20);  // the simulator's ground truth travels with each frame
    EXPECT_EQ(r->had_navigation, 0);
    EXPECT_EQ(r->finished, 1);
    EXPECT_EQ(r->finished_frames, 20);
  }
  EXPECT_TRUE(source.drives.empty());  // no navigator, nothing driven
}

// The same frames through the loop and through PeopleTracking by hand: the same tracks.
TEST(RunTracking, GivesTheTracksOfProcessingFrameByFrame) {
  ScriptedSource source("crowd", 40);
  auto tracking = Tracking();
  RecordingSink sink;
  RunTracking(source, *tracking, nullptr, {&sink});
  ASSERT_EQ(sink.confirmed.size(), 40u);

  SimOptions o;
  o.frames = 40;
  std::string error;
  auto sim = Simulator::Create("crowd", o, &error);
  auto by_hand = Tracking();
  Frame frame;
  std::vector<GroundTruth> truth;
  int confirmed_total = 0;
  for (int k = 0; sim->Next(&frame, &truth); ++k) {
    std::vector<int> ids;
    for (const auto& t : by_hand->Process(frame).tracks.tracks)
      if (t.state == TrackState::kConfirmed || t.state == TrackState::kOccluded)
        ids.push_back(t.id);
    EXPECT_EQ(sink.confirmed[std::size_t(k)], ids) << "frame " << k;
    confirmed_total += int(ids.size());
  }
  EXPECT_GT(confirmed_total, 40);  // people were tracked at all
}

TEST(RunTracking, ASourceErrorIsCountedRecordedAndTheRunGoesOn) {
  ScriptedSource source("normal", 10, {{3, FrameSource::Status::kError}});
  auto tracking = Tracking();
  RecordingSink sink;
  std::vector<std::string> log;
  RunOptions o;
  o.log = [&](const std::string& line) { log.push_back(line); };
  const RunSummary s = RunTracking(source, *tracking, nullptr, {&sink}, o);
  EXPECT_EQ(s.frames, 11);  // 10 delivered + 1 that failed
  EXPECT_EQ(s.failed, 1);
  EXPECT_EQ(sink.indices.size(), 10u);
  ASSERT_EQ(sink.failures.size(), 1u);
  EXPECT_EQ(sink.failures[0].first, 3);
  EXPECT_EQ(sink.failures[0].second, "scripted failure at call 3");
  ASSERT_EQ(s.first_errors.size(), 1u);
  EXPECT_EQ(s.first_errors[0], "scripted failure at call 3");
  ASSERT_EQ(log.size(), 1u);
  EXPECT_EQ(log[0], "error: scripted failure at call 3");
}

TEST(RunTracking, AStallEndsTheRunAndFinishStillWrites) {
  ScriptedSource source("normal", 10, {{4, FrameSource::Status::kStalled}});
  auto tracking = Tracking();
  RecordingSink sink;
  const RunSummary s = RunTracking(source, *tracking, nullptr, {&sink});
  EXPECT_EQ(s.stalled, "scripted failure at call 4");
  EXPECT_EQ(s.frames, 4);
  EXPECT_EQ(sink.indices.size(), 4u);
  ASSERT_EQ(sink.failures.size(), 1u);
  EXPECT_EQ(sink.failures[0].first, 4);
  EXPECT_EQ(sink.finished, 1);
}

TEST(RunTracking, StopsWhenAskedAndWhenASinkAsks) {
  ScriptedSource source("normal", 30);
  auto tracking = Tracking();
  RecordingSink sink;
  RunOptions o;
  o.stop_requested = [&] { return sink.indices.size() >= 5; };
  const RunSummary s = RunTracking(source, *tracking, nullptr, {&sink}, o);
  EXPECT_TRUE(s.stopped);
  EXPECT_FALSE(s.sink_stopped);
  EXPECT_EQ(s.frames, 5);
  EXPECT_EQ(sink.finished, 1);

  ScriptedSource source2("normal", 30);
  RecordingSink closing;
  closing.stop_after = 7;
  const RunSummary s2 = RunTracking(source2, *Tracking(), nullptr, {&closing});
  EXPECT_TRUE(s2.sink_stopped);
  EXPECT_EQ(s2.frames, 7);
}

// A result that cannot be written (a full disk) ends the run after the frame in hand: the rest
// could not be kept either. It is a write error, not a failed frame; every sink still finishes.
TEST(RunTracking, ASinkThatCannotWriteEndsTheRunAfterTheFrameInHand) {
  ScriptedSource source("normal", 6);
  auto tracking = Tracking();
  RecordingSink failing, other;
  failing.fail_at = 2;
  std::vector<std::string> log;
  RunOptions o;
  o.log = [&](const std::string& line) { log.push_back(line); };
  const RunSummary s = RunTracking(source, *tracking, nullptr, {&failing, &other}, o);
  EXPECT_EQ(s.failed, 0);
  EXPECT_EQ(s.frames, 3);
  ASSERT_EQ(s.write_errors.size(), 1u);
  EXPECT_EQ(s.write_errors[0], "recording sink failed on purpose");
  EXPECT_EQ(other.indices.size(), 3u);
  EXPECT_EQ(failing.indices.size(), 3u);
  EXPECT_EQ(other.finished, 1);
  EXPECT_EQ(failing.finished, 1);
  ASSERT_EQ(log.size(), 1u);
  EXPECT_EQ(log[0], "recording sink failed on purpose");
}

TEST(RunTracking, TheNavigatorsCommandsAreDrivenOnlyWhenAsked) {
  for (const bool drive : {true, false}) {
    ScriptedSource source("follow", 12);
    auto tracking = Tracking();
    std::string error;
    auto navigator = Navigator::Create(NavigationConfig{}, &error);
    ASSERT_TRUE(navigator) << error;
    RecordingSink sink;
    RunOptions o;
    o.drive = drive;
    RunTracking(source, *tracking, navigator.get(), {&sink}, o);
    EXPECT_EQ(sink.had_navigation, 12);
    EXPECT_EQ(source.drives.size(), drive ? 12u : 0u);
  }
}

TEST(RunTracking, PosesReplaceTheFramesOwn) {
  ScriptedSource source("normal", 5);
  auto tracking = Tracking();
  RecordingSink sink;
  RunOptions o;
  for (int k = 0; k < 5; ++k)
    o.poses.push_back({k / 30.0, Eigen::Isometry3f(Eigen::Translation3f(float(k), 0, 1.2f))});
  RunTracking(source, *tracking, nullptr, {&sink}, o);
  ASSERT_EQ(sink.poses.size(), 5u);
  for (int k = 0; k < 5; ++k)
    EXPECT_FLOAT_EQ(sink.poses[std::size_t(k)].translation().x(), float(k));
}

// --realtime: no frame is processed before its stamp's offset from the first (a lower bound
// only: a loaded machine may run later, never earlier).
TEST(RunTracking, RealtimeWaitsForEachFramesStamp) {
  SimOptions so;
  so.frames = 4;
  std::string error;
  SimulatorSource sim(Simulator::Create("normal", so, &error));
  class Slowed final : public FrameSource {  // stamps 0, 0.2, 0.4, 0.6 s
   public:
    explicit Slowed(FrameSource& s) : s_(s) {}
    Status Next(Frame* f, std::string* e) override {
      const Status st = s_.Next(f, e);
      f->stamp_s = 0.2 * f->index;
      return st;
    }
    std::optional<std::size_t> size() const override { return s_.size(); }
    std::string NextName() const override { return s_.NextName(); }

   private:
    FrameSource& s_;
  } source(sim);
  auto tracking = Tracking();
  RecordingSink sink;
  RunOptions o;
  o.realtime = true;
  const auto start = Clock::now();
  RunTracking(source, *tracking, nullptr, {&sink}, o);
  ASSERT_EQ(sink.added_at.size(), 4u);
  for (int k = 0; k < 4; ++k)
    EXPECT_GE(std::chrono::duration<double>(sink.added_at[std::size_t(k)] - start).count(),
              0.2 * k - 1e-3);
}

// A person beyond the depth the detector keeps cannot be seen there: the tracker must not think
// them hidden (an occluded track coasts on and can take someone else), but out of view.
TEST(PeopleTracking, APersonBeyondTheDepthRangeIsOutOfViewNotHidden) {
  Eigen::Isometry3f T_world_camera = Eigen::Isometry3f::Identity();
  T_world_camera.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // optical z along the world's x
  T_world_camera.translation() = Eigen::Vector3f(0.0f, 0.0f, 1.0f);
  const Eigen::Isometry3f T_camera_world = T_world_camera.inverse();
  const CameraIntrinsics K;
  TrackingConfig c;
  ASSERT_EQ(c.detection.voxel.max_depth_m, 5.0f);
  EXPECT_TRUE(TorsoInView(c, K, T_camera_world, {4.9f, 0.0f}));
  EXPECT_TRUE(TorsoInView(c, K, T_camera_world, {0.5f, 0.0f}));
  EXPECT_FALSE(TorsoInView(c, K, T_camera_world, {5.1f, 0.0f})) << "beyond the 5 m crop";
  EXPECT_FALSE(TorsoInView(c, K, T_camera_world, {3.0f, 3.0f})) << "outside the image";
  EXPECT_FALSE(TorsoInView(c, K, T_camera_world, {-2.0f, 0.0f})) << "behind the camera";
  c.detection.voxel.min_depth_m = 1.0f;
  EXPECT_FALSE(TorsoInView(c, K, T_camera_world, {0.5f, 0.0f})) << "nearer than the crop";
  c.detection.voxel.max_depth_m = std::numeric_limits<float>::infinity();
  EXPECT_TRUE(TorsoInView(c, K, T_camera_world, {9.0f, 0.0f}));
}

TEST(CheckPoses, RefusesTooFewAndUnorderedPoses) {
  std::vector<std::pair<double, Eigen::Isometry3f>> p = {{0.0, Eigen::Isometry3f::Identity()},
                                                         {0.1, Eigen::Isometry3f::Identity()}};
  std::string error;
  EXPECT_TRUE(CheckPoses(p, 2, "p.txt", &error)) << error;
  EXPECT_FALSE(CheckPoses(p, 3, "p.txt", &error));
  EXPECT_EQ(error, "p.txt has 2 poses, the input has 3 frames");
  p[1].first = 0.0;
  EXPECT_FALSE(CheckPoses(p, std::nullopt, "p.txt", &error));
  EXPECT_EQ(error, "p.txt: timestamps are not increasing at entry 2");
}

// The output directory: what the sinks write is what `pptrack eval` reads back.
TEST(TrackOutputs, WritesTheFilesThatEvalReadsBack) {
  const fs::path dir = fs::path(testing::TempDir()) / "run_test_outputs";
  fs::remove_all(dir);
  TrackOutputOptions o;
  o.dir = dir.string();
  o.config_yaml = "seed: 1\n";
  o.snapshots = 2;
  std::string error;
  auto outputs = TrackOutputs::Open(o, nullptr, &error);
  ASSERT_TRUE(outputs) << error;
  ScriptedSource source("normal", 30, {{10, FrameSource::Status::kError}});
  auto tracking = Tracking();
  RecordingSink sink;
  std::vector<RunSink*> sinks = outputs->sinks();
  sinks.push_back(&sink);
  RunTracking(source, *tracking, nullptr, sinks);
  EXPECT_EQ(outputs->Written(),
            "config.yaml, tracks.jsonl, tracks_mot.csv, similarity.png, frames/, gt.csv");
  std::vector<MotObject> hyp, gt;
  ASSERT_TRUE(ReadTracksCsv((dir / "tracks_mot.csv").string(), &hyp, &error)) << error;
  ASSERT_TRUE(ReadGroundTruthCsv((dir / "gt.csv").string(), 0.0f, &gt, &error)) << error;
  std::size_t rows = 0;
  for (const auto& ids : sink.confirmed) rows += ids.size();
  EXPECT_EQ(hyp.size(), rows);
  EXPECT_GT(rows, 0u);
  EXPECT_EQ(gt.size() > 0, true);
  std::ifstream jsonl(dir / "tracks.jsonl");
  int lines = 0, errors = 0;
  for (std::string line; std::getline(jsonl, line); ++lines)
    errors += line.find("\"error\":\"scripted failure at call 10\"") != std::string::npos;
  EXPECT_EQ(lines, 31);  // 30 frames and the failure's record
  EXPECT_EQ(errors, 1);
  int snapshots = 0;
  for (const auto& e : fs::directory_iterator(dir / "frames")) snapshots += e.is_regular_file();
  EXPECT_GE(snapshots, 1);
  EXPECT_LE(snapshots, 2);
  EXPECT_TRUE(fs::exists(dir / "similarity.png"));
}

TEST(TrackOutputs, RefusesADirectoryItCannotWriteAndBadSettings) {
  const fs::path file = fs::path(testing::TempDir()) / "run_test_a_file";
  std::ofstream(file) << "x";
  TrackOutputOptions o;
  o.dir = (file / "sub").string();
  std::string error;
  EXPECT_FALSE(TrackOutputs::Open(o, nullptr, &error));
  EXPECT_EQ(error, o.dir + ": cannot create the folder (" + file.string() + " is a file)");
  o.dir = (fs::path(testing::TempDir()) / "run_test_ok").string();
  o.snapshots = -1;
  EXPECT_FALSE(TrackOutputs::Open(o, nullptr, &error));
  EXPECT_EQ(error, "--snapshots must be >= 0");
  o.snapshots = 0;
  o.navigation = true;  // the map files need a navigator
  EXPECT_FALSE(TrackOutputs::Open(o, nullptr, &error));
}

}  // namespace
}  // namespace pptrack

namespace pptrack {
namespace {

/// Frames 0..n-1 of a 4 × 4 grey image whose pixels hold the index; frame `bad` cannot be read.
class CountingImages final : public ImageSource {
 public:
  CountingImages(std::size_t n, std::size_t bad = SIZE_MAX) : n_(n), bad_(bad) {}
  std::size_t size() const override { return n_; }
  bool Read(std::size_t i, ImageFrame* f, std::string* error) override {
    if (i == bad_) {
      *error = "frame " + std::to_string(i) + " is unreadable";
      return false;
    }
    f->stamp = double(i);
    f->image = cv::Mat(4, 4, CV_8UC1, cv::Scalar(double(i)));
    return true;
  }

 private:
  std::size_t n_, bad_;
};

/// One detection per frame whose x is the frame's pixel value; refuses frame `refuse`.
class EchoPlugin final : public ImagePlugin {
 public:
  explicit EchoPlugin(int refuse = -1) : refuse_(refuse) {}
  std::string name() const override { return "echo"; }

 protected:
  bool DoProcess(const ImageFrame& f, ImageResult* r, std::string* error) override {
    const int v = f.image.at<std::uint8_t>(0, 0);
    if (v == refuse_) {
      *error = "refused";
      return false;
    }
    ImageDetection d;
    d.box.x = float(v);
    r->detections.push_back(d);
    return true;
  }

 private:
  int refuse_;
};

TEST(RunImageBranch, EveryFrameInOrderThroughThePluginIntoEverySink) {
  CountingImages source(6);
  EchoPlugin plugin;
  ImageResults a, b;
  const ImageRunSummary s = RunImageBranch(source, plugin, {&a, &b});
  EXPECT_TRUE(s.ok());
  EXPECT_EQ(s.frames, 6u);
  for (const ImageResults* r : {&a, &b}) {
    ASSERT_EQ(r->results.size(), 6u);
    for (std::size_t i = 0; i < 6; ++i) {
      EXPECT_DOUBLE_EQ(r->results[i].stamp, double(i));
      ASSERT_EQ(r->results[i].detections.size(), 1u);
      EXPECT_FLOAT_EQ(r->results[i].detections[0].box.x, float(i));
    }
  }
  ImageResults first;
  CountingImages again(6);
  EXPECT_EQ(RunImageBranch(again, plugin, {&first}, 4).frames, 4u);  // max_frames
  EXPECT_EQ(first.results.size(), 4u);
}

TEST(RunImageBranch, AFailureEndsTheRunSayingWhereAndWhy) {
  CountingImages unreadable(6, 3);
  EchoPlugin plugin;
  ImageResults kept;
  ImageRunSummary s = RunImageBranch(unreadable, plugin, {&kept});
  EXPECT_EQ(s.failure, ImageRunSummary::Failure::kRead);
  EXPECT_EQ(s.failed_at, 3u);
  EXPECT_EQ(s.error, "frame 3 is unreadable");
  EXPECT_EQ(kept.results.size(), 3u);  // the frames before it

  CountingImages source(6);
  EchoPlugin refusing(2);
  ImageResults kept2;
  s = RunImageBranch(source, refusing, {&kept2});
  EXPECT_EQ(s.failure, ImageRunSummary::Failure::kPlugin);
  EXPECT_EQ(s.failed_at, 2u);
  EXPECT_EQ(s.error, "refused");
  EXPECT_EQ(kept2.results.size(), 2u);
}

}  // namespace
}  // namespace pptrack
