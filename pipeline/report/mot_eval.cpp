#include "pipeline/report/mot_eval.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>

#include "people/hungarian.hpp"

namespace pptrack {

std::string MotMetrics::BriefReport() const {
  char buf[320];
  std::snprintf(buf, sizeof(buf),
                "MOTA %.3f  MOTP %.3f m  IDF1 %.3f  FP %d  FN %d  IDSW %d  FM %d  MT %d  PT %d  "
                "ML %d  (GT %d, hypotheses %d, %d on ignore regions)",
                mota, motp_m, idf1, false_positives, misses, id_switches, fragmentations,
                mostly_tracked, partially_tracked, mostly_lost, gt, hypotheses, ignored);
  return buf;
}

const char* ToString(BelowVisible b) { return b == BelowVisible::kIgnore ? "ignore" : "drop"; }

bool GroundTruthObject(int frame, int id, const Eigen::Vector2f& position, float visible,
                       float min_visible, BelowVisible below, MotObject* out) {
  const bool counted = visible > 0 && visible >= min_visible;
  if (!counted && below == BelowVisible::kDrop) return false;
  *out = {frame, id, position, !counted};
  return true;
}

namespace {

/// MOTA, MOTP and IDF1 from the counts; NaN where undefined (py-motmetrics).
void SetRatios(double dist_sum, MotMetrics* out) {
  MotMetrics& m = *out;
  const double kUndefined = std::numeric_limits<double>::quiet_NaN();
  m.mota = m.gt ? 1.0 - double(m.misses + m.false_positives + m.id_switches) / m.gt : kUndefined;
  m.motp_m = m.matches ? dist_sum / m.matches : kUndefined;
  const int denom = 2 * m.idtp + m.idfp + m.idfn;
  m.idf1 = denom ? 2.0 * m.idtp / denom : kUndefined;
}

/// MOTChallenge's preprocessing: per frame, the hypotheses paired (minimum total distance within
/// the threshold) with an ignore region are dropped, and so are the ignore regions.
void DropIgnoreRegions(const std::vector<MotObject>& gt, const std::vector<MotObject>& hyp,
                       float threshold_m, std::vector<MotObject>* gt_out,
                       std::vector<MotObject>* hyp_out, int* ignored) {
  std::set<int> frames;  // the frames that have an ignore region
  for (const auto& o : gt)
    if (o.ignore) frames.insert(o.frame);
  std::map<int, std::vector<const MotObject*>> gt_by_frame, hyp_by_frame;
  for (const auto& o : gt) {
    if (!o.ignore) gt_out->push_back(o);
    if (frames.count(o.frame)) gt_by_frame[o.frame].push_back(&o);
  }
  for (const auto& o : hyp) {
    if (frames.count(o.frame))
      hyp_by_frame[o.frame].push_back(&o);
    else
      hyp_out->push_back(o);
  }
  const double kForbidden = 1e9;
  for (const auto& [f, h] : hyp_by_frame) {
    const auto& g = gt_by_frame[f];
    std::vector<std::vector<double>> cost(h.size(), std::vector<double>(g.size(), kForbidden));
    for (std::size_t j = 0; j < h.size(); ++j)
      for (std::size_t i = 0; i < g.size(); ++i) {
        const double d = (h[j]->position - g[i]->position).norm();
        if (d <= threshold_m) cost[j][i] = d;
      }
    const std::vector<int> assigned = SolveAssignment(cost, kForbidden);
    for (std::size_t j = 0; j < h.size(); ++j) {
      if (assigned[j] >= 0 && g[std::size_t(assigned[j])]->ignore)
        ++*ignored;
      else
        hyp_out->push_back(*h[j]);
    }
  }
}

}  // namespace

MotMetrics EvaluateMot(const std::vector<MotObject>& all_gt, const std::vector<MotObject>& all_hyp,
                       float threshold_m) {
  MotMetrics m;
  std::vector<MotObject> gt, hyp;
  DropIgnoreRegions(all_gt, all_hyp, threshold_m, &gt, &hyp, &m.ignored);
  m.gt = int(gt.size());
  m.hypotheses = int(hyp.size());
  std::map<int, std::vector<const MotObject*>> gt_by_frame, hyp_by_frame;
  for (const auto& o : gt) gt_by_frame[o.frame].push_back(&o);
  for (const auto& o : hyp) hyp_by_frame[o.frame].push_back(&o);
  std::set<int> frames;
  for (const auto& [f, v] : gt_by_frame) frames.insert(f);
  for (const auto& [f, v] : hyp_by_frame) frames.insert(f);

  std::map<int, int> last_hyp;                    // gt id → hypothesis id it was last matched to
  std::map<int, int> frames_of, tracked_of;       // per gt id
  std::map<int, bool> was_tracked, interrupted;   // for fragmentations
  std::map<std::pair<int, int>, int> co_matched;  // (gt id, hyp id) → frames within threshold
  double dist_sum = 0;
  const double kForbidden = 1e9;
  static const std::vector<const MotObject*> kNone;
  for (int f : frames) {
    const auto& g = gt_by_frame.count(f) ? gt_by_frame[f] : kNone;
    const auto& h = hyp_by_frame.count(f) ? hyp_by_frame[f] : kNone;
    for (const auto* a : g)
      for (const auto* b : h)
        if ((a->position - b->position).norm() <= threshold_m) ++co_matched[{a->id, b->id}];

    std::vector<int> match(g.size(), -1);
    std::vector<char> hyp_used(h.size(), 0);
    for (std::size_t i = 0; i < g.size(); ++i) {  // keep last frame's correspondences
      const auto it = last_hyp.find(g[i]->id);
      if (it == last_hyp.end()) continue;
      for (std::size_t j = 0; j < h.size(); ++j) {
        if (!hyp_used[j] && h[j]->id == it->second &&
            (g[i]->position - h[j]->position).norm() <= threshold_m) {
          match[i] = int(j);
          hyp_used[j] = 1;
        }
      }
    }
    std::vector<int> gi, hj;
    for (std::size_t i = 0; i < g.size(); ++i)
      if (match[i] < 0) gi.push_back(int(i));
    for (std::size_t j = 0; j < h.size(); ++j)
      if (!hyp_used[j]) hj.push_back(int(j));
    std::vector<std::vector<double>> cost(gi.size(), std::vector<double>(hj.size(), kForbidden));
    for (std::size_t a = 0; a < gi.size(); ++a)
      for (std::size_t b = 0; b < hj.size(); ++b) {
        const double d = (g[gi[a]]->position - h[hj[b]]->position).norm();
        if (d <= threshold_m) cost[a][b] = d;
      }
    const std::vector<int> assigned = SolveAssignment(cost, kForbidden);
    for (std::size_t a = 0; a < gi.size(); ++a) {
      if (assigned[a] < 0) continue;
      const int i = gi[a], j = hj[assigned[a]];
      match[i] = j;
      hyp_used[j] = 1;
      const auto it = last_hyp.find(g[i]->id);
      if (it != last_hyp.end() && it->second != h[j]->id) ++m.id_switches;
    }
    for (std::size_t i = 0; i < g.size(); ++i) {
      const int id = g[i]->id;
      ++frames_of[id];
      const bool tracked = match[i] >= 0;
      if (tracked) {
        ++m.matches;
        ++tracked_of[id];
        dist_sum += (g[i]->position - h[match[i]]->position).norm();
        last_hyp[id] = h[match[i]]->id;
        if (interrupted[id]) ++m.fragmentations, interrupted[id] = false;
      } else {
        ++m.misses;
        if (was_tracked[id]) interrupted[id] = true;
      }
      was_tracked[id] = tracked;
    }
    for (std::size_t j = 0; j < h.size(); ++j) m.false_positives += !hyp_used[j];
  }
  m.gt_tracks = int(frames_of.size());
  for (const auto& [id, n] : frames_of) {
    const double r = double(tracked_of[id]) / n;
    if (r >= 0.8)
      ++m.mostly_tracked;
    else if (r < 0.2)
      ++m.mostly_lost;
    else
      ++m.partially_tracked;
  }

  // IDF1: identities paired one to one, maximising the frames matched.
  std::vector<int> gt_ids, hyp_ids;
  for (const auto& [id, n] : frames_of) gt_ids.push_back(id);
  {
    std::set<int> s;
    for (const auto& o : hyp) s.insert(o.id);
    hyp_ids.assign(s.begin(), s.end());
  }
  std::vector<std::vector<double>> cost(gt_ids.size(), std::vector<double>(hyp_ids.size(), 0.0));
  for (std::size_t a = 0; a < gt_ids.size(); ++a)
    for (std::size_t b = 0; b < hyp_ids.size(); ++b) {
      const auto it = co_matched.find({gt_ids[a], hyp_ids[b]});
      cost[a][b] = it == co_matched.end() ? 0.0 : -double(it->second);
    }
  const std::vector<int> pairing = SolveAssignment(cost, 0.0);  // 0: never worth pairing
  for (std::size_t a = 0; a < gt_ids.size(); ++a)
    if (pairing[a] >= 0) m.idtp += int(-cost[a][pairing[a]]);
  m.idfn = m.gt - m.idtp;
  m.idfp = m.hypotheses - m.idtp;
  SetRatios(dist_sum, &m);
  return m;
}

MotMetrics CombineMot(const std::vector<MotMetrics>& runs) {
  MotMetrics m;
  double dist_sum = 0;
  for (const MotMetrics& r : runs) {
    m.gt += r.gt, m.hypotheses += r.hypotheses, m.ignored += r.ignored, m.matches += r.matches;
    m.false_positives += r.false_positives, m.misses += r.misses;
    m.id_switches += r.id_switches, m.fragmentations += r.fragmentations;
    m.gt_tracks += r.gt_tracks, m.mostly_tracked += r.mostly_tracked;
    m.partially_tracked += r.partially_tracked, m.mostly_lost += r.mostly_lost;
    m.idtp += r.idtp, m.idfp += r.idfp, m.idfn += r.idfn;
    if (r.matches) dist_sum += r.motp_m * r.matches;
  }
  SetRatios(dist_sum, &m);
  return m;
}

}  // namespace pptrack
