#include "heed/scoring/centring.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string>

#include "attention_frames.h"

namespace heed::scoring {
namespace {

void Require(bool ok, const std::string& field, double value, const char* expected) {
  if (!ok) {
    throw std::invalid_argument("CentringParams." + field + " = " + std::to_string(value) +
                                ", expected " + expected);
  }
}

}  // namespace

namespace internal {

void ValidateFaceCentres(const AttentionFrame& frame, std::size_t i) {
  std::set<int> seen;
  for (const FaceCentre& c : frame.face_centres_px) {
    const std::string where =
        "attention frame " + std::to_string(i) + ": face centre of " + std::to_string(c.gt_id);
    if (!std::isfinite(c.u_px) || !std::isfinite(c.v_px)) {
      throw std::invalid_argument(where + " is not finite");
    }
    if (!seen.insert(c.gt_id).second) throw std::invalid_argument(where + " is listed twice");
  }
}

}  // namespace internal

void CentringParams::Validate() const {
  Require(image_width_px > 0.0 && std::isfinite(image_width_px), "image_width_px", image_width_px,
          "a finite value > 0");
  Require(image_height_px > 0.0 && std::isfinite(image_height_px), "image_height_px",
          image_height_px, "a finite value > 0");
  Require(cx_px >= 0.0 && cx_px <= image_width_px, "cx_px", cx_px,
          "a value in [0, image_width_px]");
  Require(cy_px >= 0.0 && cy_px <= image_height_px, "cy_px", cy_px,
          "a value in [0, image_height_px]");
  Require(band_fraction > 0.0 && band_fraction <= 1.0, "band_fraction", band_fraction,
          "a value in (0, 1]");
  Require(group_margin_fraction >= 0.0 && group_margin_fraction < 0.5, "group_margin_fraction",
          group_margin_fraction, "a value in [0, 0.5)");
}

CentringMetrics ComputeCentringMetrics(const std::vector<AttentionFrame>& frames,
                                       const CentringParams& params) {
  return internal::StreamAttention(frames, params).centring;
}

}  // namespace heed::scoring
