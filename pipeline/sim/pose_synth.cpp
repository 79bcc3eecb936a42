#include "pipeline/sim/pose_synth.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

namespace pptrack {

const char* PoseName(BodyPose pose) {
  switch (pose) {
    case BodyPose::kY:
      return "Y";
    case BodyPose::kT:
      return "T";
    case BodyPose::kLeftArmRaised:
      return "left_arm_raised";
    case BodyPose::kArmsDown:
      return "arms_down";
  }
  return "?";
}

namespace {

// Arm angles of a pose from straight up, outwards [deg]: the person's left arm is on the image's
// right (they face the camera).
void ArmAngles(BodyPose pose, float* left, float* right) {
  switch (pose) {
    case BodyPose::kY:
      *left = *right = 35;
      return;
    case BodyPose::kT:
      *left = *right = 90;
      return;
    case BodyPose::kLeftArmRaised:
      *left = 8, *right = 172;
      return;
    case BodyPose::kArmsDown:
      *left = *right = 168;
      return;
  }
}

cv::Mat Ground(int rows, int cols) {
  cv::Mat img(rows, cols, CV_32F);
  for (int v = 0; v < img.rows; ++v)
    for (int u = 0; u < img.cols; ++u) img.at<float>(v, u) = 60.0f + 30.0f * v / img.rows;
  return img;
}

cv::Mat Finish(cv::Mat img, std::mt19937* rng) {
  cv::GaussianBlur(img, img, cv::Size(0, 0), 0.8);
  std::normal_distribution<float> noise(0, 3);
  for (auto it = img.begin<float>(); it != img.end<float>(); ++it) *it += noise(*rng);
  cv::Mat grey;
  img.convertTo(grey, CV_8U);
  return grey;
}

}  // namespace

PersonBuild MakeBuild(int person, float size) {
  const int k = ((person % 5) + 5) % 5;
  PersonBuild b;
  b.height = (78 + 7 * k) * size;
  b.shoulders = (0.22f + 0.02f * float(k % 3)) * b.height;
  b.arm = (0.36f + 0.025f * float((k + 1) % 3)) * b.height;
  b.thick = std::max(3.0f, (0.05f + 0.01f * float((k + 2) % 3)) * b.height);
  return b;
}

void DrawPosedPerson(cv::Mat* img, cv::Point2f feet, const PersonBuild& b, float left_deg,
                     float right_deg, float lean_deg, float body) {
  const float h = b.height, cx = feet.x, top = feet.y - h;
  const float lean = lean_deg * float(M_PI) / 180;
  // Points of the upright body, leaned about the feet.
  auto P = [&](float x, float y) {
    const float dx = x - feet.x, dy = y - feet.y;
    return cv::Point2f(feet.x + dx * std::cos(lean) - dy * std::sin(lean),
                       feet.y + dx * std::sin(lean) + dy * std::cos(lean));
  };
  auto quad = [&](float x0, float y0, float x1, float y1, float value) {
    const cv::Point corners[4] = {P(x0, y0), P(x1, y0), P(x1, y1), P(x0, y1)};
    cv::fillConvexPoly(*img, corners, 4, cv::Scalar(value), cv::LINE_AA);
  };
  const float neck = top + 0.13f * h, hip = top + 0.52f * h, sy = top + 0.18f * h;
  cv::circle(*img, P(cx, top + 0.065f * h), int(std::round(0.065f * h)), cv::Scalar(body + 15),
             cv::FILLED, cv::LINE_AA);
  quad(cx - b.shoulders / 2, neck, cx + b.shoulders / 2, hip, body);  // torso
  quad(cx - b.shoulders / 2 + 1, hip, cx - 1, top + h, body - 10);    // legs, a small gap
  quad(cx + 1, hip, cx + b.shoulders / 2 - 1, top + h, body - 10);
  for (int side : {-1, 1}) {  // -1: image left (the person's right arm)
    const float a = (side > 0 ? left_deg : right_deg) * float(M_PI) / 180;
    const cv::Point2f s = P(cx + side * (b.shoulders / 2 - b.thick / 2), sy);
    const cv::Point2f e =
        s + b.arm * cv::Point2f(side * std::sin(a + side * lean), -std::cos(a + side * lean));
    cv::line(*img, s, e, cv::Scalar(body - 5), int(std::round(b.thick)), cv::LINE_AA);
  }
}

PoseFrame RenderPose(BodyPose pose, int person, std::uint64_t seed) {
  std::mt19937 rng(std::uint32_t(seed * 2246822519u + std::uint64_t(person) * 3266489917u + 7));
  std::uniform_real_distribution<float> U(-1, 1);
  const PersonBuild b = MakeBuild(person, 1 + 0.06f * U(rng));
  float left = 0, right = 0;
  ArmAngles(pose, &left, &right);
  left += 7 * U(rng), right += 7 * U(rng);
  const float lean = 3 * U(rng);
  const float cx = 160 + 40 * U(rng), top = 120 - b.height / 2 + 10 * U(rng);
  cv::Mat img = Ground(240, 320);
  DrawPosedPerson(&img, {cx, top + b.height}, b, left, right, lean, 200 + 8 * U(rng));
  PoseFrame f;
  f.grey = Finish(img, &rng);
  cv::Mat warm;
  cv::threshold(f.grey, warm, 150, 255, cv::THRESH_BINARY);
  const cv::Rect r = cv::boundingRect(warm);
  f.box = {float(r.x), float(r.y), float(r.width), float(r.height)};
  return f;
}

ThermalSequence MakeLockOnSequence(std::uint64_t seed, int frames) {
  std::mt19937 rng(std::uint32_t(seed * 2654435761u + 99));
  const int show = std::max(1, frames / 5);  // the frames in which the poses are shown
  ThermalSequence s;
  s.name = "lock-on";
  // A walks across with the arms down; B (the target) shows "T", then walks left; C shows "Y",
  // then walks right. Each their own build and body grey.
  const PersonBuild a = MakeBuild(0, 1.0f), b = MakeBuild(2, 1.05f), c = MakeBuild(4, 0.95f);
  for (int k = 0; k < frames; ++k) {
    const float walk = float(std::max(0, k - show));  // frames since the poses ended
    cv::Mat img = Ground(240, 320);
    const cv::Point2f fa(30 + 1.6f * float(k), 200), fb(200 - 1.2f * walk, 215),
        fc(270 + 0.4f * walk, 195);
    const bool posing = k < show;
    DrawPosedPerson(&img, fa, a, 168, 168, 0, 196);
    DrawPosedPerson(&img, fb, b, posing ? 90 : 168, posing ? 90 : 168, 0, 210);
    DrawPosedPerson(&img, fc, c, posing ? 35 : 168, posing ? 35 : 168, 0, 204);
    s.frames.push_back(Finish(img, &rng));
    // §4.2's boxes: head to feet, the torso's width.
    s.truth.push_back({fb.x - b.shoulders / 2, fb.y - b.height, b.shoulders, b.height});
    s.other.push_back({fc.x - c.shoulders / 2, fc.y - c.height, c.shoulders, c.height});
  }
  return s;
}

bool WritePoseSet(const std::string& dir, const std::vector<BodyPose>& poses, int people, int reps,
                  std::uint64_t seed, int* written, std::string* error) {
  *written = 0;
  for (BodyPose pose : poses) {
    const std::filesystem::path folder = std::filesystem::path(dir) / PoseName(pose);
    std::error_code ec;
    std::filesystem::create_directories(folder, ec);
    for (int p = 0; p < people; ++p)
      for (int r = 0; r < reps; ++r) {
        char name[40];
        std::snprintf(name, sizeof(name), "person%d_rep%02d.png", p + 1, r + 1);
        const PoseFrame f = RenderPose(pose, p, seed * 1000 + std::uint64_t(r));
        if (!cv::imwrite((folder / name).string(), f.grey)) {
          *error = folder.string() + ": cannot write";
          return false;
        }
        ++*written;
      }
  }
  return true;
}

}  // namespace pptrack
