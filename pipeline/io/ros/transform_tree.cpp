#include "pipeline/io/ros/transform_tree.hpp"

#include <algorithm>
#include <cstdio>

namespace pptrack {

void TransformTree::Add(const std::string& parent, const std::string& child, double t_s,
                        const Eigen::Isometry3d& T_parent_child, bool is_static) {
  Edge& e = edges_[child];
  e.parent = parent;
  e.is_static = is_static;
  if (is_static) {
    e.samples = {{t_s, T_parent_child}};
    return;
  }
  const auto at = std::upper_bound(e.samples.begin(), e.samples.end(), t_s,
                                   [](double t, const Stamped& s) { return t < s.t; });
  e.samples.insert(at, {t_s, T_parent_child});
}

void TransformTree::Prune(double before_s) {
  for (auto& [child, e] : edges_) {
    if (e.is_static) continue;
    // The last sample before `before_s` stays: a time just after it still interpolates.
    auto keep = std::lower_bound(e.samples.begin(), e.samples.end(), before_s,
                                 [](const Stamped& s, double t) { return s.t < t; });
    if (keep != e.samples.begin()) --keep;
    e.samples.erase(e.samples.begin(), keep);
  }
}

bool TransformTree::EdgeAt(const std::string& child, const Edge& e, double t_s,
                           Eigen::Isometry3d* T, std::string* why) const {
  if (e.is_static || e.samples.size() == 1) {
    if (e.is_static || e.samples[0].t == t_s) {
      *T = e.samples[0].T;
      return true;
    }
  }
  const auto hi = std::lower_bound(e.samples.begin(), e.samples.end(), t_s,
                                   [](const Stamped& s, double t) { return s.t < t; });
  if (hi != e.samples.end() && hi->t == t_s) {
    *T = hi->T;
    return true;
  }
  if (hi == e.samples.begin() || hi == e.samples.end()) {
    char s[160];
    const double gap =
        hi == e.samples.begin() ? e.samples.front().t - t_s : t_s - e.samples.back().t;
    std::snprintf(s, sizeof(s), " at %.6f s: %.3f s %s its transforms (%.6f to %.6f s)", t_s, gap,
                  hi == e.samples.begin() ? "before" : "after", e.samples.front().t,
                  e.samples.back().t);
    *why = e.parent + " → " + child + s;
    return false;
  }
  const Stamped& a = *(hi - 1);
  const Stamped& b = *hi;
  const double w = (t_s - a.t) / (b.t - a.t);
  const Eigen::Quaterniond qa(a.T.linear()), qb(b.T.linear());
  T->setIdentity();
  T->linear() = qa.slerp(w, qb).toRotationMatrix();
  T->translation() = (1 - w) * a.T.translation() + w * b.T.translation();
  return true;
}

std::vector<std::string> TransformTree::PathToRoot(const std::string& frame) const {
  std::vector<std::string> path{frame};
  for (auto e = edges_.find(frame); e != edges_.end() && path.size() < 64;
       e = edges_.find(e->second.parent)) {
    if (std::find(path.begin(), path.end(), e->second.parent) != path.end()) break;  // a loop
    path.push_back(e->second.parent);
  }
  return path;
}

bool TransformTree::Connects(const std::string& target, const std::string& source) const {
  const auto path = PathToRoot(source);
  return std::find(path.begin(), path.end(), target) != path.end();
}

bool TransformTree::Lookup(const std::string& target, const std::string& source, double t_s,
                           Eigen::Isometry3d* T_target_source, std::string* why) const {
  // Both up to their common ancestor: T_target_source = (T_root_target)⁻¹ · T_root_source.
  const auto up_source = PathToRoot(source);
  const auto up_target = PathToRoot(target);
  std::string common;
  for (const auto& f : up_source)
    if (std::find(up_target.begin(), up_target.end(), f) != up_target.end()) {
      common = f;
      break;
    }
  if (common.empty()) {
    *why = "no transform from " + source + " to " + target + " (the root above " + source + " is " +
           up_source.back() + ", above " + target + " " + up_target.back() + ")";
    return false;
  }
  auto chain = [&](const std::vector<std::string>& up, Eigen::Isometry3d* T) {
    T->setIdentity();  // T_common_frame
    for (std::size_t i = 0; i + 1 < up.size() && up[i] != common; ++i) {
      Eigen::Isometry3d edge;
      if (!EdgeAt(up[i], edges_.at(up[i]), t_s, &edge, why)) return false;
      *T = edge * *T;
    }
    return true;
  };
  Eigen::Isometry3d T_common_source, T_common_target;
  if (!chain(up_source, &T_common_source) || !chain(up_target, &T_common_target)) return false;
  *T_target_source = T_common_target.inverse() * T_common_source;
  return true;
}

}  // namespace pptrack
