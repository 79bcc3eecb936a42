#include "pipeline/people_detector.hpp"

#include <gtest/gtest.h>
#include <pcl/common/io.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "pipeline/bench/pcl_reference.hpp"
#include "pipeline/io/pcd_source.hpp"
#include "pipeline/sim/sim_render.hpp"
#include "test_util.hpp"

namespace pptrack {
namespace {

const Eigen::Vector4f kPclPlane(-0.0103586f, 0.997011f, 0.0765573f, -1.26614f);

Frame LoadFivePeople(const std::string& path) {
  Frame f;
  std::string error;
  EXPECT_TRUE(LoadPcdFrame(path, CameraIntrinsics{}, &f, &error)) << error;
  return f;
}

std::unique_ptr<PeopleDetector> Make(const PipelineConfig& cfg) {
  std::string error;
  auto d = PeopleDetector::Create(cfg, &error);
  EXPECT_TRUE(d) << error;
  return d;
}

/// Middle of the person (foot + height/2 along the normal), PCL's getTCenter.
Eigen::Vector3f Middle(const PersonCandidate& p) { return 0.5f * (p.foot + p.top); }

TEST(PeopleDetector, FivePeopleWithPclSvmAndAutomaticGround) {
  PPTRACK_REQUIRE_DATA(pcd, "pcl/five_people.pcd");
  PPTRACK_REQUIRE_DATA(svm, "pcl/trainedLinearSVMForPeopleDetectionWithHOG.yaml");
  const Frame f = LoadFivePeople(pcd);
  PipelineConfig cfg;
  cfg.hog.kind = HogClassifierKind::kPcl;
  cfg.hog.svm_path = svm;
  const DetectionResult r = Make(cfg)->Detect(f);
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(r.people.size(), 5u);

  // PCL's own app on the same frame, from PCL's test plane: the same five people.
  ReferenceConfig rc;
  rc.svm_path = svm;
  std::string error;
  auto pcl_app = PclReferenceDetector::Create(rc, &error);
  ASSERT_TRUE(pcl_app) << error;
  std::vector<ReferencePerson> theirs;
  ASSERT_TRUE(pcl_app->Detect(f.cloud, kPclPlane, &theirs));
  theirs.erase(std::remove_if(theirs.begin(), theirs.end(),
                              [](const ReferencePerson& p) { return !(p.confidence > -1.5); }),
               theirs.end());
  ASSERT_EQ(theirs.size(), 5u);
  for (const auto& p : r.people) {
    const bool same = std::any_of(theirs.begin(), theirs.end(), [&](const ReferencePerson& q) {
      return (Middle(p) - q.center).norm() < 0.10f;
    });
    EXPECT_TRUE(same) << "pptrack person at " << Middle(p).transpose() << " not in PCL's result";
    EXPECT_GT(p.height_m, 1.65f);
    EXPECT_LT(p.height_m, 1.85f);
    EXPECT_GE(p.rho_hog, 0.0);
    EXPECT_LE(p.rho_hog, 1.0);
  }
  // The positions the issue measured with PCL's app (camera-frame x, z of the middle).
  const std::vector<Eigen::Vector2f> measured = {
      {0.12f, 2.88f}, {0.47f, 2.64f}, {-0.92f, 2.17f}, {-0.60f, 2.42f}, {0.76f, 1.93f}};
  for (const auto& m : measured) {
    EXPECT_TRUE(std::any_of(r.people.begin(), r.people.end(),
                            [&](const PersonCandidate& p) {
                              return std::hypot(Middle(p).x() - m.x(), Middle(p).z() - m.y()) <
                                     0.10f;
                            }))
        << "nobody at (" << m.transpose() << ")";
  }
}

// OpenCV's built-in Dalal–Triggs detector, scored over scales and offsets inside the enlarged box:
// it finds all five people of five_people.pcd (scores 0.69–2.37 when measured) and rejects the
// two background clusters at 4.9 m (−1.23, −0.97) with the default threshold −0.5.
TEST(PeopleDetector, OpenCvClassifierFindsAllFiveAndRejectsBackground) {
  PPTRACK_REQUIRE_DATA(pcd, "pcl/five_people.pcd");
  const Frame f = LoadFivePeople(pcd);
  const DetectionResult r = Make(PipelineConfig{})->Detect(f);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.people.size(), 5u);
  EXPECT_EQ(r.rejected.size(), 2u);
  for (const auto& p : r.people) EXPECT_LT(p.foot.z(), 3.2f) << "a person is 1.9–3 m away";
  for (const auto& p : r.rejected) EXPECT_GT(p.foot.z(), 4.5f) << "background is at 4.9 m";
}

TEST(PeopleDetector, XyzOnlyCloudRunsWithoutHog) {
  PPTRACK_REQUIRE_DATA(pcd, "pcl/five_people.pcd");
  Frame f = LoadFivePeople(pcd);
  f.has_color = false;
  f.image = RgbImage{};
  const DetectionResult r = Make(PipelineConfig{})->Detect(f);
  ASSERT_TRUE(r.ok);
  EXPECT_FALSE(r.hog_applied);
  EXPECT_EQ(r.people.size(), 7u);  // the five people and the two background clusters
  for (const auto& p : r.people) EXPECT_TRUE(std::isnan(p.confidence));
}

TEST(PeopleDetector, BuiltInSceneCandidatesWithoutHog) {
  const auto s = DefaultSyntheticScene();
  PipelineConfig cfg;
  cfg.use_hog = false;
  const DetectionResult r = Make(cfg)->Detect(test::RenderFrame(s));
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(r.people.size(), s.people.size());
  GroundPlane truth;
  GroundPlane::FromCoefficients(test::TrueFloor(s), &truth);
  EXPECT_LT(PlaneAngleDeg(r.ground, truth), 1.0f);
  for (const auto& person : s.people) {
    EXPECT_TRUE(std::any_of(r.people.begin(), r.people.end(), [&](const PersonCandidate& c) {
      return std::hypot(c.foot.x() - person.x_m, c.foot.z() - person.z_m) < 0.10f;
    }));
  }
}

// A camera pitched 46° down (at a desk) sees its floor tilted beyond the 30° prior: with the
// pitched search off, the error says what was searched and names the tilt to allow, and that
// tilt finds the floor.
TEST(PeopleDetector, AFloorBeyondTheTiltPriorIsNamedInTheError) {
  auto s = DefaultSyntheticScene();
  s.camera_pitch_deg = 46.0f;
  s.camera_height_m = 1.4f;
  const Frame frame = test::RenderFrame(s);
  PipelineConfig cfg;
  cfg.use_hog = false;
  cfg.ground.pitched_max_tilt_deg = 0.0f;  // the second search off (it finds this floor)
  const DetectionResult r = Make(cfg)->Detect(frame);
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find("within 30 deg of the camera's up axis"), std::string::npos) << r.error;
  EXPECT_EQ(r.error.find("a camera pitched down"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("tilted 46 deg"), std::string::npos) << r.error;
  const std::string flag = "give --ground-max-tilt ";
  const auto at = r.error.find(flag);
  ASSERT_NE(at, std::string::npos) << r.error;
  cfg.ground.max_tilt_deg = std::stof(r.error.substr(at + flag.size()));
  EXPECT_GT(cfg.ground.max_tilt_deg, 50.0f);
  EXPECT_LT(cfg.ground.max_tilt_deg, 60.0f);
  const DetectionResult again = Make(cfg)->Detect(frame);
  ASSERT_TRUE(again.ok) << again.error;
  GroundPlane truth;
  GroundPlane::FromCoefficients(test::TrueFloor(s), &truth);
  EXPECT_LT(PlaneAngleDeg(again.ground, truth), 1.0f);
  // A second search that does not reach the floor's tilt is named too.
  PipelineConfig short_reach;
  short_reach.use_hog = false;
  short_reach.ground.pitched_max_tilt_deg = 40.0f;
  const DetectionResult both = Make(short_reach)->Detect(frame);
  ASSERT_FALSE(both.ok);
  EXPECT_NE(both.error.find("nor one within 40 deg of it rolled at most 20 deg (a camera pitched "
                            "down)"),
            std::string::npos)
      << both.error;
}

// Issue 24: the floor at any pitch. With the frame's pose (world z up, as tf or a poses file
// gives it) or a given up (an IMU's), the automatic search finds the floor of a camera pitched
// 0-80 deg within 1 deg; without either, so does the second search for a camera pitched down.
// With that search off, a camera pitched past the prior fails with an error that names
// --camera-up.
TEST(PeopleDetector, APoseAGivenUpOrThePitchedSearchFindsTheFloorAtAnyPitch) {
  for (float pitch : {0.0f, 20.0f, 46.0f, 60.0f, 80.0f}) {
    auto s = DefaultSyntheticScene();
    s.camera_pitch_deg = pitch;
    s.camera_height_m = 1.4f;
    Frame frame = test::RenderFrame(s);
    GroundPlane truth;
    ASSERT_TRUE(GroundPlane::FromCoefficients(test::TrueFloor(s), &truth));
    PipelineConfig cfg;
    cfg.use_hog = false;
    const DetectionResult blind = Make(cfg)->Detect(frame);
    ASSERT_TRUE(blind.ok) << pitch << ": " << blind.error;
    EXPECT_LT(PlaneAngleDeg(blind.ground, truth), 1.0f) << pitch;
    PipelineConfig first_only = cfg;
    first_only.ground.pitched_max_tilt_deg = 0.0f;
    const DetectionResult unsearched = Make(first_only)->Detect(frame);
    if (pitch >= 46.0f) {
      EXPECT_FALSE(unsearched.ok) << pitch;
      EXPECT_NE(unsearched.error.find("give --camera-up"), std::string::npos) << unsearched.error;
    }
    PipelineConfig given = first_only;
    given.camera_up = truth.Normal() + Eigen::Vector3f(0.05f, 0.0f, 0.0f);  // an IMU, 3 deg off
    const DetectionResult with_up = Make(given)->Detect(frame);
    ASSERT_TRUE(with_up.ok) << pitch << ": " << with_up.error;
    EXPECT_LT(PlaneAngleDeg(with_up.ground, truth), 1.0f) << pitch;
    // A pose whose world z is the floor's normal, turned about it (the robot's heading).
    frame.T_world_camera = Eigen::Isometry3f(
        Eigen::AngleAxisf(0.7f, Eigen::Vector3f::UnitZ()) *
        Eigen::Quaternionf::FromTwoVectors(truth.Normal(), Eigen::Vector3f::UnitZ()));
    const DetectionResult with_pose = Make(first_only)->Detect(frame);
    ASSERT_TRUE(with_pose.ok) << pitch << ": " << with_pose.error;
    EXPECT_LT(PlaneAngleDeg(with_pose.ground, truth), 1.0f) << pitch;
  }
}

// What the pitched search cannot tell: a camera pitched up 30 deg at a wall 3 m ahead, no floor
// in view, sees the wall as a camera 3 m up pitched down 60 deg sees its floor. The pitched
// search takes it (README: Ground plane); with it off the error names both options.
TEST(PeopleDetector, APitchedUpCameraSeesAWallAheadAsAFloorUnlessThePitchedSearchIsOff) {
  auto s = DefaultSyntheticScene();
  s.camera_pitch_deg = -30.0f;
  s.wall_distance_m = 3.0f;
  const Frame frame = test::RenderFrame(s);
  PipelineConfig cfg;
  cfg.use_hog = false;
  const DetectionResult taken = Make(cfg)->Detect(frame);
  ASSERT_TRUE(taken.ok) << taken.error;
  EXPECT_NEAR(taken.ground.coeffs[3], 3.0f, 0.15f);
  cfg.ground.pitched_max_tilt_deg = 0.0f;
  const DetectionResult refused = Make(cfg)->Detect(frame);
  EXPECT_FALSE(refused.ok);
  EXPECT_NE(refused.error.find("give --camera-up"), std::string::npos) << refused.error;
  EXPECT_NE(refused.error.find("--ground-max-tilt"), std::string::npos) << refused.error;
}

TEST(PeopleDetector, GroundIsCarriedFromFrameToFrame) {
  auto s = DefaultSyntheticScene();
  PipelineConfig cfg;
  cfg.use_hog = false;
  auto d = Make(cfg);
  const DetectionResult first = d->Detect(test::RenderFrame(s));
  ASSERT_TRUE(first.ok);
  s.seed = 2;  // new noise, same floor
  const DetectionResult second = d->Detect(test::RenderFrame(s));
  ASSERT_TRUE(second.ok);
  EXPECT_TRUE(second.ground_refit);
  EXPECT_LT(PlaneAngleDeg(first.ground, second.ground), 0.5f);
}

TEST(PeopleDetector, EmptyOrNaNFramesAreErrors) {
  PipelineConfig cfg;
  cfg.use_hog = false;
  auto d = Make(cfg);
  Frame f;
  EXPECT_FALSE(d->Detect(f).ok);
  f.cloud = pcl::make_shared<Cloud>(4, 4);
  for (auto& p : *f.cloud) p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
  const DetectionResult r = d->Detect(f);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("no finite point (all 16 points are NaN)"), std::string::npos) << r.error;
}

// One rendered frame of a person `distance` ahead of a camera 1 m up, with a table beside them.
Frame PersonAhead(float distance, bool wall_instead = false) {
  SimWorld world;
  if (wall_instead) {
    world.boxes.push_back(
        {{distance, -3.0f, 0.0f}, {distance + 0.1f, 3.0f, 2.5f}, {205, 195, 175}});
  } else {
    SimPerson p;
    p.position = {distance, 0.0f};
    p.yaw = float(M_PI);  // facing the camera
    p.height_m = 1.75f;
    world.people.push_back(p);
    world.boxes.push_back({{distance - 0.4f, 0.35f, 0.0f},
                           {distance + 0.4f, 1.2f, 0.75f},
                           {130, 95, 60}});  // table, touching the person's cluster
  }
  const Eigen::Isometry3f T = CameraOnBase(Eigen::Isometry3f::Identity(), 1.0f, 0.0f);
  SimRender r = RenderWorld(world, SensorModel{}, T, 7);
  Frame f;
  f.cloud = pcl::make_shared<Cloud>(std::move(r.cloud));
  f.has_color = true;
  f.image = ImageFromCloud(*f.cloud, f.intrinsics);
  return f;
}

TEST(PeopleDetector, APersonTooNearToBeSeenWholeIsAPartialView) {
  PipelineConfig cfg;
  cfg.ground_coeffs = Eigen::Vector4f(0, -1, 0, 1);  // floor 1 m below the camera (y down)
  auto far = Make(cfg)->Detect(PersonAhead(3.0f));
  ASSERT_TRUE(far.ok) << far.error;
  ASSERT_EQ(far.people.size(), 1u) << "seen whole at 3 m and confirmed by HOG";
  EXPECT_TRUE(far.partial.empty());
  EXPECT_FALSE(far.people[0].partial);

  // At 0.8 m the camera sees 0.7–1.3 m of them: too low or HOG-rejected, but cut by the image's
  // top edge, so a partial view — cut free of the table it touches.
  for (float d : {0.8f, 1.2f}) {
    auto near = Make(cfg)->Detect(PersonAhead(d));
    ASSERT_TRUE(near.ok) << near.error;
    EXPECT_TRUE(near.people.empty()) << d << " m: HOG cannot confirm a torso";
    ASSERT_EQ(near.partial.size(), 1u) << d << " m";
    const PersonCandidate& p = near.partial[0];
    EXPECT_TRUE(p.partial);
    EXPECT_LT(p.width_m, 0.7f) << d << " m: the table is not part of them";
    // Camera frame: x right, z ahead; the person's front is ~0.15 m before their centre.
    EXPECT_NEAR(p.foot.z(), d - 0.12f, 0.12f) << d << " m";
    EXPECT_NEAR(p.foot.x(), 0.0f, 0.1f) << d << " m";
  }

  // A wall 1 m ahead is cut by the top edge too, but no person is that wide.
  auto wall = Make(cfg)->Detect(PersonAhead(1.0f, true));
  ASSERT_TRUE(wall.ok) << wall.error;
  EXPECT_TRUE(wall.people.empty());
  EXPECT_TRUE(wall.partial.empty());
}

// uc3m's 22 frames (a camera at sofa height pitched up, one woman 1.52 m tall) with their ground
// truth from the sensor's user mask: per frame, its name, her centroid and what `cfg` detects.
struct LivingRoomFrame {
  std::string name;
  Eigen::Vector3f truth;
  std::vector<PersonCandidate> people;
};
std::vector<LivingRoomFrame> LivingRoom(const std::string& dir, const PipelineConfig& cfg) {
  std::ifstream gt_file(dir + "/gt.csv");
  std::string line;
  std::getline(gt_file, line);  // name,id,u,v,w,h,x,y,z,points
  auto detector = Make(cfg);
  std::vector<LivingRoomFrame> out;
  while (std::getline(gt_file, line)) {
    std::istringstream row(line);
    std::vector<std::string> f;
    for (std::string cell; std::getline(row, cell, ',');) f.push_back(cell);
    EXPECT_EQ(f.size(), 10u) << line;
    if (f.size() != 10u) break;
    Frame frame;
    std::string error;
    EXPECT_TRUE(LoadPcdFrame(dir + "/frame_" + f[0] + ".pcd", CameraIntrinsics{}, &frame, &error))
        << error;
    const DetectionResult r = detector->Detect(frame);
    EXPECT_TRUE(r.ok) << f[0] << ": " << r.error;
    out.push_back({f[0], {std::stof(f[6]), std::stof(f[7]), std::stof(f[8])}, r.people});
  }
  return out;
}

// The automatic plane used to be a diagonal through table and seats (false people on the back
// wall in 8 frames, boxes ending at her knees), and a strip of wall seen between her arm and body
// scored like her (frames 9, 11).
TEST(PeopleDetector, RealLivingRoomHasOneWomanAndNoFalsePeople) {
  PPTRACK_REQUIRE_DATA(dir, "rgbd/uc3m-breast");
  const auto frames = LivingRoom(dir, PipelineConfig{});
  int found = 0;
  std::vector<float> heights;
  for (const auto& f : frames) {
    EXPECT_LE(f.people.size(), 1u) << f.name;
    for (const auto& p : f.people) {
      const Eigen::Vector3f d = p.centroid - f.truth;
      EXPECT_LT(std::hypot(d.x(), d.z()), 0.3f) << f.name << " at " << p.centroid.transpose();
      heights.push_back(p.height_m);
    }
    found += !f.people.empty();
  }
  EXPECT_EQ(frames.size(), 22u);
  // Measured: 20 (the two misses are her bent forward and crouching with HOG at -0.64 and -0.52).
  EXPECT_GE(found, 19);
  ASSERT_FALSE(heights.empty());
  std::nth_element(heights.begin(), heights.begin() + heights.size() / 2, heights.end());
  EXPECT_NEAR(heights[heights.size() / 2], 1.52f, 0.10f);
}

// Crouching at 1.24 and 1.29 m (HOG 0.90 and 0.13, no standing profile: her knees are bent) and
// stooping at 1.23 m (HOG -0.39, with the profile), she is lower than the 1.3 m of a standing
// adult: found as a low candidate, which needs the SVM's own boundary (0) or the profile. Without
// low candidates (low_min_height = min_height) she is missed in those three frames; asking more
// of HOG (1.0) keeps only the stooping one, which has the profile.
TEST(PeopleDetector, RealLowPeopleNeedASureHogOrAStandingProfile) {
  PPTRACK_REQUIRE_DATA(dir, "rgbd/uc3m-breast");
  const auto low_frames = [&](const PipelineConfig& cfg, int* found) {
    std::vector<std::string> low;
    *found = 0;
    for (const auto& f : LivingRoom(dir, cfg)) {
      EXPECT_LE(f.people.size(), 1u) << f.name;
      for (const auto& p : f.people) {
        const Eigen::Vector3f d = p.centroid - f.truth;
        EXPECT_LT(std::hypot(d.x(), d.z()), 0.3f) << f.name << " at " << p.centroid.transpose();
        if (p.low) {
          EXPECT_LT(p.height_m, cfg.person.min_height_m) << f.name;
          EXPECT_GE(p.height_m, cfg.person.low_min_height_m) << f.name;
          EXPECT_GE(p.shoulder_width_m, kMinShoulderWidthM) << f.name;
          EXPECT_TRUE(p.confidence >= cfg.low_min_confidence || HasStandingProfile(p)) << f.name;
          low.push_back(f.name);
        }
      }
      *found += !f.people.empty();
    }
    return low;
  };
  int found = 0;
  const std::vector<std::string> crouching{"2013-10-05_15-46-35-989", "2013-10-05_15-46-40-027",
                                           "2013-10-05_15-46-45-998"};
  EXPECT_EQ(low_frames(PipelineConfig{}, &found), crouching);
  EXPECT_EQ(found, 20);
  PipelineConfig off;
  off.person.low_min_height_m = off.person.min_height_m;
  EXPECT_TRUE(low_frames(off, &found).empty());
  EXPECT_EQ(found, 17);
  PipelineConfig sure;
  sure.low_min_confidence = 1.0;
  EXPECT_EQ(low_frames(sure, &found), std::vector<std::string>{crouching[2]});
  EXPECT_EQ(found, 18);
}

// A standing person's profile in depth (people/person.hpp): a front surface at 3 m sampled every
// 3 cm, heights above a floor 1 m below the camera.
PersonCandidate Figure(const std::vector<std::array<float, 3>>& parts) {  // {half width, from, to}
  Cloud cloud;
  for (const auto& [half, from, to] : parts)
    for (float h = from; h <= to + 1e-4f; h += 0.03f)
      for (float x = -half; x <= half + 1e-4f; x += 0.03f) {
        PointT p;
        p.x = x, p.y = 1.0f - h, p.z = 3.0f;
        cloud.push_back(p);
      }
  std::vector<int> all(cloud.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = int(i);
  return MakeCandidate(cloud, all, GroundPlane{});
}

TEST(PersonProfile, AHeadAboveShouldersAndLegsSeenIsStandingAndClutterIsNot) {
  const std::array<float, 3> legs{0.12f, 0.05f, 0.85f}, torso{0.22f, 0.85f, 1.45f},
      head{0.09f, 1.45f, 1.72f};
  const PersonCandidate person = Figure({legs, torso, head});
  EXPECT_NEAR(person.head_width_m, 0.18f, 0.03f);  // within the sampling step
  EXPECT_NEAR(person.shoulder_width_m, 0.44f, 0.03f);
  EXPECT_NEAR(person.lowest_m, 0.05f, 0.01f);
  EXPECT_TRUE(HasStandingProfile(person));
  EXPECT_FALSE(HasStandingProfile(Figure({{0.25f, 0.05f, 1.75f}}))) << "a cabinet: no head";
  EXPECT_FALSE(HasStandingProfile(Figure({{0.25f, 1.4f, 1.6f}, {0.09f, 1.6f, 1.75f}})))
      << "a lamp on a wall: nothing under it";
  EXPECT_FALSE(HasStandingProfile(Figure({{0.12f, 0.6f, 0.85f}, torso, head})))
      << "legs hidden below 0.6 m";
  EXPECT_FALSE(HasStandingProfile(Figure({{0.06f, 0.05f, 1.6f}, {0.03f, 1.6f, 1.75f}})))
      << "a pole: shoulders under 0.3 m";
}

// Real frames: the candidates HOG rejects in uc3m's living room and in five_people.pcd's
// background (lamps, pictures, door-frame edges: 8 of them, seen only in their top 0.2-0.4 m, or
// 0.1-0.2 m wide) have no standing profile, so they never become people by standing; the woman
// and five_people's five mostly have one (measured 21 of 25: she has none crouching).
TEST(PersonProfile, RealClutterHogRejectsHasNoneAndRealPeopleMostly) {
  PPTRACK_REQUIRE_DATA(dir, "rgbd/uc3m-breast");
  PPTRACK_REQUIRE_DATA(pcd, "pcl/five_people.pcd");
  std::vector<std::string> files{pcd};
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".pcd") files.push_back(e.path().string());
  ASSERT_EQ(files.size(), 23u);
  auto detector = Make(PipelineConfig{});
  int people = 0, standing = 0, clutter = 0;
  for (const std::string& file : files) {
    detector->ResetGround();
    Frame frame;
    std::string error;
    ASSERT_TRUE(LoadPcdFrame(file, CameraIntrinsics{}, &frame, &error)) << error;
    const DetectionResult r = detector->Detect(frame);
    ASSERT_TRUE(r.ok) << file << ": " << r.error;
    for (const auto& p : r.people) ++people, standing += HasStandingProfile(p);
    for (const auto& p : r.rejected) {
      if (p.foot.z() < 3.0f) continue;  // her, bent over at 1.9 m (uc3m's last frame)
      ++clutter;
      EXPECT_FALSE(HasStandingProfile(p)) << file << ": at " << p.centroid.transpose();
    }
  }
  EXPECT_EQ(people, 25);
  EXPECT_EQ(clutter, 8);
  EXPECT_GE(standing, 19);
}

// The same on real frames: each of uc3m's 22 frames turned as if its camera were pitched further
// down by 30-80 deg (each point rotated about the camera's x axis). Given the up an IMU would
// report for the turned camera (the level camera's -y, turned: about 8 deg from these floors'
// normals), the search finds the frame's own floor, turned, within 3 deg and 5 cm: measured in
// 77 of 88 (4 of the misses are one frame, 15-46-24-254, whose level plane is itself 0.2 m off
// the others; 7 are a sofa cushion or a diagonal 3-11 deg off, which RANSAC's 400 draws
// preferred over a floor seen as a strip). Without it, from 46 deg on, the pitched search finds
// it in 57 of 66; each miss is a plane within 11 deg of the floor (the same cushions and
// diagonals, and that frame), never a wall: with no roll limit (and 80 deg) 7 were planes 43-84
// deg off, side walls and planes leaning across. With the pitched search off it finds none, and
// the error names --camera-up.
TEST(PeopleDetector, RealFramesPitchedDownFindTheirFloorGivenUpOrBlind) {
  PPTRACK_REQUIRE_DATA(dir, "rgbd/uc3m-breast");
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".pcd") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  ASSERT_EQ(files.size(), 22u);
  PipelineConfig cfg;
  cfg.use_hog = false;
  PipelineConfig first_only = cfg;
  first_only.ground.pitched_max_tilt_deg = 0.0f;
  int tried = 0, found = 0, found_blind = 0, found_unsearched = 0;
  for (const std::string& file : files) {
    Frame frame;
    std::string error;
    ASSERT_TRUE(LoadPcdFrame(file, CameraIntrinsics{}, &frame, &error)) << error;
    const DetectionResult level = Make(cfg)->Detect(frame);
    ASSERT_TRUE(level.ok) << level.error;
    for (float pitch : {30.0f, 46.0f, 60.0f, 80.0f}) {
      // Pitching the camera down by θ turns the scene up by θ in its frame (y down, z ahead).
      const Eigen::Matrix3f R =
          Eigen::AngleAxisf(pitch * float(M_PI) / 180.0f, Eigen::Vector3f::UnitX()).matrix();
      Frame turned = frame;
      turned.cloud = pcl::make_shared<Cloud>(*frame.cloud);
      for (auto& p : *turned.cloud) p.getVector3fMap() = R * p.getVector3fMap();
      const Eigen::Vector3f normal = R * level.ground.Normal();
      auto is_floor = [&](const DetectionResult& r) {
        return r.ok && r.ground.Normal().dot(normal) > std::cos(3.0f * float(M_PI) / 180.0f) &&
               std::fabs(r.ground.coeffs[3] - level.ground.coeffs[3]) < 0.05f;
      };
      PipelineConfig given = cfg;
      given.camera_up = R * Eigen::Vector3f(0, -1, 0);
      ++tried;
      found += is_floor(Make(given)->Detect(turned));
      if (pitch >= 46.0f) {
        const DetectionResult blind = Make(cfg)->Detect(turned);
        found_blind += is_floor(blind);
        if (blind.ok) {
          EXPECT_GT(blind.ground.Normal().dot(normal), std::cos(15.0f * float(M_PI) / 180.0f))
              << file << " at " << pitch << " deg: not the floor";
        }
        const DetectionResult unsearched = Make(first_only)->Detect(turned);
        found_unsearched += is_floor(unsearched);
        if (!unsearched.ok) {
          EXPECT_NE(unsearched.error.find("give --camera-up"), std::string::npos)
              << unsearched.error;
        }
      }
    }
  }
  std::printf(
      "uc3m turned 30-80 deg down: the floor found in %d of %d given up, %d of %d blind, %d "
      "without the pitched search\n",
      found, tried, found_blind, tried * 3 / 4, found_unsearched);
  EXPECT_GE(found, tried * 8 / 10);
  EXPECT_GE(found_blind, tried * 3 / 4 * 8 / 10);
  EXPECT_EQ(found_unsearched, 0);
}

TEST(PipelineConfig, DerivesFromVoxelAndValidates) {
  PipelineConfig c;
  c.DeriveFromVoxel(0.03f);
  EXPECT_FLOAT_EQ(c.cluster.tolerance_m, 0.06f);
  EXPECT_FLOAT_EQ(c.ground.inlier_band_m, 0.06f);
  EXPECT_EQ(c.ground.min_inliers, 600);
  std::string error;
  EXPECT_TRUE(c.IsValid(&error)) << error;
  c.ground_coeffs = Eigen::Vector4f(0, 0, 0, 1);
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("ground"), std::string::npos);
}

}  // namespace
}  // namespace pptrack
