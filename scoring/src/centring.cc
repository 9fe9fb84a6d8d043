#include "heed/scoring/centring.h"

#include <algorithm>
#include <cmath>
#include <map>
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

const FaceCentre* FindFace(const AttentionFrame& f, int gt_id) {
  for (const FaceCentre& c : f.face_centres_px) {
    if (c.gt_id == gt_id) return &c;
  }
  return nullptr;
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
  params.Validate();
  internal::ValidateAttentionFrames(frames);
  for (size_t i = 0; i < frames.size(); ++i) internal::ValidateFaceCentres(frames[i], i);

  CentringMetrics r;
  std::map<int, CentringPerPerson> person;
  double sum_du = 0.0;
  double sum_dv = 0.0;
  int with_face = 0;
  const auto centred_in = [&params](const FaceCentre& face) {
    return std::abs(face.u_px - params.cx_px) <= params.band_fraction * params.image_width_px &&
           std::abs(face.v_px - params.cy_px) <= params.band_fraction * params.image_height_px;
  };
  const auto inside_margin = [&params](const FaceCentre& face) {
    const double mu = params.group_margin_fraction * params.image_width_px;
    const double mv = params.group_margin_fraction * params.image_height_px;
    return face.u_px >= mu && face.u_px <= params.image_width_px - mu && face.v_px >= mv &&
           face.v_px <= params.image_height_px - mv;
  };
  for (const AttentionFrame& f : frames) {
    if (!r.first_intent_s.has_value() && !f.intent_gt_ids.empty()) r.first_intent_s = f.time_s;
    if (f.framing_group) {
      ++r.group_frames;
      const bool framed =
          !f.tracked_gt_ids.empty() &&
          std::all_of(f.tracked_gt_ids.begin(), f.tracked_gt_ids.end(), [&](int id) {
            const FaceCentre* face = FindFace(f, id);
            return face != nullptr && inside_margin(*face);
          });
      if (framed) ++r.group_framed_frames;
    }
    if (f.followed_gt_id.has_value()) {
      ++r.followed_frames;
      const FaceCentre* face = FindFace(f, *f.followed_gt_id);
      if (face == nullptr) {
        ++r.followed_no_face_frames;
      } else if (centred_in(*face)) {
        ++r.followed_centred_frames;
      }
    }
    if (!f.attended_gt_id.has_value()) continue;
    const int id = *f.attended_gt_id;
    CentringPerPerson& p = person[id];
    p.gt_id = id;
    ++p.attended_frames;
    ++r.attended_frames;
    const FaceCentre* face = FindFace(f, id);
    if (face == nullptr) {
      ++r.no_face_frames;
      continue;
    }
    // Centre band: |u - cx| <= b W and |v - cy| <= b H.
    const double du = std::abs(face->u_px - params.cx_px);
    const double dv = std::abs(face->v_px - params.cy_px);
    sum_du += du / params.image_width_px;
    sum_dv += dv / params.image_height_px;
    ++with_face;
    if (!centred_in(*face)) continue;
    ++p.centred_frames;
    ++r.centred_frames;
    if (r.first_intent_s.has_value() && !r.acquired_s.has_value() &&
        internal::Contains(f.intent_gt_ids, id)) {
      r.acquired_s = f.time_s;
      r.time_to_acquire_s = f.time_s - *r.first_intent_s;
      r.acquired_gt_id = id;
    }
  }
  r.centred_fraction = r.centred_frames / std::max(1.0, static_cast<double>(r.attended_frames));
  r.followed_centred_fraction =
      r.followed_centred_frames / std::max(1.0, static_cast<double>(r.followed_frames));
  if (r.group_frames > 0) {
    r.group_framed_fraction = r.group_framed_frames / static_cast<double>(r.group_frames);
  }
  if (with_face > 0) {
    r.mean_abs_du_fraction = sum_du / with_face;
    r.mean_abs_dv_fraction = sum_dv / with_face;
  }
  for (auto& [id, p] : person) {
    p.centred_fraction = p.centred_frames / std::max(1.0, static_cast<double>(p.attended_frames));
    r.per_person.push_back(p);
  }
  return r;
}

}  // namespace heed::scoring
