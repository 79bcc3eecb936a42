#include "pipeline/sim/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <random>

namespace pptrack {
namespace {

constexpr float kStride = 1.4f;  // one gait cycle (two steps) of a 1.75 m adult [m]

float SegmentYaw(const Track& tr, std::size_t i) {  // direction of segment i → i+1
  const Eigen::Vector2f d = tr.points[i + 1].p - tr.points[i].p;
  return std::atan2(d.y(), d.x());
}

/// Walls of an axis-aligned room or corridor [x0, x1] × [y0, y1], 2.5 m high.
void AddWalls(std::vector<SimBox>* boxes, float x0, float x1, float y0, float y1, Rgb color) {
  const float t = 0.1f, h = 2.5f;
  boxes->push_back({{x0 - t, y0 - t, 0}, {x1 + t, y0, h}, color});
  boxes->push_back({{x0 - t, y1, 0}, {x1 + t, y1 + t, h}, color});
  boxes->push_back({{x0 - t, y0, 0}, {x0, y1, h}, color});
  boxes->push_back({{x1, y0, 0}, {x1 + t, y1, h}, color});
}

SimBox Furniture(float x, float y, float sx, float sy, float h, Rgb c) {
  return {{x - sx / 2, y - sy / 2, 0}, {x + sx / 2, y + sy / 2, h}, c};
}

/// The robot drives the target's route from `start`, reaching its first waypoint `lead_m` (of
/// walking) after the target.
Track FollowRoute(const Track& target, Eigen::Vector2f start, float lead_m) {
  Track robot;
  robot.points.push_back({start, 0, 0});
  for (std::size_t i = 1; i < target.points.size(); ++i) robot.points.push_back(target.points[i]);
  const float v = target.points[1].speed_mps;
  const float to_first_robot = (target.points[1].p - start).norm();
  const float to_first_target = (target.points[1].p - target.points[0].p).norm();
  robot.start_s = target.start_s + (to_first_target + lead_m - to_first_robot) / v;
  return robot;
}

Appearance Look(Rgb shirt, Rgb trousers, Rgb skin, Rgb hair) {
  return {shirt, trousers, skin, hair};
}

/// Seeded colours and heights for the people who are not the target.
struct Extras {
  std::mt19937 rng;
  explicit Extras(std::uint32_t seed) : rng(seed) {}
  float Uniform(float a, float b) { return std::uniform_real_distribution<float>(a, b)(rng); }
  Rgb Color() {
    return {std::uint8_t(Uniform(20, 235)), std::uint8_t(Uniform(20, 235)),
            std::uint8_t(Uniform(20, 235))};
  }
  Appearance RandomLook() {
    static const Rgb skins[] = {{225, 185, 150}, {200, 160, 130}, {170, 120, 90}, {120, 85, 60}};
    return Look(Color(), Color(), skins[rng() % 4], {40, 30, 25});
  }
};

const Appearance kTargetLook = Look({200, 35, 35}, {35, 40, 110}, {225, 185, 150}, {60, 40, 25});

/// Corridor scenarios share: a 20 × 3.2 m corridor, the target walking a gentle weave ahead.
void Corridor(Scenario* s, Extras* ex, float speed) {
  AddWalls(&s->boxes, -2.0f, 18.0f, -1.6f, 1.6f, {205, 195, 175});
  s->boxes.push_back(Furniture(6.5f, 1.3f, 0.9f, 0.5f, 0.9f, {130, 95, 60}));
  s->boxes.push_back(Furniture(12.0f, -1.3f, 1.2f, 0.5f, 1.1f, {90, 100, 120}));
  ScriptedPerson target;
  target.id = 0;
  target.height_m = ex->Uniform(1.70f, 1.82f);
  target.look = kTargetLook;
  const float j = ex->Uniform(-0.15f, 0.15f);
  target.track.points = {{{2.8f, 0.0f}, 0, 0},
                         {{6.0f, 0.35f + j}, speed, 0},
                         {{9.5f, -0.35f - j}, speed, 1.0f},
                         {{13.5f, 0.25f}, speed, 0},
                         {{17.0f, 0.0f}, speed, 0}};
  target.track.start_s = 1.0f;
  s->people.push_back(target);
  s->robot = FollowRoute(target.track, {0.0f, 0.0f}, 2.8f);
}

bool Build(const std::string& name, Scenario* s) {
  Extras ex(s->seed);
  if (name == "normal" || name == "lighting" || name == "occlusion" || name == "interference") {
    Corridor(s, &ex, 0.7f);
    s->frames = 360;
    const Track& tt = s->people[0].track;
    const double tc = 6.5;  // the moment of the event [s]
    const WalkState at_tc = EvaluateTrack(tt, tc);
    if (name == "lighting") {
      Lighting dim{0.45f, {1.0f, 0.85f, 0.65f}}, half{0.8f, {1.0f, 0.95f, 0.9f}};
      s->lighting = {{0.0, Lighting{}}, {4.0, Lighting{}}, {6.0, dim}, {9.0, dim}, {11.0, half}};
    } else if (name == "occlusion") {
      // A companion joins the target 0.6 m to its left. Someone cuts in between the robot
      // and the pair and walks ahead of the robot for 2 s; behind them the companion crosses
      // behind the target to its right side — hidden, so motion alone cannot tell who is who.
      const double t0 = tc - 1.2, t1 = tc + 0.8;  // the cut-in hides the pair over [t0, t1]
      ScriptedPerson mate;
      mate.id = 1;
      mate.height_m = ex.Uniform(1.60f, 1.85f);
      mate.look = ex.RandomLook();
      const double step = 0.25, end = s->frames / 30.0 + 1.0;
      auto offset = [&](double t) -> Eigen::Vector2f {  // the companion relative to the target
        const double a = t0 + 0.2, b = t1 - 0.4;        // the swap, inside the hidden time
        if (t <= a) return {0.0f, 0.6f};
        if (t >= b) return {0.0f, -0.6f};
        const float f = float((t - a) / (b - a));
        return {0.5f * std::sin(float(M_PI) * f), 0.6f * std::cos(float(M_PI) * f)};
      };
      const Track tt0 = s->people[0].track;  // a copy: people grows below
      // The companion waits ahead, beyond the sensor's 5 m, and joins the target as it passes
      // (so the target is the first person confirmed).
      const double t_join = tc - 2.5;
      mate.track.start_s = float(t_join);
      mate.track.points.push_back({EvaluateTrack(tt0, t_join).position + offset(t_join), 0, 0});
      for (double t = t_join + step; t < end; t += step) {
        const Eigen::Vector2f p = EvaluateTrack(tt0, t).position + offset(t);
        const float len = (p - mate.track.points.back().p).norm();
        if (len < 1e-3f) {
          mate.track.points.back().pause_s += float(step);  // standing with the target
        } else {
          mate.track.points.push_back({p, len / float(step), 0});
        }
      }
      s->people.push_back(mate);
      // The one who cuts in: from the right wall to 1.1 m ahead of the robot, on the line to the
      // pair, along with the robot, and off to the right again.
      ScriptedPerson o;
      o.id = 2;
      o.height_m = ex.Uniform(1.65f, 1.85f);
      o.look = ex.RandomLook();
      auto ahead = [&](double t) -> Eigen::Vector2f {
        const Eigen::Vector2f r = EvaluateTrack(s->robot, t).position;
        const Eigen::Vector2f pair = EvaluateTrack(tt0, t).position + 0.5f * offset(t);
        return r + 1.1f * (pair - r).normalized();
      };
      const Eigen::Vector2f join = ahead(t0), leave = ahead(t1);
      const Eigen::Vector2f from(join.x() - 0.6f, -1.45f), to(leave.x() + 0.8f, -1.45f);
      o.track.points = {{from, 0, 0}, {join, 1.2f, 0}};
      for (double t = t0 + step; t <= t1 + 1e-6; t += step) {
        const Eigen::Vector2f p = ahead(t);
        o.track.points.push_back({p, (p - o.track.points.back().p).norm() / float(step), 0});
      }
      o.track.points.push_back({to, 1.2f, 30.0f});
      o.track.start_s = float(t0 - (join - from).norm() / 1.2f);
      s->people.push_back(o);
    } else if (name == "interference") {
      // A look-alike comes towards the robot and passes close beside the target at tc.
      ScriptedPerson o;
      o.id = 1;
      o.height_m = s->people[0].height_m + ex.Uniform(-0.04f, 0.04f);
      o.look = kTargetLook;
      const Eigen::Vector2f pass = at_tc.position + Eigen::Vector2f(0.0f, -0.55f);
      const Eigen::Vector2f from = pass + Eigen::Vector2f(4.5f, 1.2f);
      o.track.points = {
          {from, 0, 0}, {pass, 0.9f, 0}, {pass + Eigen::Vector2f(-1.4f, -0.6f), 0.9f, 60.0f}};
      o.track.start_s = float(tc - (pass - from).norm() / 0.9);
      s->people.push_back(o);
    }
    return true;
  }
  if (name == "loss") {
    // The target ducks quickly through a side door, waits, and comes back; the robot waits.
    s->frames = 600;
    const Rgb wall{205, 195, 175};
    const float door = 8.0f;
    const float t = 0.1f, h = 2.5f;
    s->boxes = {{{-2.1f, -1.7f, 0}, {18.1f, -1.6f, h}, wall},      // right wall
                {{-2.1f, 1.6f, 0}, {door - 0.6f, 1.7f, h}, wall},  // left wall, to the door
                {{door + 0.6f, 1.6f, 0}, {18.1f, 1.7f, h}, wall},  // left wall, after it
                {{-2.1f, -1.6f, 0}, {-2.0f, 1.6f, h}, wall},
                {{18.0f, -1.6f, 0}, {18.1f, 1.6f, h}, wall},
                {{door - 2.0f, 4.6f, 0}, {door + 2.0f, 4.6f + t, h}, wall},  // the side room
                {{door - 2.0f - t, 1.7f, 0}, {door - 2.0f, 4.6f, h}, wall},
                {{door + 2.0f, 1.7f, 0}, {door + 2.0f + t, 4.6f, h}, wall},
                Furniture(12.0f, -1.3f, 1.2f, 0.5f, 1.1f, {90, 100, 120})};
    ScriptedPerson target;
    target.height_m = ex.Uniform(1.70f, 1.82f);
    target.look = kTargetLook;
    target.track.points = {{{2.8f, 0.0f}, 0, 0},
                           {{door, 0.0f}, 0.7f, 0},
                           {{door, 3.4f}, 1.5f, 3.5f},
                           {{door, 0.0f}, 1.0f, 0},
                           {{15.0f, 0.0f}, 0.7f, 0}};
    target.track.start_s = 1.0f;
    s->people.push_back(target);
    // The robot drives to 2.6 m short of the door, waits until the target is back, goes on.
    const double back = ArrivalTime(target.track, 3);
    s->robot.points = {
        {{0.0f, 0.0f}, 0, 0}, {{door - 2.6f, 0.0f}, 0.7f, 0}, {{15.0f - 2.6f, 0.0f}, 0.7f, 0}};
    s->robot.start_s = target.track.start_s;  // 2.8 m behind, at the same speed
    s->robot.points[1].pause_s = float(std::max(0.0, back + 0.5 - ArrivalTime(s->robot, 1)));
    return true;
  }
  if (name == "follow") {
    // Closed loop: the target walks a loop around a table in a 10 × 8 m room and the robot, which
    // starts 2.5 m behind, has to follow it (driven by velocity commands, not by a script).
    s->frames = 750;
    AddWalls(&s->boxes, 0.0f, 10.0f, -4.0f, 4.0f, {205, 195, 175});
    s->boxes.push_back(Furniture(5.2f, 0.3f, 1.4f, 0.8f, 0.75f, {130, 95, 60}));   // table
    s->boxes.push_back(Furniture(9.3f, -3.3f, 0.8f, 0.8f, 1.2f, {90, 100, 120}));  // cupboard
    ScriptedPerson target;
    target.height_m = ex.Uniform(1.70f, 1.82f);
    target.look = kTargetLook;
    const float j = ex.Uniform(-0.2f, 0.2f);
    const float v = ex.Uniform(0.5f, 0.7f);
    target.track.points = {{{3.0f, 0.0f}, 0, 0}, {{7.5f, -1.6f + j}, v, 0},
                           {{8.2f, 1.8f}, v, 0}, {{5.0f, 2.6f - j}, v, 1.0f},
                           {{2.6f, 1.4f}, v, 0}, {{3.0f, -1.2f + j}, v, 0},
                           {{6.5f, -2.2f}, v, 0}};
    target.track.start_s = 1.0f;
    s->people.push_back(target);
    s->robot.points = {{{0.5f, 0.0f}, 0, 0}};  // waits for its first command
    return true;
  }
  if (name == "crowd" || name == "soak") {
    // Six people walking independently 2.4–5.4 m in front of the robot in an 8 × 6 m room; they
    // stop, turn, and pass behind each other and the furniture. The robot creeps forward.
    s->frames = 300;
    AddWalls(&s->boxes, 0.0f, 8.0f, -3.0f, 3.0f, {205, 195, 175});
    s->boxes.push_back(Furniture(5.2f, -2.4f, 1.0f, 0.8f, 0.8f, {130, 95, 60}));
    s->boxes.push_back(Furniture(7.4f, 2.2f, 0.8f, 1.2f, 1.2f, {90, 100, 120}));
    // Six in the middle of the room (crowd's figures); more spread over all of it.
    const bool many = s->crowd_people > 6;
    const float x0 = many ? 2.6f : 3.0f, x1 = many ? 7.2f : 6.0f, y1 = many ? 2.7f : 2.0f;
    const float wx1 = many ? 7.2f : 6.2f, wy1 = many ? 2.7f : 2.3f;
    for (int id = 0; id < s->crowd_people; ++id) {
      ScriptedPerson p;
      p.id = id;
      p.height_m = id == 0 ? 1.78f : ex.Uniform(1.5f, 1.9f);
      p.look = id == 0 ? kTargetLook : ex.RandomLook();
      Eigen::Vector2f at(ex.Uniform(x0, x1), ex.Uniform(-y1, y1));
      p.track.points.push_back({at, 0, 0});
      for (int k = 0; k < 10; ++k) {
        at = {ex.Uniform(x0, wx1), ex.Uniform(-wy1, wy1)};
        const bool stop = ex.Uniform(0.0f, 1.0f) < 0.3f;
        p.track.points.push_back(
            {at, ex.Uniform(0.3f, 1.5f), stop ? ex.Uniform(0.5f, 2.0f) : 0.0f});
      }
      p.track.start_s = ex.Uniform(0.0f, 1.0f);
      s->people.push_back(p);
    }
    s->robot.points = {{{0.6f, 0.0f}, 0, 0}, {{1.2f, 0.0f}, 0.1f, 0}};
    if (name == "soak") {
      // `crowd` walking on for an hour (`pptrack bench soak`): its first 300 frames are crowd's.
      s->frames = 10000;
      for (ScriptedPerson& p : s->people)
        while (ArrivalTime(p.track, p.track.points.size() - 1) < 3600.0) {
          const Eigen::Vector2f at(ex.Uniform(3.0f, 6.2f), ex.Uniform(-2.3f, 2.3f));
          const bool stop = ex.Uniform(0.0f, 1.0f) < 0.3f;
          p.track.points.push_back(
              {at, ex.Uniform(0.3f, 1.5f), stop ? ex.Uniform(0.5f, 2.0f) : 0.0f});
        }
    }
    return true;
  }
  return false;
}

}  // namespace

WalkState EvaluateTrack(const Track& tr, double t) {
  WalkState st;
  if (tr.points.empty()) return st;
  st.position = tr.points[0].p;
  if (tr.points.size() > 1) st.yaw = SegmentYaw(tr, 0);
  double clock = tr.start_s;
  for (std::size_t i = 0; i + 1 < tr.points.size(); ++i) {
    const Waypoint& next = tr.points[i + 1];
    const float len = (next.p - tr.points[i].p).norm();
    const double dur = next.speed_mps > 0 ? len / next.speed_mps : 0.0;
    if (t < clock) return st;  // not started, or pausing at point i
    if (t < clock + dur) {
      const float f = float((t - clock) / dur);
      st.position = tr.points[i].p + f * (next.p - tr.points[i].p);
      st.yaw = SegmentYaw(tr, i);
      st.speed = next.speed_mps;
      st.distance += f * len;
      return st;
    }
    st.position = next.p;
    st.yaw = SegmentYaw(tr, i);
    st.distance += len;
    clock += dur + next.pause_s;
  }
  return st;
}

double ArrivalTime(const Track& tr, std::size_t i) {
  double clock = tr.start_s;
  for (std::size_t k = 0; k + 1 < tr.points.size() && k < i; ++k) {
    const Waypoint& next = tr.points[k + 1];
    const float len = (next.p - tr.points[k].p).norm();
    clock += next.speed_mps > 0 ? len / next.speed_mps : 0.0;
    if (k + 1 < i) clock += next.pause_s;
  }
  return clock;
}

Lighting Scenario::LightingAt(double t) const {
  if (lighting.empty()) return Lighting{};
  if (t <= lighting.front().t) return lighting.front().lighting;
  for (std::size_t i = 0; i + 1 < lighting.size(); ++i) {
    const LightingKey &a = lighting[i], &b = lighting[i + 1];
    if (t <= b.t) {
      const float f = float((t - a.t) / std::max(1e-9, b.t - a.t));
      return {a.lighting.gain + f * (b.lighting.gain - a.lighting.gain),
              a.lighting.cast + f * (b.lighting.cast - a.lighting.cast)};
    }
  }
  return lighting.back().lighting;
}

SimWorld Scenario::WorldAt(double t) const {
  SimWorld w;
  w.boxes = boxes;
  w.lighting = LightingAt(t);
  for (const auto& sp : people) {
    const WalkState st = EvaluateTrack(sp.track, t);
    SimPerson p;
    p.id = sp.id;
    p.position = st.position;
    p.yaw = st.yaw;
    p.height_m = sp.height_m;
    p.look = sp.look;
    // Swing grows with speed; the phase follows the distance walked (Eq.-free gait model).
    const float amplitude = st.speed > 0 ? 0.35f * std::clamp(st.speed / 1.0f, 0.4f, 1.0f) : 0.0f;
    p.swing_rad =
        amplitude * std::sin(2.0f * float(M_PI) * st.distance / (kStride * sp.height_m / 1.75f));
    w.people.push_back(p);
  }
  return w;
}

const std::vector<std::string>& ScenarioNames() {
  static const std::vector<std::string> names = {"normal", "lighting", "occlusion", "interference",
                                                 "loss",   "crowd",    "follow",    "soak"};
  return names;
}

bool MakeScenario(const std::string& name, std::uint32_t seed, Scenario* scenario,
                  std::string* error, int crowd_people) {
  Scenario s;
  s.name = name;
  s.seed = seed;
  s.crowd_people = crowd_people;
  if (!Build(name, &s)) {
    std::string list;
    for (const auto& n : ScenarioNames()) list += (list.empty() ? "" : ", ") + n;
    *error = "unknown scenario '" + name + "' (valid: " + list + ")";
    return false;
  }
  *scenario = std::move(s);
  return true;
}

std::string ScenarioJson(const Scenario& s) {
  nlohmann::json boxes = nlohmann::json::array();
  for (const auto& b : s.boxes)
    boxes.push_back({{"min", {b.min.x(), b.min.y(), b.min.z()}},
                     {"max", {b.max.x(), b.max.y(), b.max.z()}},
                     {"color", {b.color[0], b.color[1], b.color[2]}}});
  const auto& k = s.sensor.intrinsics;
  const nlohmann::json j = {{"scenario", s.name},
                            {"seed", s.seed},
                            {"fps", s.fps},
                            {"frame", "world: x, y on the floor, z up [m]"},
                            {"floor_z", 0.0},
                            {"boxes", boxes},
                            {"camera",
                             {{"height_m", s.camera_height_m},
                              {"pitch_rad", s.camera_pitch_rad},
                              {"intrinsics",
                               {{"fx", k.fx},
                                {"fy", k.fy},
                                {"cx", k.cx},
                                {"cy", k.cy},
                                {"width", k.width},
                                {"height", k.height}}}}},
                            {"people", s.people.size()}};
  return j.dump(2);
}

}  // namespace pptrack
