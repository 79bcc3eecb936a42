#include "people/subclustering.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "filters/voxel_grid.hpp"
#include "people/euclidean_clustering.hpp"
#include "test_util.hpp"

namespace pptrack {
namespace {

struct Pipeline {
  Cloud cloud;
  GroundPlane ground;
  std::vector<std::vector<int>> clusters;
  SubclusterResult result;
};

Pipeline RunScene(const SyntheticSceneConfig& s, const SubclusterConfig& cfg = {}) {
  Pipeline p;
  p.cloud = VoxelGridFilter(RenderSyntheticScene(s), VoxelGridConfig{}).cloud;
  GroundPlane::FromCoefficients(test::TrueFloor(s), &p.ground);
  const auto above = AboveGroundIndices(p.cloud, p.ground, 0.12f);
  p.clusters = EuclideanClusters(p.cloud, above, ClusterConfig{});
  p.result = SubclusterPeople(p.cloud, p.clusters, p.ground, cfg);
  return p;
}

/// Every person of the scene has one candidate whose foot is within tol of it (camera frame with
/// zero pitch: world (X, Z) = camera (x, z)).
void ExpectPeopleAt(const std::vector<PersonCandidate>& got, const SyntheticSceneConfig& s,
                    float tol) {
  ASSERT_EQ(got.size(), s.people.size());
  for (const auto& person : s.people) {
    const bool found = std::any_of(got.begin(), got.end(), [&](const PersonCandidate& c) {
      return std::hypot(c.foot.x() - person.x_m, c.foot.z() - person.z_m) < tol &&
             std::fabs(c.height_m - person.height_m) < 0.08f;
    });
    EXPECT_TRUE(found) << "no candidate near (" << person.x_m << ", " << person.z_m << ")";
  }
}

SyntheticSceneConfig Scene(std::vector<SyntheticPerson> people) {
  SyntheticSceneConfig s;
  s.people = std::move(people);
  return s;
}

TEST(Subclustering, OnePersonWithArmsIsOneCandidate) {
  const auto s = Scene({{0.0f, 3.0f, 1.80f}});
  const Pipeline p = RunScene(s);
  ExpectPeopleAt(p.result.people, s, 0.10f);
  EXPECT_EQ(p.result.split, 0);
}

TEST(Subclustering, TwoPeopleShoulderToShoulderAreSplit) {
  for (float gap : {0.45f, 0.55f}) {
    const auto s = Scene({{-gap / 2, 3.2f, 1.78f}, {gap / 2, 3.2f, 1.70f}});
    const Pipeline p = RunScene(s);
    ASSERT_EQ(p.clusters.size(), 1u) << "the two touch: one Euclidean cluster (gap " << gap << ")";
    ExpectPeopleAt(p.result.people, s, 0.10f);
    EXPECT_EQ(p.result.split, 1);
  }
}

TEST(Subclustering, OneBehindTheOtherSplitsIn2D) {
  // Side by side in depth, overlapping in x: PCL's 1-D map along x cannot split these.
  const auto s = Scene({{0.0f, 2.9f, 1.65f}, {0.30f, 3.45f, 1.85f}});
  const Pipeline p = RunScene(s);
  ExpectPeopleAt(p.result.people, s, 0.12f);
}

TEST(Subclustering, DefaultSceneGivesItsFivePeople) {
  const auto s = DefaultSyntheticScene();
  const Pipeline p = RunScene(s);
  ExpectPeopleAt(p.result.people, s, 0.10f);  // the 0.75 m box is too short to be anyone
}

TEST(Subclustering, TooTallAndTooShortObjectsAreDropped) {
  SyntheticSceneConfig s = Scene({{0.0f, 3.0f, 1.75f}});
  s.boxes = {{-1.2f, 3.5f, 0.3f, 0.3f, 2.6f, {200, 200, 200}},  // pillar
             {1.2f, 3.0f, 0.6f, 0.6f, 1.0f, {100, 60, 20}}};    // cabinet
  const Pipeline p = RunScene(s);
  ExpectPeopleAt(p.result.people, s, 0.10f);
}

TEST(Subclustering, APersonCutInTwoIsMerged) {
  SyntheticSceneConfig s = Scene({{0.0f, 3.0f, 1.75f}});
  Pipeline p;
  p.cloud = VoxelGridFilter(RenderSyntheticScene(s), VoxelGridConfig{}).cloud;
  GroundPlane::FromCoefficients(test::TrueFloor(s), &p.ground);
  // An occluder hides the person between 0.9 and 1.2 m: legs and upper body fall apart.
  std::vector<int> above;
  for (int i : AboveGroundIndices(p.cloud, p.ground, 0.12f)) {
    const float h = p.ground.HeightOf(p.cloud[i].getVector3fMap());
    if (h < 0.9f || h > 1.2f) above.push_back(i);
  }
  ClusterConfig cc;
  cc.min_points = 10;
  const auto clusters = EuclideanClusters(p.cloud, above, cc);
  ASSERT_EQ(clusters.size(), 2u);
  const SubclusterResult r = SubclusterPeople(p.cloud, clusters, p.ground, SubclusterConfig{});
  EXPECT_EQ(r.merged, 1);
  ExpectPeopleAt(r.people, s, 0.10f);
}

TEST(Subclustering, LimitsAreConfigurable) {
  const auto s = Scene({{0.0f, 3.0f, 1.55f}});
  SubclusterConfig cfg;
  cfg.min_height_m = 1.6f;
  EXPECT_TRUE(RunScene(s, cfg).result.people.empty());
  cfg = SubclusterConfig{};
  cfg.max_width_m = 0.3f;  // a person with arms is ~0.6 m wide
  EXPECT_TRUE(RunScene(s, cfg).result.people.empty());
  std::string error;
  cfg.max_width_m = 0.0f;
  EXPECT_FALSE(cfg.IsValid(&error));
  EXPECT_NE(error.find("max_width_m"), std::string::npos);
}

}  // namespace
}  // namespace pptrack
