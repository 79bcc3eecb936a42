#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "people/color_histogram.hpp"
#include "people/particle_filter.hpp"

namespace pptrack {

/// @brief One detection handed to the tracker, on the floor of the world frame.
struct TrackDetection {
  Eigen::Vector2f position{0, 0};  ///< world floor position [m]
  float range_m = 3.0f;            ///< distance from the camera (depth error of Eq. 7) [m]
  float height_m = 1.7f, width_m = 0.5f;
  double rho_hog = std::numeric_limits<double>::quiet_NaN();  ///< Eq. (18); NaN: no HOG
  ColorHistogram color;  ///< empty (mass 0) when the frame has no colour
  /// A view of part of a person (cut by the image border, unconfirmed by HOG).
  bool partial = false;
  /// A candidate the HOG stage rejected: ByteTrack's low-confidence detection.
  bool low_confidence = false;
  /// Its points have a standing person's profile (people/person.hpp HasStandingProfile).
  bool standing_profile = false;
  /// Partial and low-confidence detections are weak: they are matched in a second stage, to the
  /// live tracks that no other detection took, within the gate and (with colour) in the track's
  /// colours; they never recover a track, and never adapt a colour model. One nobody took may
  /// start a tentative track, confirmed only by walking or, low-confidence, by a standing
  /// person's profile (weak_birth_hits).
  bool Weak() const { return partial || low_confidence; }
};

/// @brief Settings of the multi-person tracker (robot-person-tracking.txt §3–§5).
struct TrackerConfig {
  ParticleFilterConfig filter;
  /// Eq. (20) weights of motion, colour and HOG. The paper's are 0.9, 0.9 and 0.7. Its motion
  /// term here is D_M², 0–9.21 within the gate, while the colour term (the Bhattacharyya
  /// distance, Eq. 17) is 0–1: with α = 0.9 the colour of two people in one gate moved the cost
  /// by at most a tenth of the motion term's range, and the nearer one won whatever they wore.
  /// α = 4 lets a clear difference in colour (0.3–0.5) outweigh 1–2 units of D_M².
  float gamma = 0.9f, alpha = 4.0f, beta = 0.7f;
  float gate_chi2 = 9.21f;     ///< D_M gate: χ²(2 dof) at 99 %
  float voxel_m = 0.06f;       ///< σ_v of Eq. (7) is voxel / √12
  float body_sigma_m = 0.08f;  ///< σ_b added to Eq. (7): a walking body's position jitter [m]
  int confirm_hits = 3;        ///< tentative → confirmed after this many hits ...
  int confirm_window = 5;      ///< ... within this many frames
  double lost_after_s = 0.5;   ///< confirmed and unseen (not occluded) this long → lost [s]
  /// Occluded and unseen this long → lost: its prediction has drifted (behind a wall, out of the
  /// room), and as lost it is searched for and recovered by colour, not taken by motion [s].
  double occluded_max_s = 3.0;
  /// An occluded track is reported as a person (TrackReport::reported: tracks_mot.csv, the CLEAR
  /// MOT figures of `bench scenarios`) while unseen at most this long, as long as one unseen in
  /// view is kept (lost_after_s). Later its prediction is 0.25–0.6 m uncertain (1 σ) and often
  /// where the person no longer is: it is kept, to take the person back, but not reported [s].
  double report_hidden_s = 0.5;
  double delete_after_s = 3.0;     ///< other people unseen this long are deleted [s]
  double target_forget_s = 120.0;  ///< the target is kept lost this long [s]
  double search_alert_s = 8.0;     ///< lost this long: the first search layer failed → alert [s]
  float model_rate = 0.05f;        ///< colour model adaptation per confident match
  float model_min_rho = 0.75f;     ///< adapt only when ρ_color is at least this
  float recover_max_color_distance = 0.45f;  ///< a lost track takes back only a similar colour ...
  float recover_min_rho_hog = 0.2f;  ///< ... on something that looks like a person (§4.2 ③)
  /// Two confirmed tracks closer than this, of similar colour, are one person seen twice: the
  /// target (else the older track) keeps it and the other is dropped [m].
  float merge_distance_m = 0.35f;
  /// A weak detection this close to a confident one is a part of that person (a fragment the
  /// sub-clustering split off), not someone else: it is left out [m].
  float weak_separation_m = 0.5f;
  /// A hidden person walks at most this fast: a track confirmed within this reach (plus
  /// merge_distance_m) of where an occluded, lost or coasting track was last seen, since then, in
  /// its colours, is that person out again and takes the old track's id [m/s].
  float reid_speed_mps = 2.0f;
  /// ... and so is a tentative track that took a detection this frame and has lived confirm_hits
  /// frames (one started on views HOG rejects has been seen in all of them): a person out from
  /// behind someone is often rejected by HOG for a while (a mixed view, side-on), and instead of
  /// walking weak_birth_travel_m to be believed, being where a known person can be, in their
  /// colours, is enough. Not for the target, which the robot acts on. false: only tracks
  /// confirmed this frame are re-identified.
  bool reid_tentative = true;
  /// A low-confidence detection nobody took starts a tentative track, confirmed when it has taken
  /// a detection in this many frames in a row and walked weak_birth_travel_m from where it
  /// started: a person the HOG stage keeps rejecting (far, side-on, unusual clothes) who walks.
  /// 0: low-confidence detections start nothing (ByteTrack's rule).
  int weak_birth_hits = 10;
  /// Static clutter of a person's size stays put; odometry drifts by centimetres in a second [m].
  float weak_birth_travel_m = 0.25f;
  /// ... within this time (it is counted afresh after it: a person walks it in a few seconds,
  /// odometry drifting by 1–2 cm/s never does) [s].
  double weak_birth_window_s = 3.0;
  /// ... or, standing still, had a standing person's profile in depth in as many frames in a row
  /// (TrackDetection::standing_profile): a person HOG rejects who waits. The rejected clutter of
  /// real rooms (a lamp, a picture, a door frame's edge) has none.
  bool weak_birth_profile = true;
  /// A partial view (cut by the image border: someone too near to be seen whole, as one cutting
  /// in before the robot) nobody took starts such a track too; it is confirmed only by walking,
  /// as a partial view has no profile to show.
  bool partial_births = true;
  /// Added to a tentative track's Eq. (20) cost in the assignment, so that confirmed tracks are
  /// served first: larger than any gated cost.
  double tentative_cost_penalty = 100.0;
  int target_id = -1;  ///< the target track; −1: the first confirmed person
  /// false: motion only (alpha = beta = 0; lost tracks keep predicting and are taken back by the
  /// motion gate): the "particle filter" baseline of the paper's Table 2.
  bool use_appearance = true;
  std::uint32_t seed = 1;  ///< particle filter seeds derive from it

  bool IsValid(std::string* error) const;
};

enum class TrackState { kTentative, kConfirmed, kOccluded, kLost };
const char* ToString(TrackState s);

/// @brief One track after a frame.
struct TrackReport {
  int id = 0;
  TrackState state = TrackState::kTentative;
  bool is_target = false;
  Eigen::Vector4f x = Eigen::Vector4f::Zero();  ///< x, y, vx, vy (world) [m, m/s]
  Eigen::Matrix4f covariance = Eigen::Matrix4f::Zero();
  int detection = -1;  ///< index of the detection it took this frame, −1 none
  // Similarities of that detection (Eqs. 15, 16, 18) and their product (Eq. 19); NaN when none.
  float rho_motion = std::numeric_limits<float>::quiet_NaN();
  float rho_color = std::numeric_limits<float>::quiet_NaN();
  float rho_hog = std::numeric_limits<float>::quiet_NaN();
  float joint = std::numeric_limits<float>::quiet_NaN();
  double cost = std::numeric_limits<double>::quiet_NaN();  ///< Eq. (20)
  double unseen_s = 0;  ///< time since it last took a detection [s]
  /// Reported in the MOT outputs (tracks_mot.csv, `bench scenarios`' CLEAR MOT) as a person at x:
  /// confirmed, or occluded and unseen at most TrackerConfig::report_hidden_s. The viewer and the
  /// ROS node (its people and markers) still show every confirmed and occluded track.
  bool reported = false;
};

/// @brief What the tracker concluded from one frame.
struct TrackerFrame {
  double t = 0;
  std::vector<TrackReport> tracks;  ///< every live track (tentative ones too)
  int target_id = -1;               ///< −1 while no target is chosen
  bool target_lost = false;
  std::vector<Eigen::Vector2f> search_points;  ///< §5, while the target is lost
  bool alert = false;  ///< the first search layer failed: waiting for the target
};

/// @brief Tracks every person, one of them the target, with joint-likelihood data association.
class Tracker {
 public:
  /// @brief `occluded(p)`: something stands between the camera and floor point p (from the
  /// frame's depth); `in_view(p)`: p is inside the camera's field of view.
  using Probe = std::function<bool(const Eigen::Vector2f&)>;

  explicit Tracker(const TrackerConfig& config);
  ~Tracker();
  TrackerFrame Update(double t, const std::vector<TrackDetection>& detections,
                      const Probe& occluded, const Probe& in_view);
  /// @brief Whether a track with this id was ever created.
  bool Existed(int id) const { return id >= 1 && id < next_id_; }

 private:
  struct Track;
  /// Eq. (20) for every track × detection pair (kForbidden outside the gates) and the
  /// similarities each pair would report.
  struct Costs {
    static constexpr double kForbidden = 1e9;
    std::vector<std::vector<double>> cost;
    std::vector<std::vector<TrackReport>> pair;
  };
  // The phases of Update, in order.
  void Predict(double t);
  Costs PairCosts(const std::vector<TrackDetection>& dets,
                  const std::vector<char>& det_hidden) const;
  std::vector<int> Assign(const std::vector<TrackDetection>& dets, const Costs& costs) const;
  void Apply(double t, const std::vector<TrackDetection>& dets, const Costs& costs,
             const std::vector<int>& assigned, const Probe& occluded, const Probe& in_view,
             TrackerFrame* out, std::vector<char>* taken);
  /// A live track that took no detection: occluded, or lost after lost_after_s (§5 search).
  void Missed(double t, const Probe& occluded, const Probe& in_view, Track* tr);
  std::vector<char> Merge(const std::vector<TrackDetection>& dets, TrackerFrame* out);
  void Prune(double t, const std::vector<int>& assigned, const std::vector<char>& merged,
             TrackerFrame* out);
  void Birth(double t, const std::vector<TrackDetection>& dets, const std::vector<char>& taken,
             TrackerFrame* out);
  void ChooseTarget(double t, TrackerFrame* out);

  TrackerConfig config_;
  std::vector<std::unique_ptr<Track>> tracks_;
  int next_id_ = 1;
  int target_ = -1;
  double last_t_ = std::numeric_limits<double>::quiet_NaN();
  std::vector<Eigen::Vector2f> search_;
};

}  // namespace pptrack
