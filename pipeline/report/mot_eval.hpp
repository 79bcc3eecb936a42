#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

namespace pptrack {

/// @brief One object in one frame: a ground-truth person or a tracker's hypothesis.
struct MotObject {
  int frame = 0;
  int id = 0;
  Eigen::Vector2f position{0, 0};  ///< world floor position [m]
};

/// @brief CLEAR MOT (Bernardin & Stiefelhagen 2008) and identity metrics (Ristani et al. 2016),
/// matching on floor distance.
struct MotMetrics {
  int gt = 0, hypotheses = 0, matches = 0;
  int false_positives = 0, misses = 0, id_switches = 0, fragmentations = 0;
  int gt_tracks = 0, mostly_tracked = 0, partially_tracked = 0, mostly_lost = 0;
  double mota = 0;    ///< 1 − (FN + FP + IDSW) / GT
  double motp_m = 0;  ///< mean distance of the matches [m]
  int idtp = 0, idfp = 0, idfn = 0;
  double idf1 = 0;  ///< 2 IDTP / (2 IDTP + IDFP + IDFN)
  std::string BriefReport() const;
};

/// @brief Matches within `threshold_m`. CLEAR MOT per frame: a ground-truth object keeps its last
/// hypothesis while that is within the threshold; the rest are matched by minimum total distance
/// (Kuhn–Munkres); a match to a hypothesis other than the object's previous one is an identity
/// switch. A fragmentation is a ground-truth trajectory going from tracked to untracked and
/// later tracked again. Mostly tracked ≥ 80 % of its frames matched, mostly lost ≤ 20 %. IDF1: the
/// one-to-one pairing of ground-truth and hypothesis identities that maximises the frames they
/// match in (Kuhn–Munkres).
MotMetrics EvaluateMot(const std::vector<MotObject>& gt, const std::vector<MotObject>& hyp,
                       float threshold_m);

}  // namespace pptrack
