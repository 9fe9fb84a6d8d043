#pragma once
// One call per variant: 2D head boxes (IoU) and 3D head centres (distance), each giving CLEAR,
// identity and HOTA metrics plus the per-frame CLEAR matches.

#include <vector>

#include "heed/scoring/clear.h"
#include "heed/scoring/hota.h"
#include "heed/scoring/identity.h"
#include "heed/scoring/sequence.h"

namespace heed::scoring {

struct TrackingMetrics {
  ClearResult clear;
  IdentityResult identity;
  HotaResult hota;
};

struct BoxTrackingParams {
  double iou_threshold = 0.5;  ///< CLEAR and identity match threshold (TrackEval: 0.5), (0, 1]
  void Validate() const;
};

struct CentreTrackingParams {
  /// Head centres match if closer than this; similarity = max(0, 1 - d / threshold). > 0.
  double distance_threshold_mm = 300.0;
  void Validate() const;
};

/// 2D metrics on head boxes. `matches` (optional) receives the CLEAR matches of each frame.
/// Throws std::invalid_argument on bad params or input (see BoxIouSimilarity).
TrackingMetrics EvaluateBoxTracking(const HeadSequence& gt, const HeadSequence& tracker,
                                    const BoxTrackingParams& params = {},
                                    std::vector<FrameMatches>* matches = nullptr);

/// 3D metrics on head centres (p_WoH_W_mm). HOTA's alphas then threshold 1 - d / threshold.
TrackingMetrics EvaluateCentreTracking(const HeadSequence& gt, const HeadSequence& tracker,
                                       const CentreTrackingParams& params = {},
                                       std::vector<FrameMatches>* matches = nullptr);

}  // namespace heed::scoring
