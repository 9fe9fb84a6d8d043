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
  return internal::StreamAttention(frames, {}).interest;
}

}  // namespace heed::scoring
