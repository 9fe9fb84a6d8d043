// faceRect / searchRect (seed 2.2.2).
#include "heed/tracker/head_state.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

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

void RecentPositions::Add(double t_s, const Eigen::Vector3d& T_mm, double window_s) {
  samples.push_back({t_s, T_mm});
  // Keep the newest sample at or before t - window_s, so the samples span the whole window once
  // there is that much history, whatever the frame times.
  std::size_t drop = 0;
  while (drop + 1 < samples.size() && samples[drop + 1].t_s <= t_s - window_s + 1e-9) ++drop;
  samples.erase(samples.begin(), samples.begin() + static_cast<std::ptrdiff_t>(drop));
}

namespace {

double MedianOf(std::vector<double>* v) {
  std::sort(v->begin(), v->end());
  const std::size_t n = v->size();
  return n % 2 == 1 ? (*v)[n / 2] : 0.5 * ((*v)[n / 2 - 1] + (*v)[n / 2]);
}

// The component-wise median of samples [begin, end): time, x, y, z.
std::array<double, 4> MedianSample(const std::vector<RecentPositions::Sample>& s, std::size_t begin,
                                   std::size_t end) {
  std::array<double, 4> m{};
  std::vector<double> v;
  for (int c = 0; c < 4; ++c) {
    v.clear();
    for (std::size_t i = begin; i < end; ++i) v.push_back(c == 0 ? s[i].t_s : s[i].T_mm[c - 1]);
    m[c] = MedianOf(&v);
  }
  return m;
}

}  // namespace

std::optional<Eigen::Vector3d> RecentPositions::RobustVelocity(double end_t_s,
                                                               double span_s) const {
  // The samples in [end - span, end] (a little slack for irregular frame times).
  std::size_t first = 0, last = samples.size();
  while (first < samples.size() && samples[first].t_s < end_t_s - span_s - 1e-6) ++first;
  while (last > first && samples[last - 1].t_s > end_t_s + 1e-6) --last;
  const std::size_t n = last - first;
  if (n < 4 || samples[last - 1].t_s - samples[first].t_s < 0.9 * span_s) return std::nullopt;
  const std::array<double, 4> a = MedianSample(samples, first, first + n / 2);
  const std::array<double, 4> b = MedianSample(samples, last - n / 2, last);
  const double dt = b[0] - a[0];
  if (!(dt > 0)) return std::nullopt;
  return Eigen::Vector3d(b[1] - a[1], b[2] - a[2], b[3] - a[3]) / dt;
}

std::optional<Eigen::Vector3d> RecentPositions::VelocitySinceOldest(double end_t_s,
                                                                    double span_s) const {
  std::size_t first = 0;
  const std::size_t n = samples.size();
  while (first < n && samples[first].t_s < end_t_s - span_s - 1e-6) ++first;
  const std::size_t k = std::min<std::size_t>(3, first);  // the oldest, before the window
  if (k == 0 || n - first < 4) return std::nullopt;
  const std::array<double, 4> a = MedianSample(samples, 0, k);
  const std::array<double, 4> b = MedianSample(samples, first, n);
  const double dt = b[0] - a[0];
  if (!(dt > 0)) return std::nullopt;
  return Eigen::Vector3d(b[1] - a[1], b[2] - a[2], b[3] - a[3]) / dt;
}

std::optional<RecentPositions::Fit> RecentPositions::FitLine(double end_t_s, double span_s) const {
  std::size_t first = 0, last = samples.size();
  while (first < samples.size() && samples[first].t_s < end_t_s - span_s - 1e-6) ++first;
  while (last > first && samples[last - 1].t_s > end_t_s + 1e-6) --last;
  const std::size_t n = last - first;
  if (n < 4 || samples[last - 1].t_s - samples[first].t_s < 0.9 * span_s) return std::nullopt;
  double t_mean = 0.0;
  Eigen::Vector3d T_mean = Eigen::Vector3d::Zero();
  for (std::size_t i = first; i < last; ++i) {
    t_mean += samples[i].t_s;
    T_mean += samples[i].T_mm;
  }
  t_mean /= static_cast<double>(n);
  T_mean /= static_cast<double>(n);
  double tt = 0.0;
  Eigen::Vector3d tT = Eigen::Vector3d::Zero();
  for (std::size_t i = first; i < last; ++i) {
    const double dt = samples[i].t_s - t_mean;
    tt += dt * dt;
    tT += dt * (samples[i].T_mm - T_mean);
  }
  if (!(tt > 0)) return std::nullopt;
  Fit fit;
  fit.v_mm_s = tT / tt;
  const auto residual = [&](std::size_t i) {
    return Eigen::Vector3d(samples[i].T_mm - T_mean - fit.v_mm_s * (samples[i].t_s - t_mean));
  };
  const auto off = [&](std::size_t i) {
    const Eigen::Vector3d d = residual(i);
    return std::hypot(d.x(), d.y());
  };
  double ss = 0.0, ss_front = 0.0;
  for (std::size_t i = first; i + 1 < last; ++i) {
    ss += off(i) * off(i);
    ss_front += residual(i).z() * residual(i).z();
  }
  fit.spread_mm = std::sqrt(ss / static_cast<double>(n - 1));
  fit.newest_off_mm = off(last - 1);
  fit.front_spread_mm = std::sqrt(ss_front / static_cast<double>(n - 1));
  fit.newest_front_off_mm = std::abs(residual(last - 1).z());
  return fit;
}

bool InsideImage(const cv::Rect& r, int width, int height) {
  return r.width > 0 && r.height > 0 && r.x >= 0 && r.y >= 0 && r.x + r.width <= width &&
         r.y + r.height <= height;
}

}  // namespace heed
