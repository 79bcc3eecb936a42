#include "mapping/controller.hpp"

#include <algorithm>
#include <cmath>

#include "filters/validate.hpp"

namespace pptrack {
namespace {

float WrapAngle(float a) { return std::atan2(std::sin(a), std::cos(a)); }

int Sign(float x, float deadband) { return x > deadband ? 1 : x < -deadband ? -1 : 0; }

float StepTowards(float from, float to, float max_step) {
  return from + std::clamp(to - from, -max_step, max_step);
}

}  // namespace

const char* ToString(DriveMode m) {
  switch (m) {
    case DriveMode::kFollow:
      return "follow";
    case DriveMode::kSearch:
      return "search";
    case DriveMode::kGoto:
      return "goto";
    case DriveMode::kStop:
      return "stop";
  }
  return "?";
}

bool ControlConfig::IsValid(std::string* error) const {
  if (!(follow_distance_m > 0)) return Violation(error, "control follow_distance_m > 0");
  if (action_frames < 1) return Violation(error, "control action_frames >= 1");
  if (!(v_max > 0 && w_max > 0 && a_max > 0 && dw_max > 0))
    return Violation(error, "control v_max, w_max, a_max, dw_max > 0");
  if (!(k_v > 0 && k_w > 0)) return Violation(error, "control gains k_v, k_w > 0");
  if (!(turn_deadband_rad >= 0 && move_deadband_m >= 0 && lookahead_m > 0 && goal_reached_m > 0))
    return Violation(error, "control deadbands >= 0, lookahead_m and goal_reached_m > 0");
  return true;
}

Eigen::Vector2f FollowGoal(const Eigen::Vector2f& target, const Eigen::Vector2f& robot,
                           float distance) {
  const Eigen::Vector2f d = robot - target;
  const float n = d.norm();
  if (n < 1e-6f) return target;
  return target + d * (distance / n);
}

int Controller::Axis::Judge(int j, int alpha) {
  count = j == judgement ? count + 1 : 1;
  judgement = j;
  if (count >= alpha) action = j;  // α consecutive frames agree: act (§3.3)
  return action;
}

Command Controller::Shape(double t, float v_set, float w_set, int move_judgement,
                          int turn_judgement, DriveMode mode, const std::string& reason) {
  const float dt = last_t_ < 0 ? 0.0f : float(std::clamp(t - last_t_, 0.0, 0.5));
  last_t_ = t;
  const int move = move_.Judge(move_judgement, config_.action_frames);
  const int turn = turn_.Judge(turn_judgement, config_.action_frames);
  // The action gives the direction; the set-point its size (zero when the two disagree).
  const float v_want = move == 0 || move * v_set <= 0 ? 0.0f : v_set;
  const float w_want = turn == 0 || turn * w_set <= 0 ? 0.0f : w_set;
  float v_lo = -config_.v_max, v_hi = config_.v_max;
  if (block_fwd_) v_lo = std::min(v_lo, 0.0f), v_hi = 0.0f, v_ = std::min(v_, 0.0f);
  if (block_back_) v_lo = 0.0f, v_ = std::max(v_, 0.0f);
  block_fwd_ = block_back_ = false;
  // Slowing down may use twice the acceleration limit (a robot brakes harder than it speeds up):
  // a target that stops or turns in front of the robot must not be run into.
  const float v_goal = std::clamp(v_want, v_lo, v_hi);
  const bool braking = std::abs(v_goal) < std::abs(v_) && v_goal * v_ >= 0;
  v_ = StepTowards(v_, v_goal, (braking ? 2 : 1) * config_.a_max * dt);
  w_ = StepTowards(w_, std::clamp(w_want, -config_.w_max, config_.w_max), config_.dw_max * dt);
  Command c;
  c.t = t;
  c.v = v_;
  c.w = w_;
  c.mode = mode;
  c.reason = reason;
  return c;
}

Command Controller::Follow(double t, const BasePose& robot, const Eigen::Vector2f& target,
                           const Eigen::Vector2f& target_velocity, const Plan* path) {
  if (path && path->reachable && path->points.size() > 2)
    return Drive(t, robot, *path, DriveMode::kFollow, "following the target around an obstacle");
  const Eigen::Vector2f d = target - robot.position;
  const float bearing = WrapAngle(std::atan2(d.y(), d.x()) - robot.yaw);
  // Distance along the heading: backing off only makes sense for a target in front.
  const float error = d.norm() * std::cos(bearing) - config_.follow_distance_m;
  const Eigen::Vector2f heading(std::cos(robot.yaw), std::sin(robot.yaw));
  // Forward only as far as the target is ahead: a target walking across the view is turned to
  // before it is driven at.
  float v = config_.k_v * error + target_velocity.dot(heading);
  if (v > 0) v *= std::max(0.0f, std::cos(bearing));
  const float w = config_.k_w * bearing;
  // The move judged is the set-point's direction, feed-forward included: a target walking at the
  // robot is backed away from before it comes within the follow distance.
  return Shape(t, std::abs(bearing) > config_.turn_in_place_rad ? 0.0f : v, w,
               Sign(v, config_.k_v * config_.move_deadband_m),
               Sign(bearing, config_.turn_deadband_rad), DriveMode::kFollow,
               "keeping the target centred and at the follow distance");
}

bool Controller::Reached(const BasePose& robot, const Plan& path) const {
  return path.reachable && !path.points.empty() &&
         (path.points.back() - robot.position).norm() <= config_.goal_reached_m;
}

Command Controller::Drive(double t, const BasePose& robot, const Plan& path, DriveMode mode,
                          const std::string& reason) {
  if (!path.reachable || path.points.empty()) return Stop(t, "no path: " + path.reason);
  if (Reached(robot, path)) return Stop(t, "reached the goal (" + reason + ")");
  // The path point nearest the robot, then the first point lookahead_m beyond it.
  std::size_t nearest = 0;
  float best = 1e30f;
  for (std::size_t k = 0; k < path.points.size(); ++k) {
    const float d = (path.points[k] - robot.position).squaredNorm();
    if (d < best) best = d, nearest = k;
  }
  std::size_t aim = nearest;
  while (aim + 1 < path.points.size() &&
         (path.points[aim] - robot.position).norm() < config_.lookahead_m)
    ++aim;
  const Eigen::Vector2f d = path.points[aim] - robot.position;
  const float bearing = WrapAngle(std::atan2(d.y(), d.x()) - robot.yaw);
  const float to_goal = (path.points.back() - robot.position).norm();
  const float v = std::abs(bearing) > config_.turn_in_place_rad
                      ? 0.0f
                      : config_.k_v * to_goal * std::max(0.0f, std::cos(bearing));
  return Shape(t, v, config_.k_w * bearing, v > 0 ? 1 : 0, Sign(bearing, config_.turn_deadband_rad),
               mode, reason);
}

Command Controller::Face(double t, const BasePose& robot, const Eigen::Vector2f& point,
                         DriveMode mode, const std::string& reason, bool* facing) {
  const Eigen::Vector2f d = point - robot.position;
  const float bearing = WrapAngle(std::atan2(d.y(), d.x()) - robot.yaw);
  *facing = std::abs(bearing) <= 2 * config_.turn_deadband_rad;
  return Shape(t, 0.0f, *facing ? 0.0f : config_.k_w * bearing, 0,
               *facing ? 0 : Sign(bearing, config_.turn_deadband_rad), mode, reason);
}

Command Controller::Stop(double t, const std::string& reason) {
  return Shape(t, 0.0f, 0.0f, 0, 0, DriveMode::kStop, reason);
}

BoolGrid BodyGrid(const Grid2D& floor, const TraversabilityConfig& traversability) {
  TraversabilityConfig body = traversability;
  body.clearance_m = 0.0f;
  body.unknown_traversable = false;
  return Traversable(floor, body);
}

bool ClearAhead(const BoolGrid& body, const BasePose& robot, float distance) {
  if (body.free.empty()) return false;  // no map yet: nothing is known to be clear
  const Eigen::Vector2f dir(std::cos(robot.yaw), std::sin(robot.yaw));
  const float step = 0.5f * body.geometry.resolution;
  for (float s = 0.0f; s <= std::abs(distance); s += step) {
    const Eigen::Vector2i c = body.geometry.CellOf(robot.position + dir * (distance < 0 ? -s : s));
    if (!body.Free(c) && c != body.geometry.CellOf(robot.position)) return false;
  }
  return true;
}

}  // namespace pptrack
