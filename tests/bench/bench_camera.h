#pragma once
// Camera models the benchmarks share.
#include "heed/tracker/camera_model.h"

namespace heed::bench {

/// The camera model of an image upscaled by 2, the same field of view (pixel centres:
/// u' = 2u + 0.5; the inverse of the tracker's half-resolution model).
inline CameraModel DoubleResolution(const CameraModel& c) {
  CameraModel d = c;
  d.width_px = c.width_px * 2;
  d.height_px = c.height_px * 2;
  d.fx_px = c.fx_px * 2;
  d.fy_px = c.fy_px * 2;
  d.cx_px = c.cx_px * 2 + 0.5;
  d.cy_px = c.cy_px * 2 + 0.5;
  return d;
}

}  // namespace heed::bench
