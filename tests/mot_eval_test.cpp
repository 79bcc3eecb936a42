#include "pipeline/report/mot_eval.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "pipeline/report/mot_io.hpp"

namespace pptrack {
namespace {

std::vector<MotObject> Walk(int id, int first, int last, float y, float dx = 0.0f) {
  std::vector<MotObject> v;
  for (int f = first; f <= last; ++f) v.push_back({f, id, {0.5f * f + dx, y}});
  return v;
}

std::vector<MotObject> Cat(std::vector<MotObject> a, const std::vector<MotObject>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

TEST(MotEval, PerfectTracking) {
  const auto gt = Cat(Walk(1, 1, 5, 0.0f), Walk(2, 1, 5, 2.0f));
  const auto hyp = Cat(Walk(7, 1, 5, 0.0f), Walk(9, 1, 5, 2.0f));
  const MotMetrics m = EvaluateMot(gt, hyp, 0.5f);
  EXPECT_EQ(m.gt, 10);
  EXPECT_EQ(m.matches, 10);
  EXPECT_DOUBLE_EQ(m.mota, 1.0);
  EXPECT_DOUBLE_EQ(m.motp_m, 0.0);
  EXPECT_DOUBLE_EQ(m.idf1, 1.0);
  EXPECT_EQ(m.mostly_tracked, 2);
  EXPECT_EQ(m.id_switches + m.fragmentations + m.false_positives + m.misses, 0);
}

TEST(MotEval, MotpIsTheMeanMatchDistance) {
  const MotMetrics m = EvaluateMot(Walk(1, 1, 4, 0.0f), Walk(3, 1, 4, 0.1f), 0.5f);
  EXPECT_NEAR(m.motp_m, 0.1, 1e-6);
  EXPECT_DOUBLE_EQ(m.mota, 1.0);
}

TEST(MotEval, AnIdentitySwitch) {
  // One person for 6 frames; the tracker calls it A for 3 frames and B for 3.
  const auto hyp = Cat(Walk(10, 1, 3, 0.0f), Walk(11, 4, 6, 0.0f));
  const MotMetrics m = EvaluateMot(Walk(1, 1, 6, 0.0f), hyp, 0.5f);
  EXPECT_EQ(m.id_switches, 1);
  EXPECT_EQ(m.fragmentations, 0);
  EXPECT_NEAR(m.mota, 1.0 - 1.0 / 6.0, 1e-12);
  // IDF1: the best pairing keeps 3 of 6 frames: IDTP 3, IDFN 3, IDFP 3 → 6 / 12.
  EXPECT_EQ(m.idtp, 3);
  EXPECT_EQ(m.idfn, 3);
  EXPECT_EQ(m.idfp, 3);
  EXPECT_DOUBLE_EQ(m.idf1, 0.5);
}

TEST(MotEval, AFragmentationAndItsMisses) {
  // Tracked in frames 1–2 and 5–6 under one identity, lost in 3–4.
  const auto hyp = Cat(Walk(4, 1, 2, 0.0f), Walk(4, 5, 6, 0.0f));
  const MotMetrics m = EvaluateMot(Walk(1, 1, 6, 0.0f), hyp, 0.5f);
  EXPECT_EQ(m.misses, 2);
  EXPECT_EQ(m.fragmentations, 1);
  EXPECT_EQ(m.id_switches, 0);
  EXPECT_NEAR(m.mota, 1.0 - 2.0 / 6.0, 1e-12);
  EXPECT_EQ(m.partially_tracked, 1);  // 4 of 6 frames: between 20 % and 80 %
}

TEST(MotEval, AFalsePositiveAndAMiss) {
  // The hypothesis is 1 m off: beyond 0.5 m it matches nothing.
  const MotMetrics m = EvaluateMot(Walk(1, 1, 2, 0.0f), Walk(2, 1, 2, 1.0f), 0.5f);
  EXPECT_EQ(m.false_positives, 2);
  EXPECT_EQ(m.misses, 2);
  EXPECT_DOUBLE_EQ(m.mota, 1.0 - 4.0 / 2.0);
  EXPECT_EQ(m.mostly_lost, 1);
  EXPECT_DOUBLE_EQ(m.idf1, 0.0);
  // With a looser threshold the same pair matches.
  EXPECT_DOUBLE_EQ(EvaluateMot(Walk(1, 1, 2, 0.0f), Walk(2, 1, 2, 1.0f), 1.5f).mota, 1.0);
}

TEST(MotEval, KeepsTheEstablishedCorrespondenceOverACloserNewcomer) {
  // gt 1 tracked by A; in frame 3 hypothesis B appears closer to gt 1 than A: no switch, B is FP.
  std::vector<MotObject> hyp = Walk(1, 1, 3, 0.3f);
  hyp.push_back({3, 2, {1.5f, 0.05f}});
  const MotMetrics m = EvaluateMot(Walk(7, 1, 3, 0.0f), hyp, 0.5f);
  EXPECT_EQ(m.id_switches, 0);
  EXPECT_EQ(m.false_positives, 1);
}

TEST(MotIo, ReadsTheFilesAndNamesMalformedLines) {
  const std::string dir = ::testing::TempDir();
  std::ofstream(dir + "gt.csv") << "frame,t,id,x,y,height,visible,u,v,w,h\n"
                                   "0,0.0,0,1.0,2.0,1.7,1.0,10,20,30,40\n"
                                   "0,0.0,1,3.0,2.0,1.7,0.0,,,,\n"
                                   "1,0.033,0,1.1,2.0,1.7,0.5,10,20,30,40\n";
  std::vector<MotObject> gt;
  std::string error;
  ASSERT_TRUE(ReadGroundTruthCsv(dir + "gt.csv", 0.0f, &gt, &error)) << error;
  EXPECT_EQ(gt.size(), 2u);  // the invisible person is not an object to track
  ASSERT_TRUE(ReadGroundTruthCsv(dir + "gt.csv", 0.6f, &gt, &error));
  EXPECT_EQ(gt.size(), 1u);
  std::ofstream(dir + "bad.csv") << "frame,t,id,x,y,height,visible\n0,0,0,1,2,1.7,1\n0,0,x,1\n";
  EXPECT_FALSE(ReadGroundTruthCsv(dir + "bad.csv", 0.0f, &gt, &error));
  EXPECT_NE(error.find("bad.csv:3: malformed row"), std::string::npos) << error;
  std::ofstream(dir + "t.csv") << "frame,id,x,y,is_target\n0,5,1.0,2.0,1\n";
  std::vector<MotObject> hyp;
  ASSERT_TRUE(ReadTracksCsv(dir + "t.csv", &hyp, &error)) << error;
  ASSERT_EQ(hyp.size(), 1u);
  EXPECT_EQ(hyp[0].id, 5);
  EXPECT_FALSE(ReadTracksCsv(dir + "gt.csv", &hyp, &error));
  EXPECT_NE(error.find(":1: expected the header"), std::string::npos);
  EXPECT_FALSE(ReadTracksCsv(dir + "missing.csv", &hyp, &error));
}

// Found by fuzzing (tests/fuzz/corpus/{ground_truth,tracks}/finding-*): an id beyond int overflowed
// when stored, a field holding a NUL byte was read as 0, 9e99 became an infinite position.
TEST(MotIo, NumbersThatDoNotFitTheirTypeAreMalformed) {
  const std::string dir = ::testing::TempDir();
  std::vector<MotObject> out;
  std::string error;
  std::ofstream(dir + "big_id.csv")
      << "frame,t,id,x,y,height,visible\n0,0,88888888888888,1,2,1.7,1\n";
  EXPECT_FALSE(ReadGroundTruthCsv(dir + "big_id.csv", 0.0f, &out, &error));
  EXPECT_NE(error.find("big_id.csv:2: malformed row"), std::string::npos) << error;
  std::ofstream(dir + "half.csv") << "frame,t,id,x,y,height,visible\n0.5,0,1,1,2,1.7,1\n";
  EXPECT_FALSE(ReadGroundTruthCsv(dir + "half.csv", 0.0f, &out, &error));
  std::ofstream(dir + "nul.csv", std::ios::binary)
      << "frame,id,x,y\n0," << std::string(1, '\0') << "7,1,2\n";
  EXPECT_FALSE(ReadTracksCsv(dir + "nul.csv", &out, &error));
  EXPECT_NE(error.find("nul.csv:2: malformed row"), std::string::npos) << error;
  std::ofstream(dir + "far.csv") << "frame,id,x,y\n0,1,9e99,2\n";
  EXPECT_FALSE(ReadTracksCsv(dir + "far.csv", &out, &error));
  std::ofstream(dir + "ok.csv") << "frame,id,x,y\n3,1,-12.5,2e2\n";
  ASSERT_TRUE(ReadTracksCsv(dir + "ok.csv", &out, &error)) << error;
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].frame, 3);
  EXPECT_FLOAT_EQ(out[0].position.y(), 200.0f);
}

}  // namespace
}  // namespace pptrack
