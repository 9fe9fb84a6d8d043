// AttentionStream: ScoreAttention's figures (interest, centring, attention, following,
// engagement, persons, pictures) reduced frame by frame. A frame's duration is the next frame's
// time minus its own, so each frame is reduced when the next arrives (the last in Result, as
// long as the one before it). What is kept is per person and per intent interval, and for the
// following's medians one pan and one tilt lag per following frame.

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>

#include "attention_frames.h"
#include "heed/scoring/policy.h"
#include "heed/scoring/run_metrics.h"
#include "heed/scoring/spill.h"

namespace heed::scoring {
namespace internal {

constexpr double kStreamDegPerRad = 180.0 / 3.14159265358979323846;

// What `on` (attended, engaged) does in an intent interval and after it: the running form of
// attention.cc's Analyse.
struct RunningOnOff {
  std::optional<double> latency_s, off_latency_s;
  int gaps = 0;
  double gap = 0.0, gap_longest_s = 0.0, gap_total_s = 0.0, on_s = 0.0;
  bool last_on = false;      ///< at the interval's last frame so far
  bool off_pending = false;  ///< the interval ended on: the switch-off not yet seen
  void Step(bool is_on, double time_s, double start_s, double dur) {
    if (is_on) on_s += dur;
    last_on = is_on;
    if (!latency_s) {
      if (is_on) latency_s = time_s - start_s;
      return;
    }
    // After the first "on" frame: runs of "off" frames are gaps.
    if (!is_on) gap += dur;
    if (is_on && gap > 0.0) CloseGap();
  }
  void CloseGap() {
    ++gaps;
    gap_total_s += gap;
    gap_longest_s = std::max(gap_longest_s, gap);
    gap = 0.0;
  }
  /// The interval ended with a frame after it (`after`): 0 if its last frame was off, else
  /// pending until a frame is off.
  void End() {
    if (gap > 0.0) CloseGap();
  }
  void StartOffScan() {
    if (!last_on) {
      off_latency_s = 0.0;
    } else {
      off_pending = true;
    }
  }
  /// A frame after the interval: the next interval of the person ends the scan unseen.
  void ScanOff(bool intends, bool is_on, double time_s, double end_s) {
    if (!off_pending) return;
    if (intends) {
      off_pending = false;
    } else if (!is_on) {
      off_latency_s = time_s - end_s;
      off_pending = false;
    }
  }
};

inline bool IsAttended(const AttentionFrame& f, int id) { return f.attended_gt_id == id; }
inline bool IsEngaged(const AttentionFrame& f, int id) { return Contains(f.engaged_gt_ids, id); }

}  // namespace internal

using internal::Contains;
using internal::IsAttended;
using internal::IsEngaged;
using internal::kStreamDegPerRad;
using internal::MaxOf;
using internal::MedianOf;

struct AttentionStream::State {
  CentringParams centring_params;
  std::vector<int> person_ids;
  std::size_t added = 0;
  std::optional<AttentionFrame> pending;  ///< the last frame added, its duration unknown yet
  double first_time_s = 0.0;
  double last_dur = 0.0;                ///< the duration of the frame reduced last
  std::string frame_error, face_error;  ///< the first of each (thrown by Result, in this order)

  // Interest.
  InterestMetrics interest;
  std::map<int, InterestPerPerson> interest_person;
  std::optional<int> last_attended;
  // Intent intervals, open (by person) and closed.
  struct Interval {
    IntentInterval iv;
    internal::RunningOnOff attended, engaged;
  };
  std::map<int, Interval> open;
  std::vector<Interval> closed;
  // Attention.
  AttentionMetrics attention;
  std::map<int, FirstTrack> first_track;
  struct Switches {
    std::optional<int> last;
    int count = 0;
  };
  std::map<int, Switches> attended_switches;  ///< by person, in order of first attention
  std::vector<int> attended_order;
  // Following.
  FollowingMetrics following;
  ValueSpill pan_lag, tilt_lag;  ///< in a spill file each when the stream has a spill stem
  double pan_over = 0.0, tilt_over = 0.0;
  struct Previous {
    bool following = false;
    int gt_id = 0;
    double pan_rad = 0.0, tilt_rad = 0.0;
  } previous;
  // Engagement.
  EngagementMetrics engagement;
  // Centring.
  CentringMetrics centring;
  std::map<int, CentringPerPerson> centring_person;
  double sum_du = 0.0, sum_dv = 0.0;
  int with_face = 0;
  // Persons.
  struct Person {
    std::optional<double> first_attended_s, attended_after_s;
    double in_view_s = 0.0, engaged_s = 0.0;
    int engaged_with_intent = 0;
  };
  std::map<int, Person> person;
  PictureScores pictures;

  void Reduce(const AttentionFrame& f, int i, double dur);
  void CloseInterval(std::map<int, Interval>::iterator it, bool frame_after);
  void Finish(RunScores* s);
};

void AttentionStream::State::Reduce(const AttentionFrame& f, int i, double dur) {
  // Interest: the frame classes and the per-person times (interest.cc).
  const bool on_intending =
      f.attended_gt_id.has_value() && Contains(f.intent_gt_ids, *f.attended_gt_id);
  InterestMetrics& r = interest;
  ++r.frames;
  if (on_intending) {
    ++r.tp;
  } else {
    if (f.attending) ++r.fp;
    if (!f.intent_gt_ids.empty()) ++r.fn;
    if (!f.attending && f.intent_gt_ids.empty()) ++r.tn;
  }
  auto per = [&](int id) -> InterestPerPerson& {
    InterestPerPerson& p = interest_person[id];
    p.gt_id = id;
    return p;
  };
  for (int id : f.intent_gt_ids) {
    ++per(id).intent_frames;
    per(id).intent_s += dur;
  }
  if (f.attending && !f.attended_gt_id.has_value()) r.attention_unmatched_s += dur;
  if (f.attended_gt_id.has_value()) {
    InterestPerPerson& p = per(*f.attended_gt_id);
    ++p.attended_frames;
    p.attended_s += dur;
    if (on_intending) {
      ++p.attended_with_intent_frames;
    } else {
      p.attended_without_intent_s += dur;
      r.attention_without_intent_s += dur;
    }
    if (last_attended.has_value() && *last_attended != *f.attended_gt_id) {
      ++r.attention_switches;
    }
    last_attended = f.attended_gt_id;
  }

  // Intervals: the ones this frame ends, the switch-off scans, then the ones it begins or holds.
  for (auto it = open.begin(); it != open.end();) {
    if (!Contains(f.intent_gt_ids, it->first)) {
      auto next = std::next(it);
      CloseInterval(it, /*frame_after=*/true);
      it = next;
    } else {
      ++it;
    }
  }
  for (Interval& c : closed) {
    const int id = c.iv.gt_id;
    const bool intends = Contains(f.intent_gt_ids, id);
    c.attended.ScanOff(intends, IsAttended(f, id), f.time_s, c.iv.end_s);
    c.engaged.ScanOff(intends, IsEngaged(f, id), f.time_s, c.iv.end_s);
  }
  for (int id : f.intent_gt_ids) {
    if (open.count(id)) continue;
    Interval& n = open[id];
    n.iv.gt_id = id;
    n.iv.first_frame = i;
    n.iv.start_s = f.time_s;
  }
  for (auto& [id, o] : open) {
    o.iv.last_frame = i;
    o.iv.end_s = f.time_s + dur;
    o.attended.Step(IsAttended(f, id), f.time_s, o.iv.start_s, dur);
    o.engaged.Step(IsEngaged(f, id), f.time_s, o.iv.start_s, dur);
  }

  // Attention: time attending, first tracks, attended identity switches (attention.cc).
  if (f.attending) attention.attending_s += dur;
  for (int id : f.visible_gt_ids) {
    if (!first_track.count(id)) first_track[id] = {id, f.time_s, std::nullopt, std::nullopt};
  }
  for (int id : f.tracked_gt_ids) {
    if (!first_track.count(id)) first_track[id] = {id, f.time_s, std::nullopt, std::nullopt};
    FirstTrack& t = first_track[id];
    if (!t.first_tracked_s) {
      t.first_tracked_s = f.time_s;
      t.time_to_first_track_s = f.time_s - t.entered_view_s;
    }
  }
  if (f.attended_gt_id) {
    if (!attended_switches.count(*f.attended_gt_id)) attended_order.push_back(*f.attended_gt_id);
    Switches& w = attended_switches[*f.attended_gt_id];
    if (f.attended_tracker_id) {
      if (w.last && *w.last != *f.attended_tracker_id) ++w.count;
      w.last = f.attended_tracker_id;
    }
  }

  // Following (attention.cc, ComputeFollowingMetrics).
  const Bearing* b = nullptr;
  if (f.followed_gt_id && f.pan_rad && f.tilt_rad) {
    for (const Bearing& x : f.bearings) {
      if (x.gt_id == *f.followed_gt_id) b = &x;
    }
  }
  if (b == nullptr) {
    previous.following = false;
  } else {
    ++following.frames;
    const double pan_err = *f.pan_rad - b->pan_rad;  // > 0: right of the bearing
    const double tilt_err = *f.tilt_rad - b->tilt_rad;
    pan_lag.Add(std::abs(pan_err) * kStreamDegPerRad);
    tilt_lag.Add(std::abs(tilt_err) * kStreamDegPerRad);
    if (previous.following && previous.gt_id == b->gt_id) {
      const double pan_v = *f.pan_rad - previous.pan_rad;
      const double tilt_v = *f.tilt_rad - previous.tilt_rad;
      if (pan_v != 0.0)
        pan_over = std::max(pan_over, pan_err * (pan_v > 0 ? 1 : -1) * kStreamDegPerRad);
      if (tilt_v != 0.0) {
        tilt_over = std::max(tilt_over, tilt_err * (tilt_v > 0 ? 1 : -1) * kStreamDegPerRad);
      }
    }
    previous = {true, b->gt_id, *f.pan_rad, *f.tilt_rad};
  }

  // Engagement (attention.cc, ComputeEngagementMetrics).
  for (int id : f.intent_gt_ids) {
    if (Contains(f.engaged_gt_ids, id)) {
      ++engagement.tp;
    } else {
      ++engagement.fn;
    }
  }
  for (int id : f.engaged_gt_ids) {
    if (Contains(f.intent_gt_ids, id)) continue;
    ++engagement.fp;
    engagement.engaged_without_intent_s += dur;
  }
  engagement.fp += f.engaged_unmatched;

  // Centring (centring.cc).
  const CentringParams& cp = centring_params;
  const auto find_face = [&f](int gt_id) -> const FaceCentre* {
    for (const FaceCentre& c : f.face_centres_px) {
      if (c.gt_id == gt_id) return &c;
    }
    return nullptr;
  };
  const auto centred_in = [&cp](const FaceCentre& face) {
    return std::abs(face.u_px - cp.cx_px) <= cp.band_fraction * cp.image_width_px &&
           std::abs(face.v_px - cp.cy_px) <= cp.band_fraction * cp.image_height_px;
  };
  CentringMetrics& c = centring;
  if (!c.first_intent_s.has_value() && !f.intent_gt_ids.empty()) c.first_intent_s = f.time_s;
  if (f.framing_group) {
    ++c.group_frames;
    const double mu = cp.group_margin_fraction * cp.image_width_px;
    const double mv = cp.group_margin_fraction * cp.image_height_px;
    const bool framed = !f.tracked_gt_ids.empty() &&
                        std::all_of(f.tracked_gt_ids.begin(), f.tracked_gt_ids.end(), [&](int id) {
                          const FaceCentre* face = find_face(id);
                          return face != nullptr && face->u_px >= mu &&
                                 face->u_px <= cp.image_width_px - mu && face->v_px >= mv &&
                                 face->v_px <= cp.image_height_px - mv;
                        });
    if (framed) ++c.group_framed_frames;
  }
  if (f.followed_gt_id.has_value()) {
    ++c.followed_frames;
    const FaceCentre* face = find_face(*f.followed_gt_id);
    if (face == nullptr) {
      ++c.followed_no_face_frames;
    } else if (centred_in(*face)) {
      ++c.followed_centred_frames;
    }
  }
  if (f.attended_gt_id.has_value()) {
    const int id = *f.attended_gt_id;
    CentringPerPerson& p = centring_person[id];
    p.gt_id = id;
    ++p.attended_frames;
    ++c.attended_frames;
    const FaceCentre* face = find_face(id);
    if (face == nullptr) {
      ++c.no_face_frames;
    } else {
      const double du = std::abs(face->u_px - cp.cx_px);
      const double dv = std::abs(face->v_px - cp.cy_px);
      sum_du += du / cp.image_width_px;
      sum_dv += dv / cp.image_height_px;
      ++with_face;
      if (centred_in(*face)) {
        ++p.centred_frames;
        ++c.centred_frames;
        if (c.first_intent_s.has_value() && !c.acquired_s.has_value() &&
            Contains(f.intent_gt_ids, id)) {
          c.acquired_s = f.time_s;
          c.time_to_acquire_s = f.time_s - *c.first_intent_s;
          c.acquired_gt_id = id;
        }
      }
    }
  }

  // Persons (run_metrics.cc, ScorePerson) and pictures.
  for (int id : person_ids) {
    Person& p = person[id];
    if (f.attended_gt_id == id && !p.first_attended_s) {
      p.first_attended_s = f.time_s;
      p.attended_after_s = f.time_s - first_time_s;
    }
    if (Contains(f.visible_gt_ids, id)) p.in_view_s += dur;
    if (!Contains(f.engaged_gt_ids, id)) continue;
    p.engaged_s += dur;
    if (Contains(f.intent_gt_ids, id)) ++p.engaged_with_intent;
  }
  pictures.count = std::max(pictures.count, f.pictures);
  if (f.pictures_in_view > 0) pictures.in_view_s += dur;
}

void AttentionStream::State::CloseInterval(std::map<int, Interval>::iterator it, bool frame_after) {
  Interval& o = it->second;
  o.iv.latency_s = o.attended.latency_s;
  o.attended.End();
  o.engaged.End();
  if (frame_after) {
    o.attended.StartOffScan();
    o.engaged.StartOffScan();
  }
  closed.push_back(std::move(o));
  open.erase(it);
}

void AttentionStream::State::Finish(RunScores* s) {
  while (!open.empty()) CloseInterval(open.begin(), /*frame_after=*/false);
  std::sort(closed.begin(), closed.end(), [](const Interval& a, const Interval& b) {
    return a.iv.first_frame != b.iv.first_frame ? a.iv.first_frame < b.iv.first_frame
                                                : a.iv.gt_id < b.iv.gt_id;
  });

  // Interest.
  InterestMetrics& r = interest;
  r.precision = r.tp / std::max(1.0, static_cast<double>(r.tp + r.fp));
  r.recall = r.tp / std::max(1.0, static_cast<double>(r.tp + r.fn));
  r.f1 = 2.0 * r.tp / std::max(1.0, static_cast<double>(2 * r.tp + r.fp + r.fn));
  std::vector<double> latencies;
  std::map<int, std::vector<double>> person_latencies;
  for (const Interval& c : closed) {
    r.intervals.push_back(c.iv);
    InterestPerPerson& p = interest_person[c.iv.gt_id];
    p.gt_id = c.iv.gt_id;
    ++p.intervals;
    if (c.iv.latency_s.has_value()) {
      ++p.intervals_attended;
      latencies.push_back(*c.iv.latency_s);
      person_latencies[c.iv.gt_id].push_back(*c.iv.latency_s);
    }
  }
  r.intervals_attended = static_cast<int>(latencies.size());
  r.intervals_never_attended = static_cast<int>(r.intervals.size() - latencies.size());
  if (!latencies.empty()) {
    double sum = 0.0;
    for (double l : latencies) sum += l;
    r.mean_latency_s = sum / latencies.size();
    r.median_latency_s = Median(latencies);
    r.max_latency_s = *std::max_element(latencies.begin(), latencies.end());
  }
  for (auto& [id, p] : interest_person) {
    const auto it = person_latencies.find(id);
    if (it != person_latencies.end()) {
      double sum = 0.0;
      for (double l : it->second) sum += l;
      p.mean_latency_s = sum / it->second.size();
    }
    r.per_person.push_back(p);
  }

  // Centring.
  CentringMetrics& c = centring;
  c.centred_fraction = c.centred_frames / std::max(1.0, static_cast<double>(c.attended_frames));
  c.followed_centred_fraction =
      c.followed_centred_frames / std::max(1.0, static_cast<double>(c.followed_frames));
  if (c.group_frames > 0) {
    c.group_framed_fraction = c.group_framed_frames / static_cast<double>(c.group_frames);
  }
  if (with_face > 0) {
    c.mean_abs_du_fraction = sum_du / with_face;
    c.mean_abs_dv_fraction = sum_dv / with_face;
  }
  for (auto& [id, p] : centring_person) {
    p.centred_fraction = p.centred_frames / std::max(1.0, static_cast<double>(p.attended_frames));
    c.per_person.push_back(p);
  }

  // Attention.
  AttentionMetrics& a = attention;
  std::vector<double> first;
  for (const auto& [id, t] : first_track) {
    a.first_track.push_back(t);
    if (t.time_to_first_track_s) {
      first.push_back(*t.time_to_first_track_s);
    } else {
      ++a.persons_never_tracked;
    }
  }
  a.time_to_first_track_max_s = MaxOf(first);
  std::vector<double> off;
  std::vector<double> engaged_latencies;
  for (const Interval& iv : closed) {
    IntervalAttention x;
    x.gt_id = iv.iv.gt_id;
    x.start_s = iv.iv.start_s;
    x.end_s = iv.iv.end_s;
    x.latency_s = iv.attended.latency_s;
    x.off_latency_s = iv.attended.off_latency_s;
    x.gaps = iv.attended.gaps;
    x.gap_longest_s = iv.attended.gap_longest_s;
    x.gap_total_s = iv.attended.gap_total_s;
    const double length_s = iv.iv.end_s - iv.iv.start_s;
    x.attended_fraction = length_s > 0.0 ? iv.attended.on_s / length_s : 0.0;
    x.engaged_latency_s = iv.engaged.latency_s;
    x.disengaged_latency_s = iv.engaged.off_latency_s;
    if (x.off_latency_s) off.push_back(*x.off_latency_s);
    a.gaps += x.gaps;
    a.gap_total_s += x.gap_total_s;
    a.gap_longest_s = std::max(a.gap_longest_s, x.gap_longest_s);
    a.intervals.push_back(x);
    if (iv.engaged.latency_s) {
      engaged_latencies.push_back(*iv.engaged.latency_s);
    } else {
      ++engagement.intervals_never_engaged;
    }
  }
  a.off_latency_max_s = MaxOf(off);
  a.off_latency_median_s = MedianOf(off);
  for (int id : attended_order) a.attended_idsw += attended_switches[id].count;

  // Following.
  FollowingMetrics& fm = following;
  if (fm.frames > 0) {
    fm.pan_lag_peak_deg = pan_lag.Max();
    fm.pan_lag_median_deg = pan_lag.Median();
    fm.tilt_lag_peak_deg = tilt_lag.Max();
    fm.tilt_lag_median_deg = tilt_lag.Median();
    fm.pan_overshoot_deg = pan_over;
    fm.tilt_overshoot_deg = tilt_over;
  }

  // Engagement.
  EngagementMetrics& e = engagement;
  e.precision = e.tp / std::max(1.0, static_cast<double>(e.tp + e.fp));
  e.recall = e.tp / std::max(1.0, static_cast<double>(e.tp + e.fn));
  e.f1 = 2.0 * e.tp / std::max(1.0, static_cast<double>(2 * e.tp + e.fp + e.fn));
  e.intervals_engaged = static_cast<int>(engaged_latencies.size());
  e.median_latency_s = MedianOf(engaged_latencies);
  e.max_latency_s = MaxOf(engaged_latencies);

  s->interest = std::move(interest);
  s->centring = std::move(centring);
  s->attention = std::move(attention);
  s->following = following;
  s->engagement = engagement;
  s->persons.clear();
  s->pictures = {};
  if (added == 0) return;
  s->pictures = pictures;

  // Persons, gathered from the sections as ScorePerson does.
  for (int id : person_ids) {
    PersonScores p;
    p.gt_id = id;
    for (const FirstTrack& t : s->attention.first_track) {
      if (t.gt_id != id) continue;
      p.entered_view_s = t.entered_view_s;
      p.first_tracked_s = t.first_tracked_s;
      p.time_to_first_track_s = t.time_to_first_track_s;
    }
    for (const ClearPerGt& g : s->tracking_3d.clear.per_gt) {
      if (g.gt_id != id) continue;
      p.tracked_ratio = g.tracked_ratio;
      p.idsw = g.idsw;
    }
    int intent_frames = 0;
    for (const InterestPerPerson& x : s->interest.per_person) {
      if (x.gt_id != id) continue;
      p.intent_s = x.intent_s;
      p.attended_s = x.attended_s;
      p.attended_without_intent_s = x.attended_without_intent_s;
      intent_frames = x.intent_frames;
      p.recall = x.intent_frames > 0
                     ? static_cast<double>(x.attended_with_intent_frames) / x.intent_frames
                     : 0.0;
      p.intervals = x.intervals;
      p.intervals_attended = x.intervals_attended;
      p.mean_latency_s = x.mean_latency_s;
    }
    const Person& acc = person[id];
    p.first_attended_s = acc.first_attended_s;
    p.attended_after_s = acc.attended_after_s;
    for (const IntervalAttention& iv : s->attention.intervals) {
      if (iv.gt_id != id) continue;
      if (iv.off_latency_s) {
        p.off_latency_max_s = std::max(p.off_latency_max_s.value_or(0.0), *iv.off_latency_s);
      }
      p.gaps += iv.gaps;
      p.gap_longest_s = std::max(p.gap_longest_s, iv.gap_longest_s);
      p.gap_total_s += iv.gap_total_s;
    }
    const auto sw = attended_switches.find(id);
    p.attended_idsw = sw == attended_switches.end() ? 0 : sw->second.count;
    for (const CentringPerPerson& cp : s->centring.per_person) {
      if (cp.gt_id == id) p.centred_fraction = cp.centred_fraction;
    }
    p.in_view_s = acc.in_view_s;
    p.engaged_s = acc.engaged_s;
    p.engagement_recall =
        intent_frames > 0 ? static_cast<double>(acc.engaged_with_intent) / intent_frames : 0.0;
    s->persons.push_back(p);
  }
}

AttentionStream::AttentionStream(const CentringParams& centring, std::vector<int> person_ids,
                                 const std::string& spill_stem)
    : state_(std::make_unique<State>()) {
  if (!spill_stem.empty()) {
    state_->pan_lag = ValueSpill(spill_stem + "-pan-lag.spill", "the following's pan lags");
    state_->tilt_lag = ValueSpill(spill_stem + "-tilt-lag.spill", "the following's tilt lags");
  }
  state_->centring_params = centring;
  state_->person_ids = std::move(person_ids);
}
AttentionStream::~AttentionStream() = default;
AttentionStream::AttentionStream(AttentionStream&&) noexcept = default;
AttentionStream& AttentionStream::operator=(AttentionStream&&) noexcept = default;

void AttentionStream::Add(AttentionFrame frame) {
  State& st = *state_;
  const std::size_t i = st.added++;
  if (!st.frame_error.empty()) return;  // Result throws it
  try {
    internal::ValidateAttentionFrame(frame, st.pending ? &*st.pending : nullptr, i);
  } catch (const std::invalid_argument& e) {
    st.frame_error = e.what();
    return;
  }
  if (st.face_error.empty()) {
    try {
      internal::ValidateFaceCentres(frame, i);
    } catch (const std::invalid_argument& e) {
      st.face_error = e.what();
    }
  }
  if (i == 0) st.first_time_s = frame.time_s;
  if (st.pending) {
    st.last_dur = frame.time_s - st.pending->time_s;
    st.Reduce(*st.pending, static_cast<int>(i) - 1, st.last_dur);
  }
  st.pending = std::move(frame);
}

void AttentionStream::Result(RunScores* scores) {
  State& st = *state_;
  // The checks in ScoreAttention's order: the frames, the centring params, the face centres.
  if (!st.frame_error.empty()) throw std::invalid_argument(st.frame_error);
  st.centring_params.Validate();
  if (!st.face_error.empty()) throw std::invalid_argument(st.face_error);
  if (st.pending) {
    // The last frame lasts as long as the one before it (0 if alone).
    st.Reduce(*st.pending, static_cast<int>(st.added) - 1, st.added >= 2 ? st.last_dur : 0.0);
    st.pending.reset();
  }
  st.Finish(scores);
}

std::size_t AttentionStream::frames() const { return state_->added; }

std::size_t AttentionStream::retained() const {
  const State& st = *state_;
  return st.interest_person.size() + st.open.size() + st.closed.size() + st.first_track.size() +
         st.attended_switches.size() + st.attended_order.size() + st.centring_person.size() +
         st.person.size() + st.pan_lag.retained() + st.tilt_lag.retained();
}

namespace internal {

RunScores StreamAttention(const std::vector<AttentionFrame>& frames,
                          const CentringParams& centring) {
  RunScores scores;
  ScoreAttention(frames, centring, {}, &scores);
  return scores;
}

}  // namespace internal

}  // namespace heed::scoring
