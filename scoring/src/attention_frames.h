#pragma once
// Internal: checks on AttentionFrame sequences and frame durations, shared by the interest and
// centring metrics.

#include <vector>

#include "heed/scoring/interest.h"

namespace heed::scoring::internal {

/// Throws std::invalid_argument as documented at ComputeInterestMetrics.
void ValidateAttentionFrames(const std::vector<AttentionFrame>& frames);

/// Frame i lasts time[i + 1] - time[i]; the last frame as long as the one before it (0 if alone).
std::vector<double> FrameDurations(const std::vector<AttentionFrame>& frames);

bool Contains(const std::vector<int>& ids, int id);

}  // namespace heed::scoring::internal
