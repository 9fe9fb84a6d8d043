#pragma once

#include <algorithm>
#include <limits>

// Arithmetic shared by the metrics' sources, in TrackEval's terms.
namespace heed::scoring::internal {

/// Ties and empty areas: TrackEval's np.finfo(float).eps.
inline constexpr double kEps = std::numeric_limits<double>::epsilon();

/// num / max(1, den): TrackEval's ratio of counts that may be zero.
inline double Ratio(double num, double den) { return num / std::max(1.0, den); }

}  // namespace heed::scoring::internal
