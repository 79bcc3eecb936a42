#include "pipeline/surveil/surveil_sim.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "pipeline/frame.hpp"
#include "pipeline/timing.hpp"

namespace pptrack {
namespace {

constexpr float kRoomX = 10.0f, kRoomY = 8.0f;  // the room [0, 10] × [0, 8] m
// The partition: the fixed camera in the corner (0.2, 0.2) cannot see the corner behind it.
const SimBox kPartition{{6.0f, 4.2f, 0.0f}, {6.2f, kRoomY, 2.5f}, {170, 160, 150}};

float Uniform(std::mt19937* rng, float a, float b) {
  return std::uniform_real_distribution<float>(a, b)(*rng);
}

Rgb RandomColour(std::mt19937* rng) {
  return {std::uint8_t(Uniform(rng, 20, 235)), std::uint8_t(Uniform(rng, 20, 235)),
          std::uint8_t(Uniform(rng, 20, 235))};
}

Track Walk(std::initializer_list<Eigen::Vector2f> points, float speed, float start_s) {
  Track t;
  t.start_s = start_s;
  for (const auto& p : points) t.points.push_back({p, speed, 0.0f});
  return t;
}

Eigen::Vector2f Jitter(std::mt19937* rng, Eigen::Vector2f p, float r) {
  return p + Eigen::Vector2f(Uniform(rng, -r, r), Uniform(rng, -r, r));
}

Eigen::Isometry3f BaseAt(const BasePose& p) {
  Eigen::Isometry3f T = Eigen::Isometry3f::Identity();
  T.linear() = Eigen::AngleAxisf(p.yaw, Eigen::Vector3f::UnitZ()).matrix();
  T.translation() = Eigen::Vector3f(p.position.x(), p.position.y(), 0.0f);
  return T;
}

SensorModel Sensor(int width, int height) {
  SensorModel s;
  CameraIntrinsics& k = s.intrinsics;
  const float scale = float(width) / 640.0f;
  k.fx = k.fy = 525.0f * scale;
  k.cx = 0.5f * float(width) - 0.5f;
  k.cy = 0.5f * float(height) - 0.5f;
  k.width = width;
  k.height = height;
  s.max_range_m = 15.0f;
  return s;
}

}  // namespace

SurveilScene MakeSurveilScene(std::uint32_t seed) {
  SurveilScene s;
  s.seed = seed;
  std::mt19937 rng(seed * 7919u + 13u);
  Scenario& w = s.world;
  w.name = "surveil";
  w.seed = seed;
  w.fps = s.fps;
  w.frames = s.frames;
  const Rgb wall{205, 195, 175};
  const float t = 0.1f, h = 2.5f;
  w.boxes.push_back({{-t, -t, 0}, {kRoomX + t, 0, h}, wall});
  w.boxes.push_back({{-t, kRoomY, 0}, {kRoomX + t, kRoomY + t, h}, wall});
  w.boxes.push_back({{-t, 0, 0}, {0, kRoomY, h}, wall});
  w.boxes.push_back({{kRoomX, 0, 0}, {kRoomX + t, kRoomY, h}, wall});
  w.boxes.push_back(kPartition);
  w.boxes.push_back({{2.6f, 6.9f, 0}, {3.8f, 7.5f, 0.8f}, {120, 90, 60}});  // a table

  // The intruder walks in view, then behind the partition, where it wanders slowly.
  ScriptedPerson intruder;
  intruder.id = 0;
  intruder.height_m = Uniform(&rng, 1.65f, 1.85f);
  intruder.look.shirt = RandomColour(&rng);
  intruder.look.trousers = RandomColour(&rng);
  const float speed = Uniform(&rng, 0.6f, 0.8f);
  intruder.track = Walk({Jitter(&rng, {1.6f, 3.2f}, 0.3f), Jitter(&rng, {4.5f, 2.4f}, 0.3f),
                         Jitter(&rng, {7.2f, 2.6f}, 0.2f), Jitter(&rng, {8.0f, 6.6f}, 0.2f)},
                        speed, 1.0f);
  // Behind the partition: a slow loop of the corner the camera cannot see, repeated. (Hidden:
  // the ray from the camera at (0.2, 0.2) crosses the partition's x = 6 above its end y = 4.2,
  // i.e. y > 0.2 + 4 (x − 0.2) / 5.8, here with 0.4 m to spare for the body's width; the head
  // stays below the partition's 2.5 m top on the ray from 3 m.)
  const Eigen::Vector2f a = Jitter(&rng, {8.9f, 7.2f}, 0.2f), b = Jitter(&rng, {7.2f, 6.9f}, 0.2f),
                        c = Jitter(&rng, {8.4f, 6.6f}, 0.2f);
  for (int lap = 0; lap < 4; ++lap)
    for (const auto& p : {a, b, c}) intruder.track.points.push_back({p, 0.35f, 1.5f});
  w.people.push_back(intruder);
  s.tags.push_back("");

  // Two authorised people walk loops in the camera's part of the room.
  const std::vector<std::vector<Eigen::Vector2f>> loops = {
      {{2.5f, 1.5f}, {5.2f, 1.2f}, {4.8f, 3.8f}, {2.2f, 4.2f}},
      {{3.0f, 5.6f}, {1.5f, 2.5f}, {4.0f, 3.0f}, {5.0f, 5.8f}}};
  for (int k = 0; k < 2; ++k) {
    ScriptedPerson p;
    p.id = k + 1;
    p.height_m = Uniform(&rng, 1.6f, 1.9f);
    p.look.shirt = RandomColour(&rng);
    p.look.trousers = RandomColour(&rng);
    const float sp = Uniform(&rng, 0.5f, 0.9f);
    p.track.start_s = Uniform(&rng, 0.0f, 2.0f);
    for (int lap = 0; lap < 6; ++lap)
      for (const auto& q : loops[std::size_t(k)])
        p.track.points.push_back({Jitter(&rng, q, 0.3f), sp, 0.0f});
    w.people.push_back(p);
    s.tags.push_back("tag-" + std::to_string(k + 1));
  }

  // The corner camera, 3 m up, looking along the diagonal.
  BasePose corner;
  corner.position = {0.2f, 0.2f};
  corner.yaw = std::atan2(3.8f, 4.8f);
  s.T_world_fixed = CameraOnBase(BaseAt(corner), 3.0f, std::atan2(3.0f, 6.0f));
  s.fixed_sensor = Sensor(384, 288);
  // Calibration: floor markers projected into the camera and "clicked" to ±1 px.
  s.calibration.name = "corner";
  const Eigen::Isometry3f T_camera_world = s.T_world_fixed.inverse();
  for (const Eigen::Vector2f& m :
       {Eigen::Vector2f(2, 1), Eigen::Vector2f(5, 1), Eigen::Vector2f(1.5, 4),
        Eigen::Vector2f(5, 4.5), Eigen::Vector2f(3.5, 2.5), Eigen::Vector2f(6, 2)}) {
    const Eigen::Vector3f pc = T_camera_world * Eigen::Vector3f(m.x(), m.y(), 0);
    const Eigen::Vector2f uv = s.fixed_sensor.intrinsics.Project(pc);
    s.calibration.image.push_back({uv.x() + Uniform(&rng, -1, 1), uv.y() + Uniform(&rng, -1, 1)});
    s.calibration.map.push_back({m.x(), m.y()});
  }
  std::string error;
  FloorHomography::Fit(s.calibration.image, s.calibration.map, &s.calibration.homography, &error);

  // The floor plan at 0.1 m: the boxes' footprints occupied.
  GridGeometry g;
  g.resolution = 0.1f;
  g.origin = {-0.5f, -0.5f};
  g.width = int((kRoomX + 1.0f) / g.resolution);
  g.height = int((kRoomY + 1.0f) / g.resolution);
  s.floor = Grid2D(g, Cell::kFree);
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      const Eigen::Vector2f c = g.CenterOf({x, y});
      bool inside = c.x() > 0 && c.y() > 0 && c.x() < kRoomX && c.y() < kRoomY;
      for (const SimBox& b : w.boxes)
        if (c.x() >= b.min.x() && c.x() <= b.max.x() && c.y() >= b.min.y() && c.y() <= b.max.y())
          inside = false;
      s.floor.at({x, y}) = inside ? Cell::kFree : Cell::kOccupied;
    }

  s.robot_start.position = Jitter(&rng, {1.2f, 6.8f}, 0.3f);
  s.robot_start.yaw = Uniform(&rng, -3.1f, 3.1f);
  s.robot_sensor = Sensor(320, 240);
  return s;
}

std::vector<TagFix> SceneTagStream(const SurveilScene& scene) {
  std::mt19937 rng(scene.seed * 31u + 7u);
  std::normal_distribution<float> noise(0.0f, scene.tag_noise_m);
  std::vector<TagFix> fixes;
  const double end = scene.frames / scene.fps;
  for (double t = 0; t <= end; t += scene.tag_period_s)
    for (std::size_t i = 0; i < scene.world.people.size(); ++i) {
      if (scene.tags[i].empty()) continue;
      const Eigen::Vector2f p = EvaluateTrack(scene.world.people[i].track, t).position;
      fixes.push_back({t, scene.tags[i], p + Eigen::Vector2f(noise(rng), noise(rng))});
    }
  return fixes;
}

cv::Mat RenderFixedCamera(const SurveilScene& scene, double t, bool empty_room,
                          PersonPixels* intruder) {
  SimWorld world = scene.world.WorldAt(t);
  if (empty_room) world.people.clear();
  const SimRender r =
      RenderWorld(world, scene.fixed_sensor, scene.T_world_fixed, std::uint64_t(t * 1000.0) + 17u);
  if (intruder) *intruder = r.people.empty() ? PersonPixels{} : r.people[0];
  return BgrFromRgb(ImageFromCloud(r.cloud, scene.fixed_sensor.intrinsics));
}

Eigen::Vector2f IntruderAt(const SurveilScene& scene, double t) {
  return EvaluateTrack(scene.world.people[0].track, t).position;
}

bool IntruderInView(const PersonPixels& p) { return p.total > 0 && p.VisibleFraction() >= 0.25f; }

bool OnIntruder(const ImageBox& box, const PersonPixels& p) {
  if (p.visible == 0) return false;
  return box.cx() >= float(p.u0) && box.cx() <= float(p.u1) && box.cy() >= float(p.v0) &&
         box.cy() <= float(p.v1);
}

// --- camera ---------------------------------------------------------------------------------

CameraStation::CameraStation(const CameraCalibration& calibration, const BlobConfig& config)
    : name_(calibration.name), plugin_(config, calibration.name) {
  plugin_.set_calibration(calibration.homography);
}

bool CameraStation::WatchEmptyRoom(const SurveilScene& scene, std::string* error, int frames,
                                   double start_s, double period_s) {
  std::vector<CameraSighting> sightings;
  const cv::Mat empty = RenderFixedCamera(scene, 0.0, true);
  for (int k = 0; k < frames; ++k)
    if (!Process(start_s + k * period_s, empty, &sightings, error)) return false;
  return true;
}

bool CameraStation::Process(double t, const cv::Mat& bgr, std::vector<CameraSighting>* sightings,
                            std::string* error) {
  ImageResult result;
  if (!plugin_.Process({t, bgr}, &result, error)) return false;
  sightings->clear();
  if (result.detections.empty()) return true;
  const RgbImage rgb = RgbFromBgr(bgr);
  const cv::Mat& fg = plugin_.foreground();
  for (const ImageDetection& d : result.detections) {
    if (!d.map) continue;
    CameraSighting s;
    s.camera = name_;
    s.box = d.box;
    s.xy = *d.map;
    s.model = ComputeMaskedColorHistogram(rgb, d.box, fg.isContinuous() ? fg.data : nullptr);
    if (s.model.mass <= 0) continue;
    sightings->push_back(s);
  }
  return true;
}

// --- centre ---------------------------------------------------------------------------------

bool CentreConfig::IsValid(std::string* error) const {
  if (!(merge_radius_m > 0) || !(tag_radius_m > 0) || !(gate_m > 0)) {
    *error = "centre: merge radius, tag radius and gate must be > 0 m";
    return false;
  }
  if (confirm_frames < 1 || !(resend_s > 0) || !(lost_s > 0) || !(tag_max_age_s > 0)) {
    *error = "centre: confirm frames must be >= 1 and resend / lost / tag age > 0 s";
    return false;
  }
  if (!(walk_speed >= 0) || !(max_gate_m >= gate_m) ||
      !(max_model_distance > 0 && max_model_distance <= 1) ||
      !(reacquire_model_distance > 0 && reacquire_model_distance <= 1)) {
    *error =
        "centre: walk speed and colour-after >= 0, max gate >= gate, model distances in "
        "(0, 1]";
    return false;
  }
  if (!(model_rate > 0 && model_rate <= 1)) {
    *error = "centre: model rate must be in (0, 1]";
    return false;
  }
  return true;
}

std::optional<HandOff> ControlCentre::Update(double t, const std::vector<CameraSighting>& sightings,
                                             const std::vector<TagFix>& tags) {
  std::vector<LocalisedPerson> people = MergeSightings(sightings, config_.merge_radius_m);
  IdentifyIntruders(&people, tags, config_.tag_radius_m);
  // The intruder nearest the candidate (any intruder when there is none yet).
  const LocalisedPerson* best = nullptr;
  float best_d = 1e30f;
  for (const auto& p : people) {
    if (!p.intruder) continue;
    const float d = have_ ? (p.xy - last_.xy).norm() : 0.0f;
    if (have_) {
      // Unseen for long, the last position says nothing any more (the camera missed frames,
      // the person crossed a blind spot): then colour alone decides.
      const float gate = config_.gate_m + config_.walk_speed * float(t - last_seen_);
      const bool stale = gate > config_.max_gate_m;
      if (!stale && d > gate) continue;
      float colour = 1;
      for (const auto& c : p.sightings)
        colour = std::min({colour, BhattacharyyaDistance(c.model, last_.model),
                           BhattacharyyaDistance(c.model, last_sighting_)});
      if (colour > (stale ? config_.reacquire_model_distance : config_.max_model_distance))
        continue;
    }
    if (d < best_d) best_d = d, best = &p;
  }
  if (best) {
    // The sighting with the most kernel mass gives the colour evidence.
    const CameraSighting* s = &best->sightings.front();
    for (const auto& c : best->sightings)
      if (c.model.mass > s->model.mass) s = &c;
    last_sighting_ = s->model;
    const bool single = s->box.height >= config_.min_model_aspect * s->box.width;
    if (!have_) {
      last_.model = s->model;
      run_ = 0;
      model_clean_ = single;
    } else if (single) {  // a merged first model is replaced by the first clean one
      if (model_clean_)
        last_.model.Blend(s->model, config_.model_rate);
      else
        last_.model = s->model;
      model_clean_ = true;
    }
    have_ = true;
    ++run_;  // seen again after a loss: confirmed again before the next hand-off
    last_.t = t;
    last_.xy = best->xy;
    last_.camera = s->camera;
    last_seen_ = t;
    lost_sent_ = false;
    if (run_ >= config_.confirm_frames) confirmed_ = true;
    if (confirmed_ && run_ >= config_.confirm_frames && t - last_sent_ >= config_.resend_s - 1e-9) {
      last_sent_ = t;
      return last_;
    }
    return std::nullopt;
  }
  if (have_ && t - last_seen_ > config_.lost_s) run_ = 0;
  if (have_ && !confirmed_ && t - last_seen_ > config_.lost_s) have_ = false;
  if (confirmed_ && !lost_sent_ && t - last_seen_ >= config_.lost_s) {
    lost_sent_ = true;  // the last sighting: where it went out of view ...
    if (last_sent_ == last_seen_) return std::nullopt;  // ... unless that one was just sent
    last_sent_ = t;
    return last_;
  }
  return std::nullopt;
}

// --- robot ----------------------------------------------------------------------------------

const char* RobotPhaseName(RobotPhase p) {
  switch (p) {
    case RobotPhase::kIdle:
      return "idle";
    case RobotPhase::kGoing:
      return "going";
    case RobotPhase::kFacing:
      return "facing";
    case RobotPhase::kSearching:
      return "searching";
    case RobotPhase::kFollowing:
      return "following";
  }
  return "?";
}

bool RobotConfig::IsValid(std::string* error) const {
  if (!traversability.IsValid(error) || !control.IsValid(error) || !search.IsValid(error) ||
      !filter.IsValid(error))
    return false;
  if (replan_frames < 1) {
    *error = "robot: replan_frames >= 1";
    return false;
  }
  if (!(view_min_m > 0) || !(view_max_m > view_min_m)) {
    *error = "robot: viewing distances must satisfy 0 < min < max";
    return false;
  }
  if (!(view_radius_m >= 0) || !(view_coverage >= 0 && view_coverage <= 1) ||
      reference_frames < 1 || !(close_fraction > 0 && close_fraction <= 1)) {
    *error =
        "robot: view radius >= 0, coverage and close fraction in [0, 1], reference frames >= 1";
    return false;
  }
  if (scan_after_frames < 1 || lost_frames < 1 || !(lost_distance > 0 && lost_distance <= 1)) {
    *error = "robot: scan / lost frames must be >= 1 and the lost distance in (0, 1]";
    return false;
  }
  if (!camera.IsValid(error)) return false;
  if (!(camera_height_m > 0) || !(accept_m > 0) || !(walk_speed >= 0) || !(fresh_s > 0) ||
      mismatch_frames < 1) {
    *error =
        "robot: camera height, accept distance, fresh age > 0, walk speed >= 0, "
        "mismatch frames >= 1";
    return false;
  }
  if (!(frame_s > 0)) {
    *error = "robot: the frame period must be > 0 s";
    return false;
  }
  if (!(turn_rate > 0) || !(forward_speed > 0) || !(back_speed > 0) || !(scan_rate > 0)) {
    *error = "robot: turn, scan, forward and back speeds must be > 0";
    return false;
  }
  if (decider.alpha < 1) {
    *error = "robot: alpha must be >= 1";
    return false;
  }
  return true;
}

SurveilRobot::SurveilRobot(const RobotConfig& config, const Grid2D& floor, std::uint32_t seed)
    : config_(config),
      floor_(floor),
      free_(Traversable(floor, config.traversability)),
      body_(BodyGrid(floor, config.traversability)),
      controller_(config.control),
      filter_(config.filter),
      decider_(config.decider),
      rng_(seed) {}

std::unique_ptr<SurveilRobot> SurveilRobot::Create(const RobotConfig& config, const Grid2D& floor,
                                                   std::uint32_t seed, std::string* error) {
  if (!config.IsValid(error)) return nullptr;
  if (floor.cells.empty()) {
    *error = "robot: the floor plan is empty";
    return nullptr;
  }
  return std::unique_ptr<SurveilRobot>(new SurveilRobot(config, floor, seed));
}

void SurveilRobot::Receive(const HandOff& h) {
  if (handoff_ && h.t < handoff_->t) return;  // an older message arriving late
  handoff_ = h;
  new_handoff_ = true;
}

bool SurveilRobot::ViewingLocation(const Eigen::Vector2f& from, const Eigen::Vector2f& target,
                                   const std::vector<Eigen::Vector2f>& excluded,
                                   Eigen::Vector2f* place, Plan* plan) const {
  const GridGeometry& g = free_.geometry;
  auto sees = [&](const Eigen::Vector2f& p, const Eigen::Vector2f& q) {  // every 5 cm
    const int n = std::max(1, int((q - p).norm() / 0.05f));
    for (int k = 1; k < n; ++k) {
      const Eigen::Vector2i c = g.CellOf(p + (q - p) * (float(k) / float(n)));
      if (!g.Contains(c) || floor_.at(c) == Cell::kOccupied) return false;
    }
    return true;
  };
  // Where the person may be by now: the goal and two rings around it.
  std::vector<Eigen::Vector2f> disc{target};
  for (const float r : {0.5f * config_.view_radius_m, config_.view_radius_m})
    for (int k = 0; k < 12; ++k) {
      const float a = float(k) * float(M_PI) / 6.0f;
      disc.push_back(target + r * Eigen::Vector2f(std::cos(a), std::sin(a)));
    }
  struct Candidate {
    Eigen::Vector2i cell;
    float crow;
    int seen;
  };
  std::vector<Candidate> candidates;
  int best_seen = 0;
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      const Eigen::Vector2i c(x, y);
      if (!free_.Free(c)) continue;
      const Eigen::Vector2f p = g.CenterOf(c);
      const float d = (p - target).norm();
      if (d < config_.view_min_m || d > config_.view_max_m || !sees(p, target)) continue;
      bool near_tried = false;
      for (const auto& e : excluded) near_tried |= (p - e).norm() < 1.0f;
      if (near_tried) continue;
      int seen = 0;
      for (const auto& q : disc) {
        const Eigen::Vector2i qc = g.CellOf(q);
        seen += g.Contains(qc) && floor_.at(qc) != Cell::kOccupied && sees(p, q);
      }
      best_seen = std::max(best_seen, seen);
      candidates.push_back({c, (p - from).norm(), seen});
    }
  candidates.erase(std::remove_if(candidates.begin(), candidates.end(),
                                  [&](const Candidate& c) {
                                    return float(c.seen) < config_.view_coverage * float(best_seen);
                                  }),
                   candidates.end());
  if (candidates.empty()) return false;
  // The nearest few as the crow flies, then the shortest path among them.
  std::sort(candidates.begin(), candidates.end(),
            [](const Candidate& a, const Candidate& b) { return a.crow < b.crow; });
  bool any = false;
  for (std::size_t i = 0; i < candidates.size() && i < 40; ++i) {
    const Plan p = PlanBfsCells(free_, g.CellOf(from), candidates[i].cell);
    if (!p.reachable) continue;
    if (!any || p.length_m < plan->length_m) *plan = p, *place = g.CenterOf(candidates[i].cell);
    any = true;
  }
  return any;
}

std::optional<Eigen::Vector2f> SurveilRobot::FloorOf(const BasePose& pose,
                                                     const ImageBox& box) const {
  const CameraIntrinsics& k = config_.camera;
  const float v = box.y + box.height;
  if (v >= 0.97f * float(k.height)) return std::nullopt;  // cut by the image's edge
  const Eigen::Isometry3f T = CameraOnBase(BaseAt(pose), config_.camera_height_m, 0.0f);
  const Eigen::Vector3f d =
      T.linear() * Eigen::Vector3f((box.cx() - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0f);
  if (d.z() > -1e-3f) return std::nullopt;  // at or above the horizon
  const Eigen::Vector3f p = T.translation() - (T.translation().z() / d.z()) * d;
  return Eigen::Vector2f(p.x(), p.y());
}

bool SurveilRobot::SetGoal(const Eigen::Vector2f& from) {
  Eigen::Vector2f place;
  Plan plan;
  if (!ViewingLocation(from, handoff_->xy, tried_, &place, &plan)) return false;
  goal_ = place;
  plan_ = plan;
  phase_ = RobotPhase::kGoing;
  since_plan_ = 0;
  return true;
}

RobotStep SurveilRobot::Step(double t, const BasePose& pose, const RgbImage& image) {
  RobotStep out;
  if (new_handoff_ && phase_ != RobotPhase::kFollowing) {
    new_handoff_ = false;
    tried_.clear();
    SetGoal(pose.position);
  }
  out.goal = goal_;
  Command cmd;
  switch (phase_) {
    case RobotPhase::kIdle:
      cmd = controller_.Stop(t, "waiting for a hand-off");
      break;
    case RobotPhase::kGoing:
      cmd = Going(t, pose);
      break;
    case RobotPhase::kFacing:
      cmd = Facing(t, pose);  // facing the hand-off: the search starts in this same frame
      break;
    case RobotPhase::kSearching:
    case RobotPhase::kFollowing:
      break;
  }
  if (phase_ == RobotPhase::kSearching)
    cmd = Searching(t, pose, image, &out);
  else if (phase_ == RobotPhase::kFollowing && !out.found_now)
    cmd = Following(t, pose, image, &out);
  // Never into a wall: the plan's cells are safe, the decisions' moves are checked (the
  // Navigator's stop check, on the body grid of the building's plan).
  if (cmd.v != 0 && !ClearAhead(body_, pose, float(cmd.v * config_.frame_s * 3))) cmd.v = 0;
  out.phase = phase_;
  out.v = cmd.v;
  out.w = cmd.w;
  return out;
}

Command SurveilRobot::Going(double t, const BasePose& pose) {
  if (controller_.Reached(pose, plan_)) {
    phase_ = RobotPhase::kFacing;
    return controller_.Stop(t, "at the viewing location");
  }
  if (++since_plan_ >= config_.replan_frames) {  // replanned from where the robot is now
    Plan p = PlanBfs(free_, pose.position, goal_);
    if (p.reachable) plan_ = p;
    since_plan_ = 0;
  }
  return controller_.Drive(t, pose, plan_, DriveMode::kGoto, "to the hand-off");
}

Command SurveilRobot::Facing(double t, const BasePose& pose) {
  bool facing = false;
  const Command cmd =
      controller_.Face(t, pose, handoff_->xy, DriveMode::kGoto, "facing the hand-off", &facing);
  if (facing) phase_ = RobotPhase::kSearching, search_frames_ = 0;
  return cmd;
}

Command SurveilRobot::Searching(double t, const BasePose& pose, const RgbImage& image,
                                RobotStep* out) {
  const double dt = config_.frame_s;
  Command cmd;
  // §3.2, every frame until found; after a while the robot turns on the spot to look around.
  SearchResult r = StochasticTargetSearch(image, handoff_->model, config_.search, &rng_);
  if (r.found) {
    // Someone the hand-off cannot be: too far from where the intruder was handed over.
    out->target_xy = FloorOf(pose, r.box);
    const float reach = config_.accept_m + config_.walk_speed * float(t - handoff_->t);
    if (out->target_xy && (*out->target_xy - handoff_->xy).norm() > reach) {
      r.found = false;
      out->rejected = 1;
      out->target_xy.reset();
    }
  }
  if (r.found) {
    mismatch_run_ = 0;
    filter_.Init(r.box, &rng_);
    reference_height_ = 0;
    heights_.clear();
    decider_ = MotionDecider(config_.decider);
    phase_ = RobotPhase::kFollowing;
    lost_run_ = 0;
    out->found_now = true;
    out->target = r.box;
    out->distance = r.best_distance;
    cmd = controller_.Stop(t, "found");
  } else if (++search_frames_ > config_.scan_after_frames) {
    cmd.v = 0, cmd.w = config_.scan_rate;
    // A whole turn without the target: the next viewing location (none left: keep turning).
    const int turn = int(2 * M_PI / config_.scan_rate / dt);
    if (search_frames_ > config_.scan_after_frames + turn) {
      tried_.push_back(pose.position);
      search_frames_ = 0;
      if (!SetGoal(pose.position)) tried_.clear();
    }
  } else {
    cmd = controller_.Stop(t, "searching");
  }
  return cmd;
}

Command SurveilRobot::Following(double t, const BasePose& pose, const RgbImage& image,
                                RobotStep* out) {
  Command cmd;
  // §3.3: the filter's estimate, then the α-gated decision.
  const ImageBox box = filter_.Step(image, handoff_->model, &rng_);
  out->target = box;
  out->distance = filter_.distance();
  out->target_xy = FloorOf(pose, box);
  lost_run_ = filter_.distance() > config_.lost_distance ? lost_run_ + 1 : 0;
  // The centre still sees the intruder, and somewhere else: this is someone else — unless the
  // colours match so well that the robot trusts its own eyes (the centre, too, can take
  // someone else for the intruder once it has lost it).
  if (out->target_xy && t - handoff_->t <= config_.fresh_s &&
      filter_.distance() > config_.trusted_distance)
    mismatch_run_ =
        (*out->target_xy - handoff_->xy).norm() > config_.accept_m + 0.5f ? mismatch_run_ + 1 : 0;
  if (mismatch_run_ >= config_.mismatch_frames) {
    mismatch_run_ = 0;
    tried_.clear();
    if (!SetGoal(pose.position)) phase_ = RobotPhase::kSearching, search_frames_ = 0;
    out->target.reset();
    cmd = controller_.Stop(t, "following someone else");
  } else if (lost_run_ >= config_.lost_frames) {
    phase_ = RobotPhase::kSearching;
    search_frames_ = 0;
    out->target.reset();
    cmd = controller_.Stop(t, "lost");
  } else {
    cmd.v = cmd.w = 0;
    // The reference size is the filter's own (the search's mean box is larger): the median
    // of its first frames; until then turns only.
    if (reference_height_ <= 0) {
      heights_.push_back(box.height);
      if (int(heights_.size()) >= config_.reference_frames) {
        std::nth_element(heights_.begin(), heights_.begin() + heights_.size() / 2, heights_.end());
        reference_height_ = heights_[heights_.size() / 2];
      }
    }
    const float reference = reference_height_ > 0 ? reference_height_ : box.height;
    switch (decider_.Update(box, image.width, reference)) {
      case RobotMove::kTurnLeft:
        cmd.w = config_.turn_rate;
        break;
      case RobotMove::kTurnRight:
        cmd.w = -config_.turn_rate;
        break;
      case RobotMove::kForward:  // not onto a person who already fills the view
        if (box.height < config_.close_fraction * float(image.height))
          cmd.v = config_.forward_speed;
        break;
      case RobotMove::kBack:
        cmd.v = -config_.back_speed;
        break;
      case RobotMove::kStay:
        break;
    }
  }
  return cmd;
}

// --- the simulated robot --------------------------------------------------------------------

Eigen::Isometry3f SimulatedRobot::CameraPose() const {
  return CameraOnBase(BaseAt(pose_), scene_->robot_camera_height_m, 0.0f);
}

RgbImage SimulatedRobot::View(double t, PersonPixels* intruder) {
  const SimRender r = renderer_.Render(scene_->world.WorldAt(t), scene_->robot_sensor, CameraPose(),
                                       ++frame_ + 1000003u * scene_->seed);
  if (intruder) *intruder = r.people.empty() ? PersonPixels{} : r.people[0];
  return ImageFromCloud(r.cloud, scene_->robot_sensor.intrinsics);
}

void SimulatedRobot::Drive(float v, float w, double dt) {
  BasePose next = pose_;
  next.yaw = std::atan2(std::sin(pose_.yaw + w * float(dt)), std::cos(pose_.yaw + w * float(dt)));
  next.position += float(v * dt) * Eigen::Vector2f(std::cos(pose_.yaw), std::sin(pose_.yaw));
  const GridGeometry& g = scene_->floor.geometry;
  const Eigen::Vector2i c = g.CellOf(next.position);
  if (!g.Contains(c) || scene_->floor.at(c) == Cell::kOccupied) next.position = pose_.position;
  pose_ = next;
}

// --- one process ----------------------------------------------------------------------------

std::unique_ptr<RobotRun> RobotRun::Create(const SurveilScene& scene, const RobotConfig& config,
                                           const std::string& frames_csv, std::string* error) {
  auto robot = SurveilRobot::Create(config, scene.floor, scene.seed, error);
  if (!robot) return nullptr;
  std::unique_ptr<RobotRun> run(new RobotRun(scene));
  run->robot_ = std::move(robot);
  run->trial_.seed = scene.seed;
  if (!frames_csv.empty()) {
    if (!MakeParentDirectories(frames_csv, error) || !run->csv_.Open(frames_csv, error) ||
        !run->csv_.Write(
            "t,phase,robot_x,robot_y,robot_yaw,v,w,intruder_x,intruder_y,visible,in_view,"
            "box_x,box_y,box_w,box_h,on_target,distance,handoff_x,handoff_y,handoff_error\n",
            error))
      return nullptr;
  }
  return run;
}

bool RobotRun::Receive(const HandOff& h, double t) {
  // QoS 1 delivers at least once: a message resent after a reconnect may arrive twice.
  for (const double seen : received_)
    if (seen == h.t) return false;
  received_.push_back(h.t);
  const double e = (h.xy - IntruderAt(*scene_, h.t)).norm();
  ++trial_.handoffs;
  error_sum_ += e;
  if (trial_.first_handoff_t < 0) trial_.first_handoff_t = t;
  if (trial_.found_t < 0) trial_.handoff_error_m = e;
  robot_->Receive(h);
  pending_ = h;
  pending_error_ = e;
  return true;
}

RobotStep RobotRun::Frame(double t, const PersonPixels* fixed_view) {
  PersonPixels px, fixed;
  if (fixed_view)
    fixed = *fixed_view;
  else
    RenderFixedCamera(*scene_, t, false, &fixed);
  image_ = body_.View(t, &px);
  const auto t0 = std::chrono::steady_clock::now();
  const RobotStep step = robot_->Step(t, body_.pose(), image_);
  robot_ms_ += MsSince(t0);
  ++frames_;
  if (trial_.first_handoff_t >= 0 && fixed.VisibleFraction() < 0.05f) {
    ++trial_.hidden_frames;
    hidden_in_view_ += IntruderInView(px);
  }
  if (step.found_now && trial_.found_t < 0) {
    trial_.found_t = t;
    trial_.time_to_find_s = trial_.first_handoff_t >= 0 ? t - trial_.first_handoff_t : -1;
    trial_.found_right = step.target && OnIntruder(*step.target, px);
  } else if (trial_.found_t >= 0) {
    ++trial_.frames_after;
    in_view_ += IntruderInView(px);
    on_target_ +=
        step.phase == RobotPhase::kFollowing && step.target && OnIntruder(*step.target, px);
  }
  if (csv_.is_open()) {  // a row at a time: a stopped or killed run keeps whole rows
    const Eigen::Vector2f ip = IntruderAt(*scene_, t);
    const BasePose& bp = body_.pose();
    char row[384];
    int n =
        std::snprintf(row, sizeof(row), "%.2f,%s,%.3f,%.3f,%.3f,%.2f,%.2f,%.3f,%.3f,%.3f,%d,", t,
                      RobotPhaseName(step.phase), bp.position.x(), bp.position.y(), bp.yaw, step.v,
                      step.w, ip.x(), ip.y(), px.VisibleFraction(), int(IntruderInView(px)));
    if (step.target)
      n += std::snprintf(row + n, sizeof(row) - n, "%.1f,%.1f,%.1f,%.1f,%d,%.3f,", step.target->x,
                         step.target->y, step.target->width, step.target->height,
                         int(OnIntruder(*step.target, px)), step.distance);
    else
      n += std::snprintf(row + n, sizeof(row) - n, ",,,,,,");
    if (pending_)
      std::snprintf(row + n, sizeof(row) - n, "%.3f,%.3f,%.3f\n", pending_->xy.x(),
                    pending_->xy.y(), pending_error_);
    else
      std::snprintf(row + n, sizeof(row) - n, ",,\n");
    std::string error;
    csv_.Write(row, &error);  // a failure is kept and reported by Finish
  }
  pending_.reset();
  body_.Drive(step.v, step.w, 1.0 / scene_->fps);
  return step;
}

bool RobotRun::Finish(SurveilTrial* trial, std::string* error) {
  trial_.mean_handoff_error_m = trial_.handoffs ? error_sum_ / trial_.handoffs : -1;
  if (trial_.frames_after > 0) {
    trial_.in_view = double(in_view_) / trial_.frames_after;
    trial_.on_target = double(on_target_) / trial_.frames_after;
  }
  if (trial_.hidden_frames > 0)
    trial_.hidden_in_view = double(hidden_in_view_) / trial_.hidden_frames;
  trial_.robot_ms = frames_ ? robot_ms_ / frames_ : 0;
  *trial = trial_;
  return !csv_.is_open() || csv_.Close(error);
}

bool RunSurveilTrial(const SurveilScene& scene, const SurveilOptions& options, SurveilTrial* trial,
                     std::string* error) {
  if (!options.blobs.IsValid(error) || !options.centre.IsValid(error)) return false;
  RobotConfig robot_config = options.robot;
  robot_config.frame_s = 1.0 / scene.fps;
  auto robot = RobotRun::Create(scene, robot_config, options.frames_csv, error);
  if (!robot) return false;
  CameraStation camera(scene.calibration, options.blobs);
  ControlCentre centre(options.centre);
  const std::vector<TagFix> tags = SceneTagStream(scene);
  // The camera has watched the empty room before the trial starts (its background model).
  if (!camera.WatchEmptyRoom(scene, error)) return false;
  std::vector<CameraSighting> sightings;
  double fixed_ms = 0;
  std::vector<cv::Mat> strip;
  const int strip_every = scene.frames / 6;
  for (int f = 0; f < scene.frames; ++f) {
    const double t = f / scene.fps;
    PersonPixels seen;
    const cv::Mat view = RenderFixedCamera(scene, t, false, &seen);
    const auto t0 = std::chrono::steady_clock::now();
    if (!camera.Process(t, view, &sightings, error)) return false;
    const std::optional<HandOff> h = centre.Update(t, sightings, TagsAt(tags, t, 1.5));
    fixed_ms += MsSince(t0);
    if (h) {
      // Through the message format, as over the broker.
      HandOff received;
      if (!HandOffFromJson(HandOffToJson(*h), &received, error)) return false;
      robot->Receive(received, t);
    }
    const RobotStep step = robot->Frame(t, &seen);
    if (!options.strip_path.empty() && strip_every > 0 && f % strip_every == strip_every / 2) {
      cv::Mat a = view.clone(), b = BgrFromRgb(robot->image());
      for (const auto& s : sightings)
        cv::rectangle(a, cv::Rect2f(s.box.x, s.box.y, s.box.width, s.box.height), {0, 255, 255}, 1);
      if (step.target)
        cv::rectangle(
            b, cv::Rect2f(step.target->x, step.target->y, step.target->width, step.target->height),
            {0, 0, 255}, 2);
      cv::putText(b, std::string(RobotPhaseName(step.phase)) + " t=" + std::to_string(int(t)),
                  {4, 14}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {255, 255, 255}, 1);
      cv::resize(b, b, a.size());  // 320 × 240 → 384 × 288, the same aspect
      cv::Mat pair;
      cv::hconcat(a, b, pair);
      strip.push_back(pair);
    }
  }
  if (!robot->Finish(trial, error)) return false;
  trial->fixed_ms = fixed_ms / scene.frames;
  if (!strip.empty()) {
    cv::Mat all;
    cv::vconcat(strip, all);
    if (!cv::imwrite(options.strip_path, all)) {
      *error = "cannot write " + options.strip_path;
      return false;
    }
  }
  return true;
}

}  // namespace pptrack
