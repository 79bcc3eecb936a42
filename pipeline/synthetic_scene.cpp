#include "pipeline/synthetic_scene.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace pptrack {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kDegToRad = 3.14159265358979f / 180.0f;
using Color = std::array<std::uint8_t, 3>;

struct Hit {
  float t = kInf;
  Eigen::Vector3f normal{0, 1, 0};
  Color color{0, 0, 0};
};

/// Vertical elliptic cylinder (axis along Y) from y0 to y1.
void HitCylinder(const Eigen::Vector3f& o, const Eigen::Vector3f& d, float cx, float cz, float rx,
                 float rz, float y0, float y1, const Color& c, Hit* hit) {
  const float ox = (o.x() - cx) / rx, oz = (o.z() - cz) / rz, dx = d.x() / rx, dz = d.z() / rz;
  const float a = dx * dx + dz * dz, b = 2 * (ox * dx + oz * dz), cc = ox * ox + oz * oz - 1;
  const float disc = b * b - 4 * a * cc;
  if (a < 1e-12f || disc < 0) return;
  const float t = (-b - std::sqrt(disc)) / (2 * a);
  if (t <= 0 || t >= hit->t) return;
  const Eigen::Vector3f p = o + t * d;
  if (p.y() < y0 || p.y() > y1) return;
  hit->t = t;
  hit->normal = Eigen::Vector3f((p.x() - cx) / (rx * rx), 0, (p.z() - cz) / (rz * rz)).normalized();
  hit->color = c;
}

void HitSphere(const Eigen::Vector3f& o, const Eigen::Vector3f& d, const Eigen::Vector3f& c,
               float r, const Color& col, Hit* hit) {
  const Eigen::Vector3f oc = o - c;
  const float a = d.squaredNorm(), b = oc.dot(d), cc = oc.squaredNorm() - r * r;
  const float disc = b * b - a * cc;
  if (disc < 0) return;
  const float t = (-b - std::sqrt(disc)) / a;
  if (t <= 0 || t >= hit->t) return;
  hit->t = t;
  hit->normal = (o + t * d - c).normalized();
  hit->color = col;
}

void HitBox(const Eigen::Vector3f& o, const Eigen::Vector3f& d, const SyntheticBox& b, Hit* hit) {
  const Eigen::Vector3f lo(b.x_m - b.width_m / 2, 0, b.z_m - b.depth_m / 2);
  const Eigen::Vector3f hi(b.x_m + b.width_m / 2, b.height_m, b.z_m + b.depth_m / 2);
  float t0 = 0, t1 = kInf;
  int axis = -1;
  for (int a = 0; a < 3; ++a) {
    if (std::fabs(d[a]) < 1e-12f) {
      if (o[a] < lo[a] || o[a] > hi[a]) return;
      continue;
    }
    float ta = (lo[a] - o[a]) / d[a], tb = (hi[a] - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    if (ta > t0) t0 = ta, axis = a;
    t1 = std::min(t1, tb);
    if (t0 > t1) return;
  }
  if (axis < 0 || t0 >= hit->t) return;
  hit->t = t0;
  hit->normal = Eigen::Vector3f::Zero();
  hit->normal[axis] = d[axis] > 0 ? -1.f : 1.f;
  hit->color = b.color;
}

void HitPerson(const Eigen::Vector3f& o, const Eigen::Vector3f& d, const SyntheticPerson& p,
               Hit* hit) {
  const float h = p.height_m, s = h / 1.75f;  // proportions of a 1.75 m adult
  const float head_r = 0.115f * s, torso_rx = 0.19f * s, torso_rz = 0.12f * s;
  const float hip = 0.47f * h, shoulder = 0.81f * h;
  for (float side : {-1.f, 1.f}) {
    HitCylinder(o, d, p.x_m + side * 0.1f * s, p.z_m, 0.075f * s, 0.075f * s, 0, hip, p.trousers,
                hit);
    HitCylinder(o, d, p.x_m + side * (torso_rx + 0.06f * s), p.z_m, 0.05f * s, 0.05f * s, 0.43f * h,
                shoulder, p.shirt, hit);
  }
  HitCylinder(o, d, p.x_m, p.z_m, torso_rx, torso_rz, hip, shoulder, p.shirt, hit);
  HitCylinder(o, d, p.x_m, p.z_m, 0.05f * s, 0.05f * s, shoulder, h - 2 * head_r + 0.02f, p.skin,
              hit);
  HitSphere(o, d, Eigen::Vector3f(p.x_m, h - head_r, p.z_m), head_r, p.skin, hit);
}

}  // namespace

SyntheticSceneConfig DefaultSyntheticScene() {
  SyntheticSceneConfig s;
  s.people = {
      {-1.0f, 3.0f, 1.78f, {180, 30, 30}, {30, 30, 90}, {225, 185, 150}},
      {0.25f, 3.6f, 1.68f, {30, 120, 40}, {60, 50, 40}, {200, 160, 130}},
      {1.15f, 2.8f, 1.84f, {230, 200, 40}, {20, 20, 20}, {170, 120, 90}},
      {-0.45f, 4.6f, 1.72f, {40, 60, 200}, {90, 90, 90}, {230, 190, 160}},  // shoulder to shoulder
      {0.05f, 4.6f, 1.80f, {240, 240, 240}, {50, 40, 90}, {160, 110, 80}},
  };
  s.boxes = {{2.0f, 4.2f, 0.9f, 0.6f, 0.75f, {130, 95, 60}}};
  return s;
}

Cloud RenderSyntheticScene(const SyntheticSceneConfig& s) {
  const auto& K = s.intrinsics;
  Cloud cloud;
  cloud.width = K.width;
  cloud.height = K.height;
  cloud.is_dense = false;
  cloud.resize(std::size_t(K.width) * K.height);

  // World from camera: camera x = X; y (down) and z (forward) pitched down, then rolled.
  const float pitch = s.camera_pitch_deg * kDegToRad, roll = s.camera_roll_deg * kDegToRad;
  Eigen::Matrix3f R_world_camera;
  R_world_camera.col(0) = Eigen::Vector3f(1, 0, 0);
  R_world_camera.col(1) = Eigen::Vector3f(0, -std::cos(pitch), -std::sin(pitch));
  R_world_camera.col(2) = Eigen::Vector3f(0, -std::sin(pitch), std::cos(pitch));
  R_world_camera = R_world_camera * Eigen::AngleAxisf(roll, Eigen::Vector3f::UnitZ()).matrix();
  const Eigen::Vector3f o(0, s.camera_height_m, 0);
  const Eigen::Vector3f light = Eigen::Vector3f(0.3f, 1.0f, -0.6f).normalized();

  std::mt19937 rng(s.seed);
  std::normal_distribution<float> gauss(0.0f, 1.0f);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < K.height; ++v) {
    for (int u = 0; u < K.width; ++u) {
      const Eigen::Vector3f ray_c((u - K.cx) / K.fx, (v - K.cy) / K.fy, 1.0f);
      const Eigen::Vector3f d = R_world_camera * ray_c;  // not normalised: t is camera depth z
      Hit hit;
      if (d.y() < 0) {  // floor: grey tiles of 0.5 m
        const float t = -o.y() / d.y();
        const Eigen::Vector3f p = o + t * d;
        const bool dark = (int(std::floor(p.x() * 2)) + int(std::floor(p.z() * 2))) & 1;
        hit = {t, {0, 1, 0}, dark ? Color{105, 105, 110} : Color{150, 150, 155}};
      }
      if (s.wall_distance_m > 0 && d.z() > 1e-6f) {
        const float t = (s.wall_distance_m - o.z()) / d.z();
        if (t > 0 && t < hit.t) {
          const Eigen::Vector3f p = o + t * d;
          const bool band = std::fmod(std::fabs(p.y()), 1.0f) < 0.1f;
          hit = {t, {0, 0, -1}, band ? Color{150, 130, 100} : Color{210, 200, 180}};
        }
      }
      for (const auto& b : s.boxes) HitBox(o, d, b, &hit);
      for (const auto& p : s.people) HitPerson(o, d, p, &hit);

      PointT& pt = cloud(u, v);
      const float shade = 0.45f + 0.55f * std::max(0.0f, hit.normal.dot(light));
      pt.r = std::uint8_t(std::min(255.0f, hit.color[0] * shade));
      pt.g = std::uint8_t(std::min(255.0f, hit.color[1] * shade));
      pt.b = std::uint8_t(std::min(255.0f, hit.color[2] * shade));
      pt.a = 255;
      const float z = hit.t;  // ray_c.z = 1, so t is the depth along the optical axis
      if (!std::isfinite(z) || z > s.max_range_m) {
        pt.x = pt.y = pt.z = nan;
        continue;
      }
      const float zn = z + s.noise_coeff * z * z * gauss(rng);
      pt.x = ray_c.x() * zn;
      pt.y = ray_c.y() * zn;
      pt.z = zn;
    }
  }
  return cloud;
}

}  // namespace pptrack
