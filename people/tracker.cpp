#include "people/tracker.hpp"

#include <algorithm>
#include <cmath>

#include "filters/validate.hpp"
#include "people/hungarian.hpp"
#include "people/search.hpp"

namespace pptrack {

struct Tracker::Track {
  int id;
  TrackState state = TrackState::kTentative;
  ParticleFilter filter;
  ColorHistogram model;
  double last_seen = 0, lost_since = 0, born = 0;
  Eigen::Vector2f seen_at = Eigen::Vector2f::Zero();  // the last detection it took
  bool confirmed_now = false;                         // tentative → confirmed this frame
  // The last time it was occluded or lost: last seen at gap_from, seen again at gap_to (−1: never).
  double gap_from = -1, gap_to = -1;
  // Detections taken (while tentative, confident ones only); frames since creation.
  int hits = 1, age = 1;
  // Started on a weak detection: dropped at its first miss, so while tentative it has been seen
  // in all its `age` frames; confirmed at weak_birth_hits of them once it has walked
  // weak_birth_travel_m from born_at (re-anchored every weak_birth_window_s), or has had a
  // standing profile in weak_birth_hits of them in a row (profile_run), or by confirm_hits
  // confident ones.
  bool weak_born = false;
  Eigen::Vector2f born_at = Eigen::Vector2f::Zero();  ///< where the walk is counted from ...
  double born_at_t = 0;                               ///< ... since then [s]
  int profile_run = 0;  ///< weak-born: frames in a row with a standing person's profile, to now
  float height_m = 1.7f, width_m = 0.5f;
  Track(int id_, const TrackerConfig& c) : id(id_), filter(c.filter, c.seed * 7919u + id_) {}
};

namespace {
bool Live(TrackState s) { return s == TrackState::kConfirmed || s == TrackState::kOccluded; }

/// A weak detection this close to a confident one is a part of that person.
bool PartOfAConfidentOne(const std::vector<TrackDetection>& dets, std::size_t j, float within_m) {
  return std::any_of(dets.begin(), dets.end(), [&](const TrackDetection& d) {
    return !d.Weak() && (d.position - dets[j].position).norm() < within_m;
  });
}
}  // namespace

const char* ToString(TrackState s) {
  switch (s) {
    case TrackState::kTentative:
      return "tentative";
    case TrackState::kConfirmed:
      return "confirmed";
    case TrackState::kOccluded:
      return "occluded";
    case TrackState::kLost:
      return "lost";
  }
  return "?";
}

bool TrackerConfig::IsValid(std::string* error) const {
  if (!filter.IsValid(error)) return false;
  if (gamma < 0 || alpha < 0 || beta < 0)
    return Violation(error, "tracker gamma, alpha, beta >= 0");
  if (!(gate_chi2 > 0)) return Violation(error, "tracker gate_chi2 > 0");
  if (!(voxel_m > 0)) return Violation(error, "tracker voxel_m > 0");
  if (!(body_sigma_m >= 0)) return Violation(error, "tracker body_sigma_m >= 0");
  if (confirm_hits < 1 || confirm_window < confirm_hits)
    return Violation(error, "1 <= tracker confirm_hits <= confirm_window");
  if (!(occluded_max_s >= lost_after_s))
    return Violation(error, "tracker occluded_max_s >= lost_after_s");
  if (!(report_hidden_s >= 0)) return Violation(error, "tracker report_hidden_s >= 0");
  if (!(lost_after_s > 0) || !(delete_after_s >= lost_after_s) ||
      !(target_forget_s >= lost_after_s))
    return Violation(error, "0 < lost_after_s <= delete_after_s, target_forget_s");
  if (!(model_rate >= 0 && model_rate <= 1))
    return Violation(error, "0 <= tracker model_rate <= 1");
  if (!(merge_distance_m >= 0)) return Violation(error, "tracker merge_distance_m >= 0");
  if (!(weak_separation_m >= 0)) return Violation(error, "tracker weak_separation_m >= 0");
  if (!(reid_speed_mps >= 0)) return Violation(error, "tracker reid_speed_mps >= 0");
  if (weak_birth_hits < 0) return Violation(error, "tracker weak_birth_hits >= 0");
  if (!(weak_birth_travel_m >= 0)) return Violation(error, "tracker weak_birth_travel_m >= 0");
  if (!(weak_birth_window_s > 0)) return Violation(error, "tracker weak_birth_window_s > 0");
  if (!(tentative_cost_penalty >= 0))
    return Violation(error, "tracker tentative_cost_penalty >= 0");
  if (target_id < -1 || target_id == 0)
    return Violation(error, "tracker target_id >= 1 (or -1: automatic)");
  return true;
}

Tracker::Tracker(const TrackerConfig& config) : config_(config) {}
Tracker::~Tracker() = default;

TrackerFrame Tracker::Update(double t, const std::vector<TrackDetection>& dets,
                             const Probe& occluded, const Probe& in_view) {
  Predict(t);
  // §6.3 drops the colour term while the target is occluded because what is seen of it then is
  // partly the occluder. That holds for a detection that is itself partly hidden; a detection in
  // full view — the person stepping out, or someone else, such as the occluder — has a colour
  // worth comparing, and ignoring it lets an occluded track take whoever stands in its gate.
  std::vector<char> det_hidden(dets.size());
  for (std::size_t j = 0; j < dets.size(); ++j) det_hidden[j] = occluded(dets[j].position);
  const Costs costs = PairCosts(dets, det_hidden);
  const std::vector<int> assigned = Assign(dets, costs);
  TrackerFrame out;
  out.t = t;
  std::vector<char> taken(dets.size(), 0);
  Apply(t, dets, costs, assigned, occluded, in_view, &out, &taken);
  const std::vector<char> merged = Merge(dets, &out);
  Prune(t, assigned, merged, &out);
  Birth(t, dets, taken, &out);
  ChooseTarget(t, &out);
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    TrackReport& r = out.tracks[i];
    r.unseen_s = t - tracks_[i]->last_seen;
    r.reported = r.state == TrackState::kConfirmed ||
                 (r.state == TrackState::kOccluded && r.unseen_s <= config_.report_hidden_s);
  }
  return out;
}

void Tracker::Predict(double t) {
  // A gap in frames is elapsed time; a repeated or backward stamp predicts nothing.
  const double dt = std::isnan(last_t_) ? 0.0 : std::max(0.0, t - last_t_);
  last_t_ = std::max(std::isnan(last_t_) ? t : last_t_, t);
  for (auto& tr : tracks_) {
    ++tr->age;
    if ((tr->state != TrackState::kLost || !config_.use_appearance) && dt > 0)
      tr->filter.Predict(dt);
  }
}

Tracker::Costs Tracker::PairCosts(const std::vector<TrackDetection>& dets,
                                  const std::vector<char>& det_hidden) const {
  // Cost of every track × detection pair: Eq. (20) with the weights of the track's state.
  const TrackerConfig& c = config_;
  Costs out;
  out.cost.assign(tracks_.size(), std::vector<double>(dets.size(), Costs::kForbidden));
  out.pair.assign(tracks_.size(), std::vector<TrackReport>(dets.size()));
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    const Track& tr = *tracks_[i];
    const bool appearance = c.use_appearance;
    const Eigen::Vector2f predicted = tr.filter.Mean().head<2>();
    for (std::size_t j = 0; j < dets.size(); ++j) {
      const TrackDetection& d = dets[j];
      float g = c.gamma, a = c.alpha, b = c.beta;
      if (!appearance) a = b = 0.0f;
      if (appearance && tr.state == TrackState::kOccluded && det_hidden[j])
        g *= 0.5f, a = 0.0f, b *= 0.5f;  // §6.3
      if (appearance && tr.state == TrackState::kLost)
        a += 0.5f * g, b += 0.5f * g, g = 0.0f;  // §6.2
      const Eigen::Matrix2f S =
          tr.filter.InnovationCovariance(ObservationNoise(c.voxel_m, d.range_m, c.body_sigma_m));
      const float dm = MahalanobisSquared(d.position, predicted, S);
      const bool colour = tr.model.mass > 0 && d.color.mass > 0;
      const float rho_c = colour ? BhattacharyyaCoefficient(tr.model, d.color) : 0.5f;
      const float dist_c = colour ? BhattacharyyaDistance(tr.model, d.color) : 0.5f;
      const float rho_h = std::isnan(d.rho_hog) ? 0.5f : float(d.rho_hog);
      if (d.Weak()) {
        // Only a person already tracked, within the gate, and (with colour) in its colours; a
        // low-confidence view (rejected by HOG: often a mixed view of people passing each other)
        // only for a track in view, not for one coming out of an occlusion. A track started on a
        // low-confidence view lives on them until it is confirmed.
        const bool weak_tentative = tr.weak_born && tr.state == TrackState::kTentative;
        if ((!Live(tr.state) && !weak_tentative) ||
            (d.low_confidence && tr.state != TrackState::kConfirmed && !weak_tentative) ||
            dm > c.gate_chi2 || (appearance && colour && dist_c > c.recover_max_color_distance))
          continue;
      } else if (appearance && tr.state == TrackState::kLost) {
        // Recovery: colour first, then HOG (§4.2 ③); motion is not trusted.
        if (!colour || dist_c > c.recover_max_color_distance || rho_h < c.recover_min_rho_hog)
          continue;
      } else if (dm > c.gate_chi2) {
        continue;
      } else if (appearance && tr.state == TrackState::kOccluded && !det_hidden[j] && colour &&
                 dist_c > c.recover_max_color_distance) {
        continue;  // coming out of occlusion, in full view: only with the track's colour
      }
      TrackReport& r = out.pair[i][j];
      r.rho_motion = std::clamp(1.0f - dm / c.gate_chi2, 0.0f, 1.0f);  // Eq. (15) on the gate
      r.rho_color = rho_c;
      r.rho_hog = rho_h;
      r.joint = r.rho_motion * r.rho_color * r.rho_hog;   // Eq. (19)
      r.cost = g * dm + a * dist_c + b * (1.0f - rho_h);  // Eq. (20)
      // Confirmed tracks are served before tentative ones claim a detection.
      out.cost[i][j] =
          r.cost + (tr.state == TrackState::kTentative ? c.tentative_cost_penalty : 0.0);
    }
  }
  return out;
}

std::vector<int> Tracker::Assign(const std::vector<TrackDetection>& dets,
                                 const Costs& costs) const {
  // Two stages, as ByteTrack (Zhang et al. 2022) matches: the confident detections first, then
  // the weak ones to the tracks left without a detection.
  std::vector<std::vector<double>> first = costs.cost;
  for (auto& row : first)
    for (std::size_t j = 0; j < dets.size(); ++j)
      if (dets[j].Weak()) row[j] = Costs::kForbidden;
  std::vector<int> assigned = SolveAssignment(first, Costs::kForbidden);
  std::vector<std::size_t> rows, cols;
  for (std::size_t i = 0; i < tracks_.size(); ++i)
    if (assigned[i] < 0) rows.push_back(i);
  for (std::size_t j = 0; j < dets.size(); ++j) {
    if (!dets[j].Weak()) continue;
    if (!PartOfAConfidentOne(dets, j, config_.weak_separation_m)) cols.push_back(j);
  }
  if (rows.empty() || cols.empty()) return assigned;
  std::vector<std::vector<double>> second(rows.size(), std::vector<double>(cols.size()));
  for (std::size_t a = 0; a < rows.size(); ++a)
    for (std::size_t b = 0; b < cols.size(); ++b) second[a][b] = costs.cost[rows[a]][cols[b]];
  const std::vector<int> weak = SolveAssignment(second, Costs::kForbidden);
  for (std::size_t a = 0; a < rows.size(); ++a)
    if (weak[a] >= 0) assigned[rows[a]] = int(cols[std::size_t(weak[a])]);
  return assigned;
}

void Tracker::Apply(double t, const std::vector<TrackDetection>& dets, const Costs& costs,
                    const std::vector<int>& assigned, const Probe& occluded, const Probe& in_view,
                    TrackerFrame* out, std::vector<char>* taken) {
  const TrackerConfig& c = config_;
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    Track& tr = *tracks_[i];
    const int j = assigned[i];
    tr.confirmed_now = false;
    TrackReport report;
    if (j >= 0) {
      (*taken)[j] = 1;
      report = costs.pair[i][j];
      report.detection = j;
      const TrackDetection& d = dets[j];
      const Eigen::Matrix2f R = ObservationNoise(c.voxel_m, d.range_m, c.body_sigma_m);
      if (tr.state == TrackState::kOccluded || tr.state == TrackState::kLost)
        tr.gap_from = tr.last_seen, tr.gap_to = t;
      if (tr.state == TrackState::kLost && c.use_appearance) {
        tr.filter.Init(d.position, R);  // back after a loss: the old motion says nothing
      } else {
        tr.filter.Update(d.position, R);
      }
      if (report.rho_color >= c.model_min_rho && !d.Weak()) tr.model.Blend(d.color, c.model_rate);
      tr.last_seen = t;
      tr.seen_at = d.position;
      tr.height_m = d.height_m;
      tr.width_m = d.width_m;
      if (!d.Weak() || tr.state != TrackState::kTentative) ++tr.hits;
      if (d.Weak())
        tr.profile_run = d.low_confidence && d.standing_profile ? tr.profile_run + 1 : 0;
      // Something HOG keeps rejecting is a person when it walks: a coat stand, a door frame or a
      // plant of a person's size stands still in the world. Standing still, it is one when its
      // depth has had a person's profile in as many frames in a row.
      // The walk is counted afresh every weak_birth_window_s: odometry's slow drift never adds
      // up to it.
      if (tr.weak_born && tr.state == TrackState::kTentative &&
          t - tr.born_at_t > c.weak_birth_window_s)
        tr.born_at = d.position, tr.born_at_t = t;
      const bool walked = tr.weak_born && tr.age >= c.weak_birth_hits &&
                          ((tr.seen_at - tr.born_at).norm() >= c.weak_birth_travel_m ||
                           (c.weak_birth_profile && tr.profile_run >= c.weak_birth_hits));
      const bool confirm = tr.hits >= c.confirm_hits || walked;
      tr.confirmed_now = tr.state == TrackState::kTentative && confirm;
      if (tr.state != TrackState::kTentative || confirm) tr.state = TrackState::kConfirmed;
    } else if (tr.state != TrackState::kTentative) {
      Missed(t, occluded, in_view, &tr);
    }
    report.id = tr.id;
    report.state = tr.state;
    report.x = tr.filter.Mean();
    report.covariance = tr.filter.Covariance();
    out->tracks.push_back(report);
  }
}

void Tracker::Missed(double t, const Probe& occluded, const Probe& in_view, Track* tr) {
  if (tr->state == TrackState::kLost) return;
  const Eigen::Vector2f p = tr->filter.Mean().head<2>();
  const double unseen = t - tr->last_seen;
  if (in_view(p) && occluded(p) && unseen <= config_.occluded_max_s) {
    tr->state = TrackState::kOccluded;  // the model is frozen while occluded
  } else if (unseen > config_.lost_after_s) {
    tr->state = TrackState::kLost;
    tr->lost_since = t;
    if (tr->id == target_) {
      const Eigen::Vector4f x = tr->filter.Mean();
      const float heading = std::atan2(x[3], x[2]) * 180.0f / float(M_PI);
      search_ = SearchPoints(x.head<2>(), heading, tr->width_m, tr->height_m);  // §5
    }
  }
}

std::vector<char> Tracker::Merge(const std::vector<TrackDetection>& dets, TrackerFrame* out) {
  // One person seen as two tracks (a duplicate started while its track missed a manoeuvre, then
  // the old one taken back): two live tracks on the same spot with similar colour. The target,
  // else the older track, keeps the person.
  // Likewise a lost target whose return started a new track (the recovery gate was not met on
  // the first, partial views): a track born after the target was last seen, with its colour, is the
  // target come back, and the target takes it over (§4.2 ③, colour first; motion is not trusted).
  const TrackerConfig& c = config_;
  std::vector<char> merged(tracks_.size(), 0);
  const auto take_over = [&](std::size_t i, std::size_t k) {
    Track &old = *tracks_[i], &back = *tracks_[k];
    old.gap_from = old.last_seen;
    old.gap_to = back.last_seen;
    old.filter = back.filter;
    old.state = back.state;
    old.last_seen = back.last_seen;
    old.seen_at = back.seen_at;
    old.height_m = back.height_m;
    old.width_m = back.width_m;
    out->tracks[i] = out->tracks[k];
    out->tracks[i].id = old.id;
    merged[k] = 1;
  };
  // Re-identification: a track confirmed this frame (with reid_tentative, or tentative, seen now
  // and confirm_hits frames old), born after an occluded, lost or coasting track was last seen,
  // within the distance a person walks in the time since, and in that track's colours, is that
  // person come out (the prediction coasting on while the person turned behind the occluder, or
  // turned out of its gate in view): the old track takes it over, the nearest in colour if
  // several could, and is confirmed. Coasting: confirmed, and it took no detection this frame.
  for (std::size_t k = 0; k < tracks_.size() && c.use_appearance; ++k) {
    Track& back = *tracks_[k];
    const bool young = c.reid_tentative && back.state == TrackState::kTentative &&
                       out->tracks[k].detection >= 0 && back.age >= c.confirm_hits;
    if (!(back.confirmed_now || young) || back.model.mass <= 0) continue;
    std::size_t best = tracks_.size();
    float best_distance = c.recover_max_color_distance;
    for (std::size_t i = 0; i < tracks_.size(); ++i) {
      const Track& old = *tracks_[i];
      const bool coasting = old.state == TrackState::kConfirmed && out->tracks[i].detection < 0;
      // The robot acts on the target: it is taken back only by a confirmed track.
      if (i == k || merged[i] || (young && old.id == target_) ||
          (old.state != TrackState::kOccluded && !coasting &&
           (old.state != TrackState::kLost || old.id == target_)))
        continue;
      const double hidden = back.born - old.last_seen;
      // seen_at is where the new track is now, so the walk is from the old one's last view to now.
      const double walked_s = back.last_seen - old.last_seen;
      const float reach = c.reid_speed_mps * float(walked_s) + c.merge_distance_m;
      if (hidden <= 0 || old.model.mass <= 0 || (back.seen_at - old.seen_at).norm() > reach)
        continue;
      // The new track's young model or the view it took now, the nearer in colour: either may be
      // mixed with whoever the person came out from behind (the model is its first views; the
      // view now may be half hidden again). Asking both to match left a person who came out in
      // a mixed view a new id.
      float colour = BhattacharyyaDistance(old.model, back.model);
      const int j = out->tracks[k].detection;
      if (j >= 0 && dets[std::size_t(j)].color.mass > 0)
        colour = std::min(colour, BhattacharyyaDistance(old.model, dets[std::size_t(j)].color));
      if (colour <= best_distance) best = i, best_distance = colour;
    }
    if (best < tracks_.size()) {
      take_over(best, k);
      tracks_[best]->state = out->tracks[best].state = TrackState::kConfirmed;
    }
  }
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    Track& lost = *tracks_[i];
    if (lost.id != target_ || lost.state != TrackState::kLost || !c.use_appearance) continue;
    for (std::size_t k = 0; k < tracks_.size(); ++k) {
      Track& back = *tracks_[k];
      if (k == i || merged[k] || !Live(back.state) || back.born <= lost.last_seen ||
          back.model.mass <= 0 || lost.model.mass <= 0 ||
          BhattacharyyaDistance(lost.model, back.model) > c.recover_max_color_distance)
        continue;
      take_over(i, k);
      break;
    }
  }
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    for (std::size_t k = i + 1; k < tracks_.size(); ++k) {
      Track &a = *tracks_[i], &b = *tracks_[k];
      if (merged[i] || merged[k] || !Live(a.state) || !Live(b.state)) continue;
      if ((a.filter.Mean().head<2>() - b.filter.Mean().head<2>()).norm() > c.merge_distance_m)
        continue;
      // A track started on a person while their track was hidden, now coasting on the spot where
      // that track has just taken them back: its first views were mixed (it failed the colour
      // test of re-identification above), and it is the duplicate.
      const auto started_while_hidden = [&](const Track& young, std::size_t y, const Track& old,
                                            std::size_t o) {
        return young.id != target_ && out->tracks[y].detection < 0 &&
               out->tracks[o].detection >= 0 && old.gap_from >= 0 && young.born > old.gap_from &&
               young.born <= old.gap_to;
      };
      if (started_while_hidden(a, i, b, k) || started_while_hidden(b, k, a, i)) {
        merged[started_while_hidden(a, i, b, k) ? i : k] = 1;
        continue;
      }
      const bool colour = c.use_appearance && a.model.mass > 0 && b.model.mass > 0;
      if (colour && BhattacharyyaDistance(a.model, b.model) > c.recover_max_color_distance)
        continue;
      const bool drop_a = b.id == target_ || (a.id != target_ && a.id > b.id);
      merged[drop_a ? i : k] = 1;
    }
  }
  return merged;
}

void Tracker::Prune(double t, const std::vector<int>& assigned, const std::vector<char>& merged,
                    TrackerFrame* out) {
  // Deletion: tentative tracks that can no longer reach confirm_hits within confirm_window (a
  // missed frame is allowed while they still can), others unseen for too long.
  const TrackerConfig& c = config_;
  std::vector<std::unique_ptr<Track>> kept;
  std::vector<TrackReport> kept_reports;
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    Track& tr = *tracks_[i];
    const double unseen = t - tr.last_seen;
    const bool drop =
        (tr.state == TrackState::kTentative &&
         (tr.weak_born ? assigned[i] < 0  // a weak candidate holds only while seen in every frame
                       : tr.hits + (c.confirm_window - tr.age) < c.confirm_hits)) ||
        (tr.id != target_ && unseen > c.delete_after_s) ||
        (tr.id == target_ && unseen > c.target_forget_s);
    if (drop || merged[i]) continue;
    kept.push_back(std::move(tracks_[i]));
    kept_reports.push_back(out->tracks[i]);
  }
  tracks_.swap(kept);
  out->tracks.swap(kept_reports);
}

void Tracker::Birth(double t, const std::vector<TrackDetection>& dets,
                    const std::vector<char>& taken, TrackerFrame* out) {
  // New tentative tracks for the detections nobody took; a weak one (low-confidence, or a partial
  // view with partial_births; not a fragment of a confident detection) only with weak_birth_hits
  // set.
  const TrackerConfig& c = config_;
  for (std::size_t j = 0; j < dets.size(); ++j) {
    if (taken[j]) continue;
    const bool weak_birth = dets[j].Weak();
    if (weak_birth && (c.weak_birth_hits <= 0 || (dets[j].partial && !c.partial_births) ||
                       PartOfAConfidentOne(dets, j, c.weak_separation_m)))
      continue;
    auto tr = std::make_unique<Track>(next_id_++, c);
    tr->weak_born = weak_birth;
    tr->born_at = dets[j].position;
    tr->born_at_t = t;
    tr->profile_run = dets[j].low_confidence && dets[j].standing_profile ? 1 : 0;
    if (weak_birth) tr->hits = 0;
    tr->filter.Init(dets[j].position, ObservationNoise(c.voxel_m, dets[j].range_m, c.body_sigma_m));
    tr->model = dets[j].color;
    tr->last_seen = tr->born = t;
    tr->seen_at = dets[j].position;
    tr->height_m = dets[j].height_m;
    tr->width_m = dets[j].width_m;
    if (c.confirm_hits <= 1 && !weak_birth) tr->state = TrackState::kConfirmed;
    TrackReport r;
    r.id = tr->id;
    r.state = tr->state;
    r.detection = int(j);
    r.x = tr->filter.Mean();
    r.covariance = tr->filter.Covariance();
    out->tracks.push_back(r);
    tracks_.push_back(std::move(tr));
  }
}

void Tracker::ChooseTarget(double t, TrackerFrame* out) {
  // The target: the one asked for, else the first person confirmed.
  const TrackerConfig& c = config_;
  if (target_ < 0) {
    for (const auto& tr : tracks_) {
      if (c.target_id > 0 ? tr->id == c.target_id : tr->state == TrackState::kConfirmed) {
        target_ = tr->id;
        break;
      }
    }
  }
  out->target_id = target_;
  for (auto& r : out->tracks) r.is_target = r.id == target_;
  const auto it = std::find_if(tracks_.begin(), tracks_.end(),
                               [&](const auto& tr) { return tr->id == target_; });
  if (it != tracks_.end() && (*it)->state == TrackState::kLost) {
    out->target_lost = true;
    out->search_points = search_;
    out->alert = t - (*it)->lost_since > c.search_alert_s;
  }
}

}  // namespace pptrack
