#include "heed/hardware/uvc_stereo_camera.h"

#include <algorithm>
#include <cctype>
#include <stdexcept>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

namespace heed::hw {

namespace {

bool AllDigits(const std::string& s) {
  return !s.empty() &&
         std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); });
}

/// One OpenCV capture: a device index, a /dev/video path (V4L2), or a video file.
struct Source {
  std::string spec;
  bool is_file = false;
  cv::VideoCapture cap;

  void Open(const std::string& s, int width_px, int height_px, double fps,
            const std::string& device) {
    spec = s;
    bool ok = false;
    try {
      if (AllDigits(s)) {
        ok = cap.open(std::stoi(s), cv::CAP_V4L2);
      } else if (s.rfind("/dev/", 0) == 0) {
        ok = cap.open(s, cv::CAP_V4L2);
      } else {
        is_file = true;
        ok = cap.open(s, cv::CAP_FFMPEG) || cap.open(s, cv::CAP_ANY);
      }
    } catch (const cv::Exception& e) {
      throw std::runtime_error(device + ": cannot open video source '" + s + "': " + e.what());
    }
    if (!ok || !cap.isOpened())
      throw std::runtime_error(
          device + ": cannot open video source '" + s + "'" +
          (is_file ? " (no such file, or not a video)" : " (no such camera, or it is in use)"));
    if (!is_file) {
      cap.set(cv::CAP_PROP_FRAME_WIDTH, width_px);
      cap.set(cv::CAP_PROP_FRAME_HEIGHT, height_px);
      cap.set(cv::CAP_PROP_FPS, fps);
    }
  }
};

cv::Mat ToBgr(const cv::Mat& image) {
  if (image.type() == CV_8UC3) return image;
  cv::Mat bgr;
  if (image.type() == CV_8UC1)
    cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR);
  else if (image.type() == CV_8UC4)
    cv::cvtColor(image, bgr, cv::COLOR_BGRA2BGR);
  else
    throw std::runtime_error("unsupported image type from VideoCapture");
  return bgr;
}

}  // namespace

struct UvcStereoCamera::Impl {
  std::string name;
  StereoCameraOptions options;
  bool side_by_side = false;
  Source left, right;
  StereoCalibration calibration;
  std::unique_ptr<StereoRectifier> rectifier;  ///< built for the first frame's size
  CameraModel raw_model;                       ///< options.rectify false: no rectifier

  /// The rectifier, or (raw pairs) a placeholder model of the capture size.
  void Prepare(cv::Size capture) {
    if (!options.rectify) {
      raw_model.width_px = capture.width;
      raw_model.height_px = capture.height;
      raw_model.cx_px = (capture.width - 1) / 2.0;
      raw_model.cy_px = (capture.height - 1) / 2.0;
      raw_model.rectified = false;
      return;
    }
    rectifier = std::make_unique<StereoRectifier>(calibration, capture);
  }
  const CameraModel& CurrentModel() const { return rectifier ? rectifier->Model() : raw_model; }
  double last_timestamp_s = 0.0;
  bool have_timestamp = false;

  void CheckOptions() {
    options.Validate();
    if (!options.clock_s)
      throw std::invalid_argument(
          "StereoCameraOptions.clock_s is empty: " + name +
          " has no device clock; pass a function returning the capture time in seconds");
    if (!options.rectify) return;  // raw pairs for calibration
    if (options.calibration_path.empty())
      throw std::invalid_argument("StereoCameraOptions.calibration_path is empty: " + name +
                                  " needs an OpenCV stereo calibration file (YAML/XML with M1 D1 "
                                  "M2 D2 R T, see hardware/README.md)");
    calibration = LoadOpenCvStereoCalibration(options.calibration_path);
  }

  /// Grabs one raw pair; false at the end of a file source.
  bool GrabRaw(cv::Mat* l, cv::Mat* r) {
    auto fail = [&](const Source& s) -> bool {
      if (s.is_file) return false;
      throw std::runtime_error(name + ": video source '" + s.spec +
                               "' stopped delivering frames (camera unplugged?)");
    };
    if (side_by_side) {
      cv::Mat both;
      if (!left.cap.read(both) || both.empty()) return fail(left);
      both = ToBgr(both);
      if (both.cols % 2)
        throw std::runtime_error(name + ": side-by-side frame width " + std::to_string(both.cols) +
                                 " is odd");
      const int half = both.cols / 2;
      *l = both(cv::Rect(0, 0, half, both.rows)).clone();
      *r = both(cv::Rect(half, 0, half, both.rows)).clone();
      return true;
    }
    // Grab both first, then decode, to keep the two exposures close in time.
    const bool gl = left.cap.grab();
    const bool gr = right.cap.grab();
    if (!gl) return fail(left);
    if (!gr) return fail(right);
    cv::Mat a, b;
    if (!left.cap.retrieve(a) || a.empty()) return fail(left);
    if (!right.cap.retrieve(b) || b.empty()) return fail(right);
    *l = ToBgr(a);
    *r = ToBgr(b);
    if (l->size() != r->size())
      throw std::runtime_error(name + ": left frames are " + std::to_string(l->cols) + "x" +
                               std::to_string(l->rows) + " but right frames are " +
                               std::to_string(r->cols) + "x" + std::to_string(r->rows));
    return true;
  }
};

UvcStereoCamera::UvcStereoCamera(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
UvcStereoCamera::~UvcStereoCamera() = default;

std::unique_ptr<UvcStereoCamera> UvcStereoCamera::OpenPair(const std::string& left,
                                                           const std::string& right,
                                                           const StereoCameraOptions& options) {
  auto impl = std::make_unique<Impl>();
  impl->name = "uvc:" + left + "," + right;
  impl->options = options;
  impl->CheckOptions();
  impl->left.Open(left, options.width_px, options.height_px, options.framerate_hz, impl->name);
  impl->right.Open(right, options.width_px, options.height_px, options.framerate_hz, impl->name);
  // The capture size is what the devices deliver; the calibration is scaled to it.
  const int w = static_cast<int>(impl->left.cap.get(cv::CAP_PROP_FRAME_WIDTH));
  const int h = static_cast<int>(impl->left.cap.get(cv::CAP_PROP_FRAME_HEIGHT));
  impl->Prepare(w > 0 && h > 0 ? cv::Size(w, h) : cv::Size(options.width_px, options.height_px));
  return std::unique_ptr<UvcStereoCamera>(new UvcStereoCamera(std::move(impl)));
}

std::unique_ptr<UvcStereoCamera> UvcStereoCamera::OpenSideBySide(
    const std::string& source, const StereoCameraOptions& options) {
  auto impl = std::make_unique<Impl>();
  impl->name = "uvc-sbs:" + source;
  impl->options = options;
  impl->side_by_side = true;
  impl->CheckOptions();
  impl->left.Open(source, 2 * options.width_px, options.height_px, options.framerate_hz,
                  impl->name);
  const int w = static_cast<int>(impl->left.cap.get(cv::CAP_PROP_FRAME_WIDTH)) / 2;
  const int h = static_cast<int>(impl->left.cap.get(cv::CAP_PROP_FRAME_HEIGHT));
  impl->Prepare(w > 0 && h > 0 ? cv::Size(w, h) : cv::Size(options.width_px, options.height_px));
  return std::unique_ptr<UvcStereoCamera>(new UvcStereoCamera(std::move(impl)));
}

bool UvcStereoCamera::Grab(StereoFrame* frame) {
  Impl& m = *impl_;
  cv::Mat l, r;
  if (!m.GrabRaw(&l, &r)) return false;
  const double t = m.options.clock_s();
  const CameraModel& model = m.CurrentModel();
  if (l.cols != model.width_px || l.rows != model.height_px)
    throw std::runtime_error(m.name + ": frames are " + std::to_string(l.cols) + "x" +
                             std::to_string(l.rows) + " but the source announced " +
                             std::to_string(model.width_px) + "x" +
                             std::to_string(model.height_px));
  *frame = StereoFrame{};
  if (m.rectifier) {
    m.rectifier->Rectify(l, r, &frame->left_bgr, &frame->right_bgr);
  } else {
    frame->left_bgr = l;
    frame->right_bgr = r;
  }
  // Strictly increasing along the stream, as StereoFrame requires.
  frame->timestamp_s =
      (!m.have_timestamp || t > m.last_timestamp_s) ? t : m.last_timestamp_s + 1e-6;
  m.last_timestamp_s = frame->timestamp_s;
  m.have_timestamp = true;
  frame->camera = model;
  return true;
}

CameraModel UvcStereoCamera::Model() const { return impl_->CurrentModel(); }
std::string UvcStereoCamera::Describe() const { return impl_->name; }

}  // namespace heed::hw
