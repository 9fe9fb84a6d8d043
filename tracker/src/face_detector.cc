// detectFace(I, r) (seed 2.1.4, 2.2.2) with the Haar cascade or BlazeFace, or among known faces.
#include "heed/tracker/face_detector.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <stdexcept>

#include <opencv2/dnn.hpp>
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

#ifndef HEED_TRACKER_MODEL_DIR
#define HEED_TRACKER_MODEL_DIR "tracker/models"
#endif

constexpr int kBlazeInput = 128;  // the front model's input side
constexpr int kBlazeAnchors = 896;
constexpr int kBlazeMaxSquares = 4;

}  // namespace

// MediaPipe's short-range BlazeFace: input NHWC [1,128,128,3], RGB in [-1, 1]; outputs the logits
// [1,512,1] and [1,384,1] and the boxes [1,512,16] and [1,384,16] of 896 SSD anchors (strides 8
// and 16: 2 anchors per cell of a 16x16 grid, then 6 per cell of an 8x8 grid). A box is the
// anchor's centre plus (dx, dy) / 128 and (w, h) / 128, as fractions of the input side.
struct FaceDetector::BlazeFace {
  explicit BlazeFace(const std::string& path) {
    net = cv::dnn::readNetFromONNX(path);
    if (net.empty()) throw std::runtime_error("empty network");
    net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
    net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
    outputs = net.getUnconnectedOutLayersNames();
    anchors.reserve(kBlazeAnchors);
    for (const auto& [grid, per_cell] : {std::pair{16, 2}, std::pair{8, 6}})
      for (int y = 0; y < grid; ++y)
        for (int x = 0; x < grid; ++x)
          for (int a = 0; a < per_cell; ++a)
            anchors.emplace_back((x + 0.5) / grid, (y + 0.5) / grid);
    const int sizes[] = {1, kBlazeInput, kBlazeInput, 3};
    blob.create(4, sizes, CV_32F);
  }

  struct Box {
    cv::Rect2d box;
    float score;
    float turn;
  };

  // The faces in the square `sq` of `bgr` (outside the image: mid grey), image coordinates.
  void Run(const cv::Mat& bgr, const cv::Rect& sq, double min_score, std::vector<Box>* found) {
    square.create(sq.height, sq.width, CV_8UC3);
    square.setTo(cv::Scalar::all(128));
    const cv::Rect in = sq & cv::Rect(0, 0, bgr.cols, bgr.rows);
    if (in.empty()) return;
    bgr(in).copyTo(square(in - sq.tl()));
    cv::resize(square, input, cv::Size(kBlazeInput, kBlazeInput), 0, 0,
               sq.width > kBlazeInput ? cv::INTER_AREA : cv::INTER_LINEAR);
    cv::cvtColor(input, rgb, cv::COLOR_BGR2RGB);
    cv::Mat hwc(kBlazeInput, kBlazeInput, CV_32FC3, blob.ptr<float>());
    rgb.convertTo(hwc, CV_32FC3, 1.0 / 127.5, -1.0);
    net.setInput(blob);
    net.forward(outs, outputs);
    const float* scores[2] = {nullptr, nullptr};
    const float* boxes[2] = {nullptr, nullptr};
    for (const cv::Mat& o : outs) {
      const std::size_t n = o.total();
      if (n == 512) scores[0] = o.ptr<float>();
      if (n == 384) scores[1] = o.ptr<float>();
      if (n == 512 * 16) boxes[0] = o.ptr<float>();
      if (n == 384 * 16) boxes[1] = o.ptr<float>();
    }
    if (!scores[0] || !scores[1] || !boxes[0] || !boxes[1])
      throw std::runtime_error(
          "FaceDetector: the BlazeFace model's outputs are not 512 + 384 "
          "anchors (scores and 16 box values each)");
    const double min_logit = std::log(min_score / std::max(1e-9, 1.0 - min_score));
    const double side = sq.width;
    for (int i = 0; i < kBlazeAnchors; ++i) {
      const int part = i < 512 ? 0 : 1;
      const int j = part == 0 ? i : i - 512;
      const float logit = scores[part][j];
      if (!(logit >= min_logit)) continue;
      const float* b = boxes[part] + 16 * j;
      const double w = b[2] / kBlazeInput, h = b[3] / kBlazeInput;
      if (!(w > 0 && h > 0)) continue;
      const double cx = anchors[i].x + b[0] / kBlazeInput;
      const double cy = anchors[i].y + b[1] / kBlazeInput;
      // Key points 0 and 1 are the eyes, 2 the nose tip: the nose's offset from the eyes' middle
      // over half their distance is about tan(yaw).
      const double eyes = std::fabs(b[6] - b[4]);
      const double turn = (b[8] - (b[4] + b[6]) / 2) / std::max(eyes / 2, 1e-3);
      found->push_back(
          {cv::Rect2d(sq.x + (cx - w / 2) * side, sq.y + (cy - h / 2) * side, w * side, h * side),
           static_cast<float>(1.0 / (1.0 + std::exp(-logit))), static_cast<float>(turn)});
    }
  }

  cv::dnn::Net net;
  std::vector<std::string> outputs;
  std::vector<cv::Point2d> anchors;
  cv::Mat blob, square, input, rgb;
  std::vector<cv::Mat> outs;
};

std::string FaceDetector::ShippedBlazeFaceModel() {
  return std::string(HEED_TRACKER_MODEL_DIR) +
         "/blazeface/face_detection_front_128x128_barracuda.onnx";
}

FaceDetector::FaceDetector(const TrackerParams& params, const std::string& shipped_model)
    : params_(params) {
  LoadCascade(params.face_cascade_path, "face_cascade_path", &cascade_);
  if (params.profile_faces)
    LoadCascade(params.profile_cascade_path, "profile_cascade_path", &profile_cascade_);
  if (!params.blazeface_faces) return;
  const bool shipped = params.blazeface_model_path.empty();
  const std::string path = shipped ? shipped_model : params.blazeface_model_path;
  if (shipped && !std::filesystem::exists(path)) {
    // The fallback: said once, the cascade does the frontal detection.
    static std::atomic<bool> told{false};
    if (!told.exchange(true))
      std::cerr << "heed tracker: blazeface_faces: the shipped BlazeFace model " << path
                << " is absent; frontal faces are found by the Haar cascade ("
                << params.face_cascade_path << ")\n";
    return;
  }
  try {
    blaze_ = std::make_unique<BlazeFace>(path);
  } catch (const std::exception& e) {
    throw std::runtime_error("FaceDetector: cannot load the BlazeFace model '" + path +
                             "' (TrackerParams.blazeface_model_path): " + e.what());
  }
}

FaceDetector::~FaceDetector() = default;
FaceDetector::FaceDetector(FaceDetector&&) noexcept = default;
FaceDetector& FaceDetector::operator=(FaceDetector&&) noexcept = default;

std::vector<cv::Rect> FaceDetector::BlazeFaceBoxes(const cv::Mat& bgr, const cv::Rect& r,
                                                   const cv::Rect& expected_px) {
  std::vector<cv::Rect> boxes;
  for (const BlazeFaceDetection& d : BlazeFaceDetections(bgr, r, expected_px))
    boxes.push_back(d.box);
  return boxes;
}

std::vector<FaceDetector::BlazeFaceDetection> FaceDetector::BlazeFaceDetections(
    const cv::Mat& bgr, const cv::Rect& r, const cv::Rect& expected_px) {
  std::vector<BlazeFaceDetection> result;
  if (!blaze_) return result;
  // Squares about blazeface_crop_faces expected faces wide covering r (overlapping by a quarter),
  // at most kBlazeMaxSquares: larger squares when r would need more.
  const double ew = std::max(expected_px.width, 8);
  double side = std::max(params_.blazeface_crop_faces * ew, 16.0);
  const auto count = [&](int extent) {
    return extent <= side ? 1 : static_cast<int>(std::ceil((extent - side) / (0.75 * side))) + 1;
  };
  while (count(r.width) * count(r.height) > kBlazeMaxSquares) side *= 1.25;
  const int nx = count(r.width), ny = count(r.height);
  const int s = static_cast<int>(std::lround(side));
  std::vector<BlazeFace::Box> found;
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix) {
      const double x0 =
          nx == 1 ? r.x + (r.width - side) / 2 : r.x + (r.width - side) * ix / (nx - 1);
      const double y0 =
          ny == 1 ? r.y + (r.height - side) / 2 : r.y + (r.height - side) * iy / (ny - 1);
      blaze_->Run(
          bgr, cv::Rect(static_cast<int>(std::lround(x0)), static_cast<int>(std::lround(y0)), s, s),
          params_.blazeface_min_score, &found);
    }
  // Non-maximum suppression (OpenCV's: best score first, ties in the order found, a box dropped
  // when its IoU with a kept one exceeds 0.3).
  std::vector<cv::Rect2d> rects;
  std::vector<float> scores;
  for (const BlazeFace::Box& f : found) {
    rects.push_back(f.box);
    scores.push_back(f.score);
  }
  std::vector<int> kept;
  cv::dnn::NMSBoxes(rects, scores, 0.0f, 0.3f, kept);
  const double k = 1.0 / params_.blazeface_box_ratio;
  for (const int i : kept) {
    const BlazeFace::Box* d = &found[i];
    const cv::Rect2d& b = d->box;
    const double w = b.width * k, h = b.height * k;
    const double cx = b.x + b.width / 2, cy = b.y + b.height / 2 - params_.blazeface_box_shift * w;
    result.push_back({cv::Rect(static_cast<int>(std::lround(cx - w / 2)),
                               static_cast<int>(std::lround(cy - h / 2)),
                               static_cast<int>(std::lround(w)), static_cast<int>(std::lround(h))),
                      d->score, d->turn});
  }
  return result;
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

// face_resolution_limit: a face narrower than face_min_expected_px is not looked for.
bool FaceDetector::BelowResolution(const cv::Rect& expected_px) const {
  return params_.face_resolution_limit && expected_px.width < params_.face_min_expected_px;
}

std::optional<cv::Rect> FaceDetector::Detect(const cv::Mat& grey, const cv::Rect& region,
                                             const cv::Rect& expected_px, const cv::Mat& bgr) {
  CV_Assert(grey.type() == CV_8U);
  const cv::Rect r = ClipRect(region, grey.cols, grey.rows);
  if (r.width < 8 || r.height < 8) return std::nullopt;
  if (BelowResolution(expected_px)) return std::nullopt;
  if (blaze_) {
    const cv::Mat* colour = &bgr;
    if (bgr.empty()) {
      cv::cvtColor(grey, colour_, cv::COLOR_GRAY2BGR);
      colour = &colour_;
    }
    CV_Assert(colour->type() == CV_8UC3 && colour->size() == grey.size());
    // Frontal faces only: a face turned further than blazeface_max_turn is no frontal face.
    std::vector<cv::Rect> frontal;
    for (const BlazeFaceDetection& d : BlazeFaceDetections(*colour, r, expected_px))
      if (std::fabs(d.turn) <= params_.blazeface_max_turn) frontal.push_back(d.box);
    return Best(frontal, r, expected_px);
  }
  return Best(Run(&cascade_, grey, r, expected_px, false, params_.face_min_size_px), r,
              expected_px);
}

std::optional<cv::Rect> FaceDetector::DetectProfile(const cv::Mat& grey, const cv::Rect& region,
                                                    const cv::Rect& expected_px) {
  if (!params_.profile_faces) return std::nullopt;
  CV_Assert(grey.type() == CV_8U);
  const cv::Rect r = ClipRect(region, grey.cols, grey.rows);
  if (r.width < 8 || r.height < 8) return std::nullopt;
  if (BelowResolution(expected_px)) return std::nullopt;
  // The cascade finds faces turned one way; the mirror image finds those turned the other.
  const int min_size = params_.profile_face_min_size_px;
  std::vector<cv::Rect> found = Run(&profile_cascade_, grey, r, expected_px, false, min_size);
  const std::vector<cv::Rect> other = Run(&profile_cascade_, grey, r, expected_px, true, min_size);
  found.insert(found.end(), other.begin(), other.end());
  return Best(found, r, expected_px);
}

}  // namespace heed
