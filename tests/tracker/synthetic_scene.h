#pragma once
// Synthetic stereo frames with known answers for the tracker's tests and benchmark: a textured
// grey background plane, optional skin-coloured floor, and skin-coloured elliptical "heads" (flat
// discs facing the camera) at known 3D positions in the left camera frame, each optionally on a
// body: a skin-coloured neck and a torso (a shirt of any colour, skin-coloured included) as flat
// rectangles just behind the head, as a person stands. Both views are ray-cast from the same
// surfaces, so a right image makes StereoBM find the true disparities.

#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "heed/tracker/camera_model.h"
#include "heed/tracker/frame.h"
#include "heed/tracker/params.h"

namespace heed::testing {

struct SceneHead {
  Eigen::Vector3d centre_mm{0.0, 0.0, 1500.0};  ///< left camera frame
  double semi_x_mm = 70.0;                      ///< half of W = 140
  double semi_y_mm = 84.0;                      ///< half of H = 168
  cv::Vec3b bgr{100, 140, 200};                 ///< H 24 deg, S 127, V 200: skin
  bool body = false;                            ///< a neck and a torso below the head
  double neck_width_mm = 110.0;                 ///< the neck: from the chin 100 mm down
  double torso_width_mm = 440.0;                ///< the torso (shoulders): 600 mm high
  cv::Vec3b torso_bgr{150, 70, 40};             ///< a blue shirt; the skin colour for a skin shirt
  /// A head turned away: dark hair covers the disc down to this far below its centre (mm, the
  /// camera's y); the skin shows below it (the nape, an ear). None: skin all over (a face).
  std::optional<double> hair_to_mm;
  cv::Vec3b hair_bgr{20, 25, 35};
};

/// A horizontal skin-coloured floor (plane y = y_mm in the camera frame, below the camera).
struct SceneFloor {
  double y_mm = 1200.0;
  double z_min_mm = 500.0;
  double z_max_mm = 6000.0;
  double half_width_mm = 3000.0;
  cv::Vec3b bgr{100, 150, 210};
};

struct Scene {
  double background_z_mm = 4000.0;
  std::vector<SceneHead> heads;
  std::optional<SceneFloor> floor;
  std::uint32_t seed = 7;
};

struct RenderedFrame {
  cv::Mat left_bgr, right_bgr;
  cv::Mat depth_mm;        ///< CV_32F, left view
  cv::Mat disparity_px16;  ///< CV_16S, left view
};

/// The default (heed) parameters reporting T itself (report_head_centre off): the tests that
/// check the tracker's head position against a synthetic head compare T, the measured surface.
inline TrackerParams ParamsReportingT() {
  TrackerParams p;
  p.report_head_centre = false;
  return p;
}

inline std::uint32_t Hash3(std::int64_t a, std::int64_t b, std::uint32_t seed) {
  std::uint64_t h =
      static_cast<std::uint64_t>(a) * 0x9E3779B97F4A7C15ull ^
      (static_cast<std::uint64_t>(b) + 0x632BE59BD9B4E019ull) * 0xC2B2AE3D27D4EB4Full ^
      seed * 0x165667B19E3779F9ull;
  h ^= h >> 33;
  h *= 0xFF51AFD7ED558CCDull;
  h ^= h >> 33;
  h *= 0xC4CEB9FE1A85EC53ull;
  h ^= h >> 33;
  return static_cast<std::uint32_t>(h);
}

/// Block noise in [0, 1) on a surface, cells of cell_mm.
inline double Noise(double x_mm, double y_mm, double cell_mm, std::uint32_t seed) {
  const auto ix = static_cast<std::int64_t>(std::floor(x_mm / cell_mm));
  const auto iy = static_cast<std::int64_t>(std::floor(y_mm / cell_mm));
  return (Hash3(ix, iy, seed) & 0xFFFF) / 65536.0;
}

/// Ray-casts one view; camera_x_mm is the view's optical centre along x_L (0 left, B right).
inline void RenderView(const CameraModel& cam, const Scene& scene, double camera_x_mm, cv::Mat* bgr,
                       cv::Mat* depth) {
  bgr->create(cam.height_px, cam.width_px, CV_8UC3);
  if (depth) depth->create(cam.height_px, cam.width_px, CV_32F);
  for (int v = 0; v < cam.height_px; ++v) {
    for (int u = 0; u < cam.width_px; ++u) {
      const double dx = (u - cam.cx_px) / cam.fx_px, dy = (v - cam.cy_px) / cam.fy_px;
      // Background plane.
      double z = scene.background_z_mm;
      double X = camera_x_mm + dx * z, Y = dy * z;
      const double g = 50 + 170 * Noise(X, Y, 9.0, scene.seed);
      cv::Vec3b c(static_cast<uchar>(g), static_cast<uchar>(g), static_cast<uchar>(g));
      if (scene.floor && dy > 1e-9) {
        const SceneFloor& f = *scene.floor;
        const double zf = f.y_mm / dy;
        const double Xf = camera_x_mm + dx * zf;
        if (zf < z && zf >= f.z_min_mm && zf <= f.z_max_mm && std::abs(Xf) <= f.half_width_mm) {
          z = zf;
          const double k = 0.7 + 0.35 * Noise(Xf, zf, 15.0, scene.seed + 1);
          c = cv::Vec3b(cv::saturate_cast<uchar>(f.bgr[0] * k),
                        cv::saturate_cast<uchar>(f.bgr[1] * k),
                        cv::saturate_cast<uchar>(f.bgr[2] * k));
        }
      }
      for (std::size_t i = 0; i < scene.heads.size(); ++i) {
        const SceneHead& h = scene.heads[i];
        if (!h.body) continue;
        // Neck (skin, 20 mm behind the face) and torso (40 mm behind), flat, facing the camera.
        const double chin = h.centre_mm.y() + 0.8 * h.semi_y_mm;
        const double shoulders = chin + 100.0;
        struct Part {
          double z, y0, y1, half_w;
          cv::Vec3b bgr;
        };
        const Part parts[] = {
            {h.centre_mm.z() + 20, chin, shoulders, h.neck_width_mm / 2, h.bgr},
            {h.centre_mm.z() + 40, shoulders, shoulders + 600, h.torso_width_mm / 2, h.torso_bgr}};
        for (const Part& part : parts) {
          if (part.z >= z) continue;
          const double X = camera_x_mm + dx * part.z, Y = dy * part.z;
          if (Y < part.y0 || Y > part.y1 || std::abs(X - h.centre_mm.x()) > part.half_w) continue;
          z = part.z;
          const double k = 0.75 + 0.3 * Noise(X, Y, 7.0, scene.seed + 20 + i);
          c = cv::Vec3b(cv::saturate_cast<uchar>(part.bgr[0] * k),
                        cv::saturate_cast<uchar>(part.bgr[1] * k),
                        cv::saturate_cast<uchar>(part.bgr[2] * k));
        }
      }
      for (std::size_t i = 0; i < scene.heads.size(); ++i) {
        const SceneHead& h = scene.heads[i];
        const double zh = h.centre_mm.z();
        if (zh >= z || zh <= 0) continue;
        const double ex = (camera_x_mm + dx * zh - h.centre_mm.x()) / h.semi_x_mm;
        const double ey = (dy * zh - h.centre_mm.y()) / h.semi_y_mm;
        if (ex * ex + ey * ey > 1.0) continue;
        z = zh;
        const double k =
            0.75 + 0.3 * Noise(ex * h.semi_x_mm, ey * h.semi_y_mm, 7.0, scene.seed + 10 + i);
        const cv::Vec3b& own =
            h.hair_to_mm && ey * h.semi_y_mm < *h.hair_to_mm ? h.hair_bgr : h.bgr;
        c = cv::Vec3b(cv::saturate_cast<uchar>(own[0] * k), cv::saturate_cast<uchar>(own[1] * k),
                      cv::saturate_cast<uchar>(own[2] * k));
      }
      bgr->at<cv::Vec3b>(v, u) = c;
      if (depth) depth->at<float>(v, u) = static_cast<float>(z);
    }
  }
}

inline RenderedFrame Render(const CameraModel& cam, const Scene& scene, bool right = true) {
  RenderedFrame r;
  RenderView(cam, scene, 0.0, &r.left_bgr, &r.depth_mm);
  if (right) RenderView(cam, scene, cam.baseline_mm, &r.right_bgr, nullptr);
  r.disparity_px16.create(r.depth_mm.size(), CV_16S);
  const double k = 16.0 * cam.fx_px * cam.baseline_mm;
  for (int v = 0; v < r.depth_mm.rows; ++v)
    for (int u = 0; u < r.depth_mm.cols; ++u)
      r.disparity_px16.at<short>(v, u) =
          static_cast<short>(std::lround(k / r.depth_mm.at<float>(v, u)));
  return r;
}

enum class DepthSource { kDepth, kDisparity, kStereo };

/// A StereoFrame of the scene at time t (pan/tilt still at zero unless given).
inline StereoFrame MakeFrame(const CameraModel& cam, const Scene& scene, double t_s,
                             DepthSource source, const PanTiltState& pt = {}) {
  const RenderedFrame r = Render(cam, scene, source == DepthSource::kStereo);
  StereoFrame f;
  f.timestamp_s = t_s;
  f.camera = cam;
  f.pantilt = pt;
  f.left_bgr = r.left_bgr;
  if (source == DepthSource::kStereo) f.right_bgr = r.right_bgr;
  if (source == DepthSource::kDepth) f.depth_mm = r.depth_mm;
  if (source == DepthSource::kDisparity) f.disparity_px16 = r.disparity_px16;
  return f;
}

}  // namespace heed::testing
