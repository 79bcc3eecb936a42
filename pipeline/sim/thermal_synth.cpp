#include "pipeline/sim/thermal_synth.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>

namespace pptrack {
namespace {

constexpr int kWidth = 320, kHeight = 240;

// A walking person of height h [px] whose head top is at (cx, top); t is the grey of its
// clothing's middle. The thesis's Fig. 12: two people of one body temperature, so one grey-level
// histogram, but a different distribution of edges. `textured`: a jacket of horizontal bands
// t + 22 / t - 22, 3 px each, and legs apart with a gap that opens and closes with the step;
// plain: the same two greys as an upper and a lower block, legs together. Either way about
// half the torso is at each grey, so the grey histograms match and only the edges differ.
void DrawPerson(cv::Mat* img, float cx, float top, float h, float t, bool textured, float phase) {
  auto rect = [&](float x0, float y0, float x1, float y1, float value) {
    cv::rectangle(*img, cv::Point2f(x0, y0), cv::Point2f(x1, y1), cv::Scalar(value), cv::FILLED);
  };
  const float torso = 0.12f * h, t0 = top + 0.14f * h, t1 = top + 0.55f * h;
  cv::ellipse(*img, cv::Point2f(cx, top + 0.07f * h), cv::Size2f(0.06f * h, 0.07f * h), 0, 0, 360,
              cv::Scalar(t + 30), cv::FILLED);  // head: bare skin, the warmest
  // Sleeved arms, cooler than the torso (clothing insulates them).
  rect(cx - torso - 0.05f * h, top + 0.16f * h, cx - torso, top + 0.48f * h, t - 30);
  rect(cx + torso, top + 0.16f * h, cx + torso + 0.05f * h, top + 0.48f * h, t - 30);
  if (textured) {
    int band = 0;
    for (float y = t0; y < t1; y += 3, ++band)
      rect(cx - torso, y, cx + torso, std::min(y + 3, t1), band % 2 ? t - 22 : t + 22);
    const float gap = 0.015f * h + 0.03f * h * (0.5f + 0.5f * std::sin(phase));
    rect(cx - torso + 0.01f * h, t1, cx - gap, top + h, t - 12);  // legs apart
    rect(cx + gap, t1, cx + torso - 0.01f * h, top + h, t - 12);
  } else {
    const float mid = 0.5f * (t0 + t1);
    rect(cx - torso, t0, cx + torso, mid, t + 22);
    rect(cx - torso, mid, cx + torso, t1, t - 22);
    rect(cx - torso + 0.01f * h, t1, cx + torso - 0.01f * h, top + h, t - 12);
  }
}

ImageBox PersonBox(float cx, float top, float h) {  // head to feet, the torso's width (§4.2)
  return {cx - 0.12f * h, top, 0.24f * h, h};
}

// The static scene: a cool ground with a vertical gradient, warmer blotches, a wall and a path.
cv::Mat Background(std::mt19937* rng) {
  cv::Mat bg(kHeight, kWidth, CV_32F);
  for (int v = 0; v < kHeight; ++v)
    for (int u = 0; u < kWidth; ++u) bg.at<float>(v, u) = 55.0f + 25.0f * v / kHeight;
  std::uniform_real_distribution<float> U(0, 1);
  for (int k = 0; k < 12; ++k) {  // sun-warmed patches, soft
    cv::Mat blob = cv::Mat::zeros(bg.size(), CV_32F);
    cv::circle(blob, cv::Point(int(U(*rng) * kWidth), int(U(*rng) * kHeight)),
               int(10 + 25 * U(*rng)), cv::Scalar(8 + 10 * U(*rng)), cv::FILLED);
    cv::GaussianBlur(blob, blob, cv::Size(0, 0), 8);
    bg += blob;
  }
  cv::rectangle(bg, cv::Point(0, 20), cv::Point(kWidth, 60), cv::Scalar(95), cv::FILLED);  // wall
  cv::rectangle(bg, cv::Point(0, 175), cv::Point(kWidth, 200), cv::Scalar(72), cv::FILLED);
  return bg;
}

}  // namespace

bool ParseThermalCondition(const std::string& name, ThermalCondition* condition) {
  if (name == "s1" || name == "S1") return *condition = ThermalCondition::kS1, true;
  if (name == "s2" || name == "S2") return *condition = ThermalCondition::kS2, true;
  if (name == "s3" || name == "S3") return *condition = ThermalCondition::kS3, true;
  return false;
}

ThermalSequence MakeThermalSequence(ThermalCondition condition, std::uint64_t seed, int frames) {
  std::mt19937 rng(std::uint32_t(seed * 2654435761u + 17));
  const cv::Mat bg = Background(&rng);
  std::normal_distribution<float> noise(0.0f, 2.5f);
  ThermalSequence s;
  s.name = condition == ThermalCondition::kS1   ? "S1"
           : condition == ThermalCondition::kS2 ? "S2"
                                                : "S3";
  const float h = 90, t = 185;  // the target: 60 px tall, jacket 207 / 163, head 215, legs 173
  for (int k = 0; k < frames; ++k) {
    const float f = float(k) / std::max(1, frames - 1);  // 0 … 1 over the sequence
    cv::Mat img = bg.clone();
    float cx = 0, top = 110;
    ImageBox other;
    switch (condition) {
      case ThermalCondition::kS1: {  // a vehicle drives behind the target: bonnet, doors and
        cx = 110 + 70 * f;           // tyres in the greys of the target's jacket and legs
        const float vx = 300 - 260 * f;
        cv::rectangle(img, cv::Point2f(vx - 40, 122), cv::Point2f(vx + 40, 138), cv::Scalar(t + 22),
                      cv::FILLED);
        cv::rectangle(img, cv::Point2f(vx - 40, 138), cv::Point2f(vx + 40, 154), cv::Scalar(t - 22),
                      cv::FILLED);
        cv::rectangle(img, cv::Point2f(vx - 40, 154), cv::Point2f(vx + 40, 172), cv::Scalar(t - 12),
                      cv::FILLED);
        other = {vx - 40, 122, 80, 50};
        DrawPerson(&img, cx, top, h, t, true, 0.3f * k);
        break;
      }
      case ThermalCondition::kS2: {  // a lamp at 225, near the path; the drift takes it to 185
        cx = 60 + 200 * f;
        cv::circle(img, cv::Point2f(175, 150), 13, cv::Scalar(225), cv::FILLED);
        other = {162, 137, 26, 26};
        DrawPerson(&img, cx, top, h, t, true, 0.3f * k);
        break;
      }
      case ThermalCondition::kS3: {  // a second person, plain, crossing in front
        cx = 90 + 140 * f;
        const float ox = 240 - 150 * f, otop = 145, oh = 92;  // nearer: lower, hides the legs
        DrawPerson(&img, cx, top, h, t, true, 0.3f * k);
        DrawPerson(&img, ox, otop, oh, t, false, 0.3f * k);
        other = PersonBox(ox, otop, oh);
        break;
      }
    }
    cv::GaussianBlur(img, img, cv::Size(0, 0), 0.8);  // the optics' blur
    if (condition == ThermalCondition::kS2) img = img * (1.0 - 0.3 * f) + 45.0 * f;  // drift
    for (auto it = img.begin<float>(); it != img.end<float>(); ++it) *it += noise(rng);
    cv::Mat out;
    img.convertTo(out, CV_8U);  // saturating
    s.frames.push_back(out);
    s.truth.push_back(PersonBox(cx, top, h));
    s.other.push_back(other);
  }
  return s;
}

}  // namespace pptrack
