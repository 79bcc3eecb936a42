// The measurements and recordings behind `pptrack bench`, `pptrack simulate` and `track --map
// --threads` as library calls, without spawning the command line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "mapping/navigation.hpp"
#include "pipeline/bench/clustering_measure.hpp"
#include "pipeline/bench/follow_trial.hpp"
#include "pipeline/bench/thermal_eval.hpp"
#include "pipeline/io/image_sequence.hpp"
#include "pipeline/open_source.hpp"
#include "pipeline/people_detector.hpp"
#include "pipeline/report/recording.hpp"
#include "pipeline/run.hpp"
#include "pipeline/settings.hpp"
#include "pipeline/sim/scenario.hpp"
#include "pipeline/sim/simulator.hpp"
#include "tests/test_util.hpp"

namespace pptrack {
namespace {

namespace fs = std::filesystem;

fs::path TempDir(const std::string& name) {
  const char* tmp = std::getenv("TEST_TMPDIR");
  const fs::path dir = fs::path(tmp ? tmp : "/tmp") / ("bench_test_" + name);
  fs::remove_all(dir);
  return dir;
}

std::string Text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Recording, ASimulatedRunIsWrittenAsFramesPosesGroundTruthAndSceneThatReadBack) {
  SimOptions o;
  o.seed = 3;
  o.frames = 4;
  std::string error;
  auto sim = Simulator::Create("occlusion", o, &error);
  ASSERT_TRUE(sim) << error;
  SimulatorSource source(std::move(sim));
  const fs::path dir = TempDir("recording");
  const RecordingSummary r =
      WriteRecording(source, dir.string(), ScenarioJson(source.simulator().scenario()));
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.frames, 4);
  for (const char* f :
       {"frame_000000.pcd", "frame_000003.pcd", "poses.txt", "gt.csv", "scene.json"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  EXPECT_FALSE(fs::exists(dir / "frame_000004.pcd"));
  const std::string gt = Text(dir / "gt.csv");
  EXPECT_EQ(gt.rfind("frame,t,id,x,y,height,visible,u,v,w,h", 0), 0u);
  EXPECT_EQ(std::count(gt.begin(), gt.end(), '\n'), 1 + 4 * 3) << "header + 4 frames x 3 people";
  // The frames are ordinary PCD files: a detection run reads all four.
  auto pcd = OpenSource(dir.string(), CameraIntrinsics{}, 30.0, &error);
  ASSERT_TRUE(pcd) << error;
  PipelineConfig config;
  config.use_hog = false;
  auto detector = PeopleDetector::Create(config, &error);
  ASSERT_TRUE(detector) << error;
  const DetectionRunSummary d = RunDetection(*pcd, *detector, {}, [](const std::string&) {});
  EXPECT_EQ(d.frames, 4);
  EXPECT_EQ(d.failed, 0);
  // A directory that cannot be made is refused before anything is read.
  const RecordingSummary bad = WriteRecording(source, "/proc/pptrack/x", "");
  EXPECT_FALSE(bad.opened);
  EXPECT_NE(bad.error.find("/proc/pptrack/x: cannot create the folder"), std::string::npos)
      << bad.error;
}

TEST(ClusteringMeasure, PclsAppAndPptrackFindTheSamePeopleOnTheRecordingAndTheSimulatedOne) {
  PPTRACK_REQUIRE_DATA(five, "pcl/five_people.pcd");
  PPTRACK_REQUIRE_DATA(svm, "pcl/trainedLinearSVMForPeopleDetectionWithHOG.yaml");
  ClusteringInputSpec spec;
  spec.paths = {five};
  spec.crowds = {1};
  spec.sizes = {"320x240"};
  std::vector<ClusteringInput> inputs;
  std::string error;
  ASSERT_TRUE(LoadClusteringInputs(spec, &inputs, &error)) << error;
  ASSERT_EQ(inputs.size(), 2u);
  ClusteringMeasureOptions options;
  options.repeats = 1;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    Settings s;
    s.tracking.detection.hog.svm_path = svm;
    s.tracking.detection.intrinsics = inputs[i].frame.intrinsics;
    TrackingConfig t;
    ASSERT_TRUE(s.Resolve(&t, &error)) << error;
    auto reference = PclReferenceDetector::Create(
        ReferenceConfigFor(t.detection, inputs[i].frame.intrinsics, svm), &error);
    ASSERT_TRUE(reference) << error;
    ClusteringRow row;
    ASSERT_TRUE(MeasureClustering(inputs[i], t.detection, "default", reference.get(), options, &row,
                                  &error))
        << error;
    if (i == 0) {  // PCL's test cloud: five people for both, the same five
      EXPECT_EQ(row.ours, 5);
      EXPECT_EQ(row.pcl, 5);
      EXPECT_EQ(row.both, 5);
      EXPECT_EQ(row.truth, -1);
    } else {  // the lone simulated person, found by both where the ground truth has it
      EXPECT_EQ(row.points_in, 320u * 240u);
      EXPECT_EQ(row.ours, 1);
      EXPECT_EQ(row.both, 1);
      EXPECT_DOUBLE_EQ(row.ours_precision, 1.0);
      EXPECT_DOUBLE_EQ(row.ours_recall, 1.0);
      EXPECT_DOUBLE_EQ(row.pcl_recall, 1.0);
    }
    EXPECT_NE(ClusteringCsvRow(row).find(row.input), std::string::npos);
  }
  spec.paths = {"/nonexistent/cloud.pcd"};
  EXPECT_FALSE(LoadClusteringInputs(spec, &inputs, &error));
}

/// The navigator's command and the confirmed tracks of each frame.
class StepLog final : public RunSink {
 public:
  bool Add(const RunFrame& f, std::string*) override {
    std::ostringstream line;
    line << f.navigation->command.v << ' ' << f.navigation->command.w << ' '
         << f.navigation->map_updated;
    for (const auto& t : f.result->tracks.tracks) line << ' ' << t.id << ':' << t.x.head<2>().x();
    lines.push_back(line.str());
    return true;
  }
  std::vector<std::string> lines;
};

std::vector<std::string> FollowRun(const NavigationConfig& nav) {
  SimOptions o;
  o.frames = 40;
  std::string error;
  SimulatorSource source(Simulator::Create("follow", o, &error));
  auto tracking = PeopleTracking::Create(TrackingConfig{}, &error);
  auto navigator = Navigator::Create(nav, &error);
  StepLog log;
  RunTracking(source, *tracking, navigator.get(), {&log});
  return log.lines;
}

TEST(RunTracking, TheMapOnItsOwnThreadGivesTheSameRunAsOneCore) {
  NavigationConfig one, two, once;
  two.threads = 2;
  once.map_spread = false;
  const auto a = FollowRun(one), b = FollowRun(two), c = FollowRun(once);
  ASSERT_EQ(a.size(), 40u);
  EXPECT_EQ(a, b);
  auto updated = [](const std::vector<std::string>& lines) {
    return std::count_if(lines.begin(), lines.end(), [](const std::string& l) {
      std::istringstream in(l);
      double v, w;
      int u = 0;
      in >> v >> w >> u;
      return u == 1;
    });
  };
  EXPECT_EQ(updated(a), 40) << "spread: every frame takes a part";
  EXPECT_EQ(updated(c), 8) << "at once: every 5th frame is a map frame";
}

TEST(ThermalTrackers, EveryTrackerRunsOnEveryConditionWithAFiniteError) {
  for (ThermalCondition c : {ThermalCondition::kS1, ThermalCondition::kS2, ThermalCondition::kS3}) {
    std::string name;
    const auto rows = CompareThermalTrackers(c, 1, 12, 1, &name);
    ASSERT_EQ(rows.size(), 10u) << name;
    EXPECT_EQ(rows[0].name, "pptrack mean shift, multi-feature");
    EXPECT_EQ(rows[3].name, "pptrack thesis mean shift, single-feature");
    EXPECT_EQ(rows[5].name, "cv::meanShift, single-feature");
    EXPECT_EQ(rows[6].name, "cv::CamShift, multi-feature");
    EXPECT_EQ(rows[8].name, "OpenCV CSRT");
    EXPECT_EQ(rows[9].name, "OpenCV KCF");
    for (const auto& r : rows) {
      EXPECT_TRUE(std::isfinite(r.mae_px)) << r.name;
      EXPECT_GE(r.far_frames, 0);
      EXPECT_GE(r.success, 0);
      EXPECT_LE(r.success, 1);
    }
  }
}

// OpenCV's CSRT and KCF really run: at the synthetic walker's usual pace (120 frames a
// sequence; 12 cross the scene too fast for KCF's search window) they hold it in every frame
// (measured 1.000 for both on S1-S3, `bench thermal --seeds 1`).
TEST(ThermalTrackers, CorrelationFiltersHoldTheSyntheticWalker) {
  std::string name;
  const auto rows = CompareThermalTrackers(ThermalCondition::kS1, 1, 120, 1, &name);
  ASSERT_EQ(rows.size(), 10u);
  for (std::size_t c : {8u, 9u}) {
    EXPECT_GE(rows[c].success, 0.9) << rows[c].name;
    EXPECT_LT(rows[c].mae_px, 10) << rows[c].name;
  }
}

// issue 24's goal on the real VOT-TIR birds, the trackers as `bench thermal` runs them: pptrack's
// multi-feature tracker ahead of the thesis's, of KCF, and within 1.5x of CSRT's error.
// Measured: 31.4 px against the thesis's 65.3, KCF 45.6, CSRT 47.3.
TEST(ThermalTrackers, OnTheRealBirdsOursIsAheadOfKcfAndWithinCsrtsReach) {
  PPTRACK_REQUIRE_DATA(gt, "thermal/vot-tir-birds/groundtruth.txt");
  std::string error;
  auto seq = ImageSequence::Open(fs::path(gt).parent_path().string(), GreyScaling{}, &error);
  ASSERT_TRUE(seq) << error;
  std::vector<ThermalTrackerFigures> rows;
  ASSERT_TRUE(CompareThermalTrackers(*seq, 1, &rows, &error)) << error;
  ASSERT_EQ(rows.size(), 10u);
  for (const auto& r : rows)
    std::printf("%-42s MAE %6.1f px, success %.3f\n", r.name.c_str(), r.mae_px, r.success);
  const ThermalTrackerFigures &ours = rows[0], &thesis = rows[2], &csrt = rows[8], &kcf = rows[9];
  ASSERT_EQ(thesis.name, "pptrack thesis mean shift, multi-feature");
  EXPECT_LT(ours.mae_px, thesis.mae_px);
  EXPECT_LT(ours.mae_px, kcf.mae_px);
  EXPECT_LT(ours.mae_px, 1.5 * csrt.mae_px);
  EXPECT_GT(ours.success, thesis.success);
}

// bench follow's verdict on a trial, on hand-made trials at and past each bound.
TEST(FollowTrialVerdict,
     FollowNeedsTheTargetInViewNoContactAndTheDistanceLossNeedsEveryReacquisition) {
  NavigationConfig nav;
  nav.control.follow_distance_m = 0.8f;
  FollowTrial good;
  good.in_view = 0.95, good.median_distance = 0.95, good.collisions = 0;
  EXPECT_TRUE(FollowTrialSucceeded("follow", good, nav));
  FollowTrial t = good;
  t.in_view = 0.94;
  EXPECT_FALSE(FollowTrialSucceeded("follow", t, nav)) << "in view under 95 %";
  t = good, t.collisions = 1;
  EXPECT_FALSE(FollowTrialSucceeded("follow", t, nav)) << "a contact";
  t = good, t.median_distance = 1.05;
  EXPECT_FALSE(FollowTrialSucceeded("follow", t, nav)) << "0.25 m from the follow distance";
  t = good, t.error = "could not run";
  EXPECT_FALSE(FollowTrialSucceeded("follow", t, nav));
  FollowTrial loss;
  loss.losses = 2, loss.reacquired = 2;
  EXPECT_TRUE(FollowTrialSucceeded("loss", loss, nav));
  loss.reacquired = 1;
  EXPECT_FALSE(FollowTrialSucceeded("loss", loss, nav)) << "one loss not re-acquired";
  loss.losses = 0, loss.reacquired = 0;
  EXPECT_FALSE(FollowTrialSucceeded("loss", loss, nav)) << "never lost: nothing shown";
}

}  // namespace
}  // namespace pptrack
