#include "mapping/navigation.hpp"

#include <chrono>
#include <cmath>

#include "filters/validate.hpp"
#include "pipeline/timing.hpp"

namespace pptrack {

bool NavigationConfig::IsValid(std::string* error) const {
  if (!map.IsValid(error) || !traversability.IsValid(error) || !control.IsValid(error))
    return false;
  if (threads < 1) return Violation(error, "threads >= 1");
  if (map_every < 1 || replan_every < 1)
    return Violation(error, "navigation map_every, replan_every >= 1");
  if (!(search_view_distance_m >= 0))
    return Violation(error, "navigation search_view_distance_m >= 0");
  if (!(stop_margin_m >= 0)) return Violation(error, "navigation stop_margin_m >= 0");
  return true;
}

BasePose BaseFromCamera(const Eigen::Isometry3f& T) {
  BasePose p;
  p.position = T.translation().head<2>();
  const Eigen::Vector3f z = T.linear().col(2);
  p.yaw = std::atan2(z.y(), z.x());
  return p;
}

Navigator::Navigator(const NavigationConfig& config)
    : config_(config), map_(config.map), controller_(config.control) {}

std::unique_ptr<Navigator> Navigator::Create(const NavigationConfig& config, std::string* error) {
  if (!config.IsValid(error)) return nullptr;
  return std::make_unique<Navigator>(config);
}

void Navigator::CollectInsertion() {
  if (!Inserting()) return;
  insertion_.get();
  stale_ = true;
}

void Navigator::FinishMap() {
  CollectInsertion();
  if (!map_.pending()) return;
  map_.Finish();
  stale_ = true;
}

const Grid2D& Navigator::Floor() {
  if (stale_ && !Inserting()) {  // never reads the octree while its thread writes it
    const ScopedTimer timer(&grid_ms_);
    floor_ = map_.Project();
    free_ = Traversable(floor_, config_.traversability);
    safe_ = BodyGrid(floor_, config_.traversability);
    stale_ = false;
  }
  return floor_;
}

const BoolGrid& Navigator::Traversability() {
  Floor();
  return free_;
}

bool Navigator::ClearAhead(const BasePose& robot, float distance) {
  Floor();
  return pptrack::ClearAhead(safe_, robot, distance);
}

NavigationStep Navigator::Step(const TrackingResult& r) {
  NavigationStep out;
  out.robot = BaseFromCamera(r.T_world_camera);
  robot_path_.Add(out.robot.position);
  const double t = r.tracks.t;
  UpdateMap(r, &out);

  const TrackReport* target = nullptr;
  for (const auto& tr : r.tracks.tracks)
    if (tr.is_target) target = &tr;
  const bool seen =
      target && (target->state == TrackState::kConfirmed || target->state == TrackState::kOccluded);
  if (seen) target_path_.Add(target->x.head<2>());

  ++plan_age_;
  // Stop check: the stopping distance at full speed, plus a margin, must be clear.
  const ControlConfig& cc = config_.control;
  const float stop_m = cc.v_max * cc.v_max / (2 * cc.a_max) + config_.stop_margin_m;
  controller_.Block(!ClearAhead(out.robot, stop_m), !ClearAhead(out.robot, -stop_m));
  if (seen) {
    out.command = FollowTarget(t, out.robot, *target);
  } else if (r.tracks.target_lost && !r.tracks.alert && !r.tracks.search_points.empty()) {
    out.command = Search(t, out.robot, r.tracks.search_points);
  } else if (goto_) {
    out.command = GoToPlace(t, out.robot);
  } else {
    plan_ = Plan{};
    plan_for_ = DriveMode::kStop;
    out.command =
        controller_.Stop(t, r.tracks.alert ? "target lost, first search layer failed: waiting"
                            : target       ? "target not in view"
                                           : "no target yet");
  }
  out.plan = plan_;
  out.grid_ms = grid_ms_;
  grid_ms_ = 0;
  return out;
}

void Navigator::UpdateMap(const TrackingResult& r, NavigationStep* out) {
  const Eigen::Isometry3f& T = r.T_world_camera;
  // The map: this frame's filtered cloud in the world frame, without the people in it, inserted
  // at once or spread over the frames until the next one goes in (each frame then pays a part).
  const auto start = std::chrono::steady_clock::now();
  const int frame = frames_++;
  if (frame % config_.map_every == 0 && r.detection.filtered && !r.detection.filtered->empty()) {
    std::vector<Eigen::Vector3f> points;
    points.reserve(r.detection.filtered->size());
    for (const auto& p : *r.detection.filtered) points.push_back(T * p.getVector3fMap());
    std::vector<Eigen::Vector2f> people;
    for (const auto& d : r.inputs) people.push_back(d.position);
    for (const auto& tr : r.tracks.tracks) people.push_back(tr.x.head<2>());
    if (config_.threads > 1) {
      CollectInsertion();  // (in already unless map_every is 1)
      insertion_due_ = frame + config_.map_every - 1;
      insertion_ =
          std::async(std::launch::async,
                     [this, points = std::move(points), origin = Eigen::Vector3f(T.translation()),
                      people = std::move(people)] { map_.Insert(points, origin, people); });
    } else if (config_.map_spread) {
      map_.BeginInsert(points, T.translation(), people, config_.spread_steps());
      insertion_due_ = frame + config_.map_every - 1;
      grid_due_ = true;
    } else {
      map_.Insert(points, T.translation(), people);
      stale_ = true;
    }
    out->map_updated = true;
  }
  // The thread's insertion is taken in (waited for) in the frame in which the spread one would
  // be complete, so both plan with the same map in every frame: the same commands, whatever the
  // timing of the thread.
  if (Inserting() && frame >= insertion_due_) {
    out->map_updated = true;
    CollectInsertion();
  }
  if (Inserting()) out->map_updated = true;  // a part of the scan is going in, on the thread
  if (map_.pending()) {
    out->map_updated = true;
    map_.Continue();
  }
  // The spread scan went in in the frames before; its floor grid is projected in the frame in
  // which the thread's insertion is taken in, which does nothing else for the map (the frame
  // whose call completed the scan would carry its last updates and the grid).
  if (grid_due_ && frame >= insertion_due_) {
    map_.Finish();  // (done already unless map_every is 1)
    out->map_updated = true;
    stale_ = true;
    grid_due_ = false;
  }
  if (out->map_updated) out->map_ms = MsSince(start);
}

Command Navigator::FollowTarget(double t, const BasePose& robot, const TrackReport& target) {
  goto_.reset();
  search_.clear();
  const Eigen::Vector2f p = target.x.head<2>();
  const Eigen::Vector2f goal = FollowGoal(p, robot.position, config_.control.follow_distance_m);
  // Straight at the target while the way is clear; around obstacles by BFS otherwise.
  const BoolGrid& g = Traversability();
  bool clear = true;
  const float len = (goal - robot.position).norm();
  for (float s = 0.3f; s < len && clear && !g.free.empty(); s += 0.5f * g.geometry.resolution) {
    const Eigen::Vector2i c =
        g.geometry.CellOf(robot.position + (goal - robot.position) * (s / len));
    clear = !g.geometry.Contains(c) || g.Free(c);
  }
  if (clear) {
    plan_ = Plan{};
    plan_for_ = DriveMode::kStop;
    return controller_.Follow(t, robot, p, target.x.tail<2>());
  } else {
    if (Stale(DriveMode::kFollow)) {
      plan_ = PlanBfs(g, robot.position, goal);
      Planned(DriveMode::kFollow);
    }
    return plan_.reachable
               ? controller_.Follow(t, robot, p, target.x.tail<2>(), &plan_)
               : controller_.Stop(t, "target behind an obstacle, no way: " + plan_.reason);
  }
}

Command Navigator::Search(double t, const BasePose& robot,
                          const std::vector<Eigen::Vector2f>& points) {
  // §5: visit the search points in their order, the first reachable one first.
  if (search_ != points) {
    search_ = points;
    search_index_ = 0;
    plan_for_ = DriveMode::kStop;  // a new search: plan afresh
  }
  // A point within the view distance is looked at; one further away is driven towards until
  // it is that near (the path's end may lie up to goal_reached_m further).
  const float view = config_.search_view_distance_m;
  const float near = view + config_.control.goal_reached_m + 0.05f;
  if (plan_for_ == DriveMode::kSearch && plan_.reachable && controller_.Reached(robot, plan_)) {
    if (search_index_ < int(search_.size()) &&
        (search_[search_index_] - robot.position).norm() > near)
      ++search_index_;             // the path ended short of it: on to the next point
    plan_for_ = DriveMode::kStop;  // plan afresh
  }
  const auto label = [&] {
    return "searching: point " + std::to_string(search_index_ + 1) + " of " +
           std::to_string(search_.size());
  };
  Command command;
  bool looking = false;
  while (search_index_ < int(search_.size()) &&
         (search_[search_index_] - robot.position).norm() <= near) {
    bool facing = false;
    command = controller_.Face(t, robot, search_[search_index_], DriveMode::kSearch,
                               label() + ", looking at it", &facing);
    if (!facing) {
      looking = true;
      break;
    }
    ++search_index_;
    plan_for_ = DriveMode::kStop;
  }
  if (!looking && Stale(DriveMode::kSearch) && search_index_ < int(search_.size())) {
    int k = -1;
    const std::vector<Eigen::Vector2f> rest(search_.begin() + search_index_, search_.end());
    plan_ = PlanFirstReachable(Traversability(), robot.position, rest, &k);
    if (k >= 0) search_index_ += k;
    // Driven only until the point is within the view distance.
    if (plan_.reachable && k >= 0) {
      const Eigen::Vector2f goal = search_[search_index_];
      while (plan_.points.size() > 1 && (plan_.points.back() - goal).norm() < view) {
        plan_.points.pop_back();
        plan_.cells.pop_back();
      }
      plan_.steps = int(plan_.cells.size()) - 1;
    }
    Planned(DriveMode::kSearch);
  }
  if (looking) return command;  // turning towards the point
  return search_index_ >= int(search_.size())
             ? controller_.Stop(t, "searched every point of the first layer")
         : plan_.reachable ? controller_.Drive(t, robot, plan_, DriveMode::kSearch, label())
                           : controller_.Stop(t, "no search point is reachable: " + plan_.reason);
}

Command Navigator::GoToPlace(double t, const BasePose& robot) {
  if (Stale(DriveMode::kGoto)) {
    plan_ = PlanBfs(Traversability(), robot.position, *goto_);
    Planned(DriveMode::kGoto);
  }
  const Command command =
      controller_.Drive(t, robot, plan_, DriveMode::kGoto, "going to the hand-off place");
  if (command.mode == DriveMode::kStop) goto_.reset();
  return command;
}

}  // namespace pptrack
