#include "heed/scoring/interest.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <string>

#include "attention_frames.h"
#include "heed/scoring/policy.h"

namespace heed::scoring {
namespace internal {

void ValidateAttentionFrame(const AttentionFrame& f, const AttentionFrame* previous,
                            std::size_t i) {
  const std::string where = "attention frame " + std::to_string(i);
  if (!std::isfinite(f.time_s)) throw std::invalid_argument(where + ": time_s is not finite");
  if (previous != nullptr && !(f.time_s > previous->time_s)) {
    throw std::invalid_argument(where + ": time_s = " + std::to_string(f.time_s) +
                                " is not after the previous frame's " +
                                std::to_string(previous->time_s));
  }
  std::set<int> seen;
  for (int id : f.intent_gt_ids) {
    if (!seen.insert(id).second) {
      throw std::invalid_argument(where + ": intent_gt_ids lists " + std::to_string(id) + " twice");
    }
  }
  if (f.attended_gt_id.has_value() && !f.attending) {
    throw std::invalid_argument(where + ": attended_gt_id is set but attending is false");
  }
}

void ValidateAttentionFrames(const std::vector<AttentionFrame>& frames) {
  for (size_t i = 0; i < frames.size(); ++i) {
    ValidateAttentionFrame(frames[i], i > 0 ? &frames[i - 1] : nullptr, i);
  }
}

std::vector<double> FrameDurations(const std::vector<AttentionFrame>& frames) {
  std::vector<double> d(frames.size(), 0.0);
  for (size_t i = 0; i + 1 < frames.size(); ++i) d[i] = frames[i + 1].time_s - frames[i].time_s;
  if (frames.size() >= 2) d.back() = d[d.size() - 2];
  return d;
}

bool Contains(const std::vector<int>& ids, int id) {
  return std::find(ids.begin(), ids.end(), id) != ids.end();
}

}  // namespace internal

std::optional<int> GtIdOfTracker(const FrameMatches& matches, int tracker_id) {
  for (const Match& m : matches) {
    if (m.tracker_id == tracker_id) return m.gt_id;
  }
  return std::nullopt;
}

InterestMetrics ComputeInterestMetrics(const std::vector<AttentionFrame>& frames) {
  using internal::Contains;
  internal::ValidateAttentionFrames(frames);
  const std::vector<double> dur = internal::FrameDurations(frames);
  InterestMetrics r;
  r.frames = static_cast<int>(frames.size());
  std::map<int, InterestPerPerson> person;
  auto per = [&](int id) -> InterestPerPerson& {
    InterestPerPerson& p = person[id];
    p.gt_id = id;
    return p;
  };

  std::optional<int> last_attended;
  for (size_t i = 0; i < frames.size(); ++i) {
    const AttentionFrame& f = frames[i];
    const bool on_intending =
        f.attended_gt_id.has_value() && Contains(f.intent_gt_ids, *f.attended_gt_id);
    // Frame classes, as defined in the header.
    if (on_intending) {
      ++r.tp;
    } else {
      if (f.attending) ++r.fp;
      if (!f.intent_gt_ids.empty()) ++r.fn;
      if (!f.attending && f.intent_gt_ids.empty()) ++r.tn;
    }
    for (int id : f.intent_gt_ids) {
      ++per(id).intent_frames;
      per(id).intent_s += dur[i];
    }
    if (f.attending && !f.attended_gt_id.has_value()) r.attention_unmatched_s += dur[i];
    if (f.attended_gt_id.has_value()) {
      InterestPerPerson& p = per(*f.attended_gt_id);
      ++p.attended_frames;
      p.attended_s += dur[i];
      if (on_intending) {
        ++p.attended_with_intent_frames;
      } else {
        p.attended_without_intent_s += dur[i];
        r.attention_without_intent_s += dur[i];
      }
      if (last_attended.has_value() && *last_attended != *f.attended_gt_id) {
        ++r.attention_switches;
      }
      last_attended = f.attended_gt_id;
    }
  }
  r.precision = r.tp / std::max(1.0, static_cast<double>(r.tp + r.fp));
  r.recall = r.tp / std::max(1.0, static_cast<double>(r.tp + r.fn));
  r.f1 = 2.0 * r.tp / std::max(1.0, static_cast<double>(2 * r.tp + r.fp + r.fn));

  // Intent intervals: maximal runs of frames listing the person, and their onset latency.
  std::map<int, int> open;  // gt id -> first frame of its running interval
  auto close = [&](int id, int first, int last) {
    IntentInterval iv;
    iv.gt_id = id;
    iv.first_frame = first;
    iv.last_frame = last;
    iv.start_s = frames[first].time_s;
    iv.end_s = frames[last].time_s + dur[last];
    for (int k = first; k <= last; ++k) {
      if (frames[k].attended_gt_id == id) {
        iv.latency_s = frames[k].time_s - iv.start_s;
        break;
      }
    }
    r.intervals.push_back(iv);
  };
  for (size_t i = 0; i < frames.size(); ++i) {
    for (auto it = open.begin(); it != open.end();) {
      if (!Contains(frames[i].intent_gt_ids, it->first)) {
        close(it->first, it->second, static_cast<int>(i) - 1);
        it = open.erase(it);
      } else {
        ++it;
      }
    }
    for (int id : frames[i].intent_gt_ids) open.emplace(id, static_cast<int>(i));
  }
  for (const auto& [id, first] : open) close(id, first, static_cast<int>(frames.size()) - 1);
  std::sort(
      r.intervals.begin(), r.intervals.end(), [](const IntentInterval& a, const IntentInterval& b) {
        return a.first_frame != b.first_frame ? a.first_frame < b.first_frame : a.gt_id < b.gt_id;
      });

  std::vector<double> latencies;
  std::map<int, std::vector<double>> person_latencies;
  for (const IntentInterval& iv : r.intervals) {
    InterestPerPerson& p = per(iv.gt_id);
    ++p.intervals;
    if (iv.latency_s.has_value()) {
      ++p.intervals_attended;
      latencies.push_back(*iv.latency_s);
      person_latencies[iv.gt_id].push_back(*iv.latency_s);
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
  for (auto& [id, p] : person) {
    const auto it = person_latencies.find(id);
    if (it != person_latencies.end()) {
      double sum = 0.0;
      for (double l : it->second) sum += l;
      p.mean_latency_s = sum / it->second.size();
    }
    r.per_person.push_back(p);
  }
  return r;
}

}  // namespace heed::scoring
