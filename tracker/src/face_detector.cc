// detectFace(I, r) (seed 2.1.4, 2.2.2) with the Haar cascade, or among known faces.
#include "heed/tracker/face_detector.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "heed/tracker/channels.h"

namespace heed {

namespace {

void LoadCascade(const std::string& path, const char* field, cv::CascadeClassifier* cascade) {
  bool ok = false;
  try {
    ok = cascade->load(path);
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok || cascade->empty())
    throw std::runtime_error("FaceDetector: cannot load the Haar cascade '" + path +
                             "' (TrackerParams." + field + "; Debian package opencv-data)");
}

}  // namespace

FaceDetector::FaceDetector(const TrackerParams& params) : params_(params) {
  LoadCascade(params.face_cascade_path, "face_cascade_path", &cascade_);
  if (params.profile_faces)
    LoadCascade(params.profile_cascade_path, "profile_cascade_path", &profile_cascade_);
}

double FaceDetector::UpscaleFor(int expected_width_px, int min_size_px) const {
  const int min_size = min_size_px > 0 ? min_size_px : params_.face_min_size_px;
  if (expected_width_px >= min_size) return 1.0;
  const double s = min_size * 1.5 / std::max(expected_width_px, 1);
  return std::clamp(s, 1.0, params_.face_max_upscale);
}

std::optional<cv::Rect> FaceDetector::Best(const std::vector<cv::Rect>& boxes,
                                           const cv::Rect& region,
                                           const cv::Rect& expected_px) const {
  const double ew = std::max(expected_px.width, 1);
  const double ex = expected_px.x + expected_px.width / 2.0;
  const double ey = expected_px.y + expected_px.height / 2.0;
  std::optional<cv::Rect> best;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (const cv::Rect& b : boxes) {
    const double cx = b.x + b.width / 2.0, cy = b.y + b.height / 2.0;
    // The face lies within the region: its centre does.
    if (cx < region.x || cx >= region.x + region.width || cy < region.y ||
        cy >= region.y + region.height)
      continue;
    // Size check against the expected face width.
    if (b.width < params_.face_min_relative_size * ew ||
        b.width > params_.face_max_relative_size * ew)
      continue;
    const double d2 = (cx - ex) * (cx - ex) + (cy - ey) * (cy - ey);
    if (d2 < best_d2) {
      best_d2 = d2;
      best = b;
    }
  }
  return best;
}

std::optional<cv::Rect> FaceDetector::SelectKnown(const std::vector<KnownFace>& faces,
                                                  const cv::Rect& region,
                                                  const cv::Rect& expected_px) const {
  std::vector<cv::Rect> boxes;
  boxes.reserve(faces.size());
  for (const KnownFace& f : faces) boxes.push_back(f.box_px);
  return Best(boxes, region, expected_px);
}

std::vector<cv::Rect> FaceDetector::Run(cv::CascadeClassifier* cascade, const cv::Mat& grey,
                                        const cv::Rect& r, const cv::Rect& expected_px, bool mirror,
                                        int min_size_px) {
  const double scale = UpscaleFor(expected_px.width, min_size_px);
  const cv::Mat* img = &roi_;
  roi_ = grey(r);
  if (scale > 1.0) {
    // seed 2.1.4: a small face is upscaled so the cascade's window can find it.
    cv::resize(roi_, scaled_, cv::Size(), scale, scale, cv::INTER_LINEAR);
    img = &scaled_;
  }
  if (mirror) {
    cv::flip(*img, mirrored_, 1);
    img = &mirrored_;
  }
  const double ew = expected_px.width * scale;
  const int min_side =
      std::max(20, static_cast<int>(std::floor(params_.face_min_relative_size * ew)));
  const int max_side =
      std::max(min_side + 1, static_cast<int>(std::ceil(params_.face_max_relative_size * ew)));
  std::vector<cv::Rect> found;
  cascade->detectMultiScale(*img, found, 1.1, 3, 0, cv::Size(min_side, min_side),
                            cv::Size(max_side, max_side));
  // Back to image coordinates (unmirrored).
  for (cv::Rect& b : found) {
    if (mirror) b.x = img->cols - b.x - b.width;
    b = cv::Rect(static_cast<int>(std::lround(r.x + b.x / scale)),
                 static_cast<int>(std::lround(r.y + b.y / scale)),
                 static_cast<int>(std::lround(b.width / scale)),
                 static_cast<int>(std::lround(b.height / scale)));
  }
  return found;
}

std::optional<cv::Rect> FaceDetector::Detect(const cv::Mat& grey, const cv::Rect& region,
                                             const cv::Rect& expected_px) {
  CV_Assert(grey.type() == CV_8U);
  const cv::Rect r = ClipRect(region, grey.cols, grey.rows);
  if (r.width < 8 || r.height < 8) return std::nullopt;
  return Best(Run(&cascade_, grey, r, expected_px, false, params_.face_min_size_px), r,
              expected_px);
}

std::optional<cv::Rect> FaceDetector::DetectProfile(const cv::Mat& grey, const cv::Rect& region,
                                                    const cv::Rect& expected_px) {
  if (!params_.profile_faces) return std::nullopt;
  CV_Assert(grey.type() == CV_8U);
  const cv::Rect r = ClipRect(region, grey.cols, grey.rows);
  if (r.width < 8 || r.height < 8) return std::nullopt;
  // The cascade finds faces turned one way; the mirror image finds those turned the other.
  const int min_size = params_.profile_face_min_size_px;
  std::vector<cv::Rect> found = Run(&profile_cascade_, grey, r, expected_px, false, min_size);
  const std::vector<cv::Rect> other = Run(&profile_cascade_, grey, r, expected_px, true, min_size);
  found.insert(found.end(), other.begin(), other.end());
  return Best(found, r, expected_px);
}

}  // namespace heed
