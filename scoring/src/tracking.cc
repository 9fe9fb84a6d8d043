#include "heed/scoring/tracking.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace heed::scoring {

void BoxTrackingParams::Validate() const {
  if (!(iou_threshold > 0.0 && iou_threshold <= 1.0)) {
    throw std::invalid_argument("BoxTrackingParams.iou_threshold = " +
                                std::to_string(iou_threshold) + ", expected a value in (0, 1]");
  }
}

void CentreTrackingParams::Validate() const {
  if (!(distance_threshold_mm > 0.0) || !std::isfinite(distance_threshold_mm)) {
    throw std::invalid_argument(
        "CentreTrackingParams.distance_threshold_mm = " + std::to_string(distance_threshold_mm) +
        ", expected a finite value > 0");
  }
}

TrackingMetrics EvaluateBoxTracking(const HeadSequence& gt, const HeadSequence& tracker,
                                    const BoxTrackingParams& params,
                                    std::vector<FrameMatches>* matches) {
  params.Validate();
  const SimilaritySequence sim = BoxIouSimilarity(gt, tracker);
  TrackingMetrics m;
  m.clear = ComputeClear(sim, ClearParams{params.iou_threshold}, matches);
  m.identity = ComputeIdentity(sim, IdentityParams{params.iou_threshold});
  m.hota = ComputeHota(sim);
  return m;
}

TrackingMetrics EvaluateCentreTracking(const HeadSequence& gt, const HeadSequence& tracker,
                                       const CentreTrackingParams& params,
                                       std::vector<FrameMatches>* matches) {
  params.Validate();
  const SimilaritySequence sim =
      CentreDistanceSimilarity(gt, tracker, params.distance_threshold_mm);
  TrackingMetrics m;
  // Any positive similarity (d < threshold) may match.
  m.clear = ComputeClear(sim, ClearParams{0.0}, matches);
  m.identity = ComputeIdentity(sim, IdentityParams{0.0});
  m.hota = ComputeHota(sim);
  return m;
}

namespace {

BoxTrackingParams Validated(const BoxTrackingParams& p) {
  p.Validate();
  return p;
}

CentreTrackingParams Validated(const CentreTrackingParams& p) {
  p.Validate();
  return p;
}

}  // namespace

TrackingStream::TrackingStream(const BoxTrackingParams& params, std::string hota_spill_path)
    : clear_(ClearParams{Validated(params).iou_threshold}),
      identity_(IdentityParams{params.iou_threshold}),
      hota_(std::move(hota_spill_path)) {}

// Any positive similarity (d < threshold) may match.
TrackingStream::TrackingStream(const CentreTrackingParams& params, std::string hota_spill_path)
    : centre_(true),
      distance_threshold_mm_(Validated(params).distance_threshold_mm),
      clear_(ClearParams{0.0}),
      identity_(IdentityParams{0.0}),
      hota_(std::move(hota_spill_path)) {}

FrameMatches TrackingStream::Add(const std::vector<HeadObservation>& gt,
                                 const std::vector<HeadObservation>& tracker) {
  const std::size_t t = clear_.frames();
  const SimilarityFrame f =
      centre_ ? CentreDistanceSimilarityFrame(gt, tracker, distance_threshold_mm_, t)
              : BoxIouSimilarityFrame(gt, tracker, t);
  FrameMatches matches = clear_.Add(f);
  identity_.Add(f);
  hota_.Add(f);
  return matches;
}

TrackingMetrics TrackingStream::Result() {
  TrackingMetrics m;
  m.clear = clear_.Result();
  m.identity = identity_.Result();
  m.hota = hota_.Result();
  return m;
}

}  // namespace heed::scoring
