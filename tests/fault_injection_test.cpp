// Fault injection (issue 10): the simulator's `normal` run, one fault injected into its frames,
// through detection and tracking as `pptrack track` runs them. Each fault must leave the
// target's track alive under the same id, every number finite, and the target tracked again
// once the fault is over.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <set>
#include <thread>

#include "pipeline/people_tracking.hpp"
#include "pipeline/sim/simulator.hpp"
#include "pipeline/source.hpp"

namespace pptrack {
namespace {

constexpr int kFrames = 150;  // 5 s of `normal`; the faults start at frame 60
constexpr int kFaultFrom = 60;

/// Changes frame k (or drops it: false).
using Fault = std::function<bool(int k, Frame* frame)>;

struct Outcome {
  std::set<int> target_ids;  // ids the tracker called the target
  int processed = 0, failed = 0;
  std::vector<std::string> errors;
  bool finite = true;
  // Frames from `check_from` on in which the target is well visible, and those of them in which
  // a confirmed (or occluded) target track stood within 0.5 m of it.
  int visible = 0, kept = 0;
  std::vector<DetectionResult> detections;  // per processed frame (people and ground only)
  std::vector<int> frame_of;                // simulator frame of each processed one
};

Outcome RunWithFault(const Fault& fault, int check_from) {
  std::string error;
  auto sim = Simulator::Create("normal", SimOptions{}, &error);
  EXPECT_TRUE(sim) << error;
  TrackingConfig cfg;
  auto tracking = PeopleTracking::Create(cfg, &error);
  EXPECT_TRUE(tracking) << error;
  Outcome o;
  if (!sim || !tracking) return o;
  Frame f;
  std::vector<GroundTruth> gt;
  for (int k = 0; k < kFrames && sim->Next(&f, &gt); ++k) {
    if (!fault(k, &f)) continue;
    const TrackingResult r = tracking->Process(f);
    ++o.processed;
    o.frame_of.push_back(k);
    DetectionResult d;
    d.ok = r.detection.ok;
    d.ground = r.detection.ground;
    d.ground_refit = r.detection.ground_refit;
    o.detections.push_back(d);
    if (!r.detection.ok) {
      ++o.failed;
      o.errors.push_back(r.detection.error);
    }
    const TrackReport* target = nullptr;
    for (const TrackReport& t : r.tracks.tracks) {
      o.finite = o.finite && t.x.allFinite() && t.covariance.allFinite();
      if (t.is_target) {
        o.target_ids.insert(t.id);
        target = &t;
      }
    }
    if (k < check_from || gt.empty() || gt[0].visible_fraction < 0.5f) continue;
    ++o.visible;
    if (target &&
        (target->state == TrackState::kConfirmed || target->state == TrackState::kOccluded) &&
        (target->x.head<2>() - gt[0].position).norm() < 0.5f)
      ++o.kept;
  }
  return o;
}

void ExpectTargetKept(const Outcome& o, double min_kept) {
  EXPECT_TRUE(o.finite) << "a track holds a NaN or infinite number";
  EXPECT_EQ(o.target_ids.size(), 1u) << "the target changed identity";
  ASSERT_GT(o.visible, 20);
  EXPECT_GE(o.kept, min_kept * o.visible) << o.kept << " of " << o.visible;
}

/// The same frame at half the resolution: every second pixel of every second row.
void HalveResolution(Frame* f) {
  const Cloud& in = *f->cloud;
  auto out = pcl::make_shared<Cloud>();
  out->width = in.width / 2;
  out->height = in.height / 2;
  out->is_dense = false;
  out->resize(std::size_t(out->width) * out->height);
  for (std::uint32_t v = 0; v < out->height; ++v)
    for (std::uint32_t u = 0; u < out->width; ++u) (*out)(u, v) = in(2 * u, 2 * v);
  CameraIntrinsics& K = f->intrinsics;
  K.fx /= 2;
  K.fy /= 2;
  K.cx = (K.cx + 0.5f) / 2 - 0.5f;
  K.cy = (K.cy + 0.5f) / 2 - 0.5f;
  K.width = int(out->width);
  K.height = int(out->height);
  f->cloud = out;
  f->image = ImageFromCloud(*out, K);
}

TEST(FaultInjection, Baseline) {
  const Outcome o = RunWithFault([](int, Frame*) { return true; }, kFaultFrom);
  EXPECT_EQ(o.failed, 0);
  ExpectTargetKept(o, 0.95);
}

TEST(FaultInjection, FramesMissingFromTheSequence) {
  // A second of frames never arrives: the tracks predict over the gap (dt = 1 s).
  const Outcome o = RunWithFault(
      [](int k, Frame*) { return k < kFaultFrom || k >= kFaultFrom + 30; }, kFaultFrom + 30);
  EXPECT_EQ(o.processed, kFrames - 30);
  ExpectTargetKept(o, 0.9);
}

TEST(FaultInjection, TimestampsThatRepeatOrGoBackwards) {
  double last = 0;
  const Outcome o = RunWithFault(
      [&](int k, Frame* f) {
        if (k >= kFaultFrom && k < kFaultFrom + 10) f->stamp_s = last;  // the same stamp 10 times
        if (k >= 90 && k < 100) f->stamp_s -= 1.0;                      // a second back in time
        if (k < kFaultFrom) last = f->stamp_s;
        return true;
      },
      kFaultFrom);
  EXPECT_EQ(o.failed, 0);
  ExpectTargetKept(o, 0.9);
}

TEST(FaultInjection, ABurstOfAllNanFrames) {
  const Outcome o = RunWithFault(
      [](int k, Frame* f) {
        if (k >= kFaultFrom && k < kFaultFrom + 15)  // half a second of a blinded sensor
          for (auto& p : *f->cloud) p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
        return true;
      },
      kFaultFrom + 15 + 5);
  EXPECT_EQ(o.failed, 15);  // each of them reported as a failed frame, none more
  for (const std::string& e : o.errors)
    EXPECT_NE(e.find("no finite point"), std::string::npos) << e;
  ExpectTargetKept(o, 0.85);  // re-found, under its id, within a few frames
}

TEST(FaultInjection, ACloudWhoseSizeChangesMidStream) {
  // 640 × 480 → 320 × 240 for 40 frames → 640 × 480 again (a driver switching modes).
  const Outcome o = RunWithFault(
      [](int k, Frame* f) {
        if (k >= kFaultFrom && k < kFaultFrom + 40) HalveResolution(f);
        return true;
      },
      kFaultFrom);
  EXPECT_EQ(o.failed, 0);
  ExpectTargetKept(o, 0.85);
}

TEST(FaultInjection, TheGroundPlaneVanishesForThirtyFrames) {
  // Every floor point gone (a dark floor the sensor cannot see): the plane estimated before is
  // kept, then refitted again once the floor is back.
  const Outcome o = RunWithFault(
      [](int k, Frame* f) {
        if (k < kFaultFrom || k >= kFaultFrom + 30) return true;
        for (auto& p : *f->cloud) {
          const Eigen::Vector3f w = *f->T_world_camera * p.getVector3fMap();
          if (std::isfinite(w.z()) && w.z() < 0.15f)
            p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
        }
        return true;
      },
      kFaultFrom);
  EXPECT_EQ(o.failed, 0);
  ExpectTargetKept(o, 0.85);
  Eigen::Vector4f before = Eigen::Vector4f::Zero();
  int refit_during = 0, refit_after = 0, after = 0;
  for (std::size_t i = 0; i < o.detections.size(); ++i) {
    const int k = o.frame_of[i];
    const DetectionResult& d = o.detections[i];
    if (k == kFaultFrom - 1) before = d.ground.coeffs;
    if (k >= kFaultFrom && k < kFaultFrom + 30) {
      refit_during += d.ground_refit;
      EXPECT_TRUE(d.ground.coeffs.isApprox(before, 1e-4f)) << "frame " << k;
    }
    if (k >= kFaultFrom + 35) {
      ++after;
      refit_after += d.ground_refit;
    }
  }
  EXPECT_EQ(refit_during, 0);
  EXPECT_EQ(refit_after, after);
}

// A live stream (an OpenNI device, replaced here by a scripted source) that stops delivering:
// the run learns of it after the stall timeout instead of waiting for ever, and a source that
// resumes delivers again.
class ScriptedSource final : public FrameSource {
 public:
  ScriptedSource(int frames, int stall_at, double stall_s)
      : frames_(frames), stall_at_(stall_at), stall_s_(stall_s) {}
  Status Next(Frame* frame, std::string*) override {
    if (next_ >= frames_) return Status::kEnd;
    if (next_ == stall_at_) std::this_thread::sleep_for(std::chrono::duration<double>(stall_s_));
    frame->index = next_++;
    frame->stamp_s = frame->index / 30.0;
    return Status::kFrame;
  }
  std::optional<std::size_t> size() const override { return std::nullopt; }
  std::string NextName() const override { return "scripted"; }

 private:
  int frames_, stall_at_, next_ = 0;
  double stall_s_;
};

TEST(FaultInjection, AStreamThatStallsOrEnds) {
  auto source = WithStallTimeout(std::make_unique<ScriptedSource>(8, 5, 1.0), 0.2);
  Frame f;
  std::string error;
  for (int k = 0; k < 5; ++k) {
    ASSERT_EQ(source->Next(&f, &error), FrameSource::Status::kFrame);
    EXPECT_EQ(f.index, k);
  }
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(source->Next(&f, &error), FrameSource::Status::kStalled);
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GE(waited, 0.2);  // it waits its timeout (only a lower bound: no wall-clock limit)
  EXPECT_NE(error.find("no frame from scripted for 0.2 s"), std::string::npos) << error;
  // The source comes back: the frame it was reading is the next one delivered, none is lost.
  int stalls = 1;
  FrameSource::Status status;
  while ((status = source->Next(&f, &error)) == FrameSource::Status::kStalled) ++stalls;
  ASSERT_EQ(status, FrameSource::Status::kFrame);
  EXPECT_EQ(f.index, 5);
  EXPECT_GE(stalls, 3);  // 1 s of silence, seen every 0.2 s
  EXPECT_LE(stalls, 6);
  ASSERT_EQ(source->Next(&f, &error), FrameSource::Status::kFrame);
  ASSERT_EQ(source->Next(&f, &error), FrameSource::Status::kFrame);
  EXPECT_EQ(f.index, 7);
  EXPECT_EQ(source->Next(&f, &error), FrameSource::Status::kEnd);
  EXPECT_EQ(source->Next(&f, &error), FrameSource::Status::kEnd);  // and stays ended
}

}  // namespace
}  // namespace pptrack
