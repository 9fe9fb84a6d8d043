#pragma once
// Internal: checks on AttentionFrame sequences and frame durations, shared by the interest and
// centring metrics.

#include <algorithm>
#include <optional>
#include <vector>

#include "heed/scoring/interest.h"
#include "heed/scoring/run_metrics.h"

namespace heed::scoring::internal {

/// Throws std::invalid_argument as documented at ComputeInterestMetrics.
void ValidateAttentionFrames(const std::vector<AttentionFrame>& frames);
/// The same checks on frame `index` (from 0), `previous` the frame before it or null.
void ValidateAttentionFrame(const AttentionFrame& frame, const AttentionFrame* previous,
                            std::size_t index);
/// The face-centre checks documented at ComputeCentringMetrics, on frame `index`.
void ValidateFaceCentres(const AttentionFrame& frame, std::size_t index);

/// Frame i lasts time[i + 1] - time[i]; the last frame as long as the one before it (0 if alone).
std::vector<double> FrameDurations(const std::vector<AttentionFrame>& frames);

bool Contains(const std::vector<int>& ids, int id);

/// Every attention-frame section of a run scored through AttentionStream (run_metrics.h), for
/// the batch functions of one section each. No persons.
RunScores StreamAttention(const std::vector<AttentionFrame>& frames,
                          const CentringParams& centring);

/// The median (the mean of the two middle values for an even count); empty for none.
inline std::optional<double> MedianOf(std::vector<double> v) {
  if (v.empty()) return std::nullopt;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

inline std::optional<double> MaxOf(const std::vector<double>& v) {
  if (v.empty()) return std::nullopt;
  return *std::max_element(v.begin(), v.end());
}

}  // namespace heed::scoring::internal
