// Detection and tracking together, on real frames.
#include "pipeline/people_tracking.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "pipeline/io/pcd_source.hpp"
#include "test_util.hpp"

namespace pptrack {
namespace {

namespace fs = std::filesystem;

struct Tally {
  int low_confidence_frames = 0;  // frames in which some candidate HOG rejected reached the tracker
  int confirmed_max = 0;          // the most confirmed tracks in one frame
  float farthest_from_her_m = 0;  // of any confirmed track, from her detection's position
};

// uc3m's frames 9-11: a static camera, the woman standing at 2 m, and two candidates of a person's
// size at 4.3 m (the back wall's furniture) that HOG rejects. Played in turn at 30 Hz for 3 s, as
// a static camera would see them: the candidates jitter by up to 0.15 m between the real frames.
Tally PlayStaticRoom(const std::string& dir, const TrackerConfig& tracker) {
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".pcd") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  EXPECT_EQ(files.size(), 22u);
  std::vector<Frame> frames(3);
  for (int i = 0; i < 3; ++i) {
    std::string error;
    EXPECT_TRUE(LoadPcdFrame(files.at(9 + i), CameraIntrinsics{}, &frames[i], &error)) << error;
  }
  TrackingConfig cfg;
  cfg.tracker = tracker;
  std::string error;
  auto tracking = PeopleTracking::Create(cfg, &error);
  EXPECT_TRUE(tracking) << error;
  Tally tally;
  if (!tracking) return tally;
  for (int k = 0; k < 90; ++k) {
    Frame& f = frames[k % 3];
    f.stamp_s = k / 30.0;
    const TrackingResult r = tracking->Process(f);
    EXPECT_TRUE(r.detection.ok) << r.detection.error;
    EXPECT_EQ(r.detection.people.size(), 1u) << "frame " << k;
    tally.low_confidence_frames += std::any_of(r.inputs.begin(), r.inputs.end(),
                                               [](const auto& d) { return d.low_confidence; });
    int confirmed = 0;
    for (const auto& t : r.tracks.tracks) {
      if (t.state != TrackState::kConfirmed || r.inputs.empty()) continue;
      ++confirmed;
      tally.farthest_from_her_m =
          std::max(tally.farthest_from_her_m,
                   (t.x.head<2>() - r.inputs[0].position).norm());  // people first
    }
    tally.confirmed_max = std::max(tally.confirmed_max, confirmed);
  }
  return tally;
}

TEST(PeopleTracking, RealStaticCluttersHogRejectsNeverBecomePeople) {
  PPTRACK_REQUIRE_DATA(dir, "rgbd/uc3m-breast");
  const Tally t = PlayStaticRoom(dir, TrackerConfig{});
  EXPECT_EQ(t.low_confidence_frames, 90) << "the clutter reaches the tracker in every frame";
  EXPECT_EQ(t.confirmed_max, 1) << "her, and nothing else";
  EXPECT_LT(t.farthest_from_her_m, 0.3f);
  // Persistence alone would make the clutter people: what the travel of 0.25 m keeps out.
  TrackerConfig no_travel;
  no_travel.weak_birth_travel_m = 0.0f;
  EXPECT_GE(PlayStaticRoom(dir, no_travel).confirmed_max, 2);
}

}  // namespace
}  // namespace pptrack
