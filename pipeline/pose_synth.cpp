#include "pipeline/pose_synth.hpp"

#include <algorithm>
#include <cmath>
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

PoseFrame RenderPose(BodyPose pose, int person, std::uint64_t seed) {
  std::mt19937 rng(std::uint32_t(seed * 2246822519u + std::uint64_t(person) * 3266489917u + 7));
  std::uniform_real_distribution<float> U(-1, 1);
  const int k = ((person % 5) + 5) % 5;
  // The five builds.
  const float h = (78 + 7 * k) * (1 + 0.06f * U(rng));  // height [px]
  const float shoulders = (0.22f + 0.02f * float(k % 3)) * h;
  const float arm = (0.36f + 0.025f * float((k + 1) % 3)) * h;
  const float thick = std::max(3.0f, (0.05f + 0.01f * float((k + 2) % 3)) * h);
  // Arm angles from straight up, outwards [deg]: the person's left arm is on the image's right
  // (they face the camera).
  float left = 0, right = 0;
  switch (pose) {
    case BodyPose::kY:
      left = right = 35;
      break;
    case BodyPose::kT:
      left = right = 90;
      break;
    case BodyPose::kLeftArmRaised:
      left = 8, right = 172;
      break;
    case BodyPose::kArmsDown:
      left = right = 168;
      break;
  }
  left += 7 * U(rng), right += 7 * U(rng);
  const float lean = 3 * U(rng) * float(M_PI) / 180;
  const float cx = 160 + 40 * U(rng), top = 120 - h / 2 + 10 * U(rng);

  cv::Mat img(240, 320, CV_32F);
  for (int v = 0; v < img.rows; ++v)
    for (int u = 0; u < img.cols; ++u) img.at<float>(v, u) = 60.0f + 30.0f * v / img.rows;
  const float body = 200 + 8 * U(rng);
  // Points of the upright body, leaned about the feet.
  const cv::Point2f feet(cx, top + h);
  auto P = [&](float x, float y) {
    const float dx = x - feet.x, dy = y - feet.y;
    return cv::Point2f(feet.x + dx * std::cos(lean) - dy * std::sin(lean),
                       feet.y + dx * std::sin(lean) + dy * std::cos(lean));
  };
  auto quad = [&](float x0, float y0, float x1, float y1, float value) {
    const cv::Point corners[4] = {P(x0, y0), P(x1, y0), P(x1, y1), P(x0, y1)};
    cv::fillConvexPoly(img, corners, 4, cv::Scalar(value), cv::LINE_AA);
  };
  const float neck = top + 0.13f * h, hip = top + 0.52f * h, sy = top + 0.18f * h;
  cv::circle(img, P(cx, top + 0.065f * h), int(std::round(0.065f * h)), cv::Scalar(body + 15),
             cv::FILLED, cv::LINE_AA);
  quad(cx - shoulders / 2, neck, cx + shoulders / 2, hip, body);  // torso
  quad(cx - shoulders / 2 + 1, hip, cx - 1, top + h, body - 10);  // legs, a small gap
  quad(cx + 1, hip, cx + shoulders / 2 - 1, top + h, body - 10);
  for (int side : {-1, 1}) {  // -1: image left (the person's right arm)
    const float a = (side > 0 ? left : right) * float(M_PI) / 180;
    const cv::Point2f s = P(cx + side * (shoulders / 2 - thick / 2), sy);
    const cv::Point2f e =
        s + arm * cv::Point2f(side * std::sin(a + side * lean), -std::cos(a + side * lean));
    cv::line(img, s, e, cv::Scalar(body - 5), int(std::round(thick)), cv::LINE_AA);
  }
  cv::GaussianBlur(img, img, cv::Size(0, 0), 0.8);
  std::normal_distribution<float> noise(0, 3);
  for (auto it = img.begin<float>(); it != img.end<float>(); ++it) *it += noise(rng);
  PoseFrame f;
  img.convertTo(f.grey, CV_8U);
  cv::Mat warm;
  cv::threshold(f.grey, warm, 150, 255, cv::THRESH_BINARY);
  const cv::Rect r = cv::boundingRect(warm);
  f.box = {float(r.x), float(r.y), float(r.width), float(r.height)};
  return f;
}

}  // namespace pptrack
