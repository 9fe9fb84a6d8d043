#pragma once
// One call per variant: 2D head boxes (IoU) and 3D head centres (distance), each giving CLEAR,
// identity and HOTA metrics plus the per-frame CLEAR matches.

#include <string>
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

/// One variant's CLEAR, identity and HOTA metrics reduced as the frames arrive: the same
/// figures as EvaluateBoxTracking / EvaluateCentreTracking over the frames added, with memory
/// bounded by the ids (HOTA's second pass reads its spill file, hota.h).
class TrackingStream {
 public:
  /// Head boxes, IoU. `hota_spill_path` as HotaStream's (empty: in memory).
  TrackingStream(const BoxTrackingParams& params, std::string hota_spill_path);
  /// Head centres, distance.
  TrackingStream(const CentreTrackingParams& params, std::string hota_spill_path);
  /// The next frame; returns its CLEAR matches. Throws std::invalid_argument as the batch
  /// functions do for that frame (then nothing more may be added).
  FrameMatches Add(const std::vector<HeadObservation>& gt,
                   const std::vector<HeadObservation>& tracker);
  /// Once, after the last frame.
  TrackingMetrics Result();
  std::size_t frames() const { return clear_.frames(); }
  /// Elements held in memory (for tests: bounded by the ids, not the frames).
  std::size_t retained() const {
    return clear_.retained() + identity_.retained() + hota_.retained();
  }

 private:
  bool centre_ = false;
  double distance_threshold_mm_ = 0.0;
  ClearStream clear_;
  IdentityStream identity_;
  HotaStream hota_;
};

}  // namespace heed::scoring
