#include "pipeline/bench/follow_trial.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "pipeline/people_tracking.hpp"
#include "pipeline/run.hpp"
#include "pipeline/sim/simulator.hpp"
#include "pipeline/stats.hpp"

namespace pptrack {
namespace {

float BoxDistance(const SimBox& b, const Eigen::Vector2f& p) {
  const float dx = std::max({b.min.x() - p.x(), 0.0f, p.x() - b.max.x()});
  const float dy = std::max({b.min.y() - p.y(), 0.0f, p.y() - b.max.y()});
  return std::hypot(dx, dy);
}

/// Tallies a closed-loop trial frame by frame: the target in view, the distance kept, contacts
/// with boxes and people (who moved), losses, re-acquisitions and frames spent searching.
class FollowTally final : public RunSink {
 public:
  FollowTally(const Simulator& sim, const NavigationConfig& nav, FollowTrial* out)
      : sim_(sim), nav_(nav), out_(*out) {}
  bool Add(const RunFrame& f, std::string*) override {
    const NavigationStep& step = *f.navigation;
    const std::vector<GroundTruth>& truth = *f.truth;
    const TrackingResult& r = *f.result;
    const GroundTruth& target = truth[0];
    const Eigen::Vector2f robot = sim_.T_world_base().translation().head<2>();
    ++frames_;
    seen_ += target.has_box && target.visible_fraction >= 0.25f;
    distance_.push_back((target.position - robot).norm());
    std::string with;
    for (std::size_t b = 0; b < sim_.scenario().boxes.size(); ++b) {
      const SimBox& box = sim_.scenario().boxes[b];
      if (box.min.z() < nav_.map.robot_height_m &&
          BoxDistance(box, robot) < nav_.traversability.robot_radius_m)
        with = "box " + std::to_string(b);
    }
    for (const GroundTruth& g : truth)  // a person's body: 0.2 m around their floor position
      if ((g.position - robot).norm() < nav_.traversability.robot_radius_m + 0.2f)
        with = "person " + std::to_string(g.id);
    const bool hit = !with.empty();
    if (hit && !colliding_) {  // count contacts, not frames in contact
      ++out_.collisions;
      // Who moved: the simulated people do not avoid the robot.
      char how[64];
      std::snprintf(how, sizeof(how), " (robot %s at %.2f m/s)",
                    step.command.v > 0.05f    ? "driving"
                    : step.command.v < -0.05f ? "backing away"
                                              : "standing",
                    std::abs(step.command.v));
      out_.first_collision += (out_.first_collision.empty() ? "" : ", ") + with +
                              " at t=" + std::to_string(int(truth[0].t)) + " s" + how;
    }
    colliding_ = hit;
    out_.search_frames += step.command.mode == DriveMode::kSearch;
    if (r.tracks.target_lost && !was_lost_) ++out_.losses;
    if (!r.tracks.target_lost && was_lost_) ++out_.reacquired;
    was_lost_ = r.tracks.target_lost;
    return true;
  }
  bool Finish(const RunSummary&, std::string*) override {
    out_.in_view = frames_ ? double(seen_) / frames_ : 0;
    out_.median_distance = Median(distance_);
    return true;
  }

 private:
  const Simulator& sim_;
  const NavigationConfig& nav_;
  FollowTrial& out_;
  std::vector<double> distance_;
  int frames_ = 0, seen_ = 0;
  bool was_lost_ = false, colliding_ = false;
};

}  // namespace

FollowTrial RunFollowTrial(const std::string& scenario, std::uint32_t seed,
                           const NavigationConfig& nav) {
  FollowTrial out;
  SimOptions o;
  o.seed = seed;
  auto sim = Simulator::Create(scenario, o, &out.error);
  if (!sim) return out;
  SimulatorSource source(std::move(sim));
  auto tracking = PeopleTracking::Create(TrackingConfig{}, &out.error);
  auto navigator = Navigator::Create(nav, &out.error);
  if (!tracking || !navigator) return out;
  FollowTally tally(source.simulator(), nav, &out);
  RunTracking(source, *tracking, navigator.get(), {&tally});
  return out;
}

bool FollowTrialSucceeded(const std::string& scenario, const FollowTrial& trial,
                          const NavigationConfig& nav) {
  if (!trial.error.empty()) return false;
  if (scenario == "follow")
    return trial.in_view >= 0.95 && trial.collisions == 0 &&
           std::abs(trial.median_distance - nav.control.follow_distance_m) <= 0.2;
  return trial.losses > 0 && trial.reacquired >= trial.losses;
}

}  // namespace pptrack
