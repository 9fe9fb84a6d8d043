// faceRect / searchRect (seed 2.2.2).
#include "heed/tracker/head_state.h"

#include <algorithm>
#include <cmath>

namespace heed {

cv::Rect RectFromCorners(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const double limit = 1e6;  // keeps far-off projections representable as int
  auto r = [limit](double v) {
    return static_cast<int>(std::lround(std::clamp(v, -limit, limit)));
  };
  const int x0 = r(a.x()), y0 = r(a.y()), x1 = r(b.x()), y1 = r(b.y());
  if (x1 <= x0 || y1 <= y0) return cv::Rect(x0, y0, 0, 0);
  return cv::Rect(x0, y0, x1 - x0, y1 - y0);
}

std::optional<cv::Rect> SearchRect(const CameraModel& camera, const Eigen::Vector3d& p_mm,
                                   double width_mm, double height_mm, double border_mm) {
  if (!(p_mm.z() > 1.0) || !p_mm.allFinite()) return std::nullopt;
  const Eigen::Vector3d half(width_mm / 2 + border_mm, height_mm / 2 + border_mm, 0.0);
  return RectFromCorners(camera.Project(p_mm - half), camera.Project(p_mm + half));
}

std::optional<cv::Rect> FaceRect(const CameraModel& camera, const Eigen::Vector3d& p_mm,
                                 double width_mm, double height_mm) {
  return SearchRect(camera, p_mm, width_mm, height_mm, 0.0);
}

bool InsideImage(const cv::Rect& r, int width, int height) {
  return r.width > 0 && r.height > 0 && r.x >= 0 && r.y >= 0 && r.x + r.width <= width &&
         r.y + r.height <= height;
}

}  // namespace heed
