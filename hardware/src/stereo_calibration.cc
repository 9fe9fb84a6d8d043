#include "heed/hardware/stereo_calibration.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <tinyxml2.h>
#include <yaml-cpp/yaml.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "heed/common/checked_number.h"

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

// --- The OpenCV calibration file, read with yaml-cpp or tinyxml2 -------------------------------
// OpenCV 4.6's own cv::FileStorage parser crashes or hangs on some damaged files (a 9-byte XML
// header segfaults it, a NUL after "---" loops forever, matrix headers allocate before the data
// is checked), so heed reads the few keys it needs itself, from the two formats' own parsers.

constexpr std::size_t kMaxFileBytes = 1 << 20;  // a calibration is a few kB
constexpr int kMaxMatrixSide = 16;              // the largest heed reads is 3x4 (or 1x14)

/// One top-level value: a scalar, a list of scalars, or an opencv-matrix.
struct CvValue {
  int line = 0;
  bool is_matrix = false;
  std::vector<std::string> scalars;  ///< one for a scalar, several for a list
  bool is_list = false;
  cv::Mat matrix;  ///< CV_64F rows x cols
};

struct CvFile {
  std::string path;
  std::map<std::string, CvValue> keys;

  const CvValue* Find(const char* key) const {
    const auto it = keys.find(key);
    return it == keys.end() ? nullptr : &it->second;
  }
  std::string At(const CvValue& v, const std::string& key) const {
    return path + ":" + std::to_string(v.line) + ": key '" + key + "'";
  }
};

// rows, cols and data of a matrix, checked before anything is allocated.
cv::Mat MatrixFrom(const std::string& rows_text, const std::string& cols_text,
                   const std::string& dt, const std::vector<std::string>& data,
                   const std::string& where) {
  const int rows = ParseInteger<int>(rows_text, where + ": rows", 1, kMaxMatrixSide);
  const int cols = ParseInteger<int>(cols_text, where + ": cols", 1, kMaxMatrixSide);
  if (dt != "d" && dt != "f" && dt != "i" && dt != "u" && dt != "s" && dt != "w" && dt != "c")
    Fail(where, "dt '" + dt.substr(0, 16) + "' is not a single-channel number type (d, f, i, ...)");
  if (data.size() != static_cast<std::size_t>(rows * cols))
    Fail(where, "data has " + std::to_string(data.size()) + " numbers for " + std::to_string(rows) +
                    "x" + std::to_string(cols));
  cv::Mat m(rows, cols, CV_64F);
  for (int i = 0; i < rows * cols; ++i)
    m.at<double>(i / cols, i % cols) =
        ParseFinite(data[i], where + ": data[" + std::to_string(i) + "]");
  return m;
}

CvFile ReadYaml(const std::string& text, const std::string& path) {
  // OpenCV's first line "%YAML:1.0" is not a directive yaml-cpp knows.
  std::string body = text;
  if (body.rfind("%YAML", 0) == 0) {
    const std::size_t nl = body.find('\n');
    body = nl == std::string::npos ? "" : "#" + body.substr(1);  // keep the line numbers
  }
  YAML::Node root;
  try {
    root = YAML::Load(body);
  } catch (const YAML::Exception& e) {
    Fail(path + ":" + std::to_string(e.mark.line + 1), "not valid YAML: " + e.msg);
  }
  if (!root.IsMap())
    Fail(path, std::string("the top level must be a map of keys (M1: ..., D1: ...), got ") +
                   (root.IsSequence() ? "a list"
                    : root.IsScalar() ? "a scalar"
                                      : "nothing"));
  CvFile f;
  f.path = path;
  for (const auto& kv : root) {
    if (!kv.first.IsScalar()) continue;
    const std::string key = kv.first.Scalar();
    const YAML::Node& n = kv.second;
    CvValue v;
    v.line = n.Mark().line + 1;
    const std::string where = path + ":" + std::to_string(v.line) + ": key '" + key + "'";
    if (n.IsScalar()) {
      v.scalars = {n.Scalar()};
    } else if (n.IsSequence()) {
      v.is_list = true;
      for (const auto& item : n) {
        if (!item.IsScalar()) Fail(where, "expected a list of numbers");
        v.scalars.push_back(item.Scalar());
      }
    } else if (n.IsMap()) {
      auto scalar = [&](const char* field) {
        const YAML::Node x = n[field];
        if (!x || !x.IsScalar()) Fail(where, std::string("opencv-matrix needs '") + field + "'");
        return x.Scalar();
      };
      const YAML::Node data = n["data"];
      if (!data || !data.IsSequence()) Fail(where, "opencv-matrix needs 'data: [...]'");
      // rows and cols first: nothing is read or allocated for an impossible size.
      const std::string rows = scalar("rows"), cols = scalar("cols"), dt = scalar("dt");
      ParseInteger<int>(rows, where + ": rows", 1, kMaxMatrixSide);
      ParseInteger<int>(cols, where + ": cols", 1, kMaxMatrixSide);
      std::vector<std::string> values;
      for (const auto& item : data) {
        if (!item.IsScalar() || values.size() > kMaxMatrixSide * kMaxMatrixSide)
          Fail(where, "data must be a list of at most " +
                          std::to_string(kMaxMatrixSide * kMaxMatrixSide) + " numbers");
        values.push_back(item.Scalar());
      }
      v.is_matrix = true;
      v.matrix = MatrixFrom(rows, cols, dt, values, where);
    }
    f.keys[key] = std::move(v);
  }
  return f;
}

std::vector<std::string> Words(const char* text) {
  std::vector<std::string> out;
  std::istringstream is(text == nullptr ? "" : text);
  for (std::string w; is >> w;) {
    if (out.size() > kMaxMatrixSide * kMaxMatrixSide) break;  // MatrixFrom names the count
    out.push_back(w);
  }
  return out;
}

CvFile ReadXml(const std::string& text, const std::string& path) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS)
    Fail(path + ":" + std::to_string(doc.ErrorLineNum()),
         std::string("not valid XML: ") + doc.ErrorName());
  const tinyxml2::XMLElement* root = doc.RootElement();
  if (root == nullptr || std::string(root->Name()) != "opencv_storage")
    Fail(path, "the top level must be <opencv_storage>");
  CvFile f;
  f.path = path;
  for (const tinyxml2::XMLElement* e = root->FirstChildElement(); e != nullptr;
       e = e->NextSiblingElement()) {
    const std::string key = e->Name();
    CvValue v;
    v.line = e->GetLineNum();
    const std::string where = path + ":" + std::to_string(v.line) + ": key '" + key + "'";
    const char* type = e->Attribute("type_id");
    if (type != nullptr && std::string(type) == "opencv-matrix") {
      auto child = [&](const char* field) {
        const tinyxml2::XMLElement* c = e->FirstChildElement(field);
        if (c == nullptr) Fail(where, std::string("opencv-matrix needs <") + field + ">");
        return c;
      };
      const std::vector<std::string> rows = Words(child("rows")->GetText());
      const std::vector<std::string> cols = Words(child("cols")->GetText());
      const std::vector<std::string> dt = Words(child("dt")->GetText());
      if (rows.size() != 1 || cols.size() != 1 || dt.size() != 1)
        Fail(where, "opencv-matrix needs one value in each of <rows>, <cols>, <dt>");
      ParseInteger<int>(rows[0], where + ": rows", 1, kMaxMatrixSide);
      ParseInteger<int>(cols[0], where + ": cols", 1, kMaxMatrixSide);
      v.is_matrix = true;
      v.matrix = MatrixFrom(rows[0], cols[0], dt[0], Words(child("data")->GetText()), where);
    } else {
      v.scalars = Words(e->GetText());
      v.is_list = v.scalars.size() != 1;
    }
    f.keys[key] = std::move(v);
  }
  return f;
}

CvFile ReadCvFile(const std::string& text, const std::string& path) {
  if (text.size() > kMaxFileBytes)
    Fail(path, "is " + std::to_string(text.size()) + " bytes; a stereo calibration is at most " +
                   std::to_string(kMaxFileBytes));
  if (const std::size_t nul = text.find('\0'); nul != std::string::npos)
    Fail(path + ":" + std::to_string(1 + std::count(text.begin(), text.begin() + nul, '\n')),
         "a NUL byte (offset " + std::to_string(nul) + "): not a text file");
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && text[first] == '<') return ReadXml(text, path);
  return ReadYaml(text, path);
}

cv::Mat ReadMat(const CvFile& file, std::initializer_list<const char*> names, int rows, int cols,
                bool required) {
  for (const char* name : names) {
    const CvValue* v = file.Find(name);
    if (v == nullptr) continue;
    if (!v->is_matrix) Fail(file.At(*v, name), "is not an opencv-matrix");
    const cv::Mat& m = v->matrix;
    if (rows > 0 && cols > 0 && (m.rows != rows || m.cols != cols) &&
        !(cols == 1 && m.total() == static_cast<size_t>(rows)))
      Fail(file.At(*v, name), "is " + std::to_string(m.rows) + "x" + std::to_string(m.cols) +
                                  ", expected " + std::to_string(rows) + "x" +
                                  std::to_string(cols));
    return m.clone();
  }
  if (required) {
    std::string list;
    for (const char* n : names) list += std::string(list.empty() ? "'" : " or '") + n + "'";
    Fail(file.path, "missing key " + list);
  }
  return {};
}

cv::Mat ReadDistortion(const CvFile& file, const char* name) {
  cv::Mat d = ReadMat(file, {name}, 0, 0, true);
  d = d.reshape(1, 1);
  const int n = d.cols;
  if (n != 4 && n != 5 && n != 8 && n != 12 && n != 14)
    Fail(file.At(*file.Find(name), name),
         "has " + std::to_string(n) + " coefficients, expected 4, 5, 8, 12 or 14");
  return d;
}

int ReadSide(const CvFile& file, const CvValue& v, const std::string& key,
             const std::string& text) {
  return ParseInteger<int>(text, file.At(v, key), 1, 1 << 16);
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

StereoCalibration ParseOpenCvStereoCalibration(const std::string& text, const std::string& path) {
  const CvFile file = ReadCvFile(text, path);
  StereoCalibration cal;
  cal.source = path;
  const CvValue* w = file.Find("image_width");
  const CvValue* h = file.Find("image_height");
  const CvValue* size = file.Find("image_size");
  if (w != nullptr || h != nullptr) {
    if (w == nullptr || h == nullptr || w->is_matrix || h->is_matrix || w->scalars.size() != 1 ||
        h->scalars.size() != 1)
      Fail(path, "keys 'image_width' and 'image_height' must both be integers");
    cal.size_px = {ReadSide(file, *w, "image_width", w->scalars[0]),
                   ReadSide(file, *h, "image_height", h->scalars[0])};
  } else if (size != nullptr) {
    if (size->is_matrix || size->scalars.size() != 2)
      Fail(file.At(*size, "image_size"), "must be [width, height]");
    cal.size_px = {ReadSide(file, *size, "image_size", size->scalars[0]),
                   ReadSide(file, *size, "image_size", size->scalars[1])};
  } else {
    Fail(path,
         "missing key 'image_width'/'image_height' (or 'image_size'): the size the "
         "calibration refers to");
  }
  cal.K1 = cv::Matx33d(ReadMat(file, {"M1", "K1"}, 3, 3, true));
  cal.K2 = cv::Matx33d(ReadMat(file, {"M2", "K2"}, 3, 3, true));
  cal.D1 = ReadDistortion(file, "D1");
  cal.D2 = ReadDistortion(file, "D2");
  const cv::Mat r1 = ReadMat(file, {"R1"}, 3, 3, false);
  const cv::Mat r2 = ReadMat(file, {"R2"}, 3, 3, false);
  const cv::Mat p1 = ReadMat(file, {"P1"}, 3, 4, false);
  const cv::Mat p2 = ReadMat(file, {"P2"}, 3, 4, false);
  if (!r1.empty() && !r2.empty() && !p1.empty() && !p2.empty()) {
    cal.R1 = cv::Matx33d(r1);
    cal.R2 = cv::Matx33d(r2);
    cal.P1 = cv::Matx34d(p1);
    cal.P2 = cv::Matx34d(p2);
  } else {
    const cv::Mat r = ReadMat(file, {"R"}, 3, 3, true);
    const cv::Mat t = ReadMat(file, {"T"}, 3, 1, true).reshape(1, 3);
    // Intrinsics are checked first: stereoRectify divides by them.
    for (const auto& [name, k] :
         {std::pair<const char*, const cv::Matx33d*>{"M1", &cal.K1}, {"M2", &cal.K2}})
      if (!((*k)(0, 0) > 0) || !((*k)(1, 1) > 0))
        Fail(path, std::string(name) + " has no positive focal length");
    cv::Mat R1, R2, P1, P2, Q;
    try {
      cv::stereoRectify(cv::Mat(cal.K1), cal.D1, cv::Mat(cal.K2), cal.D2, cal.size_px, r, t, R1, R2,
                        P1, P2, Q, cv::CALIB_ZERO_DISPARITY, 0.0, cal.size_px);
    } catch (const cv::Exception& e) {
      Fail(path, std::string("R and T give no rectification: ") + e.what());
    }
    cal.R1 = cv::Matx33d(R1);
    cal.R2 = cv::Matx33d(R2);
    cal.P1 = cv::Matx34d(P1);
    cal.P2 = cv::Matx34d(P2);
  }
  cal.Validate();
  return cal;
}

StereoCalibration LoadOpenCvStereoCalibration(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, "cannot open OpenCV stereo calibration file");
  std::string text;
  char buf[4096];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    text.append(buf, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxFileBytes) break;  // ReadCvFile names the size
  }
  return ParseOpenCvStereoCalibration(text, path);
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
