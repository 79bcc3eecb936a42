#include "pipeline/report/output.hpp"

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

namespace pptrack {
namespace {

nlohmann::json Num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

nlohmann::json Vec(const Eigen::Vector3f& v) { return {Num(v.x()), Num(v.y()), Num(v.z())}; }

nlohmann::json PersonJson(const PersonCandidate& p, const GroundPlane& g) {
  // Ground-plane position: lateral (across the view) and forward distance of the foot point from
  // the camera's own foot point [m].
  const Eigen::Vector3f n = g.Normal();
  const Eigen::Vector3f across = (Eigen::Vector3f::UnitX() - n.x() * n).normalized();
  const Eigen::Vector3f forward = n.cross(across);
  const Eigen::Vector3f rel = p.foot - g.Project(Eigen::Vector3f::Zero());
  return {{"centroid", Vec(p.centroid)},
          {"foot", Vec(p.foot)},
          {"ground_xy", {Num(across.dot(rel)), Num(forward.dot(rel))}},
          {"height", Num(p.height_m)},
          {"width", Num(p.width_m)},
          {"standing_profile", HasStandingProfile(p)},
          {"points", p.indices.size()},
          {"confidence", Num(p.confidence)},
          {"rho_hog", Num(p.rho_hog)},
          {"box", {Num(p.box.x), Num(p.box.y), Num(p.box.width), Num(p.box.height)}}};
}

}  // namespace

std::string DetectionJson(const Frame& frame, const DetectionResult& r) {
  nlohmann::json j;
  j["frame"] = frame.index;
  j["stamp"] = Num(frame.stamp_s);
  j["source"] = frame.name;
  if (!r.ok) {
    j["error"] = r.error;
    return j.dump();
  }
  const auto& c = r.ground.coeffs;
  j["ground"] = {Num(c[0]), Num(c[1]), Num(c[2]), Num(c[3])};
  j["ground_refit"] = r.ground_refit;
  j["hog"] = r.hog_applied;
  j["people"] = nlohmann::json::array();
  for (const auto& p : r.people) j["people"].push_back(PersonJson(p, r.ground));
  j["rejected"] = nlohmann::json::array();
  for (const auto& p : r.rejected) j["rejected"].push_back(PersonJson(p, r.ground));
  j["partial"] = nlohmann::json::array();
  for (const auto& p : r.partial) j["partial"].push_back(PersonJson(p, r.ground));
  j["points"] = {{"in", r.points_in},
                 {"voxel", r.points_filtered},
                 {"above_ground", r.points_above_ground},
                 {"clusters", r.clusters}};
  const auto& t = r.times;
  j["timings_ms"] = {{"voxel", t.voxel_ms},     {"ground", t.ground_ms},
                     {"cluster", t.cluster_ms}, {"subcluster", t.subcluster_ms},
                     {"hog", t.hog_ms},         {"total", t.total_ms}};
  return j.dump();
}

std::string ErrorJson(int frame_index, const std::string& source, const std::string& error) {
  return nlohmann::json{{"frame", frame_index}, {"source", source}, {"error", error}}.dump();
}

}  // namespace pptrack
