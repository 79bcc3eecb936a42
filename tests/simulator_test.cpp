#include "pipeline/sim/simulator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>

#include "pipeline/io/pcd_source.hpp"
#include "pipeline/people_detector.hpp"
#include "pipeline/sim/real_people.hpp"
#include "pipeline/sim/sim_render.hpp"
#include "pipeline/io/tum_source.hpp"
#include "test_util.hpp"

namespace pptrack {
namespace {

// The sensor model's error bound at depth z: 5 σ of the noise plus half a quantisation step.
float Tolerance(const SensorModel& s, float z) {
  return 5.0f * s.noise_coeff * z * z + 0.5f * z * z / s.disparity_factor + 1e-4f;
}

TEST(SimRender, PlaneAndBoxDepthsAreAnalyticWithinTheNoiseModel) {
  SimWorld world;
  world.boxes.push_back({{3.0f, -1.0f, 0.0f}, {3.5f, 1.0f, 2.0f}, {200, 200, 200}});
  SensorModel sensor;
  const float h = 1.0f;
  const auto T = CameraOnBase(Eigen::Isometry3f::Identity(), h, 0.0f);
  const SimRender r = RenderWorld(world, sensor, T, 7);
  const auto& K = sensor.intrinsics;
  int box_px = 0, floor_px = 0;
  double box_sum = 0;
  for (int v = 0; v < K.height; ++v) {
    for (int u = 0; u < K.width; ++u) {
      const PointT& p = r.cloud(u, v);
      const float dy = (v - K.cy) / K.fy, dx = (u - K.cx) / K.fx;
      // Face x = 3 (depth 3) where the ray meets it inside the box; else the floor, depth h / dy.
      const float y_at_face = -dx * 3.0f, z_at_face = h - dy * 3.0f;
      const bool on_face =
          y_at_face > -0.99f && y_at_face < 0.99f && z_at_face > 0.01f && z_at_face < 1.99f;
      const bool on_floor = !on_face && dy > 0 && h / dy < 3.0f - 0.05f;
      if (on_face) {
        ASSERT_TRUE(std::isfinite(p.z)) << u << "," << v;
        EXPECT_NEAR(p.z, 3.0f, Tolerance(sensor, 3.0f)) << u << "," << v;
        box_sum += p.z;
        ++box_px;
      } else if (on_floor) {
        const float z = h / dy;
        if (z > sensor.max_range_m) continue;
        if (!std::isfinite(p.z)) continue;  // grazing: no return, allowed
        EXPECT_NEAR(p.z, z, Tolerance(sensor, z)) << u << "," << v;
        // The point lies on the ray of its pixel.
        EXPECT_NEAR(p.x / p.z, dx, 1e-5f);
        ++floor_px;
      }
    }
  }
  EXPECT_GT(box_px, 10000);
  EXPECT_GT(floor_px, 10000);
  EXPECT_NEAR(box_sum / box_px, 3.0, 0.003);  // noise and quantisation are unbiased on average

  SensorModel exact = sensor;
  exact.noise_coeff = 0;
  exact.disparity_factor = 0;
  const SimRender e = RenderWorld(world, exact, T, 7);
  EXPECT_NEAR(e.cloud(int(K.cx), int(K.cy)).z, 3.0f, 1e-5f);
}

TEST(SimRender, NoReturnBeyondRangeOrAtGrazingAngles) {
  SimWorld world;  // floor only
  SensorModel sensor;
  const SimRender r =
      RenderWorld(world, sensor, CameraOnBase(Eigen::Isometry3f::Identity(), 1.0f, 0), 1);
  const auto& K = sensor.intrinsics;
  for (int v = int(K.cy) + 1; v < K.height; v += 4) {
    const float z = 1.0f * K.fy / (v - K.cy);
    const float incidence = std::atan2(z, 1.0f) * 180.0f / float(M_PI);
    const bool expect_return =
        z <= sensor.max_range_m && incidence < sensor.max_incidence_deg - 0.5f;
    if (z > sensor.max_range_m || incidence > sensor.max_incidence_deg + 0.5f) {
      EXPECT_FALSE(std::isfinite(r.cloud(int(K.cx), v).z)) << "row " << v;
    } else if (expect_return) {
      EXPECT_TRUE(std::isfinite(r.cloud(int(K.cx), v).z)) << "row " << v;
    }
  }
  // Colour is there even where depth is not (as a Kinect's RGB camera).
  EXPECT_GT(int(r.cloud(int(K.cx), int(K.cy) + 2).r), 0);
}

TEST(SimRender, LightingChangesRgbOnly) {
  SimWorld world;
  world.boxes.push_back({{3.0f, -1.0f, 0.0f}, {3.5f, 1.0f, 2.0f}, {200, 200, 200}});
  const auto T = CameraOnBase(Eigen::Isometry3f::Identity(), 1.0f, 0.0f);
  const SimRender a = RenderWorld(world, SensorModel{}, T, 3);
  world.lighting = {0.5f, {1.0f, 0.8f, 0.6f}};
  const SimRender b = RenderWorld(world, SensorModel{}, T, 3);
  const PointT &pa = a.cloud(320, 240), &pb = b.cloud(320, 240);
  EXPECT_EQ(pa.z, pb.z);
  EXPECT_NEAR(pb.r, pa.r * 0.5, 1.0);
  EXPECT_NEAR(pb.b, pa.b * 0.3, 1.0);
}

TEST(Simulator, GroundTruthBoxesEncloseEachPersonsPixels) {
  Scenario s;
  std::string error;
  ASSERT_TRUE(MakeScenario("crowd", 5, &s, &error)) << error;
  for (double t : {0.5, 3.0, 6.0}) {
    const SimWorld w = s.WorldAt(t);
    const WalkState rb = EvaluateTrack(s.robot, t);
    const Eigen::Isometry3f base = Eigen::Translation3f(rb.position.x(), rb.position.y(), 0) *
                                   Eigen::AngleAxisf(rb.yaw, Eigen::Vector3f::UnitZ());
    const SimRender r = RenderWorld(w, s.sensor, CameraOnBase(base, s.camera_height_m, 0), 1);
    std::vector<int> counted(w.people.size(), 0);
    const int W = s.sensor.intrinsics.width;
    for (std::size_t k = 0; k < r.labels.size(); ++k) {
      const int who = r.labels[k];
      if (who < 0) continue;
      ++counted[who];
      const PersonPixels& b = r.people[who];
      const int u = int(k % W), v = int(k / W);
      ASSERT_TRUE(u >= b.u0 && u <= b.u1 && v >= b.v0 && v <= b.v1) << "person " << who;
    }
    for (std::size_t i = 0; i < w.people.size(); ++i) {
      EXPECT_EQ(counted[i], r.people[i].visible);
      EXPECT_LE(r.people[i].visible, r.people[i].total);
      if (r.people[i].visible == 0) {
        EXPECT_LT(r.people[i].u1, r.people[i].u0);  // no box
      }
    }
  }
}

std::vector<std::vector<GroundTruth>> Truths(const std::string& name, int step) {
  std::string error;
  auto sim = Simulator::Create(name, SimOptions{}, &error);
  EXPECT_TRUE(sim) << error;
  std::vector<std::vector<GroundTruth>> out;
  Frame f;
  std::vector<GroundTruth> gt;
  for (int k = 0; k < sim->frames(); k += step) {
    sim->Seek(k);
    EXPECT_TRUE(sim->Next(&f, &gt));
    out.push_back(gt);
  }
  return out;
}

TEST(Simulator, OcclusionHidesTheTargetThenReleasesIt) {
  const auto all = Truths("occlusion", 3);
  float lowest = 1.0f;
  for (const auto& gt : all) lowest = std::min(lowest, gt[0].visible_fraction);
  EXPECT_LT(lowest, 0.2f);
  EXPECT_GT(all.front()[0].visible_fraction, 0.9f);
  EXPECT_GT(all.back()[0].visible_fraction, 0.9f);
}

TEST(Simulator, LossTakesTheTargetOutOfViewAndBack) {
  const auto all = Truths("loss", 10);
  bool gone = false, back = false;
  for (const auto& gt : all) {
    EXPECT_EQ(gt[0].has_box, gt[0].visible_fraction > 0);
    if (!gt[0].has_box) gone = true;
    if (gone && gt[0].visible_fraction > 0.9f) back = true;
  }
  EXPECT_TRUE(gone);
  EXPECT_TRUE(back);
}

TEST(Simulator, InterferenceLookAlikePassesCloseToTheTarget) {
  Scenario s;
  std::string error;
  ASSERT_TRUE(MakeScenario("interference", 1, &s, &error));
  ASSERT_EQ(s.people.size(), 2u);
  EXPECT_EQ(s.people[1].look.shirt, s.people[0].look.shirt);
  EXPECT_EQ(s.people[1].look.trousers, s.people[0].look.trousers);
  float closest = 1e9f;
  for (double t = 0; t < s.frames / s.fps; t += 0.1) {
    const SimWorld w = s.WorldAt(t);
    closest = std::min(closest, (w.people[0].position - w.people[1].position).norm());
  }
  EXPECT_LT(closest, 0.7f);
  EXPECT_GT(closest, 0.3f);  // close, not through each other
}

TEST(Simulator, LightingDimsTheFrameMidRun) {
  Scenario s;
  std::string error;
  ASSERT_TRUE(MakeScenario("lighting", 1, &s, &error));
  EXPECT_NEAR(s.LightingAt(0.0).gain, 1.0f, 1e-6f);
  EXPECT_LT(s.LightingAt(7.0).gain, 0.5f);
  EXPECT_LT(s.LightingAt(7.0).cast.z(), s.LightingAt(7.0).cast.x());  // a warm cast
}

TEST(Simulator, CrowdHasAtLeastFiveIndependentWalkers) {
  const auto all = Truths("crowd", 30);
  ASSERT_GE(all.front().size(), 6u);
  int max_in_view = 0;
  for (const auto& gt : all)
    max_in_view = std::max<int>(
        max_in_view,
        int(std::count_if(gt.begin(), gt.end(), [](const GroundTruth& g) { return g.has_box; })));
  EXPECT_GE(max_in_view, 5);
}

/// Field by field (PointXYZRGBA has padding that nobody initialises); NaN equals NaN.
bool SameCloud(const Cloud& a, const Cloud& b) {
  if (a.size() != b.size() || a.width != b.width) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::memcmp(&a[i].x, &b[i].x, 3 * sizeof(float)) != 0 || a[i].rgba != b[i].rgba)
      return false;
  }
  return true;
}

TEST(Simulator, SameSeedSameFramesOtherSeedOtherFrames) {
  std::string error;
  SimOptions a, b;
  a.seed = b.seed = 11;
  a.frames = b.frames = 3;
  auto s1 = Simulator::Create("crowd", a, &error), s2 = Simulator::Create("crowd", b, &error);
  b.seed = 12;
  auto s3 = Simulator::Create("crowd", b, &error);
  Frame f1, f2, f3;
  for (int k = 0; k < 3; ++k) {
    ASSERT_TRUE(s1->Next(&f1, nullptr) && s2->Next(&f2, nullptr) && s3->Next(&f3, nullptr));
  }
  ASSERT_EQ(f1.cloud->size(), f2.cloud->size());
  EXPECT_TRUE(SameCloud(*f1.cloud, *f2.cloud));
  EXPECT_FALSE(SameCloud(*f1.cloud, *f3.cloud));
  EXPECT_FALSE(s1->Next(&f1, nullptr));  // three frames asked for
}

TEST(Simulator, ClosedLoopDrivesTheRobot) {
  std::string error;
  auto sim = Simulator::Create("normal", SimOptions{}, &error);
  Frame f;
  ASSERT_TRUE(sim->Next(&f, nullptr));
  const Eigen::Vector3f start = sim->T_world_base().translation();
  const Eigen::Matrix3f R0 = sim->T_world_base().linear();
  const double yaw0 = std::atan2(R0(1, 0), R0(0, 0));
  sim->SetVelocity(0.5, 0.0);
  for (int k = 0; k < 30; ++k) ASSERT_TRUE(sim->Next(&f, nullptr));
  EXPECT_NEAR((sim->T_world_base().translation() - start).norm(), 0.5f, 0.02f);  // 1 s at 0.5 m/s
  sim->SetVelocity(0.0, M_PI / 2);
  for (int k = 0; k < 30; ++k) ASSERT_TRUE(sim->Next(&f, nullptr));
  const Eigen::Matrix3f R = sim->T_world_base().linear();
  EXPECT_NEAR(std::atan2(R(1, 0), R(0, 0)) - yaw0, M_PI / 2, 0.06);  // a quarter turn in 1 s
  EXPECT_FALSE(sim->Seek(0));
}

TEST(Simulator, BadNamesAndParametersListTheValidOnes) {
  std::string error;
  EXPECT_FALSE(Simulator::Create("party", SimOptions{}, &error));
  EXPECT_NE(error.find("valid: normal, lighting, occlusion, interference, loss, crowd"),
            std::string::npos)
      << error;
  std::string name;
  SimOptions o;
  EXPECT_TRUE(ParseSimSpec("sim:crowd?seed=4&frames=9", &name, &o, &error));
  EXPECT_EQ(name, "crowd");
  EXPECT_EQ(o.seed, 4u);
  EXPECT_EQ(o.frames, 9);
  EXPECT_FALSE(ParseSimSpec("sim:crowd?speed=4", &name, &o, &error));
  EXPECT_NE(error.find("valid: seed, frames, real"), std::string::npos);
  EXPECT_FALSE(ParseSimSpec("sim:crowd?frames=-2", &name, &o, &error));
  EXPECT_FALSE(ParseSimSpec("sim:crowd?seed=abc", &name, &o, &error));
  SimOptions bad;
  bad.frames = -1;
  EXPECT_FALSE(Simulator::Create("crowd", bad, &error));
}

TEST(TumPoses, RoundTrip) {
  const std::string path = ::testing::TempDir() + "poses.txt";
  std::vector<Eigen::Isometry3f> written;
  {
    std::ofstream out(path);
    out << "# t tx ty tz qx qy qz qw\n";
    for (int k = 0; k < 5; ++k) {
      const Eigen::Isometry3f T =
          CameraOnBase(Eigen::Translation3f(0.3f * k, -0.1f * k, 0) *
                           Eigen::AngleAxisf(0.2f * k, Eigen::Vector3f::UnitZ()),
                       1.0f, 0.05f * k);
      written.push_back(T);
      out << TumPoseLine(k / 30.0, T) << "\n";
    }
  }
  std::vector<std::pair<double, Eigen::Isometry3f>> read;
  std::string error;
  ASSERT_TRUE(ReadTumPoses(path, &read, &error)) << error;
  ASSERT_EQ(read.size(), 5u);
  for (int k = 0; k < 5; ++k) {
    EXPECT_NEAR(read[k].first, k / 30.0, 1e-6);
    EXPECT_TRUE(read[k].second.isApprox(written[k], 1e-5f));
  }
  std::ofstream(path, std::ios::app) << "0.5 1 2 3 0 0 0\n";
  EXPECT_FALSE(ReadTumPoses(path, &read, &error));
  EXPECT_NE(error.find(":7:"), std::string::npos) << error;
}

// Found by fuzzing (tests/fuzz/corpus/poses/finding-48844351e873): a translation of 1e50 was read
// as a double and became an infinite float pose.
TEST(TumPoses, ValuesBeyondFloatRangeAreAnError) {
  const std::string path = ::testing::TempDir() + "far_poses.txt";
  std::ofstream(path) << "0 0 0 1 0 0 0 1\n0.03 0 1e50 1 0 0 0 1\n";
  std::vector<std::pair<double, Eigen::Isometry3f>> read;
  std::string error;
  EXPECT_FALSE(ReadTumPoses(path, &read, &error));
  EXPECT_NE(error.find("far_poses.txt:2: "), std::string::npos) << error;
}

// The detector, run on the simulator, puts the target where the ground truth says it is.
TEST(Simulator, DetectionsLandOnTheGroundTruthInTheWorldFrame) {
  std::string error;
  auto sim = Simulator::Create("normal", SimOptions{}, &error);
  PipelineConfig cfg;
  cfg.use_hog = false;
  auto detector = PeopleDetector::Create(cfg, &error);
  Frame f;
  std::vector<GroundTruth> gt;
  for (int k : {0, 120, 240}) {
    sim->Seek(k);
    ASSERT_TRUE(sim->Next(&f, &gt));
    const DetectionResult r = detector->Detect(f);
    ASSERT_TRUE(r.ok) << r.error;
    ASSERT_EQ(r.people.size(), 1u) << "frame " << k;
    const Eigen::Vector3f foot_world = *f.T_world_camera * r.people[0].foot;
    EXPECT_NEAR(foot_world.z(), 0.0f, 0.05f);
    EXPECT_LT((foot_world.head<2>() - gt[0].position).norm(), 0.15f) << "frame " << k;
    EXPECT_NEAR(r.people[0].height_m, gt[0].height_m, 0.06f);
  }
}

TEST(RealPeople, CutsTheFivePeopleOutOfThePclFrame) {
  PPTRACK_REQUIRE_DATA(pcd, "pcl/five_people.pcd");
  std::vector<std::shared_ptr<const PointModel>> models;
  std::string error;
  ASSERT_TRUE(LoadRealPeople(pcd, &models, &error)) << error;
  ASSERT_EQ(models.size(), 5u);
  int with_feet = 0;
  for (const auto& m : models) {
    EXPECT_GT(m->points.size(), 2000u);
    EXPECT_GT(m->height_m, 1.6f);
    EXPECT_LT(m->height_m, 1.9f);
    float lowest = 1e9f;
    for (const auto& p : m->points) lowest = std::min(lowest, p.z());
    with_feet += lowest < 0.06f;
  }
  EXPECT_EQ(with_feet, 4) << "the nearest person's feet are outside the image";
  // Drawn in the simulator, OpenCV's HOG confirms the real target.
  SimOptions o;
  o.real_people = pcd;
  auto sim = Simulator::Create("normal", o, &error);
  ASSERT_TRUE(sim) << error;
  auto detector = PeopleDetector::Create(PipelineConfig{}, &error);
  Frame f;
  sim->Seek(90);
  ASSERT_TRUE(sim->Next(&f, nullptr));
  const DetectionResult r = detector->Detect(f);
  ASSERT_EQ(r.people.size(), 1u);
  EXPECT_GT(r.people[0].confidence, 0.0);
}

}  // namespace
}  // namespace pptrack

namespace pptrack {
namespace {

TEST(SimulatorOptions, CrowdSizeAndResolutionAreParameters) {
  std::string name, error;
  SimOptions o;
  ASSERT_TRUE(ParseSimSpec("sim:crowd?people=12&size=320x240&frames=2", &name, &o, &error))
      << error;
  auto sim = Simulator::Create(name, o, &error);
  ASSERT_TRUE(sim) << error;
  Frame f;
  std::vector<GroundTruth> truth;
  ASSERT_TRUE(sim->Next(&f, &truth));
  EXPECT_EQ(truth.size(), 12u);
  EXPECT_EQ(f.cloud->width, 320u);
  EXPECT_EQ(f.cloud->height, 240u);
  EXPECT_FLOAT_EQ(f.intrinsics.fx, 262.5f);  // the same field of view
  EXPECT_FLOAT_EQ(f.intrinsics.cx, 159.5f);
  // Six (the default) is crowd itself.
  SimOptions six;
  six.people = 6;
  auto a = Simulator::Create("crowd", six, &error), b = Simulator::Create("crowd", {}, &error);
  std::vector<GroundTruth> ta, tb;
  Frame fa, fb;
  ASSERT_TRUE(a->Next(&fa, &ta) && b->Next(&fb, &tb));
  ASSERT_EQ(ta.size(), tb.size());
  for (std::size_t i = 0; i < ta.size(); ++i) EXPECT_EQ(ta[i].position, tb[i].position);
  SimOptions bad;
  EXPECT_FALSE(ParseSimSpec("sim:crowd?size=320", &name, &bad, &error));
  EXPECT_FALSE(ParseSimSpec("sim:crowd?people=0", &name, &bad, &error));
  bad.people = 3;
  EXPECT_FALSE(Simulator::Create("normal", bad, &error));
  EXPECT_NE(error.find("people=N is a parameter of the crowd and soak scenarios"),
            std::string::npos);
}

}  // namespace
}  // namespace pptrack
