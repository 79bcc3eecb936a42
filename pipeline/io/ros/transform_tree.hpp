#pragma once
/// @file The transforms of /tf and /tf_static (a ROS bag's, a node's subscriptions) as a tree of
/// named frames, looked up at a time as tf2's BufferCore does: each frame has one parent; a dynamic
/// edge is interpolated between its two stamped transforms around the time (translation linearly,
/// rotation by slerp) and never extrapolated; a static edge holds at every time. ROS-free.
#include <Eigen/Geometry>
#include <map>
#include <string>
#include <vector>

namespace pptrack {

class TransformTree {
 public:
  /// @brief T_parent_child (a point in `child` → `parent`) at `t_s`. Stamps of an edge may come
  /// in any order. A frame's parent is the one of its latest transform.
  void Add(const std::string& parent, const std::string& child, double t_s,
           const Eigen::Isometry3d& T_parent_child, bool is_static);

  /// @brief T_target_source at `t_s`: true, or false + *why (a frame not in the tree, no path
  /// between them, a time outside an edge's stamps — by how much).
  bool Lookup(const std::string& target, const std::string& source, double t_s,
              Eigen::Isometry3d* T_target_source, std::string* why) const;

  /// @brief Drops the dynamic samples older than `before_s`, but the last one before it (a live
  /// tree's memory stays bounded); static edges stay.
  void Prune(double before_s);

  bool empty() const { return edges_.empty(); }
  /// @brief True when `target` is an ancestor of `source` (or the same frame).
  bool Connects(const std::string& target, const std::string& source) const;

 private:
  struct Stamped {
    double t;
    Eigen::Isometry3d T;
  };
  struct Edge {
    std::string parent;
    bool is_static = false;
    std::vector<Stamped> samples;  // by t
  };
  // T_parent_child of `child`'s edge at t_s.
  bool EdgeAt(const std::string& child, const Edge& e, double t_s, Eigen::Isometry3d* T,
              std::string* why) const;
  // The frames from `frame` up to its root, `frame` first.
  std::vector<std::string> PathToRoot(const std::string& frame) const;

  std::map<std::string, Edge> edges_;  // by child frame
};

}  // namespace pptrack
