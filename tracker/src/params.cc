// TrackerParams::Validate, RigGeometry::Validate and ToString(TrackReason).
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <variant>

#include "heed/tracker/geometry.h"
#include "heed/tracker/output.h"
#include "heed/tracker/params.h"
#include "heed/tracker/params_fields.h"

namespace heed {

namespace {

template <typename T>
[[noreturn]] void Fail(const char* type, const char* field, const T& value, const char* expected) {
  std::ostringstream os;
  os << type << "." << field << " = " << value << ": expected " << expected;
  throw std::invalid_argument(os.str());
}

struct Checker {
  const char* type;
  void Positive(const char* field, double v) const {
    if (!(v > 0) || !std::isfinite(v)) Fail(type, field, v, (std::string(field) + " > 0").c_str());
  }
  void NonNegative(const char* field, double v) const {
    if (!(v >= 0) || !std::isfinite(v))
      Fail(type, field, v, (std::string(field) + " >= 0").c_str());
  }
  void Rate(const char* field, double v) const {
    if (!(v > 0 && v <= 1)) Fail(type, field, v, ("0 < " + std::string(field) + " <= 1").c_str());
  }
  void Range(const char* field, double v, double lo, double hi) const {
    if (!(v >= lo && v <= hi)) {
      std::ostringstream e;
      e << lo << " <= " << field << " <= " << hi;
      Fail(type, field, v, e.str().c_str());
    }
  }
};

}  // namespace

void TrackerParams::Validate() const {
  const Checker c{"TrackerParams"};
  // The ranges of the field list (params_fields.cc), then the checks that involve other fields.
  for (const TrackerParamField& f : TrackerParamFields()) {
    double v = 0.0;
    if (auto m = std::get_if<double TrackerParams::*>(&f.member))
      v = this->**m;
    else if (auto mi = std::get_if<int TrackerParams::*>(&f.member))
      v = this->**mi;
    else
      continue;
    switch (f.check) {
      case FieldCheck::kNone:
        break;
      case FieldCheck::kPositive:
        c.Positive(f.name, v);
        break;
      case FieldCheck::kNonNegative:
        c.NonNegative(f.name, v);
        break;
      case FieldCheck::kRate:
        c.Rate(f.name, v);
        break;
      case FieldCheck::kRange:
        c.Range(f.name, v, f.lo, f.hi);
        break;
    }
  }
  c.Range("skin_sat_high", skin_sat_high, skin_sat_low, 256);
  c.Range("skin_val_high", skin_val_high, skin_val_low, 256);
  if (stereo_window_px < 5 || stereo_window_px > 255 || stereo_window_px % 2 == 0)
    Fail("TrackerParams", "stereo_window_px", stereo_window_px, "an odd size in 5..255");
  if (horopter_margin_px < 0 || 2 * horopter_margin_px >= stereo_disparities)
    Fail("TrackerParams", "horopter_margin_px", horopter_margin_px,
         "0 <= horopter_margin_px < stereo_disparities / 2");
  if (coarse_stereo_window_px < 5 || coarse_stereo_window_px > 255 ||
      coarse_stereo_window_px % 2 == 0)
    Fail("TrackerParams", "coarse_stereo_window_px", coarse_stereo_window_px,
         "an odd size in 5..255");
  if (face_cascade_path.empty())
    Fail("TrackerParams", "face_cascade_path", "\"\"", "the path of a Haar cascade XML file");
  if (!(face_max_relative_size >= face_min_relative_size) || !std::isfinite(face_max_relative_size))
    Fail("TrackerParams", "face_max_relative_size", face_max_relative_size,
         "face_max_relative_size >= face_min_relative_size");
  if (!(explore_max_depth_mm >= explore_min_depth_mm) || !std::isfinite(explore_max_depth_mm))
    Fail("TrackerParams", "explore_max_depth_mm", explore_max_depth_mm,
         "explore_max_depth_mm >= explore_min_depth_mm");
  if (!(max_head_height_mm > min_head_height_mm) || !std::isfinite(max_head_height_mm))
    Fail("TrackerParams", "max_head_height_mm", max_head_height_mm,
         "max_head_height_mm > min_head_height_mm");
}

void RigGeometry::Validate() const {
  const Checker c{"RigGeometry"};
  c.Range("base_height_mm", base_height_mm, 0, 1e5);
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(p_NoL_N_mm[i]) || std::abs(p_NoL_N_mm[i]) > 1e4) {
      std::ostringstream f;
      f << "p_NoL_N_mm[" << i << "]";
      Fail("RigGeometry", f.str().c_str(), p_NoL_N_mm[i], "a finite offset within 10 m");
    }
  }
}

const char* ToString(TrackReason reason) {
  switch (reason) {
    case TrackReason::kNone:
      return "none";
    case TrackReason::kInterested:
      return "interested";
    case TrackReason::kFallback:
      return "fallback";
    case TrackReason::kGroup:
      return "group";
  }
  return "unknown";
}

}  // namespace heed
