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
  /// Ground truth only: an ignore region (MOTChallenge), e.g. a person too little visible to be
  /// required. A hypothesis on it is neither a true nor a false positive; unmatched, it is no miss.
  bool ignore = false;
};

/// @brief CLEAR MOT (Bernardin & Stiefelhagen 2008) and identity metrics (Ristani et al. 2016),
/// matching on floor distance.
struct MotMetrics {
  int gt = 0;          ///< ground-truth objects to find (ignore regions not counted)
  int hypotheses = 0;  ///< hypotheses scored (those on an ignore region not counted)
  int ignored = 0;     ///< hypotheses on an ignore region, left out of every figure
  int matches = 0;
  int false_positives = 0, misses = 0, id_switches = 0, fragmentations = 0;
  int gt_tracks = 0, mostly_tracked = 0, partially_tracked = 0, mostly_lost = 0;
  // NaN where undefined, as py-motmetrics has them: MOTA without ground truth, MOTP without a
  // match, IDF1 without ground truth or hypotheses.
  double mota = 0;    ///< 1 − (FN + FP + IDSW) / GT
  double motp_m = 0;  ///< mean distance of the matches [m]
  int idtp = 0, idfp = 0, idfn = 0;
  double idf1 = 0;  ///< 2 IDTP / (2 IDTP + IDFP + IDFN)
  std::string BriefReport() const;
};

/// @brief What the evaluation does with a ground-truth person below the visibility threshold.
enum class BelowVisible {
  kIgnore,  ///< an ignore region, as MOTChallenge has it (the default)
  kDrop,    ///< left out: a track on the person is a false positive (the old evaluation)
};
const char* ToString(BelowVisible b);

/// @brief The ground-truth object of a person `visible` (fraction of its pixels) at `position` in
/// `frame`: counted at `min_visible` and above (and when any of it is visible), else an ignore
/// region or nothing, as `below` says. False when it is left out.
bool GroundTruthObject(int frame, int id, const Eigen::Vector2f& position, float visible,
                       float min_visible, BelowVisible below, MotObject* out);

/// @brief Matches within `threshold_m`. First, as MOTChallenge's evaluation does, the hypotheses of
/// each frame are paired with all of its ground truth, ignore regions included (minimum total
/// distance); those paired with an ignore region are left out, and so are the ignore regions.
/// Then CLEAR MOT per frame: a ground-truth object keeps its last
/// hypothesis while that is within the threshold; the rest are matched by minimum total distance
/// (Kuhn–Munkres); a match to a hypothesis other than the object's previous one is an identity
/// switch. A fragmentation is a ground-truth trajectory going from tracked to untracked and
/// later tracked again. Mostly tracked ≥ 80 % of its frames matched, mostly lost < 20 % (as
/// py-motmetrics counts them). IDF1: the
/// one-to-one pairing of ground-truth and hypothesis identities that maximises the frames they
/// match in (Kuhn–Munkres).
MotMetrics EvaluateMot(const std::vector<MotObject>& gt, const std::vector<MotObject>& hyp,
                       float threshold_m);

/// @brief The figures of several sequences evaluated as one (as MOTChallenge sums its sequences):
/// counts summed; MOTA, MOTP and IDF1 from the sums.
MotMetrics CombineMot(const std::vector<MotMetrics>& runs);

}  // namespace pptrack
