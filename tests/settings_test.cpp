// The settings table and the YAML config file as library code: what `pptrack track --config`,
// a ROS node's parameters or any other caller read, without the command line.
#include "pipeline/settings.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>

namespace pptrack {
namespace {

std::string Write(const std::string& name, const std::string& text) {
  const char* tmp = std::getenv("TEST_TMPDIR");
  const std::string path =
      (std::filesystem::path(tmp ? tmp : "/tmp") / ("settings_test_" + name)).string();
  std::ofstream(path) << text;
  return path;
}

TEST(Settings, EveryKeyIsUniqueInAKnownSectionAndItsDefaultReadsBackUnchanged) {
  std::set<std::string> keys;
  const auto& sections = SettingSections();
  for (const SettingField& f : SettingFields()) {
    EXPECT_TRUE(keys.insert(f.key).second) << f.key << " twice";
    EXPECT_NE(std::find(sections.begin(), sections.end(), f.section), sections.end()) << f.key;
    EXPECT_FALSE(f.help.empty()) << f.key;
    Settings s;
    const std::string before = f.get(s);
    if (before.empty()) continue;  // unset: derived or automatic
    std::string error;
    ASSERT_TRUE(f.set(s, before, &error)) << f.key << ": " << error;
    EXPECT_EQ(f.get(s), before) << f.key;
  }
  EXPECT_GT(keys.size(), 80u);
}

TEST(Settings, AFileSetsStagesBySectionOrAtTheTopAndTheVoxelRuleFillsTheRest) {
  const std::string path = Write("ok.yaml",
                                 "voxel:\n  voxel: 0.03\nground:\n  ground-band: 0.2\n"
                                 "tracker:\n  gamma: 0.5\n  no-appearance: true\n"
                                 "hog-scales: [1, 1.2]\nmap:\n  map-at-once: true\n"
                                 "control:\n  # follow-distance: 2\n");
  Settings s;
  std::string error;
  ASSERT_TRUE(LoadSettingsFile(path, &s, &error)) << error;
  TrackingConfig t;
  ASSERT_TRUE(s.Resolve(&t, &error)) << error;
  EXPECT_FLOAT_EQ(t.detection.voxel.leaf_size_m, 0.03f);
  EXPECT_FLOAT_EQ(t.detection.ground.inlier_band_m, 0.2f);  // given
  EXPECT_FLOAT_EQ(t.detection.cluster.tolerance_m, 0.06f);  // 2 × voxel
  EXPECT_EQ(t.detection.ground.min_inliers, int(300 * 0.06f / 0.03f));
  EXPECT_FLOAT_EQ(t.detection.person.bin_size_m, 0.03f);
  EXPECT_FLOAT_EQ(t.tracker.gamma, 0.5f);
  EXPECT_FALSE(t.tracker.use_appearance);
  EXPECT_EQ(t.detection.hog.scales, (std::vector<float>{1.0f, 1.2f}));
  EXPECT_FALSE(s.navigation.map_spread);
  EXPECT_FLOAT_EQ(s.navigation.control.follow_distance_m, ControlConfig{}.follow_distance_m);
  EXPECT_TRUE(t.detection.use_hog);
  EXPECT_EQ(t.detection.hog.kind, HogClassifierKind::kPptrack);  // auto without an SVM file
}

TEST(Settings, BadFilesAndValuesNameTheFileTheLineAndTheKey) {
  Settings s;
  std::string error;
  EXPECT_FALSE(LoadSettingsFile(Write("typo.yaml", "gamma: 0.5\ngama: 0.4\n"), &s, &error));
  EXPECT_NE(error.find("typo.yaml:2: unknown key 'gama'"), std::string::npos) << error;
  EXPECT_FALSE(LoadSettingsFile(Write("nan.yaml", "tracker:\n  alpha: lots\n"), &s, &error));
  EXPECT_NE(error.find("nan.yaml:2: 'alpha': expected a number, got 'lots'"), std::string::npos)
      << error;
  EXPECT_FALSE(LoadSettingsFile(Write("flag.yaml", "unknown-free: sometimes\n"), &s, &error));
  EXPECT_NE(error.find("'unknown-free': expected true or false"), std::string::npos) << error;
  EXPECT_FALSE(LoadSettingsFile(Write("yaml.yaml", "voxel: [0.1\n"), &s, &error));
  EXPECT_NE(error.find("yaml.yaml:"), std::string::npos) << error;
  EXPECT_FALSE(LoadSettingsFile(Write("list.yaml", "- a\n- b\n"), &s, &error));
  EXPECT_NE(error.find("a config file is a map"), std::string::npos) << error;
  EXPECT_FALSE(LoadSettingsFile("/nonexistent/pptrack.yaml", &s, &error));
  EXPECT_NE(error.find("cannot open the config file"), std::string::npos) << error;
  EXPECT_FALSE(FindSetting("ground")->set(s, "1,2,3", &error));
  EXPECT_NE(error.find("four comma-separated numbers"), std::string::npos) << error;
  EXPECT_FALSE(FindSetting("particles")->set(s, "12.5", &error));
  EXPECT_FALSE(FindSetting("classifier")->set(s, "svm", &error));
}

TEST(Settings, ResolveChoosesTheClassifierAndRefusesWhatNoStageTakes) {
  TrackingConfig t;
  std::string error;
  Settings with_svm;
  with_svm.tracking.detection.hog.svm_path = "model.yaml";
  ASSERT_TRUE(with_svm.Resolve(&t, &error)) << error;
  EXPECT_EQ(t.detection.hog.kind, HogClassifierKind::kPcl);  // auto with an SVM file
  Settings pcl;
  pcl.classifier = "pcl";
  EXPECT_FALSE(pcl.Resolve(&t, &error));
  EXPECT_NE(error.find("--svm FILE"), std::string::npos) << error;
  pcl.classifier = "none";
  ASSERT_TRUE(pcl.Resolve(&t, &error)) << error;
  EXPECT_FALSE(t.detection.use_hog);
  pcl.tracking.detection.voxel.leaf_size_m = -1;
  EXPECT_FALSE(pcl.Resolve(&t, &error));
  EXPECT_NE(error.find("--voxel"), std::string::npos);
  Settings limits;
  limits.tracking.detection.person.max_height_m = 1.0f;  // below min-height
  EXPECT_FALSE(limits.Resolve(&t, &error));
}

TEST(Settings, EntriesThatAreNoSettingAreHandedBackToTheCaller) {
  const std::string path = Write("rest.yaml", "run:\n  out: o\n  seed: 7\noutput:\n  view: true\n");
  std::vector<ConfigEntry> entries, rest;
  std::string error;
  ASSERT_TRUE(ReadConfigEntries(path, &entries, &error)) << error;
  Settings s;
  ASSERT_TRUE(ApplyConfigEntries(path, entries, &s, &rest, &error)) << error;
  EXPECT_EQ(s.tracking.tracker.seed, 7u);
  ASSERT_EQ(rest.size(), 2u);
  EXPECT_EQ(rest[0].key, "out");
  EXPECT_EQ(rest[0].line, 2);
  EXPECT_EQ(rest[1].key, "view");
  EXPECT_EQ(rest[1].value, "true");
}

}  // namespace
}  // namespace pptrack

namespace pptrack {
namespace {

// --intrinsics takes the image size too (a TUM folder of any size is read through it).
TEST(Settings, IntrinsicsTakeTheImageSize) {
  Settings s;
  const SettingField* f = FindSetting("intrinsics");
  ASSERT_TRUE(f);
  std::string error;
  ASSERT_TRUE(f->set(s, "262.5,262.5,159.75,119.75,320,240", &error)) << error;
  const CameraIntrinsics& k = s.tracking.detection.intrinsics;
  EXPECT_EQ(k.width, 320);
  EXPECT_EQ(k.height, 240);
  EXPECT_FLOAT_EQ(k.fx, 262.5f);
  EXPECT_EQ(f->get(s), "262.5,262.5,159.75,119.75,320,240");
  ASSERT_TRUE(f->set(s, "525,525,319.5,239.5", &error));
  EXPECT_EQ(k.width, 320) << "four numbers leave the size as it was";
  for (const char* bad : {"1,2,3", "1,2,3,4,0,240", "1,2,3,4,320.5,240", "1,2,3,4,320"})
    EXPECT_FALSE(f->set(s, bad, &error)) << bad;
  EXPECT_NE(error.find("fx,fy,cx,cy,width,height"), std::string::npos) << error;
}

}  // namespace
}  // namespace pptrack
