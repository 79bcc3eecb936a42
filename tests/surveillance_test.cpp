// The control centre (cooperative-surveillance.txt §2.2–§2.3): sightings merged across cameras,
// intruders identified against tag positions, and the hand-off message.
#include "pipeline/surveil/surveillance.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace pptrack {
namespace {

std::string Write(const std::string& name, const std::string& text) {
  const std::string p = (std::filesystem::temp_directory_path() / name).string();
  std::ofstream(p) << text;
  return p;
}

TEST(TagStream, ReadsFixesAndNamesBadLines) {
  std::vector<TagFix> fixes;
  std::string error;
  ASSERT_TRUE(ReadTagStream(Write("pptrack_tags.txt",
                                  "# t, tag, x, y\n0.0, alice, 1.0, 2.0\n0.5 bob 4 4\n\n"
                                  "1.0, alice, 1.5, 2.0  # walking\n"),
                            &fixes, &error))
      << error;
  ASSERT_EQ(fixes.size(), 3u);
  EXPECT_EQ(fixes[1].tag, "bob");
  const std::vector<TagFix> at = TagsAt(fixes, 1.2, 1.0);
  ASSERT_EQ(at.size(), 2u);
  EXPECT_FLOAT_EQ(at[0].xy.x(), 1.5f) << "alice's latest";
  EXPECT_EQ(TagsAt(fixes, 3.0, 1.0).size(), 0u) << "all too old";
  EXPECT_FALSE(ReadTagStream(Write("pptrack_tags.txt", "0, a, 1\n"), &fixes, &error));
  EXPECT_NE(error.find(":1: expected t, tag, x, y"), std::string::npos) << error;
  EXPECT_FALSE(
      ReadTagStream(Write("pptrack_tags.txt", "1, a, 1, 1\n0, a, 1, 1\n"), &fixes, &error));
  EXPECT_NE(error.find(":2: time goes back"), std::string::npos) << error;
  EXPECT_FALSE(ReadTagStream(Write("pptrack_tags.txt", "0, a, nan, 1\n"), &fixes, &error));
  EXPECT_FALSE(ReadTagStream("/nonexistent/tags", &fixes, &error));
}

TEST(Surveillance, MergesOnePersonSeenByTwoCamerasAndFindsTheIntruder) {
  std::vector<CameraSighting> s = {{"A", {}, {1.0f, 1.0f}, {}},
                                   {"B", {}, {1.2f, 0.9f}, {}},
                                   {"A", {}, {1.3f, 1.1f}, {}},  // another person, near, camera A
                                   {"B", {}, {5.0f, 5.0f}, {}},
                                   {"A", {}, {9.0f, 2.0f}, {}}};
  std::vector<LocalisedPerson> people = MergeSightings(s, 0.5f);
  ASSERT_EQ(people.size(), 4u) << "A's two sightings stay two people; B's near one merges once";
  int merged = 0;
  for (const LocalisedPerson& p : people) merged += p.sightings.size() == 2;
  EXPECT_EQ(merged, 1);
  // Two tags: one at the merged pair, one at (9, 2); (5, 5) and one of the near pair have none.
  IdentifyIntruders(&people, {{0, "alice", {1.1f, 1.0f}}, {0, "bob", {9.2f, 2.1f}}}, 0.8f);
  int intruders = 0;
  for (const LocalisedPerson& p : people) {
    intruders += p.intruder;
    if ((p.xy - Eigen::Vector2f(5, 5)).norm() < 0.1f) {
      EXPECT_TRUE(p.intruder);
    }
    if ((p.xy - Eigen::Vector2f(9, 2)).norm() < 0.1f) {
      EXPECT_EQ(p.tag, "bob");
    }
  }
  EXPECT_EQ(intruders, 2) << "the stranger at (5, 5) and the second person by alice";
}

TEST(HandOffMessage, RoundTripsAndRefusesWhatIsMalformedOrOfAnotherVersion) {
  HandOff h;
  h.t = 12.5;
  h.xy = {3.25f, -1.5f};
  h.camera = "corner";
  h.model.bins[3] = 0.75f, h.model.bins[10] = 0.25f;
  const std::string text = HandOffToJson(h);
  HandOff back;
  std::string error;
  ASSERT_TRUE(HandOffFromJson(text, &back, &error)) << error;
  EXPECT_DOUBLE_EQ(back.t, 12.5);
  EXPECT_FLOAT_EQ(back.xy.y(), -1.5f);
  EXPECT_EQ(back.camera, "corner");
  EXPECT_FLOAT_EQ(back.model.bins[3], 0.75f);
  auto refused = [&](const std::string& bad, const std::string& message) {
    EXPECT_FALSE(HandOffFromJson(bad, &back, &error)) << bad;
    EXPECT_NE(error.find(message), std::string::npos) << error;
  };
  refused("{not json", "not a JSON object");
  refused("[1,2]", "not a JSON object");
  std::string v2 = text;
  v2.replace(v2.find("\"version\":1"), 11, "\"version\":2");
  refused(v2, "version 2, this build reads version 1");
  refused(R"({"version":1,"t":"x","x":0,"y":0,"camera":"c","model":[]})", "\"t\" is not a finite");
  refused(R"({"version":1,"t":0,"x":0,"y":0,"camera":"c","model":[1]})", "is not an array of");
  std::string negative = text;
  negative.replace(negative.find("0.75"), 4, "-0.7");
  refused(negative, "is not a number >= 0");
  std::string unnormalised = text;
  unnormalised.replace(unnormalised.find("0.75"), 4, "0.95");
  refused(unnormalised, "sum to");
  refused(R"({"t":0})", "no integer \"version\"");
}

}  // namespace
}  // namespace pptrack
