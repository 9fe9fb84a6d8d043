#include "heed/scoring/attention.h"

#include <algorithm>

#include "attention_frames.h"

namespace heed::scoring {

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
  return internal::StreamAttention(frames, {}).attention;
}

FollowingMetrics ComputeFollowingMetrics(const std::vector<AttentionFrame>& frames) {
  return internal::StreamAttention(frames, {}).following;
}

EngagementMetrics ComputeEngagementMetrics(const std::vector<AttentionFrame>& frames) {
  return internal::StreamAttention(frames, {}).engagement;
}

}  // namespace heed::scoring
