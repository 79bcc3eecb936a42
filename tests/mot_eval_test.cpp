#include "pipeline/report/mot_eval.hpp"

#include <gtest/gtest.h>

#include <cmath>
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

// py-motmetrics' own hand-worked sequence (its test of the accumulator's events: all false
// positives; all misses; a match; two switches; history kept over a closer new pairing; no data),
// recast as floor positions whose distances are the ones of its distance matrices. Its published
// figures: MOTA 1 − (2 + 2 + 2) / 8, MOTP 11.1 / 6.
TEST(MotEval, PyMotmetricsHandWorkedSequence) {
  const int a = 10, b = 11;
  const std::vector<MotObject> gt = {
      {1, 1, {0, 0}}, {1, 2, {3, 0}},                    // all miss
      {2, 1, {0, 0}}, {2, 2, {0.8710287f, 0.9286214f}},  // d(1,a) 1, d(1,b) .5, d(2,a) .3, d(2,b) 1
      {3, 1, {0, 0}}, {3, 2, {20, 0}},                   // d(1,a) .2, d(2,b) .1, the rest far
      {4, 1, {0, 0}}, {4, 2, {6, 0}}};                   // d(1,a) 5, d(1,b) 1, d(2,a) 1, d(2,b) 5
  const std::vector<MotObject> hyp = {{0, a, {0, 0}},       {0, b, {1, 0}},  // all false positives
                                      {2, a, {0.6f, 0.8f}}, {2, b, {0.5f, 0}}, {3, a, {0.2f, 0}},
                                      {3, b, {20.1f, 0}},   {4, a, {5, 0}},    {4, b, {1, 0}}};
  const MotMetrics m = EvaluateMot(gt, hyp, 6.0f);  // every distance given is a possible pairing
  EXPECT_EQ(m.gt, 8);
  EXPECT_EQ(m.hypotheses, 8);
  EXPECT_EQ(m.matches, 6);
  EXPECT_EQ(m.false_positives, 2);
  EXPECT_EQ(m.misses, 2);
  EXPECT_EQ(m.id_switches, 2);  // frame 3: 1 → a and 2 → b after 1 → b and 2 → a
  EXPECT_NEAR(m.mota, 1.0 - (2 + 2 + 2) / 8.0, 1e-12);
  EXPECT_NEAR(m.motp_m, 11.1 / 6.0, 1e-5);  // frame 4 keeps 1 → a, 2 → b at 5 m each
  // IDF1 (Ristani): 1 ↔ a and 2 ↔ b are together in 3 frames each: IDTP 6 of 8 and 8.
  EXPECT_EQ(m.idtp, 6);
  EXPECT_NEAR(m.idf1, 12.0 / 16.0, 1e-12);
}

// MOTChallenge's ignore regions: a person too little visible to be required. A track on one is
// neither a true nor a false positive; an ignore region without a track is no miss.
TEST(MotEval, IgnoreRegionsAreNeitherFoundNorMissed) {
  std::vector<MotObject> gt = Cat(Walk(1, 1, 6, 0.0f), Walk(2, 1, 6, 2.0f));
  for (auto& o : gt) o.ignore = o.id == 2 && (o.frame == 3 || o.frame == 4);  // 2 hidden
  std::vector<MotObject> gt_hidden_too = gt;
  for (auto& o : gt_hidden_too) o.ignore = o.ignore || (o.id == 1 && o.frame == 6);
  const auto hyp = Cat(Walk(7, 1, 6, 0.0f), Walk(9, 1, 6, 2.0f));  // both tracks throughout
  MotMetrics m = EvaluateMot(gt, hyp, 0.5f);
  EXPECT_EQ(m.gt, 10);
  EXPECT_EQ(m.ignored, 2);
  EXPECT_EQ(m.hypotheses, 10);
  EXPECT_EQ(m.false_positives + m.misses + m.id_switches, 0);
  EXPECT_DOUBLE_EQ(m.mota, 1.0);
  EXPECT_DOUBLE_EQ(m.idf1, 1.0);
  // Ground truth 1 hidden in frame 6 and untracked there: no miss.
  m = EvaluateMot(gt_hidden_too, Cat(Walk(7, 1, 5, 0.0f), Walk(9, 1, 6, 2.0f)), 0.5f);
  EXPECT_EQ(m.gt, 9);
  EXPECT_EQ(m.misses, 0);
  // Left out instead (the old way), the track on the hidden person is two false positives.
  std::vector<MotObject> dropped;
  for (const auto& o : gt)
    if (!o.ignore) dropped.push_back(o);
  m = EvaluateMot(dropped, hyp, 0.5f);
  EXPECT_EQ(m.false_positives, 2);
  EXPECT_EQ(m.ignored, 0);
  // A hypothesis between a person and an ignore region goes to the nearer (minimum total
  // distance); the person keeps the track that is on it.
  gt = {{1, 1, {0, 0}}, {1, 2, {0.6f, 0}, true}};
  m = EvaluateMot(gt, {{1, 5, {0.05f, 0}}, {1, 6, {0.5f, 0}}}, 0.5f);
  EXPECT_EQ(m.matches, 1);
  EXPECT_EQ(m.ignored, 1);
  EXPECT_EQ(m.false_positives, 0);
}

TEST(MotEval, BelowVisibleThresholdIsAnIgnoreRegionOrLeftOut) {
  MotObject o;
  ASSERT_TRUE(GroundTruthObject(3, 1, {1, 2}, 0.5f, 0.25f, BelowVisible::kIgnore, &o));
  EXPECT_FALSE(o.ignore);
  ASSERT_TRUE(GroundTruthObject(3, 1, {1, 2}, 0.1f, 0.25f, BelowVisible::kIgnore, &o));
  EXPECT_TRUE(o.ignore);
  ASSERT_TRUE(GroundTruthObject(3, 1, {1, 2}, 0.0f, 0.0f, BelowVisible::kIgnore, &o));
  EXPECT_TRUE(o.ignore);  // nothing of it visible
  EXPECT_FALSE(GroundTruthObject(3, 1, {1, 2}, 0.1f, 0.25f, BelowVisible::kDrop, &o));
}

// py-motmetrics: mostly tracked ≥ 80 %, mostly lost < 20 %: exactly 20 % is partially tracked.
TEST(MotEval, MostlyTrackedAndMostlyLostBoundaries) {
  const MotMetrics fifth = EvaluateMot(Walk(1, 1, 5, 0.0f), Walk(4, 1, 1, 0.0f), 0.5f);
  EXPECT_EQ(fifth.mostly_lost, 0);
  EXPECT_EQ(fifth.partially_tracked, 1);
  const MotMetrics four = EvaluateMot(Walk(1, 1, 5, 0.0f), Walk(4, 1, 4, 0.0f), 0.5f);
  EXPECT_EQ(four.mostly_tracked, 1);
  const MotMetrics none = EvaluateMot(Walk(1, 1, 6, 0.0f), Walk(4, 1, 1, 0.0f), 0.5f);
  EXPECT_EQ(none.mostly_lost, 1);  // 1 of 6 < 20 %
}

// Without ground truth MOTA is undefined, as is MOTP without a match (py-motmetrics: NaN).
TEST(MotEval, UndefinedFiguresAreNaN) {
  const MotMetrics empty = EvaluateMot({}, Walk(4, 1, 3, 0.0f), 0.5f);
  EXPECT_TRUE(std::isnan(empty.mota));
  EXPECT_TRUE(std::isnan(empty.motp_m));
  EXPECT_EQ(empty.false_positives, 3);
  EXPECT_DOUBLE_EQ(empty.idf1, 0.0);
  EXPECT_TRUE(std::isnan(EvaluateMot({}, {}, 0.5f).idf1));
  const MotMetrics unmatched = EvaluateMot(Walk(1, 1, 3, 0.0f), {}, 0.5f);
  EXPECT_DOUBLE_EQ(unmatched.mota, 0.0);
  EXPECT_TRUE(std::isnan(unmatched.motp_m));
  EXPECT_NE(empty.BriefReport().find("MOTA nan"), std::string::npos) << empty.BriefReport();
}

TEST(MotIo, AnIdTwiceInOneFrameIsAnErrorNamingTheLine) {
  const std::string dir = ::testing::TempDir();
  std::vector<MotObject> out;
  std::string error;
  std::ofstream(dir + "dup.csv") << "frame,id,x,y,is_target\n0,5,1,2,1\n0,6,1,3,0\n1,5,1,2,1\n"
                                    "1,5,4,4,0\n";
  EXPECT_FALSE(ReadTracksCsv(dir + "dup.csv", &out, &error));
  EXPECT_NE(error.find("dup.csv:5: id 5 is twice in frame 1 (also on line 4)"), std::string::npos)
      << error;
  std::ofstream(dir + "dup_gt.csv") << "frame,t,id,x,y,height,visible\n2,0,3,1,2,1.7,0\n"
                                       "2,0,3,1,2,1.7,1\n";
  EXPECT_FALSE(ReadGroundTruthCsv(dir + "dup_gt.csv", 0.25f, &out, &error, BelowVisible::kDrop));
  EXPECT_NE(error.find("dup_gt.csv:3: id 3 is twice in frame 2"), std::string::npos) << error;
}

TEST(MotIo, ReadsTheFilesAndNamesMalformedLines) {
  const std::string dir = ::testing::TempDir();
  std::ofstream(dir + "gt.csv") << "frame,t,id,x,y,height,visible,u,v,w,h\n"
                                   "0,0.0,0,1.0,2.0,1.7,1.0,10,20,30,40\n"
                                   "0,0.0,1,3.0,2.0,1.7,0.0,,,,\n"
                                   "1,0.033,0,1.1,2.0,1.7,0.5,10,20,30,40\n";
  std::vector<MotObject> gt;
  std::string error;
  auto counted = [](const std::vector<MotObject>& v) {
    return std::count_if(v.begin(), v.end(), [](const MotObject& o) { return !o.ignore; });
  };
  ASSERT_TRUE(ReadGroundTruthCsv(dir + "gt.csv", 0.0f, &gt, &error)) << error;
  EXPECT_EQ(gt.size(), 3u);
  EXPECT_EQ(counted(gt), 2);  // the invisible person is an ignore region, not an object to track
  ASSERT_TRUE(ReadGroundTruthCsv(dir + "gt.csv", 0.6f, &gt, &error));
  EXPECT_EQ(counted(gt), 1);
  ASSERT_TRUE(ReadGroundTruthCsv(dir + "gt.csv", 0.6f, &gt, &error, BelowVisible::kDrop));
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
