// The robot side of the hand-off (cooperative-surveillance.txt §3): stochastic ellipses find the
// handed-over person, the colour particle filter keeps them, the decider acts after α frames.
#include "people/colour_target.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace pptrack {
namespace {

// A 320 × 240 view: grass below, a grey wall above, a person at (cx, 150) 90 px tall with a
// `top` and `legs` colour; optionally a second person in other colours.
RgbImage View(float cx, std::uint8_t seed, bool target = true, float other_cx = -1) {
  RgbImage img;
  img.width = 320, img.height = 240;
  img.rgb.resize(std::size_t(img.width) * img.height * 3);
  auto put = [&](int u, int v, int r, int g, int b) {
    if (u < 0 || v < 0 || u >= img.width || v >= img.height) return;
    std::uint8_t* p = &img.rgb[3 * (std::size_t(v) * img.width + u)];
    p[0] = std::uint8_t(r), p[1] = std::uint8_t(g), p[2] = std::uint8_t(b);
  };
  for (int v = 0; v < img.height; ++v)
    for (int u = 0; u < img.width; ++u) {
      const int n = ((u * 31 + v * 17 + seed * 7) % 23) - 11;  // texture
      if (v < 100)
        put(u, v, 150 + n, 150 + n, 155 + n);
      else
        put(u, v, 60 + n, 130 + n, 50 + n);
    }
  auto person = [&](float x, int tr, int tg, int tb, int lr, int lg, int lb) {
    for (int v = 105; v < 195; ++v)
      for (int u = int(x) - 12; u <= int(x) + 12; ++u) {
        if (v < 118) {
          if (std::abs(u - x) < 7) put(u, v, 220, 180, 150);  // head
        } else if (v < 155) {
          put(u, v, tr, tg, tb);
        } else if (std::abs(u - x) > 2) {
          put(u, v, lr, lg, lb);
        }
      }
  };
  if (target) person(cx, 200, 30, 30, 30, 40, 140);                // red top, blue trousers
  if (other_cx >= 0) person(other_cx, 240, 240, 240, 20, 20, 20);  // white top, black trousers
  return img;
}

ColorHistogram Model() { return ComputeColorHistogram(View(160, 0), {148, 105, 24, 90}); }

TEST(StochasticSearch, FindsTheHandedOverPersonAndNotALookAlikeOrAnEmptyView) {
  const ColorHistogram model = Model();
  StochasticSearchConfig c;
  int found = 0;
  double error = 0;
  for (std::uint32_t seed = 1; seed <= 10; ++seed) {
    std::mt19937 rng(seed);
    const float cx = 60 + 20 * float(seed);
    const SearchResult r =
        StochasticTargetSearch(View(cx, std::uint8_t(seed), true, 300 - cx / 2), model, c, &rng);
    if (!r.found) continue;
    ++found;
    error = std::max(error, double(std::hypot(r.box.cx() - cx, r.box.cy() - 150)));
  }
  std::printf("found in %d of 10 views, worst centre error %.1f px\n", found, error);
  EXPECT_GE(found, 9);
  EXPECT_LT(error, 25.0) << "within a quarter of the person's height";
  // Only the other person in view: not found.
  int false_found = 0;
  for (std::uint32_t seed = 1; seed <= 10; ++seed) {
    std::mt19937 rng(seed);
    false_found += StochasticTargetSearch(View(0, 1, false, 150), model, c, &rng).found;
  }
  EXPECT_LE(false_found, 1);
  StochasticSearchConfig bad;
  bad.regions = 0;
  std::string e;
  EXPECT_FALSE(bad.IsValid(&e));
  std::mt19937 rng(1);
  EXPECT_FALSE(StochasticTargetSearch(View(160, 0), model, bad, &rng).found) << "no regions";
}

// (Where another person passes right behind the target, the background around its head and
// between its legs turns into theirs, and the filter, without a motion model as §3.3 has it,
// was left behind in a test: not asserted here, left for the hand-off scenario.)
TEST(ColourParticleFilter, FollowsTheTargetWithAnotherPersonBeside) {
  const ColorHistogram model = Model();
  ColourFilterConfig c;
  ColourParticleFilter pf(c);
  std::mt19937 rng(3);
  pf.Init({88, 105, 24, 90}, &rng);
  double worst = 0;
  for (int k = 1; k <= 60; ++k) {
    const float cx = 100 + 2.0f * float(k);  // walks right
    const float other = cx + 45;             // a person of other colours walks beside
    const ImageBox b = pf.Step(View(cx, std::uint8_t(k), true, other), model, &rng);
    worst = std::max(worst, double(std::abs(b.cx() - cx)));
  }
  std::printf("colour particle filter: worst |dx| %.1f px over 60 frames\n", worst);
  EXPECT_LT(worst, 15.0);
  EXPECT_LT(pf.distance(), 0.4);
  EXPECT_NEAR(pf.box().height, 90, 20);
}

TEST(MotionDecider, ActsOnlyAfterAlphaFramesAgree) {
  MotionDeciderConfig c;
  c.alpha = 3;
  MotionDecider d(c);
  const ImageBox left{10, 50, 20, 90}, centre{150, 50, 20, 90}, far{155, 80, 10, 50};
  EXPECT_EQ(d.Update(left, 320, 90), RobotMove::kStay);
  EXPECT_EQ(d.Update(left, 320, 90), RobotMove::kStay);
  EXPECT_EQ(d.Update(left, 320, 90), RobotMove::kTurnLeft) << "third agreeing frame";
  EXPECT_EQ(d.Update(centre, 320, 90), RobotMove::kStay) << "a different judgement restarts";
  EXPECT_EQ(d.Update(far, 320, 90), RobotMove::kStay);
  EXPECT_EQ(d.Update(far, 320, 90), RobotMove::kStay);
  EXPECT_EQ(d.Update(far, 320, 90), RobotMove::kForward) << "smaller: it went away";
  EXPECT_EQ(d.Update(far, 320, 90), RobotMove::kForward);
  EXPECT_STREQ(RobotMoveName(RobotMove::kTurnRight), "turn-right");
}

}  // namespace
}  // namespace pptrack
