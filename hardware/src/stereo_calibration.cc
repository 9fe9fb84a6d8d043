#include "heed/hardware/stereo_calibration.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace heed::hw {

namespace {

[[noreturn]] void Fail(const std::string& source, const std::string& what) {
  throw std::invalid_argument(source + ": " + what);
}

std::string Num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

cv::Mat ReadMat(const cv::FileStorage& fs, const std::string& path,
                std::initializer_list<const char*> names, int rows, int cols, bool required) {
  for (const char* name : names) {
    cv::FileNode node = fs[name];
    if (node.empty()) continue;
    cv::Mat m;
    try {
      node >> m;
    } catch (const cv::Exception& e) {
      Fail(path, std::string("key '") + name + "' is not a matrix (" + e.what() + ")");
    }
    if (m.empty()) Fail(path, std::string("key '") + name + "' is not a matrix");
    m.convertTo(m, CV_64F);
    if (rows > 0 && cols > 0 && (m.rows != rows || m.cols != cols) &&
        !(cols == 1 && m.total() == static_cast<size_t>(rows)))
      Fail(path, std::string("key '") + name + "' is " + std::to_string(m.rows) + "x" +
                     std::to_string(m.cols) + ", expected " + std::to_string(rows) + "x" +
                     std::to_string(cols));
    return m;
  }
  if (required) {
    std::string list;
    for (const char* n : names) list += std::string(list.empty() ? "'" : " or '") + n + "'";
    Fail(path, "missing key " + list);
  }
  return {};
}

cv::Mat ReadDistortion(const cv::FileStorage& fs, const std::string& path, const char* name) {
  cv::Mat d = ReadMat(fs, path, {name}, 0, 0, true);
  d = d.reshape(1, 1);
  const int n = d.cols;
  if (n != 4 && n != 5 && n != 8 && n != 12 && n != 14)
    Fail(path, std::string("key '") + name + "' has " + std::to_string(n) +
                   " coefficients, expected 4, 5, 8, 12 or 14");
  return d;
}

void ScaleProjectionRows(double sx, double sy, double* row0, double* row1) {
  // u' = (u + 0.5) sx - 0.5: row0' = sx row0 + (0.5 sx - 0.5) row2, row2 = [0 0 1 (0)].
  for (int i = 0; i < 4; ++i) {
    row0[i] *= sx;
    row1[i] *= sy;
  }
  row0[2] += 0.5 * sx - 0.5;
  row1[2] += 0.5 * sy - 0.5;
}

}  // namespace

double StereoCalibration::BaselineMm() const {
  if (!(P2(0, 0) > 0))
    Fail(source, "P2(0,0) = " + Num(P2(0, 0)) + " is not a positive focal length");
  const double b = -P2(0, 3) / P2(0, 0);
  if (!(b > 0) || !std::isfinite(b))
    Fail(source, "baseline -P2(0,3)/P2(0,0) = " + Num(b) +
                     " mm is not positive (are left and right swapped? T[0] must be negative)");
  return b;
}

void StereoCalibration::Validate() const {
  if (size_px.width < 16 || size_px.height < 16)
    Fail(source, "image size " + std::to_string(size_px.width) + "x" +
                     std::to_string(size_px.height) + " is too small or missing");
  for (const auto& [name, k] : {std::pair<const char*, const cv::Matx33d*>{"K1", &K1}, {"K2", &K2}})
    if (!((*k)(0, 0) > 0) || !((*k)(1, 1) > 0))
      Fail(source, std::string(name) + " has no positive focal length");
  for (const auto& [name, d] : {std::pair<const char*, const cv::Mat*>{"D1", &D1}, {"D2", &D2}})
    if (d->empty() || d->type() != CV_64F || d->rows != 1)
      Fail(source, std::string(name) + " must be a 1xN CV_64F row of distortion coefficients");
  if (!(P1(0, 0) > 0) || !(P1(1, 1) > 0)) Fail(source, "P1 has no positive focal length");
  if (std::abs(P2(1, 3)) > 1e-6 * std::abs(P2(0, 3)) + 1e-9)
    Fail(source, "P2(1,3) = " + Num(P2(1, 3)) +
                     ": vertical stereo is not supported (expected a horizontal baseline)");
  BaselineMm();
}

StereoCalibration CalibrationFromSvs(const SvsParams& params, const std::string& source) {
  const SvsCamera& l = params.left;
  const SvsCamera& r = params.right;
  if (l.pwidth_px != r.pwidth_px || l.pheight_px != r.pheight_px)
    Fail(source, "left camera is " + std::to_string(l.pwidth_px) + "x" +
                     std::to_string(l.pheight_px) + " but right camera is " +
                     std::to_string(r.pwidth_px) + "x" + std::to_string(r.pheight_px));
  for (const SvsCamera* c : {&l, &r})
    if (c->alpha != 0.0)
      Fail(source, std::string(c == &l ? "[left camera]" : "[right camera]") + " alpha = " +
                       Num(c->alpha) + ": skewed pixels are not supported (expected 0)");
  StereoCalibration cal;
  cal.source = source;
  cal.size_px = {l.pwidth_px, l.pheight_px};
  auto k = [](const SvsCamera& c) {
    return cv::Matx33d(c.f_px, 0, c.cx_px, 0, c.fy_px, c.cy_px, 0, 0, 1);
  };
  auto d = [](const SvsCamera& c) {
    return cv::Mat(cv::Matx<double, 1, 5>(c.kappa1, c.kappa2, c.tau1, c.tau2, c.kappa3)).clone();
  };
  cal.K1 = k(l);
  cal.K2 = k(r);
  cal.D1 = d(l).reshape(1, 1);
  cal.D2 = d(r).reshape(1, 1);
  cal.R1 = l.rect;
  cal.R2 = r.rect;
  cal.P1 = l.proj;
  cal.P2 = r.proj;
  if (cal.P2(0, 3) == 0.0) {
    // Some files keep the baseline only in [external].
    const SvsExternal& e = params.external;
    const double t_mm = std::sqrt(e.tx_mm * e.tx_mm + e.ty_mm * e.ty_mm + e.tz_mm * e.tz_mm);
    cal.P2(0, 3) = -cal.P2(0, 0) * t_mm;
  }
  cal.Validate();
  return cal;
}

StereoCalibration LoadOpenCvStereoCalibration(const std::string& path) {
  cv::FileStorage fs;
  try {
    if (!fs.open(path, cv::FileStorage::READ))
      Fail(path, "cannot open OpenCV stereo calibration file");
  } catch (const cv::Exception& e) {
    Fail(path, std::string("not a valid OpenCV YAML/XML file: ") + e.what());
  }
  StereoCalibration cal;
  cal.source = path;
  if (!fs["image_width"].empty() || !fs["image_height"].empty()) {
    if (!fs["image_width"].isInt() || !fs["image_height"].isInt())
      Fail(path, "keys 'image_width' and 'image_height' must both be integers");
    cal.size_px = {static_cast<int>(fs["image_width"]), static_cast<int>(fs["image_height"])};
  } else if (!fs["image_size"].empty()) {
    cv::FileNode n = fs["image_size"];
    if (!n.isSeq() || n.size() != 2 || !n[0].isInt() || !n[1].isInt())
      Fail(path, "key 'image_size' must be [width, height]");
    cal.size_px = {static_cast<int>(n[0]), static_cast<int>(n[1])};
  } else {
    Fail(path,
         "missing key 'image_width'/'image_height' (or 'image_size'): the size the "
         "calibration refers to");
  }
  cal.K1 = cv::Matx33d(ReadMat(fs, path, {"M1", "K1"}, 3, 3, true));
  cal.K2 = cv::Matx33d(ReadMat(fs, path, {"M2", "K2"}, 3, 3, true));
  cal.D1 = ReadDistortion(fs, path, "D1");
  cal.D2 = ReadDistortion(fs, path, "D2");
  const cv::Mat r1 = ReadMat(fs, path, {"R1"}, 3, 3, false);
  const cv::Mat r2 = ReadMat(fs, path, {"R2"}, 3, 3, false);
  const cv::Mat p1 = ReadMat(fs, path, {"P1"}, 3, 4, false);
  const cv::Mat p2 = ReadMat(fs, path, {"P2"}, 3, 4, false);
  if (!r1.empty() && !r2.empty() && !p1.empty() && !p2.empty()) {
    cal.R1 = cv::Matx33d(r1);
    cal.R2 = cv::Matx33d(r2);
    cal.P1 = cv::Matx34d(p1);
    cal.P2 = cv::Matx34d(p2);
  } else {
    const cv::Mat r = ReadMat(fs, path, {"R"}, 3, 3, true);
    const cv::Mat t = ReadMat(fs, path, {"T"}, 3, 1, true).reshape(1, 3);
    cv::Mat R1, R2, P1, P2, Q;
    cv::stereoRectify(cv::Mat(cal.K1), cal.D1, cv::Mat(cal.K2), cal.D2, cal.size_px, r, t, R1, R2,
                      P1, P2, Q, cv::CALIB_ZERO_DISPARITY, 0.0, cal.size_px);
    cal.R1 = cv::Matx33d(R1);
    cal.R2 = cv::Matx33d(R2);
    cal.P1 = cv::Matx34d(P1);
    cal.P2 = cv::Matx34d(P2);
  }
  cal.Validate();
  return cal;
}

StereoCalibration ScaleCalibration(const StereoCalibration& calibration, cv::Size target) {
  if (target.width <= 0 || target.height <= 0)
    Fail(calibration.source, "target size " + std::to_string(target.width) + "x" +
                                 std::to_string(target.height) + " is not positive");
  StereoCalibration out = calibration;
  out.D1 = calibration.D1.clone();
  out.D2 = calibration.D2.clone();
  out.size_px = target;
  const double sx = static_cast<double>(target.width) / calibration.size_px.width;
  const double sy = static_cast<double>(target.height) / calibration.size_px.height;
  for (cv::Matx33d* k : {&out.K1, &out.K2}) {
    double row0[4] = {(*k)(0, 0), (*k)(0, 1), (*k)(0, 2), 0};
    double row1[4] = {(*k)(1, 0), (*k)(1, 1), (*k)(1, 2), 0};
    ScaleProjectionRows(sx, sy, row0, row1);
    for (int i = 0; i < 3; ++i) {
      (*k)(0, i) = row0[i];
      (*k)(1, i) = row1[i];
    }
  }
  for (cv::Matx34d* p : {&out.P1, &out.P2}) ScaleProjectionRows(sx, sy, &(*p)(0, 0), &(*p)(1, 0));
  return out;
}

StereoRectifier::StereoRectifier(const StereoCalibration& calibration, cv::Size capture_size) {
  calibration.Validate();
  // A different aspect ratio means a cropped mode, which scaling cannot describe.
  const double sx = static_cast<double>(capture_size.width) / calibration.size_px.width;
  const double sy = static_cast<double>(capture_size.height) / calibration.size_px.height;
  if (std::abs(sx - sy) > 0.01 * std::max(sx, sy))
    Fail(calibration.source, "calibrated for " + std::to_string(calibration.size_px.width) + "x" +
                                 std::to_string(calibration.size_px.height) +
                                 " but the capture is " + std::to_string(capture_size.width) + "x" +
                                 std::to_string(capture_size.height) +
                                 " (another aspect ratio: calibrate at this size)");
  scaled_ = ScaleCalibration(calibration, capture_size);
  // One projection for both images (the left's), so d = u_left - u_right = f B / z.
  const cv::Matx33d common(scaled_.P1(0, 0), scaled_.P1(0, 1), scaled_.P1(0, 2), scaled_.P1(1, 0),
                           scaled_.P1(1, 1), scaled_.P1(1, 2), 0, 0, 1);
  cv::initUndistortRectifyMap(scaled_.K1, scaled_.D1, scaled_.R1, common, capture_size, CV_16SC2,
                              map1_left_, map2_left_);
  cv::initUndistortRectifyMap(scaled_.K2, scaled_.D2, scaled_.R2, common, capture_size, CV_16SC2,
                              map1_right_, map2_right_);
  model_.width_px = capture_size.width;
  model_.height_px = capture_size.height;
  model_.fx_px = common(0, 0);
  model_.fy_px = common(1, 1);
  model_.cx_px = common(0, 2);
  model_.cy_px = common(1, 2);
  model_.baseline_mm = scaled_.BaselineMm();
  model_.rectified = true;
  try {
    model_.Validate();
  } catch (const std::invalid_argument& e) {
    Fail(calibration.source, std::string("gives an unusable camera model: ") + e.what());
  }
}

void StereoRectifier::Rectify(const cv::Mat& left_raw, const cv::Mat& right_raw, cv::Mat* left,
                              cv::Mat* right) const {
  const cv::Size size(model_.width_px, model_.height_px);
  if (left_raw.size() != size || right_raw.size() != size)
    throw std::invalid_argument("StereoRectifier: raw images are " + std::to_string(left_raw.cols) +
                                "x" + std::to_string(left_raw.rows) + " and " +
                                std::to_string(right_raw.cols) + "x" +
                                std::to_string(right_raw.rows) + ", expected " +
                                std::to_string(size.width) + "x" + std::to_string(size.height));
  cv::remap(left_raw, *left, map1_left_, map2_left_, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  cv::remap(right_raw, *right, map1_right_, map2_right_, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
}

}  // namespace heed::hw
