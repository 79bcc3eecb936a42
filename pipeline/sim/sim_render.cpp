#include "pipeline/sim/sim_render.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace pptrack {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

/// floor() without a library call (baseline x86-64 has no rounding instruction); |x| < 2^31.
inline int FastFloor(float x) {
  const int i = int(x);
  return i - (x < float(i));
}

/// Ray with unit direction; `depth_per_unit` converts a distance along it into camera depth z.
struct Ray {
  Eigen::Vector3f o, d;
};

// Primitive intersections: distance along a unit ray to the nearest hit in front, or kInf.

float HitSphere(const Ray& r, const Eigen::Vector3f& c, float rad, Eigen::Vector3f* n) {
  const Eigen::Vector3f oc = r.o - c;
  const float b = oc.dot(r.d), h = b * b - (oc.squaredNorm() - rad * rad);
  if (h < 0) return kInf;
  const float s = -b - std::sqrt(h);
  if (s <= 0) return kInf;
  *n = (r.o + s * r.d - c) / rad;
  return s;
}

/// Capsule from a to b (Quilez's closed form).
float HitCapsule(const Ray& r, const Eigen::Vector3f& a, const Eigen::Vector3f& b, float rad,
                 Eigen::Vector3f* n) {
  const Eigen::Vector3f ba = b - a, oa = r.o - a;
  const float baba = ba.dot(ba), bard = ba.dot(r.d), baoa = ba.dot(oa);
  const float rdoa = r.d.dot(oa), oaoa = oa.dot(oa);
  const float qa = baba - bard * bard, qb = baba * rdoa - baoa * bard;
  const float qc = baba * oaoa - baoa * baoa - rad * rad * baba;
  const float h = qb * qb - qa * qc;
  if (h < 0 || qa < 1e-12f) return kInf;
  float s = (-qb - std::sqrt(h)) / qa;
  const float y = baoa + s * bard;
  if (y <= 0 || y >= baba) {  // beyond the cylinder part: the end caps
    const Eigen::Vector3f oc = y <= 0 ? oa : Eigen::Vector3f(r.o - b);
    const float cb = r.d.dot(oc), ch = cb * cb - (oc.dot(oc) - rad * rad);
    if (ch < 0) return kInf;
    s = -cb - std::sqrt(ch);
  }
  if (s <= 0) return kInf;
  const Eigen::Vector3f p = r.o + s * r.d;
  const float k = std::clamp((p - a).dot(ba) / baba, 0.0f, 1.0f);
  *n = (p - (a + k * ba)) / rad;
  return s;
}

/// Vertical elliptic cylinder (radii rx, ry about (cx, cy)) between heights z0 and z1; its top is
/// closed so that it can be seen from above.
float HitEllipticCylinder(const Ray& r, float cx, float cy, float rx, float ry, float z0, float z1,
                          Eigen::Vector3f* n) {
  const float ox = (r.o.x() - cx) / rx, oy = (r.o.y() - cy) / ry;
  const float dx = r.d.x() / rx, dy = r.d.y() / ry;
  const float a = dx * dx + dy * dy, b = 2 * (ox * dx + oy * dy), c = ox * ox + oy * oy - 1;
  float best = kInf;
  const float disc = b * b - 4 * a * c;
  if (a > 1e-12f && disc >= 0) {
    const float s = (-b - std::sqrt(disc)) / (2 * a);
    const float z = r.o.z() + s * r.d.z();
    if (s > 0 && z >= z0 && z <= z1) {
      best = s;
      const Eigen::Vector3f p = r.o + s * r.d;
      *n = Eigen::Vector3f((p.x() - cx) / (rx * rx), (p.y() - cy) / (ry * ry), 0).normalized();
    }
  }
  if (std::fabs(r.d.z()) > 1e-9f) {  // the top disc
    const float s = (z1 - r.o.z()) / r.d.z();
    const float px = (r.o.x() + s * r.d.x() - cx) / rx, py = (r.o.y() + s * r.d.y() - cy) / ry;
    if (s > 0 && s < best && px * px + py * py <= 1) {
      best = s;
      *n = Eigen::Vector3f(0, 0, 1);
    }
  }
  return best;
}

/// Slab test; `inv_d` = 1 / r.d per axis (infinite for a zero component).
float HitBox(const Ray& r, const Eigen::Vector3f& inv_d, const SimBox& b, Eigen::Vector3f* n) {
  float s0 = 0, s1 = kInf;
  int axis = -1;
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(inv_d[a])) {
      if (r.o[a] < b.min[a] || r.o[a] > b.max[a]) return kInf;
      continue;
    }
    float ta = (b.min[a] - r.o[a]) * inv_d[a], tb = (b.max[a] - r.o[a]) * inv_d[a];
    if (ta > tb) std::swap(ta, tb);
    if (ta > s0) s0 = ta, axis = a;
    s1 = std::min(s1, tb);
    if (s0 > s1) return kInf;
  }
  if (axis < 0) return kInf;  // the camera is inside the box
  *n = Eigen::Vector3f::Zero();
  (*n)[axis] = r.d[axis] > 0 ? -1.0f : 1.0f;
  return s0;
}

/// Where a unit ray is inside the vertical cylinder of radius `rad` about the local origin between
/// heights 0 and `top`: distances [s0, s1], empty (s0 > s1) when it misses. A cheap bound before
/// the body's parts.
struct Span {
  float s0 = kInf, s1 = -kInf;
  bool empty() const { return s0 > s1; }
};

Span InsideBound(const Ray& r, float rad, float top) {
  Span sp{0, kInf};
  const float a = r.d.x() * r.d.x() + r.d.y() * r.d.y();
  const float b = r.o.x() * r.d.x() + r.o.y() * r.d.y();
  const float c = r.o.x() * r.o.x() + r.o.y() * r.o.y() - rad * rad;
  if (a > 1e-12f) {
    const float h = b * b - a * c;
    if (h < 0) return {};
    const float sq = std::sqrt(h);
    sp.s0 = std::max(0.0f, (-b - sq) / a);
    sp.s1 = (-b + sq) / a;
  } else if (c > 0) {
    return {};
  }
  if (std::fabs(r.d.z()) > 1e-12f) {  // clip to 0 <= z <= top
    float z0 = -r.o.z() / r.d.z(), z1 = (top - r.o.z()) / r.d.z();
    if (z0 > z1) std::swap(z0, z1);
    sp.s0 = std::max(sp.s0, z0);
    sp.s1 = std::min(sp.s1, z1);
  } else if (r.o.z() < 0 || r.o.z() > top) {
    return {};
  }
  return sp;
}

/// A procedural person in its own frame (x forward, y left, z up, origin on the floor), with a
/// walking swing of legs and arms. Proportions of a 1.75 m adult, scaled by height.
struct Body {
  Eigen::Vector3f hip[2], foot[2], shoulder[2], hand[2], head;
  float leg_r, arm_r, head_r, torso_rx, torso_ry, hip_z, shoulder_z, neck_r, neck_top;
  float reach = 0;  ///< radius of a vertical cylinder holding every part

  explicit Body(const SimPerson& p) {
    const float h = p.height_m, s = h / 1.75f;
    leg_r = 0.075f * s;
    arm_r = 0.05f * s;
    head_r = 0.115f * s;
    torso_rx = 0.12f * s;
    torso_ry = 0.19f * s;
    hip_z = 0.47f * h;
    shoulder_z = 0.81f * h;
    neck_r = 0.05f * s;
    neck_top = h - 2 * head_r + 0.02f * s;
    head = {0, 0, h - head_r};
    const float leg_len = hip_z - leg_r, arm_len = 0.34f * h;
    for (int side = 0; side < 2; ++side) {
      const float y = side ? 1.0f : -1.0f;  // side 1 = left
      const float leg_swing = side ? p.swing_rad : -p.swing_rad;
      hip[side] = {0, y * 0.1f * s, hip_z};
      foot[side] =
          hip[side] + leg_len * Eigen::Vector3f(std::sin(leg_swing), 0, -std::cos(leg_swing));
      shoulder[side] = {0, y * (torso_ry + arm_r + 0.01f * s), shoulder_z - arm_r};
      const float arm_swing = -0.8f * leg_swing;
      hand[side] =
          shoulder[side] + arm_len * Eigen::Vector3f(std::sin(arm_swing), 0, -std::cos(arm_swing));
    }
    reach = torso_ry + 0.01f * s;
    for (int k = 0; k < 2; ++k) {
      reach = std::max({reach, foot[k].head<2>().norm() + leg_r, hand[k].head<2>().norm() + arm_r,
                        shoulder[k].head<2>().norm() + arm_r});
    }
  }

  /// Nearest hit along the local unit ray: distance, normal (local) and colour. Only parts whose
  /// heights overlap [zlo, zhi] (where the ray is inside the bounding cylinder) are tried.
  float Hit(const Ray& r, float zlo, float zhi, const Appearance& look, Eigen::Vector3f* n,
            Rgb* color) const {
    float best = kInf;
    Eigen::Vector3f nn;
    auto take = [&](float s, const Rgb& c) {
      if (s < best) best = s, *n = nn, *color = c;
    };
    auto spans = [&](float a, float b) { return zhi >= a && zlo <= b; };
    if (spans(0.0f, hip_z + leg_r)) {
      for (int k = 0; k < 2; ++k) take(HitCapsule(r, hip[k], foot[k], leg_r, &nn), look.trousers);
    }
    if (spans(std::min(hand[0].z(), hand[1].z()) - arm_r, shoulder_z)) {
      for (int k = 0; k < 2; ++k) take(HitCapsule(r, shoulder[k], hand[k], arm_r, &nn), look.shirt);
    }
    if (spans(hip_z, shoulder_z))
      take(HitEllipticCylinder(r, 0, 0, torso_rx, torso_ry, hip_z, shoulder_z, &nn), look.shirt);
    if (spans(shoulder_z, neck_top))
      take(HitEllipticCylinder(r, 0, 0, neck_r, neck_r, shoulder_z, neck_top, &nn), look.skin);
    const float sh =
        spans(head.z() - head_r, head.z() + head_r) ? HitSphere(r, head, head_r, &nn) : kInf;
    if (sh < best) {
      const Eigen::Vector3f p = r.o + sh * r.d - head;  // hair on top and at the back
      take(sh, (p.z() > 0.25f * head_r || (p.x() < -0.3f * head_r && p.z() > -0.4f * head_r))
                   ? look.hair
                   : look.skin);
    }
    return best;
  }
};

/// Pixel rectangle an object can cover: the projection of its bounding-box corners.
struct ScreenBox {
  int u0 = 0, v0 = 0, u1 = -1, v1 = -1;
  bool Contains(int u, int v) const { return u >= u0 && u <= u1 && v >= v0 && v <= v1; }
};

ScreenBox Project(const std::array<Eigen::Vector3f, 8>& corners_world,
                  const Eigen::Isometry3f& T_camera_world, const CameraIntrinsics& K) {
  ScreenBox b;
  float u0 = kInf, v0 = kInf, u1 = -kInf, v1 = -kInf;
  int in_front = 0;
  for (const auto& c : corners_world) {
    const Eigen::Vector3f p = T_camera_world * c;
    if (p.z() <= 0.05f) continue;
    ++in_front;
    const Eigen::Vector2f uv = K.Project(p);
    u0 = std::min(u0, uv.x()), u1 = std::max(u1, uv.x());
    v0 = std::min(v0, uv.y()), v1 = std::max(v1, uv.y());
  }
  if (in_front == 0) return b;  // behind the camera: empty
  if (in_front < 8) {           // straddles the camera plane: anywhere
    b.u0 = 0, b.v0 = 0, b.u1 = K.width - 1, b.v1 = K.height - 1;
    return b;
  }
  b.u0 = std::max(0, int(std::floor(u0)) - 1);
  b.v0 = std::max(0, int(std::floor(v0)) - 1);
  b.u1 = std::min(K.width - 1, int(std::ceil(u1)) + 1);
  b.v1 = std::min(K.height - 1, int(std::ceil(v1)) + 1);
  return b;
}

std::array<Eigen::Vector3f, 8> Corners(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) {
  std::array<Eigen::Vector3f, 8> c;
  for (int i = 0; i < 8; ++i)
    c[i] = {(i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(), (i & 4) ? hi.z() : lo.z()};
  return c;
}

/// Standard normal samples, drawn once; frames index them with a seeded xorshift.
const std::vector<float>& GaussianTable() {
  static const std::vector<float> table = [] {
    std::vector<float> t(1 << 14);
    std::mt19937 rng(12345);
    std::normal_distribution<float> g(0.0f, 1.0f);
    for (auto& v : t) v = g(rng);
    return t;
  }();
  return table;
}

}  // namespace

Eigen::Isometry3f CameraOnBase(const Eigen::Isometry3f& T_world_base, float height_m,
                               float pitch_rad, float roll_rad) {
  // Optical axes in the base frame: z forward, x right (−y), y down; pitched down, then rolled.
  const float c = std::cos(pitch_rad), s = std::sin(pitch_rad);
  Eigen::Matrix3f R;
  R.col(0) = Eigen::Vector3f(0, -1, 0);
  R.col(1) = Eigen::Vector3f(-s, 0, -c);
  R.col(2) = Eigen::Vector3f(c, 0, -s);
  R = R * Eigen::AngleAxisf(roll_rad, Eigen::Vector3f::UnitZ()).matrix();
  Eigen::Isometry3f T_base_camera = Eigen::Isometry3f::Identity();
  T_base_camera.linear() = R;
  T_base_camera.translation() = Eigen::Vector3f(0, 0, height_m);
  return T_world_base * T_base_camera;
}

namespace {

/// One frame being rendered: the camera, what it sees where, and the buffers the passes fill.
struct RenderFrame {
  RenderFrame(const SimWorld& w, const SensorModel& s, const Eigen::Isometry3f& T)
      : world(w),
        sensor(s),
        K(s.intrinsics),
        W(K.width),
        H(K.height),
        N(std::size_t(W) * H),
        T_camera_world(T.inverse()),
        R(T.linear()),
        origin(T.translation()),
        light((Eigen::Vector3f(0, 0, 1) - 0.6f * R.col(2) + 0.3f * R.col(0)).normalized()),
        cos_max_incidence(std::cos(s.max_incidence_deg * float(M_PI) / 180.0f)),
        depth(N, kInf),
        valid(N, 0),
        color(N, Rgb{0, 0, 0}),
        shade(N, 1.0f),
        xs(W),
        ys(H) {
    // Ray directions in the camera frame: (xs[u], ys[v], 1).
    for (int u = 0; u < W; ++u) xs[u] = (u - K.cx) / K.fx;
    for (int v = 0; v < H; ++v) ys[v] = (v - K.cy) / K.fy;
  }
  const SimWorld& world;
  const SensorModel& sensor;
  const CameraIntrinsics& K;
  const int W, H;
  const std::size_t N;
  const Eigen::Isometry3f T_camera_world;
  const Eigen::Matrix3f R;
  const Eigen::Vector3f origin, light;
  const float cos_max_incidence;
  // Screen boxes of everything, and the people's bodies in their own frames.
  std::vector<ScreenBox> box_screen;
  std::vector<float> box_near;  // distance from the camera to the box's closest point
  std::vector<Body> bodies;
  std::vector<ScreenBox> person_screen;
  std::vector<Eigen::Matrix3f> R_world_person;
  std::vector<float> depth;  // true depth z of the nearest surface
  std::vector<char> valid;   // 1: the sensor returns depth there
  std::vector<Rgb> color;
  std::vector<float> shade;
  std::vector<float> xs, ys;
};

// Where each box and each person lands on the screen, and the people's bodies.
void ProjectScene(RenderFrame& f) {
  const SimWorld& world = f.world;
  const CameraIntrinsics& K = f.K;
  const Eigen::Isometry3f& T_camera_world = f.T_camera_world;
  const Eigen::Vector3f& origin = f.origin;
  auto& box_screen = f.box_screen;
  auto& box_near = f.box_near;
  auto& bodies = f.bodies;
  auto& person_screen = f.person_screen;
  auto& R_world_person = f.R_world_person;
  // Screen boxes of everything, and the people's bodies in their own frames.
  for (const auto& b : world.boxes) {
    box_screen.push_back(Project(Corners(b.min, b.max), T_camera_world, K));
    box_near.push_back((origin.cwiseMax(b.min).cwiseMin(b.max) - origin).norm());
  }
  for (const auto& p : world.people) {
    bodies.emplace_back(p);
    R_world_person.push_back(Eigen::AngleAxisf(p.yaw, Eigen::Vector3f::UnitZ()).matrix());
    std::array<Eigen::Vector3f, 8> c =
        Corners({-0.5f, -0.5f, 0.0f}, {0.5f, 0.5f, p.height_m + 0.05f});
    for (auto& q : c)
      q = R_world_person.back() * q + Eigen::Vector3f(p.position.x(), p.position.y(), 0);
    person_screen.push_back(Project(c, T_camera_world, K));
  }
}

// Pass 1: ray casting, a row at a time.
void CastRays(RenderFrame& f, SimRender& out) {
  const SimWorld& world = f.world;
  const int W = f.W;
  const int H = f.H;
  const Eigen::Matrix3f& R = f.R;
  const Eigen::Vector3f& origin = f.origin;
  const Eigen::Vector3f& light = f.light;
  const float cos_max_incidence = f.cos_max_incidence;
  auto& box_screen = f.box_screen;
  auto& box_near = f.box_near;
  auto& bodies = f.bodies;
  auto& person_screen = f.person_screen;
  auto& R_world_person = f.R_world_person;
  auto& depth = f.depth;
  auto& valid = f.valid;
  auto& color = f.color;
  auto& shade = f.shade;
  const auto& xs = f.xs;
  const auto& ys = f.ys;
  // Pass 1: ray casting, a row at a time: the floor for every pixel, then each box and each
  // procedural person over its own pixel span only.
  struct PixelHit {
    Eigen::Vector3f d;  // unit ray, world frame
    float len;          // |(x, y, 1)|: distance along the unit ray per unit of depth
    float best;
    Eigen::Vector3f normal;
    Rgb c;
    int who;
  };
  std::vector<PixelHit> row(W);
  std::vector<Eigen::Vector3f> local_origin;  // the camera in each person's frame
  std::vector<Eigen::Vector2f> cos_sin;       // each person's yaw
  for (std::size_t i = 0; i < world.people.size(); ++i) {
    const SimPerson& p = world.people[i];
    local_origin.push_back(R_world_person[i].transpose() *
                           (origin - Eigen::Vector3f(p.position.x(), p.position.y(), 0)));
    cos_sin.push_back({std::cos(p.yaw), std::sin(p.yaw)});
  }
  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) {
      PixelHit& px = row[u];
      const Eigen::Vector3f ray_c(xs[u], ys[v], 1.0f);
      px.len = ray_c.norm();
      px.d = R * (ray_c * (1.0f / px.len));
      px.best = kInf;
      px.normal = Eigen::Vector3f(0, 0, 1);
      px.who = -1;
      if (px.d.z() < -1e-9f) {  // the floor, tiles of 0.5 m
        const float s = -origin.z() / px.d.z();
        const float x = origin.x() + s * px.d.x(), y = origin.y() + s * px.d.y();
        const bool dark = (FastFloor(x * 2) + FastFloor(y * 2)) & 1;
        px.best = s;
        px.c = (world.floor_tiles && dark) ? Rgb{105, 105, 110} : Rgb{150, 150, 155};
      }
    }
    Eigen::Vector3f n;
    for (std::size_t i = 0; i < world.boxes.size(); ++i) {
      const ScreenBox& sb = box_screen[i];
      if (v < sb.v0 || v > sb.v1) continue;
      const SimBox& b = world.boxes[i];
      for (int u = sb.u0; u <= sb.u1; ++u) {
        PixelHit& px = row[u];
        if (box_near[i] >= px.best) continue;
        const float s = HitBox(Ray{origin, px.d}, px.d.cwiseInverse(), b, &n);
        if (s >= px.best) continue;
        px.best = s, px.normal = n, px.who = -1;
        const float z = origin.z() + s * px.d.z();
        const bool band = z - float(FastFloor(z)) < 0.1f;  // texture: a band every metre
        px.c = band ? Rgb{std::uint8_t(b.color[0] * 0.7f), std::uint8_t(b.color[1] * 0.7f),
                          std::uint8_t(b.color[2] * 0.7f)}
                    : b.color;
      }
    }
    for (std::size_t i = 0; i < world.people.size(); ++i) {
      const ScreenBox& sb = person_screen[i];
      const SimPerson& p = world.people[i];
      if (p.model || v < sb.v0 || v > sb.v1) continue;
      const float c = cos_sin[i].x(), sn = cos_sin[i].y();
      for (int u = sb.u0; u <= sb.u1; ++u) {
        PixelHit& px = row[u];
        // World → person frame is a rotation by −yaw about z.
        const Ray local{local_origin[i],
                        {c * px.d.x() + sn * px.d.y(), -sn * px.d.x() + c * px.d.y(), px.d.z()}};
        const Span in = InsideBound(local, bodies[i].reach, p.height_m + 0.01f);
        if (in.empty()) continue;  // misses the person's bounding cylinder
        const float z_in = local.o.z() + in.s0 * local.d.z();
        const float z_out = local.o.z() + in.s1 * local.d.z();
        Rgb pc;
        const float s =
            bodies[i].Hit(local, std::min(z_in, z_out), std::max(z_in, z_out), p.look, &n, &pc);
        if (s == kInf) continue;
        ++out.people[i].total;
        if (s < px.best) {
          px.best = s, px.c = pc, px.who = int(i);
          px.normal = {c * n.x() - sn * n.y(), sn * n.x() + c * n.y(), n.z()};
        }
      }
    }
    for (int u = 0; u < W; ++u) {
      const PixelHit& px = row[u];
      if (px.best == kInf) continue;
      const std::size_t k = std::size_t(v) * W + u;
      depth[k] = px.best / px.len;
      valid[k] = std::fabs(px.normal.dot(px.d)) >= cos_max_incidence;
      color[k] = px.c;
      shade[k] = 0.45f + 0.55f * std::max(0.0f, px.normal.dot(light));
      out.labels[k] = std::int16_t(px.who);
    }
  }
}

// Pass 2: real people as point splats.
void SplatRecordedPeople(RenderFrame& f, std::vector<std::int16_t>& stamp, SimRender& out) {
  const SimWorld& world = f.world;
  const CameraIntrinsics& K = f.K;
  const int W = f.W;
  const int H = f.H;
  const std::size_t N = f.N;
  const Eigen::Isometry3f& T_camera_world = f.T_camera_world;
  auto& R_world_person = f.R_world_person;
  auto& depth = f.depth;
  auto& valid = f.valid;
  auto& color = f.color;
  auto& shade = f.shade;
  // Pass 2: real people as point splats, z-tested against pass 1.
  if (std::any_of(world.people.begin(), world.people.end(),
                  [](const SimPerson& p) { return p.model; }))
    stamp.assign(N, -1);
  for (std::size_t i = 0; i < world.people.size(); ++i) {
    const SimPerson& p = world.people[i];
    if (!p.model) continue;
    const Eigen::Vector3f t(p.position.x(), p.position.y(), 0);
    for (std::size_t j = 0; j < p.model->points.size(); ++j) {
      const Eigen::Vector3f q = T_camera_world * (R_world_person[i] * p.model->points[j] + t);
      if (q.z() <= 0.1f) continue;
      const Eigen::Vector2f uv = K.Project(q);
      const int r = int(std::ceil(0.5f * p.model->spacing_m * K.fx / q.z()));
      const int uc = int(std::lround(uv.x())), vc = int(std::lround(uv.y()));
      for (int vv = std::max(0, vc - r); vv <= std::min(H - 1, vc + r); ++vv) {
        for (int uu = std::max(0, uc - r); uu <= std::min(W - 1, uc + r); ++uu) {
          const std::size_t k = std::size_t(vv) * W + uu;
          if (stamp[k] != std::int16_t(i)) stamp[k] = std::int16_t(i), ++out.people[i].total;
          if (q.z() >= depth[k]) continue;
          depth[k] = q.z();
          valid[k] = 1;
          color[k] = p.model->colors[j];
          shade[k] = 1.0f;  // recorded colours are already lit
          out.labels[k] = std::int16_t(i);
        }
      }
    }
  }
}

// Pass 3: the sensor.
void ApplySensor(const RenderFrame& f, std::uint64_t noise_seed, SimRender& out) {
  const SimWorld& world = f.world;
  const SensorModel& sensor = f.sensor;
  const int W = f.W;
  const int H = f.H;
  const std::size_t N = f.N;
  auto& depth = f.depth;
  auto& valid = f.valid;
  auto& color = f.color;
  auto& shade = f.shade;
  const auto& xs = f.xs;
  const auto& ys = f.ys;
  // Pass 3: the sensor — range limit, noise σ = coeff·z², disparity quantisation; lighting on RGB.
  const auto& gauss = GaussianTable();
  std::uint64_t state = noise_seed * 0x9E3779B97F4A7C15ull + 0x2545F4914F6CDD1Dull;
  out.cloud.points.reserve(N);  // each point is constructed once, below
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const Eigen::Vector3f gain = world.lighting.gain * world.lighting.cast;
  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) {
      const std::size_t k = std::size_t(v) * W + u;
      state ^= state << 13, state ^= state >> 7, state ^= state << 17;  // xorshift64
      out.cloud.points.emplace_back();
      PointT& pt = out.cloud.points.back();
      auto lit = [&](int ch) {
        return std::uint8_t(std::clamp(color[k][ch] * shade[k] * gain[ch], 0.0f, 255.0f));
      };
      pt.r = lit(0);
      pt.g = lit(1);
      pt.b = lit(2);
      pt.a = 255;
      float z = depth[k];
      if (!valid[k] || !(z <= sensor.max_range_m)) {
        pt.x = pt.y = pt.z = nan;
        continue;
      }
      z += sensor.noise_coeff * z * z * gauss[state >> 50];
      if (sensor.disparity_factor > 0) {
        const float k_d = sensor.disparity_factor;
        z = k_d / float(std::max(1, FastFloor(k_d / z + 0.5f)));
      }
      pt.x = xs[u] * z;
      pt.y = ys[v] * z;
      pt.z = z;
    }
  }
}

// Each person's visible pixels and their box on the screen.
void CountPersonPixels(const RenderFrame& f, SimRender& out) {
  const int W = f.W;
  const std::size_t N = f.N;
  for (std::size_t k = 0; k < N; ++k) {
    const int who = out.labels[k];
    if (who < 0) continue;
    PersonPixels& pp = out.people[who];
    const int u = int(k % W), v = int(k / W);
    if (pp.visible++ == 0) pp.u0 = pp.u1 = u, pp.v0 = pp.v1 = v;
    pp.u0 = std::min(pp.u0, u), pp.u1 = std::max(pp.u1, u);
    pp.v0 = std::min(pp.v0, v), pp.v1 = std::max(pp.v1, v);
  }
}

}  // namespace

SimRender RenderWorld(const SimWorld& world, const SensorModel& sensor,
                      const Eigen::Isometry3f& T_world_camera, std::uint64_t noise_seed) {
  return SimRenderer().Render(world, sensor, T_world_camera, noise_seed);
}

SimRender SimRenderer::Render(const SimWorld& world, const SensorModel& sensor,
                              const Eigen::Isometry3f& T_world_camera, std::uint64_t noise_seed) {
  RenderFrame f(world, sensor, T_world_camera);
  ProjectScene(f);
  SimRender out;
  out.labels.assign(f.N, -1);
  out.people.resize(world.people.size());
  for (std::size_t k = 0; k < world.people.size(); ++k) out.people[k].id = world.people[k].id;
  CastRays(f, out);
  SplatRecordedPeople(f, stamp_, out);
  ApplySensor(f, noise_seed, out);
  out.cloud.width = f.W;
  out.cloud.height = f.H;
  out.cloud.is_dense = false;
  CountPersonPixels(f, out);
  return out;
}

}  // namespace pptrack
