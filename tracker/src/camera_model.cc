#include "heed/tracker/camera_model.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace heed {

namespace {
[[noreturn]] void Fail(const char* field, double value, const char* expected) {
  std::ostringstream os;
  os << "CameraModel." << field << " = " << value << ": expected " << expected;
  throw std::invalid_argument(os.str());
}
}  // namespace

void CameraModel::Validate() const {
  if (width_px < 16 || width_px > 8192) Fail("width_px", width_px, "16..8192");
  if (height_px < 16 || height_px > 8192) Fail("height_px", height_px, "16..8192");
  if (!(fx_px > 0) || !std::isfinite(fx_px)) Fail("fx_px", fx_px, "a positive focal length");
  if (!(fy_px > 0) || !std::isfinite(fy_px)) Fail("fy_px", fy_px, "a positive focal length");
  if (!(cx_px >= 0 && cx_px <= width_px)) Fail("cx_px", cx_px, "inside the image width");
  if (!(cy_px >= 0 && cy_px <= height_px)) Fail("cy_px", cy_px, "inside the image height");
  if (!(baseline_mm > 0) || !std::isfinite(baseline_mm))
    Fail("baseline_mm", baseline_mm, "a positive baseline");
  if (!rectified) Fail("rectified", 0, "rectified images (true)");
}

}  // namespace heed
