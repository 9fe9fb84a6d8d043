#include "heed/scoring/attention.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>

#include "attention_frames.h"

namespace heed::scoring {
namespace {

using internal::Contains;
using IsOn = std::function<bool(const AttentionFrame&, int gt_id)>;

constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;

using internal::MaxOf;
using internal::MedianOf;

// What `on` (attended, engaged) does in and after one intent interval.
struct OnOff {
  std::optional<double> latency_s, off_latency_s;
  int gaps = 0;
  double gap_longest_s = 0.0, gap_total_s = 0.0, on_s = 0.0;
};

OnOff Analyse(const std::vector<AttentionFrame>& frames, const std::vector<double>& dur,
              const IntentInterval& iv, const IsOn& on) {
  OnOff r;
  const int id = iv.gt_id;
  double gap = 0.0;
  for (int k = iv.first_frame; k <= iv.last_frame; ++k) {
    const bool is_on = on(frames[k], id);
    if (is_on) r.on_s += dur[k];
    if (!r.latency_s) {
      if (is_on) r.latency_s = frames[k].time_s - iv.start_s;
      continue;
    }
    // After the first "on" frame: runs of "off" frames are gaps.
    if (!is_on) gap += dur[k];
    if ((is_on || k == iv.last_frame) && gap > 0.0) {
      ++r.gaps;
      r.gap_total_s += gap;
      r.gap_longest_s = std::max(r.gap_longest_s, gap);
      gap = 0.0;
    }
  }
  // Switching off: from the interval's end to the first frame after it that is off.
  const int n = static_cast<int>(frames.size());
  if (iv.last_frame + 1 >= n) return r;
  if (!on(frames[iv.last_frame], id)) {
    r.off_latency_s = 0.0;
    return r;
  }
  for (int j = iv.last_frame + 1; j < n; ++j) {
    if (Contains(frames[j].intent_gt_ids, id)) break;  // the next interval began first
    if (!on(frames[j], id)) {
      r.off_latency_s = frames[j].time_s - iv.end_s;
      break;
    }
  }
  return r;
}

bool Attended(const AttentionFrame& f, int id) { return f.attended_gt_id == id; }
bool Engaged(const AttentionFrame& f, int id) { return Contains(f.engaged_gt_ids, id); }

std::vector<FirstTrack> FirstTracks(const std::vector<AttentionFrame>& frames) {
  std::map<int, FirstTrack> by_id;
  for (const AttentionFrame& f : frames) {
    for (int id : f.visible_gt_ids) {
      if (!by_id.count(id)) by_id[id] = {id, f.time_s, std::nullopt, std::nullopt};
    }
    for (int id : f.tracked_gt_ids) {
      if (!by_id.count(id)) by_id[id] = {id, f.time_s, std::nullopt, std::nullopt};
      FirstTrack& t = by_id[id];
      if (!t.first_tracked_s) {
        t.first_tracked_s = f.time_s;
        t.time_to_first_track_s = f.time_s - t.entered_view_s;
      }
    }
  }
  std::vector<FirstTrack> out;
  for (const auto& [id, t] : by_id) out.push_back(t);
  return out;
}

}  // namespace

int AttendedIdentitySwitches(const std::vector<AttentionFrame>& frames, int gt_id) {
  int switches = 0;
  std::optional<int> last;
  for (const AttentionFrame& f : frames) {
    if (f.attended_gt_id != gt_id || !f.attended_tracker_id) continue;
    if (last && *last != *f.attended_tracker_id) ++switches;
    last = f.attended_tracker_id;
  }
  return switches;
}

AttentionMetrics ComputeAttentionMetrics(const std::vector<AttentionFrame>& frames) {
  const InterestMetrics interest = ComputeInterestMetrics(frames);  // validates the frames
  const std::vector<double> dur = internal::FrameDurations(frames);
  AttentionMetrics r;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (frames[i].attending) r.attending_s += dur[i];
  }

  // First track of each person.
  r.first_track = FirstTracks(frames);
  std::vector<double> first;
  for (const FirstTrack& t : r.first_track) {
    if (t.time_to_first_track_s) {
      first.push_back(*t.time_to_first_track_s);
    } else {
      ++r.persons_never_tracked;
    }
  }
  r.time_to_first_track_max_s = MaxOf(first);

  // Per interval: onset, gaps, switch-off; for attention and for engagement.
  std::vector<double> off;
  for (const IntentInterval& iv : interest.intervals) {
    const OnOff a = Analyse(frames, dur, iv, Attended);
    const OnOff e = Analyse(frames, dur, iv, Engaged);
    IntervalAttention x;
    x.gt_id = iv.gt_id;
    x.start_s = iv.start_s;
    x.end_s = iv.end_s;
    x.latency_s = a.latency_s;
    x.off_latency_s = a.off_latency_s;
    x.gaps = a.gaps;
    x.gap_longest_s = a.gap_longest_s;
    x.gap_total_s = a.gap_total_s;
    const double length_s = iv.end_s - iv.start_s;
    x.attended_fraction = length_s > 0.0 ? a.on_s / length_s : 0.0;
    x.engaged_latency_s = e.latency_s;
    x.disengaged_latency_s = e.off_latency_s;
    if (x.off_latency_s) off.push_back(*x.off_latency_s);
    r.gaps += x.gaps;
    r.gap_total_s += x.gap_total_s;
    r.gap_longest_s = std::max(r.gap_longest_s, x.gap_longest_s);
    r.intervals.push_back(x);
  }
  r.off_latency_max_s = MaxOf(off);
  r.off_latency_median_s = MedianOf(off);

  // Identity switches on the attended person, summed over persons.
  std::vector<int> attended_ids;
  for (const AttentionFrame& f : frames) {
    if (f.attended_gt_id && !Contains(attended_ids, *f.attended_gt_id)) {
      attended_ids.push_back(*f.attended_gt_id);
    }
  }
  for (int id : attended_ids) r.attended_idsw += AttendedIdentitySwitches(frames, id);
  return r;
}

FollowingMetrics ComputeFollowingMetrics(const std::vector<AttentionFrame>& frames) {
  internal::ValidateAttentionFrames(frames);
  FollowingMetrics r;
  std::vector<double> pan_lag, tilt_lag;
  double pan_over = 0.0, tilt_over = 0.0;
  // The frame before, if it followed someone.
  struct Previous {
    bool following = false;
    int gt_id = 0;
    double pan_rad = 0.0, tilt_rad = 0.0;
  } previous;
  for (const AttentionFrame& f : frames) {
    const Bearing* b = nullptr;
    if (f.followed_gt_id && f.pan_rad && f.tilt_rad) {
      for (const Bearing& x : f.bearings) {
        if (x.gt_id == *f.followed_gt_id) b = &x;
      }
    }
    if (b == nullptr) {
      previous.following = false;
      continue;
    }
    ++r.frames;
    const double pan_err = *f.pan_rad - b->pan_rad;  // > 0: right of the bearing
    const double tilt_err = *f.tilt_rad - b->tilt_rad;
    pan_lag.push_back(std::abs(pan_err) * kDegPerRad);
    tilt_lag.push_back(std::abs(tilt_err) * kDegPerRad);
    if (previous.following && previous.gt_id == b->gt_id) {
      const double pan_v = *f.pan_rad - previous.pan_rad;
      const double tilt_v = *f.tilt_rad - previous.tilt_rad;
      if (pan_v != 0.0) pan_over = std::max(pan_over, pan_err * (pan_v > 0 ? 1 : -1) * kDegPerRad);
      if (tilt_v != 0.0) {
        tilt_over = std::max(tilt_over, tilt_err * (tilt_v > 0 ? 1 : -1) * kDegPerRad);
      }
    }
    previous = {true, b->gt_id, *f.pan_rad, *f.tilt_rad};
  }
  if (r.frames > 0) {
    r.pan_lag_peak_deg = MaxOf(pan_lag);
    r.pan_lag_median_deg = MedianOf(pan_lag);
    r.tilt_lag_peak_deg = MaxOf(tilt_lag);
    r.tilt_lag_median_deg = MedianOf(tilt_lag);
    r.pan_overshoot_deg = pan_over;
    r.tilt_overshoot_deg = tilt_over;
  }
  return r;
}

EngagementMetrics ComputeEngagementMetrics(const std::vector<AttentionFrame>& frames) {
  const InterestMetrics interest = ComputeInterestMetrics(frames);  // validates the frames
  const std::vector<double> dur = internal::FrameDurations(frames);
  EngagementMetrics r;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const AttentionFrame& f = frames[i];
    for (int id : f.intent_gt_ids) {
      if (Contains(f.engaged_gt_ids, id)) {
        ++r.tp;
      } else {
        ++r.fn;
      }
    }
    for (int id : f.engaged_gt_ids) {
      if (Contains(f.intent_gt_ids, id)) continue;
      ++r.fp;
      r.engaged_without_intent_s += dur[i];
    }
    r.fp += f.engaged_unmatched;
  }
  r.precision = r.tp / std::max(1.0, static_cast<double>(r.tp + r.fp));
  r.recall = r.tp / std::max(1.0, static_cast<double>(r.tp + r.fn));
  r.f1 = 2.0 * r.tp / std::max(1.0, static_cast<double>(2 * r.tp + r.fp + r.fn));
  std::vector<double> latencies;
  for (const IntentInterval& iv : interest.intervals) {
    const OnOff e = Analyse(frames, dur, iv, Engaged);
    if (e.latency_s) {
      latencies.push_back(*e.latency_s);
    } else {
      ++r.intervals_never_engaged;
    }
  }
  r.intervals_engaged = static_cast<int>(latencies.size());
  r.median_latency_s = MedianOf(latencies);
  r.max_latency_s = MaxOf(latencies);
  return r;
}

}  // namespace heed::scoring
