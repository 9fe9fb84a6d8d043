// heed (reidentify_heads): dormant records of lost people and their re-identification (reid.h).
#include "heed/tracker/reid.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace heed {

cv::Rect ChestRect(const CameraModel& cam, const Eigen::Vector3d& T_mm, const TrackerParams& p) {
  if (!(T_mm.z() > 1.0) || !T_mm.allFinite()) return cv::Rect();
  const double half_w = 0.6 * p.head_width_mm;
  const double top = T_mm.y() + p.head_height_mm / 2 + 120.0;
  const Eigen::Vector3d a(T_mm.x() - half_w, top, T_mm.z());
  const Eigen::Vector3d b(T_mm.x() + half_w, top + 300.0, T_mm.z());
  const Eigen::Vector2d pa = cam.Project(a), pb = cam.Project(b);
  const double limit = 1e6;
  auto r = [limit](double v) {
    return static_cast<int>(std::lround(std::clamp(v, -limit, limit)));
  };
  const cv::Rect rect(cv::Point(r(pa.x()), r(pa.y())), cv::Point(r(pb.x()), r(pb.y())));
  return rect & cv::Rect(0, 0, cam.width_px, cam.height_px);
}

std::optional<ChestHistogram> MeasureChest(const cv::Mat& bgr, const CameraModel& cam,
                                           const Eigen::Vector3d& T_mm, const TrackerParams& p,
                                           int min_pixels) {
  const cv::Rect r = ChestRect(cam, T_mm, p) & cv::Rect(0, 0, bgr.cols, bgr.rows);
  if (r.area() < min_pixels) return std::nullopt;
  cv::Mat hsv;
  cv::cvtColor(bgr(r), hsv, cv::COLOR_BGR2HSV);  // H in [0, 180), S and V in [0, 255]
  ChestHistogram h{};
  for (int y = 0; y < hsv.rows; ++y) {
    const cv::Vec3b* row = hsv.ptr<cv::Vec3b>(y);
    for (int x = 0; x < hsv.cols; ++x) {
      const int H = row[x][0], S = row[x][1], V = row[x][2];
      int bin;
      if (S < 40 || V < 40) {
        bin =
            kChestHueBins * kChestSatBins + std::min(kChestGreyBins - 1, V * kChestGreyBins / 256);
      } else {
        const int hb = std::min(kChestHueBins - 1, H * kChestHueBins / 180);
        const int sb = std::min(kChestSatBins - 1, (S - 40) * kChestSatBins / 216);
        bin = hb * kChestSatBins + sb;
      }
      h[bin] += 1.0f;
    }
  }
  const float n = static_cast<float>(r.area());
  for (float& v : h) v /= n;
  return h;
}

double Similarity(const ChestHistogram& a, const ChestHistogram& b) {
  double s = 0.0;
  for (int i = 0; i < kChestBins; ++i) s += std::sqrt(static_cast<double>(a[i]) * b[i]);
  return s;
}

void ChestAppearance::Add(const ChestHistogram& h) {
  ++samples;
  const float w = samples <= 10 ? 1.0f / samples : 0.1f;
  for (int i = 0; i < kChestBins; ++i) hist[i] = (1.0f - w) * hist[i] + w * h[i];
}

void Reidentifier::Lose(const DormantHead& d) {
  if (dormant_.size() >= 16) dormant_.erase(dormant_.begin());
  dormant_.push_back(d);
}

void Reidentifier::Expire(double t_s) {
  dormant_.erase(
      std::remove_if(dormant_.begin(), dormant_.end(),
                     [&](const DormantHead& d) { return t_s - d.lost_t_s > p_.reid_memory_s; }),
      dormant_.end());
}

bool Reidentifier::Claim(const ReidQuery& q, double t_s, DormantHead* claimed) {
  int best = -1;
  double best_sim = -1.0, best_dist = 0.0;
  for (std::size_t i = 0; i < dormant_.size(); ++i) {
    const DormantHead& d = dormant_[i];
    // Never measured at once with it: born after the lost head's last measurement.
    if (!(q.born_t_s > d.lost_t_s)) continue;
    const double dt = t_s - d.lost_t_s;
    if (dt > p_.reid_memory_s) continue;
    if (std::abs(q.height_mm - d.height_mm) > p_.reid_height_tolerance_mm) continue;
    // Where it could be: its last position carried on along its bounded velocity (at most
    // max_prediction_s), within reid_radius_mm plus what it can walk in the time.
    const double n = d.v_P_mm_s.norm();
    const Eigen::Vector3d v = n > p_.max_head_speed_mm_s
                                  ? Eigen::Vector3d(d.v_P_mm_s * (p_.max_head_speed_mm_s / n))
                                  : d.v_P_mm_s;
    const Eigen::Vector3d predicted = d.p_P_mm + std::min(dt, p_.max_prediction_s) * v;
    const double dist = (q.p_P_mm - predicted).norm();
    double sim = 0.0;
    if (q.chest && q.chest->Known() && d.chest.Known()) {
      if (dist > p_.reid_radius_mm + p_.max_head_speed_mm_s * dt) continue;
      sim = Similarity(q.chest->hist, d.chest.hist);
      if (sim < p_.reid_min_similarity) continue;
    } else {
      // No colour to compare: only where it was lost, shortly after.
      if (dt > p_.reid_blind_s || dist > p_.reid_radius_mm) continue;
    }
    if (best < 0 || sim > best_sim + 1e-9 ||
        (std::abs(sim - best_sim) <= 1e-9 && dist < best_dist)) {
      best = static_cast<int>(i);
      best_sim = sim;
      best_dist = dist;
    }
  }
  if (best < 0) return false;
  *claimed = std::move(dormant_[best]);
  dormant_.erase(dormant_.begin() + best);
  return true;
}

}  // namespace heed
