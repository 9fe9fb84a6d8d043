#include "heed/hardware/stereo_calibrate.h"

#include <glob.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace heed::hw {

namespace {

[[noreturn]] void Fail(const std::string& what) { throw std::invalid_argument(what); }

std::string Num(double v, int precision = 3) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(precision);
  os << v;
  return os.str();
}

std::string SizeText(cv::Size s) {
  return std::to_string(s.width) + "x" + std::to_string(s.height);
}

std::string BaseName(const std::string& path) {
  return std::filesystem::path(path).filename().string();
}

// The last run of digits in a file's stem ("left07.jpg" -> 7), or -1 when it has none.
long long FrameNumber(const std::string& path) {
  const std::string stem = std::filesystem::path(path).stem().string();
  size_t end = stem.size();
  while (end > 0 && !std::isdigit(static_cast<unsigned char>(stem[end - 1]))) --end;
  size_t begin = end;
  while (begin > 0 && std::isdigit(static_cast<unsigned char>(stem[begin - 1]))) --begin;
  if (begin == end || end - begin > 15) return -1;
  return std::stoll(stem.substr(begin, end - begin));
}

// Natural order: runs of digits compare as numbers.
bool NaturalLess(const std::string& a, const std::string& b) {
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit(static_cast<unsigned char>(a[i])) &&
        std::isdigit(static_cast<unsigned char>(b[j]))) {
      size_t ie = i, je = j;
      while (ie < a.size() && std::isdigit(static_cast<unsigned char>(a[ie]))) ++ie;
      while (je < b.size() && std::isdigit(static_cast<unsigned char>(b[je]))) ++je;
      std::string na = a.substr(i, ie - i), nb = b.substr(j, je - j);
      na.erase(0, std::min(na.find_first_not_of('0'), na.size()));
      nb.erase(0, std::min(nb.find_first_not_of('0'), nb.size()));
      if (na.size() != nb.size()) return na.size() < nb.size();
      if (na != nb) return na < nb;
      i = ie;
      j = je;
      continue;
    }
    if (a[i] != b[j]) return a[i] < b[j];
    ++i;
    ++j;
  }
  return a.size() - i < b.size() - j;
}

std::vector<cv::Point3f> BoardPoints(const ChessboardSpec& board) {
  std::vector<cv::Point3f> points;
  for (int r = 0; r < board.inner_corners.height; ++r)
    for (int c = 0; c < board.inner_corners.width; ++c)
      points.emplace_back(static_cast<float>(c * board.square_mm),
                          static_cast<float>(r * board.square_mm), 0.0f);
  return points;
}

std::string PairName(const std::string& left, const std::string& right) {
  return BaseName(left) + " / " + BaseName(right);
}

std::string JoinList(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& s : items) out += (out.empty() ? "" : "; ") + s;
  return out;
}

cv::Matx33d CommonProjection(const StereoCalibration& cal) {
  return cv::Matx33d(cal.P1(0, 0), cal.P1(0, 1), cal.P1(0, 2), cal.P1(1, 0), cal.P1(1, 1),
                     cal.P1(1, 2), 0, 0, 1);
}

// Rectified corners of one image, in the one projection StereoRectifier maps both images into.
std::vector<cv::Point2f> RectifyPoints(const std::vector<cv::Point2f>& points, const cv::Matx33d& K,
                                       const cv::Mat& D, const cv::Matx33d& R,
                                       const cv::Matx33d& P) {
  std::vector<cv::Point2f> out;
  // Iterated to convergence: the default 5 iterations leave pixels of error near strongly
  // distorted image corners.
  cv::undistortPoints(
      points, out, K, D, R, P,
      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 200, 1e-10));
  return out;
}

// k3 stays 0 (D still holds 5 coefficients): a free k3 fits the board's extent and blows up
// beyond it, and stereoRectify's crop (alpha 0) then zooms into a small valid centre (with 8 of
// opencv-doc's pairs: f 1062 px instead of 520, the principal point outside the image).
constexpr int kIntrinsicFlags = cv::CALIB_FIX_K3;

// The board's corners as OpenCV's calibration takes them: the board's points once per pair, and
// the corners found in each left and each right image.
struct BoardViews {
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> left, right;
};

BoardViews BoardViewsOf(const std::vector<DetectedPair>& pairs, const ChessboardSpec& board) {
  BoardViews v;
  v.object.assign(pairs.size(), BoardPoints(board));
  for (const DetectedPair& p : pairs) {
    v.left.push_back(p.left_corners);
    v.right.push_back(p.right_corners);
  }
  return v;
}

// One calibration run on `pairs`; per-pair errors filled.
StereoCalibrateResult RunCalibration(const std::vector<DetectedPair>& pairs,
                                     const ChessboardSpec& board, cv::Size size) {
  const BoardViews views = BoardViewsOf(pairs, board);
  const auto& [object, left, right] = views;
  // Each camera alone first (a good start), then both together refining everything.
  cv::Mat K1, D1, K2, D2, rvecs, tvecs;
  cv::calibrateCamera(object, left, size, K1, D1, rvecs, tvecs, kIntrinsicFlags);
  cv::calibrateCamera(object, right, size, K2, D2, rvecs, tvecs, kIntrinsicFlags);
  cv::Mat R, T, E, F, per_view;
  const double rms = cv::stereoCalibrate(
      object, left, right, K1, D1, K2, D2, size, R, T, E, F, per_view,
      cv::CALIB_USE_INTRINSIC_GUESS | kIntrinsicFlags,
      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-6));
  cv::Mat R1, R2, P1, P2, Q;
  cv::stereoRectify(K1, D1, K2, D2, size, R, T, R1, R2, P1, P2, Q, cv::CALIB_ZERO_DISPARITY, 0.0,
                    size);

  StereoCalibrateResult result;
  StereoCalibration& cal = result.calibration;
  cal.source = "heed calibrate";
  cal.size_px = size;
  cal.K1 = cv::Matx33d(K1);
  cal.K2 = cv::Matx33d(K2);
  D1.convertTo(cal.D1, CV_64F);
  D2.convertTo(cal.D2, CV_64F);
  cal.D1 = cal.D1.reshape(1, 1);
  cal.D2 = cal.D2.reshape(1, 1);
  cal.R1 = cv::Matx33d(R1);
  cal.R2 = cv::Matx33d(R2);
  cal.P1 = cv::Matx34d(P1);
  cal.P2 = cv::Matx34d(P2);
  result.R = cv::Matx33d(R);
  result.T_mm = cv::Vec3d(T.at<double>(0), T.at<double>(1), T.at<double>(2));
  result.rms_px = rms;

  // Epipolar error after rectification: rows of the same corner in both images.
  const cv::Matx33d common = CommonProjection(cal);
  double sum = 0.0, worst = 0.0;
  size_t count = 0;
  for (size_t i = 0; i < pairs.size(); ++i) {
    const auto l = RectifyPoints(pairs[i].left_corners, cal.K1, cal.D1, cal.R1, common);
    const auto r = RectifyPoints(pairs[i].right_corners, cal.K2, cal.D2, cal.R2, common);
    PairError e;
    e.left_name = pairs[i].left_name;
    e.right_name = pairs[i].right_name;
    e.rms_left_px = per_view.at<double>(static_cast<int>(i), 0);
    e.rms_right_px = per_view.at<double>(static_cast<int>(i), 1);
    double pair_sum = 0.0;
    for (size_t k = 0; k < l.size(); ++k) {
      const double d = std::abs(static_cast<double>(l[k].y) - r[k].y);
      pair_sum += d;
      e.epipolar_max_px = std::max(e.epipolar_max_px, d);
    }
    e.epipolar_mean_px = pair_sum / static_cast<double>(l.size());
    e.left_corners = pairs[i].left_corners;
    sum += pair_sum;
    count += l.size();
    worst = std::max(worst, e.epipolar_max_px);
    result.pairs.push_back(e);
  }
  result.epipolar_mean_px = count > 0 ? sum / static_cast<double>(count) : 0.0;
  result.epipolar_max_px = worst;
  return result;
}

double Median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// Pairs whose two board poses (each camera calibrated alone, then solvePnP per image) imply a
// right-from-left transform far from the median of all pairs: the images were not taken at the
// same moment. Independent of the joint calibration, which such pairs would spoil.
std::vector<std::pair<size_t, std::string>> PoseOutliers(const std::vector<DetectedPair>& pairs,
                                                         const ChessboardSpec& board,
                                                         cv::Size size) {
  const BoardViews views = BoardViewsOf(pairs, board);
  const auto& [object, left, right] = views;
  cv::Mat K1, D1, K2, D2;
  std::vector<cv::Mat> rl, tl, rr, tr;
  cv::calibrateCamera(object, left, size, K1, D1, rl, tl, kIntrinsicFlags);
  cv::calibrateCamera(object, right, size, K2, D2, rr, tr, kIntrinsicFlags);
  std::vector<cv::Vec3d> t(pairs.size()), r(pairs.size());
  for (size_t i = 0; i < pairs.size(); ++i) {
    cv::Matx33d Rl, Rr;
    cv::Rodrigues(rl[i], Rl);
    cv::Rodrigues(rr[i], Rr);
    const cv::Matx33d R = Rr * Rl.t();  // right from left
    t[i] = cv::Vec3d(tr[i]) - R * cv::Vec3d(tl[i]);
    cv::Rodrigues(R, r[i]);
  }
  cv::Vec3d t_med, r_med;
  for (int k = 0; k < 3; ++k) {
    std::vector<double> tk, rk;
    for (size_t i = 0; i < pairs.size(); ++i) {
      tk.push_back(t[i][k]);
      rk.push_back(r[i][k]);
    }
    t_med[k] = Median(tk);
    r_med[k] = Median(rk);
  }
  const double t_limit_mm = 0.25 * cv::norm(t_med);
  const double r_limit_rad = 5.0 * CV_PI / 180.0;
  std::vector<std::pair<size_t, std::string>> out;
  for (size_t i = 0; i < pairs.size(); ++i) {
    const double dt = cv::norm(t[i] - t_med), dr = cv::norm(r[i] - r_med);
    if (dt > t_limit_mm || dr > r_limit_rad)
      out.emplace_back(i, PairName(pairs[i].left_name, pairs[i].right_name) + " (right camera " +
                              Num(dt, 1) + " mm and " + Num(dr * 180.0 / CV_PI, 1) +
                              " deg from where the other pairs put it)");
  }
  return out;
}

// Pairs whose error says they do not show one pose in both images.
std::vector<size_t> Outliers(const StereoCalibrateResult& r, const StereoCalibrateOptions& o) {
  std::vector<double> errors;
  for (const PairError& e : r.pairs) errors.push_back(std::max(e.rms_left_px, e.rms_right_px));
  std::vector<double> sorted = errors;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2),
                   sorted.end());
  const double median = sorted[sorted.size() / 2];
  const double limit = std::max(o.outlier_factor * median, o.outlier_floor_px);
  std::vector<size_t> out;
  for (size_t i = 0; i < errors.size(); ++i)
    if (errors[i] > limit) out.push_back(i);
  return out;
}

}  // namespace

void ChessboardSpec::Validate() const {
  if (inner_corners.width < 2 || inner_corners.height < 2)
    Fail("board " + SizeText(inner_corners) + ": expected at least 2x2 inner corners");
  if (inner_corners.width == inner_corners.height)
    Fail("board " + SizeText(inner_corners) +
         ": a square corner grid is ambiguous (its corners can be found rotated by 90 degrees); "
         "use a board with different counts, e.g. 9x6");
  if (!(square_mm > 0) || !std::isfinite(square_mm))
    Fail("square size " + Num(square_mm) + " mm: expected a positive number");
}

void StereoCalibrateOptions::Validate() const {
  if (min_pairs < 3) Fail("min_pairs = " + std::to_string(min_pairs) + ": expected at least 3");
  if (!(outlier_factor > 1)) Fail("outlier_factor must be above 1");
  if (!(outlier_floor_px > 0)) Fail("outlier_floor_px must be positive");
  if (!(max_rms_px > 0)) Fail("max_rms_px must be positive");
}

cv::Size ParseBoardSize(const std::string& text) {
  const size_t x = text.find_first_of("xX");
  int w = 0, h = 0;
  size_t used_w = 0, used_h = 0;
  try {
    if (x == std::string::npos) throw std::invalid_argument("");
    const std::string a = text.substr(0, x), b = text.substr(x + 1);
    w = std::stoi(a, &used_w);
    h = std::stoi(b, &used_h);
    if (used_w != a.size() || used_h != b.size()) throw std::invalid_argument("");
  } catch (const std::exception&) {
    Fail("board '" + text + "': expected inner corners as COLUMNSxROWS, e.g. 9x6");
  }
  return {w, h};
}

std::vector<cv::Point2f> FindChessboard(const cv::Mat& image, cv::Size inner_corners) {
  cv::Mat gray;
  if (image.channels() == 3)
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  else if (image.channels() == 4)
    cv::cvtColor(image, gray, cv::COLOR_BGRA2GRAY);
  else
    gray = image;
  std::vector<cv::Point2f> corners;
  // The sector-based detector first: its corners are markedly more accurate (on OpenCV's own
  // stereo set the worst rectified row error drops from 3.7 px to 1.2 px). The classic detector
  // with cornerSubPix finds boards it misses (strong blur, small boards).
  if (cv::findChessboardCornersSB(gray, inner_corners, corners,
                                  cv::CALIB_CB_ACCURACY | cv::CALIB_CB_NORMALIZE_IMAGE))
    return corners;
  corners.clear();
  const bool found = cv::findChessboardCorners(
      gray, inner_corners, corners, cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE);
  if (!found) return {};
  // The refinement window must stay inside one square: half of the closest corner spacing.
  double spacing = 1e9;
  for (int r = 0; r < inner_corners.height; ++r)
    for (int c = 0; c < inner_corners.width; ++c) {
      const size_t i = static_cast<size_t>(r * inner_corners.width + c);
      if (c + 1 < inner_corners.width)
        spacing = std::min(spacing, cv::norm(corners[i + 1] - corners[i]));
      if (r + 1 < inner_corners.height)
        spacing = std::min(spacing, cv::norm(corners[i + inner_corners.width] - corners[i]));
    }
  const int half = std::clamp(static_cast<int>(spacing * 0.5) - 1, 2, 11);
  cv::cornerSubPix(gray, corners, cv::Size(half, half), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 30, 0.01));
  return corners;
}

std::vector<DetectedPair> DetectPairs(const std::vector<CalibrationPair>& pairs,
                                      const ChessboardSpec& board, cv::Size* image_size,
                                      std::vector<std::string>* rejected) {
  board.Validate();
  if (pairs.empty()) Fail("no image pairs given");
  // Sizes: both sides and every pair alike.
  const cv::Size size = pairs[0].left.size();
  std::vector<std::string> bad_size, out_of_order;
  for (const CalibrationPair& p : pairs) {
    if (p.left.empty() || p.right.empty())
      Fail(PairName(p.left_name, p.right_name) + ": an image is empty");
    if (p.left.size() != size || p.right.size() != size)
      bad_size.push_back(BaseName(p.left_name) + " is " + SizeText(p.left.size()) + ", " +
                         BaseName(p.right_name) + " is " + SizeText(p.right.size()));
    const long long nl = FrameNumber(p.left_name), nr = FrameNumber(p.right_name);
    if (nl >= 0 && nr >= 0 && nl != nr) out_of_order.push_back(PairName(p.left_name, p.right_name));
  }
  if (!bad_size.empty())
    Fail("image sizes differ (every image must be " + SizeText(size) + " like " +
         BaseName(pairs[0].left_name) + "): " + JoinList(bad_size));
  if (!out_of_order.empty())
    Fail("pairs out of order (the frame numbers of left and right differ): " +
         JoinList(out_of_order));

  std::vector<DetectedPair> found;
  const std::string board_text = SizeText(board.inner_corners);
  for (const CalibrationPair& p : pairs) {
    DetectedPair d{p.left_name, p.right_name, FindChessboard(p.left, board.inner_corners),
                   FindChessboard(p.right, board.inner_corners)};
    if (d.left_corners.empty() || d.right_corners.empty()) {
      std::string missing;
      if (d.left_corners.empty()) missing = BaseName(p.left_name);
      if (d.right_corners.empty())
        missing += (missing.empty() ? "" : " and ") + BaseName(p.right_name);
      if (rejected) rejected->push_back(missing + ": no " + board_text + " board found");
      continue;
    }
    // The corner order of a non-square grid is known up to a half turn; align right to left.
    const cv::Point2f dl = d.left_corners.back() - d.left_corners.front();
    const cv::Point2f dr = d.right_corners.back() - d.right_corners.front();
    if (dl.dot(dr) < 0) std::reverse(d.right_corners.begin(), d.right_corners.end());
    found.push_back(std::move(d));
  }
  if (image_size) *image_size = size;
  return found;
}

StereoCalibrateResult CalibrateStereo(const std::vector<DetectedPair>& pairs,
                                      const ChessboardSpec& board, cv::Size image_size,
                                      const StereoCalibrateOptions& options,
                                      std::vector<std::string> rejected) {
  board.Validate();
  options.Validate();
  auto too_few = [&](size_t n) {
    std::string msg = std::to_string(n) + " usable pair" + (n == 1 ? "" : "s") +
                      " (board found in both images), need at least " +
                      std::to_string(options.min_pairs);
    if (!rejected.empty()) msg += "; rejected: " + JoinList(rejected);
    Fail(msg);
  };
  if (static_cast<int>(pairs.size()) < options.min_pairs) too_few(pairs.size());

  // Pairs taken at different moments (out of order, or the board moved between the shots).
  std::vector<DetectedPair> usable;
  {
    const auto bad = PoseOutliers(pairs, board, image_size);
    std::vector<std::string> names;
    for (const auto& [i, text] : bad) names.push_back(text);
    if (!bad.empty() && !options.drop_outliers)
      Fail("these pairs do not agree with the others on one stereo rig: " + JoinList(names) +
           ": are the pairs out of order, or did the board move between the left and right "
           "shots?");
    for (size_t i = 0; i < pairs.size(); ++i) {
      auto it = std::find_if(bad.begin(), bad.end(), [i](const auto& b) { return b.first == i; });
      if (it == bad.end())
        usable.push_back(pairs[i]);
      else
        rejected.push_back(it->second + ": not one moment in both images");
    }
    if (static_cast<int>(usable.size()) < options.min_pairs) too_few(usable.size());
  }

  StereoCalibrateResult result = RunCalibration(usable, board, image_size);
  std::vector<size_t> outliers = Outliers(result, options);
  if (!outliers.empty() && options.drop_outliers) {
    const std::vector<DetectedPair> pairs = usable;
    std::vector<DetectedPair> kept;
    for (size_t i = 0; i < pairs.size(); ++i) {
      if (std::find(outliers.begin(), outliers.end(), i) != outliers.end()) {
        const PairError& e = result.pairs[i];
        rejected.push_back(PairName(e.left_name, e.right_name) + ": reprojection error " +
                           Num(std::max(e.rms_left_px, e.rms_right_px)) +
                           " px (the two images do not show one board pose)");
      } else {
        kept.push_back(pairs[i]);
      }
    }
    if (static_cast<int>(kept.size()) < options.min_pairs) too_few(kept.size());
    result = RunCalibration(kept, board, image_size);
    outliers = Outliers(result, options);
  }
  if (!outliers.empty() || result.rms_px > options.max_rms_px) {
    std::vector<std::string> names;
    if (outliers.empty()) {  // all bad alike: name the worst
      std::vector<size_t> order(result.pairs.size());
      for (size_t i = 0; i < order.size(); ++i) order[i] = i;
      auto err = [&](size_t i) {
        return std::max(result.pairs[i].rms_left_px, result.pairs[i].rms_right_px);
      };
      std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return err(a) > err(b); });
      order.resize(std::min<size_t>(3, order.size()));
      outliers = order;
    }
    for (size_t i : outliers) {
      const PairError& e = result.pairs[i];
      names.push_back(PairName(e.left_name, e.right_name) + " " +
                      Num(std::max(e.rms_left_px, e.rms_right_px)) + " px");
    }
    Fail("the pairs do not agree on one stereo rig (overall RMS " + Num(result.rms_px) +
         " px, limit " + Num(options.max_rms_px) + " px; worst pairs: " + JoinList(names) +
         "): are the pairs out of order, or did the board move between the left and right "
         "shots?");
  }
  result.rejected = std::move(rejected);
  result.calibration.Validate();
  result.baseline_mm = result.calibration.BaselineMm();
  // The rectified camera must be one heed can use (a principal point inside the image ...).
  try {
    StereoRectifier check(result.calibration, image_size);
  } catch (const std::invalid_argument& e) {
    Fail(std::string("the calibration does not rectify to a usable camera (") + e.what() +
         "): add pairs with the board near the corners and edges of both images");
  }
  return result;
}

void WriteOpenCvStereoCalibration(const StereoCalibrateResult& result, const std::string& path) {
  const StereoCalibration& c = result.calibration;
  cv::FileStorage fs;
  try {
    if (!fs.open(path, cv::FileStorage::WRITE)) Fail(path + ": cannot write");
  } catch (const cv::Exception& e) {
    Fail(path + ": cannot write (" + e.what() + ")");
  }
  fs.writeComment(
      "heed calibrate: stereo calibration (hardware/README.md, keys as "
      "LoadOpenCvStereoCalibration reads them; T in mm)");
  fs << "image_width" << c.size_px.width << "image_height" << c.size_px.height;
  fs << "M1" << cv::Mat(c.K1) << "D1" << c.D1 << "M2" << cv::Mat(c.K2) << "D2" << c.D2;
  fs << "R" << cv::Mat(result.R) << "T" << cv::Mat(result.T_mm);
  fs << "R1" << cv::Mat(c.R1) << "R2" << cv::Mat(c.R2) << "P1" << cv::Mat(c.P1) << "P2"
     << cv::Mat(c.P2);
  fs << "rms_px" << result.rms_px << "epipolar_mean_px" << result.epipolar_mean_px
     << "epipolar_max_px" << result.epipolar_max_px << "baseline_mm" << result.baseline_mm
     << "pairs" << static_cast<int>(result.pairs.size());
  fs.release();
}

SvsParams SvsParamsFromCalibration(const StereoCalibrateResult& result) {
  const StereoCalibration& c = result.calibration;
  SvsParams p;
  p.version = "4.4";
  auto camera = [&](const cv::Matx33d& K, const cv::Mat& D, const cv::Matx33d& R,
                    const cv::Matx34d& P, const char* name) {
    if (K(0, 1) != 0.0)
      Fail(std::string("the ") + name + " camera matrix has skew " + Num(K(0, 1), 6) +
           ", which SVS cannot store");
    if (D.total() > 5)
      Fail(std::string("the ") + name + " distortion has " + std::to_string(D.total()) +
           " coefficients; SVS stores 5 (k1 k2 p1 p2 k3)");
    SvsCamera s;
    s.pwidth_px = c.size_px.width;
    s.pheight_px = c.size_px.height;
    s.f_px = K(0, 0);
    s.fy_px = K(1, 1);
    s.cx_px = K(0, 2);
    s.cy_px = K(1, 2);
    auto d = [&](int i) { return i < static_cast<int>(D.total()) ? D.at<double>(i) : 0.0; };
    s.kappa1 = d(0);
    s.kappa2 = d(1);
    s.tau1 = d(2);
    s.tau2 = d(3);
    s.kappa3 = d(4);
    s.rect = R;
    s.proj = P;
    return s;
  };
  p.left = camera(c.K1, c.D1, c.R1, c.P1, "left");
  p.right = camera(c.K2, c.D2, c.R2, c.P2, "right");
  cv::Vec3d rvec;
  cv::Rodrigues(cv::Mat(result.R), rvec);
  p.external = {result.T_mm[0], result.T_mm[1], result.T_mm[2], rvec[0], rvec[1], rvec[2]};
  return p;
}

std::vector<std::string> GlobFiles(const std::string& pattern) {
  glob_t g{};
  const int rc = glob(pattern.c_str(), 0, nullptr, &g);
  std::vector<std::string> files;
  if (rc == 0)
    for (size_t i = 0; i < g.gl_pathc; ++i) files.emplace_back(g.gl_pathv[i]);
  globfree(&g);
  if (files.empty()) Fail("'" + pattern + "': no file matches");
  std::sort(files.begin(), files.end(), NaturalLess);
  return files;
}

std::vector<CalibrationPair> ReadImagePairs(const std::vector<std::string>& left_files,
                                            const std::vector<std::string>& right_files) {
  if (left_files.size() != right_files.size()) {
    const auto& more = left_files.size() > right_files.size() ? left_files : right_files;
    std::vector<std::string> extra;
    for (size_t i = std::min(left_files.size(), right_files.size()); i < more.size(); ++i)
      extra.push_back(BaseName(more[i]));
    Fail(std::to_string(left_files.size()) + " left images but " +
         std::to_string(right_files.size()) + " right images; unpaired: " + JoinList(extra));
  }
  std::vector<CalibrationPair> pairs;
  for (size_t i = 0; i < left_files.size(); ++i) {
    CalibrationPair p{left_files[i], right_files[i], cv::imread(left_files[i]),
                      cv::imread(right_files[i])};
    for (const auto& [mat, name] :
         {std::pair{&p.left, &left_files[i]}, {&p.right, &right_files[i]}})
      if (mat->empty()) Fail(*name + ": cannot read the image");
    pairs.push_back(std::move(p));
  }
  return pairs;
}

CoverageGrid::CoverageGrid(cv::Size image_size, int cells_x, int cells_y)
    : size_(image_size),
      cells_x_(cells_x),
      cells_y_(cells_y),
      covered_(static_cast<size_t>(cells_x * cells_y), false) {
  if (image_size.width <= 0 || image_size.height <= 0 || cells_x <= 0 || cells_y <= 0)
    Fail("coverage grid: image size and cell counts must be positive");
}

namespace {

struct BoardShape {
  std::vector<size_t> cells;
  double area = 0.0;
  cv::Vec3d pose;  // top/bottom side ratio, left/right side ratio, top edge angle (rad)
};

// Cells a board touches, its apparent area (distance) and the ratio of its two horizontal side
// lengths (tilt).
BoardShape Shape(const std::vector<cv::Point2f>& corners, cv::Size inner, cv::Size size,
                 int cells_x, int cells_y) {
  BoardShape s;
  for (const cv::Point2f& p : corners) {
    const int cx = std::clamp(static_cast<int>(p.x * cells_x / size.width), 0, cells_x - 1);
    const int cy = std::clamp(static_cast<int>(p.y * cells_y / size.height), 0, cells_y - 1);
    s.cells.push_back(static_cast<size_t>(cy * cells_x + cx));
  }
  const size_t w = static_cast<size_t>(inner.width);
  const cv::Point2f a = corners[0], b = corners[w - 1], c = corners.back(),
                    d = corners[corners.size() - w];
  s.area = std::abs(cv::contourArea(std::vector<cv::Point2f>{a, b, c, d})) /
           (static_cast<double>(size.width) * size.height);
  const double top = cv::norm(b - a), bottom = cv::norm(c - d);
  const double left = cv::norm(d - a), right = cv::norm(c - b);
  s.pose = cv::Vec3d(bottom > 0 ? top / bottom : 1.0, right > 0 ? left / right : 1.0,
                     std::atan2(b.y - a.y, b.x - a.x));
  return s;
}

}  // namespace

bool CoverageGrid::Adds(const std::vector<cv::Point2f>& corners, cv::Size inner) const {
  if (corners.size() != static_cast<size_t>(inner.area()) || inner.width < 2) return false;
  const BoardShape s = Shape(corners, inner, size_, cells_x_, cells_y_);
  for (size_t c : s.cells)
    if (!covered_[c]) return true;
  // A known place: new only at another distance (area), tilt (side ratios) or roll (angle).
  for (const auto& [area, pose] : shapes_)
    if (std::abs(s.area - area) <= 0.15 * area && std::abs(s.pose[0] - pose[0]) <= 0.1 &&
        std::abs(s.pose[1] - pose[1]) <= 0.1 && std::abs(s.pose[2] - pose[2]) <= 0.17)
      return false;
  return true;
}

bool CoverageGrid::Offer(const std::vector<cv::Point2f>& corners, cv::Size inner) {
  if (!Adds(corners, inner)) return false;
  const BoardShape s = Shape(corners, inner, size_, cells_x_, cells_y_);
  for (size_t c : s.cells) covered_[c] = true;
  shapes_.emplace_back(s.area, s.pose);
  return true;
}

double CoverageGrid::CoveredFraction() const {
  return static_cast<double>(std::count(covered_.begin(), covered_.end(), true)) /
         static_cast<double>(covered_.size());
}

cv::Mat CoverageGrid::Mask() const {
  cv::Mat mask(size_, CV_8UC1, cv::Scalar(0));
  for (int cy = 0; cy < cells_y_; ++cy)
    for (int cx = 0; cx < cells_x_; ++cx)
      if (covered_[static_cast<size_t>(cy * cells_x_ + cx)])
        mask(cv::Rect(cx * size_.width / cells_x_, cy * size_.height / cells_y_,
                      (cx + 1) * size_.width / cells_x_ - cx * size_.width / cells_x_,
                      (cy + 1) * size_.height / cells_y_ - cy * size_.height / cells_y_))
            .setTo(255);
  return mask;
}

CapturedPairs CapturePairs(StereoCamera& camera, const ChessboardSpec& board,
                           const CaptureOptions& options,
                           const std::function<void(const StereoFrame&, int, bool)>& progress,
                           const std::function<bool()>& stop) {
  board.Validate();
  if (options.target_pairs < 1 || options.every_nth < 1 || options.max_frames < 0)
    Fail("capture: target_pairs and every_nth must be at least 1, max_frames at least 0");
  CapturedPairs out;
  StereoFrame frame;
  const std::string name = camera.Describe();
  // Pairs are named by frame number ("frame 000012 (left)"), never by the device path.
  for (int n = 0; static_cast<int>(out.pairs.size()) < options.target_pairs; ++n) {
    if (options.max_frames > 0 && n >= options.max_frames) break;
    if (stop && stop()) break;
    if (!camera.Grab(&frame)) break;
    if (n % options.every_nth != 0) continue;
    if (frame.left_bgr.empty() || frame.right_bgr.empty())
      throw std::runtime_error(name + ": frame " + std::to_string(n) +
                               " lacks a left or right image");
    if (out.image_size.area() == 0) {
      out.image_size = frame.left_bgr.size();
      out.coverage = CoverageGrid(out.image_size);
    }
    if (frame.left_bgr.size() != out.image_size || frame.right_bgr.size() != out.image_size)
      throw std::runtime_error(
          name + ": frame " + std::to_string(n) + " is " + SizeText(frame.left_bgr.size()) + " / " +
          SizeText(frame.right_bgr.size()) + ", the first was " + SizeText(out.image_size));
    bool taken = false;
    // The left board first; the right one is looked for only when the pair would add coverage.
    auto left = FindChessboard(frame.left_bgr, board.inner_corners);
    if (out.coverage.Adds(left, board.inner_corners)) {
      auto right = FindChessboard(frame.right_bgr, board.inner_corners);
      if (!right.empty()) {
        const cv::Point2f dl = left.back() - left.front(), dr = right.back() - right.front();
        if (dl.dot(dr) < 0) std::reverse(right.begin(), right.end());
        out.coverage.Offer(left, board.inner_corners);
        char tag[32];
        std::snprintf(tag, sizeof tag, "frame %06d", n);
        out.pairs.push_back({std::string(tag) + " (left)", std::string(tag) + " (right)",
                             frame.left_bgr.clone(), frame.right_bgr.clone()});
        out.detected.push_back(
            {out.pairs.back().left_name, out.pairs.back().right_name, left, right});
        taken = true;
      }
    }
    if (progress) progress(frame, static_cast<int>(out.pairs.size()), taken);
  }
  return out;
}

std::string CalibrationSummary(const StereoCalibrateResult& r) {
  const StereoCalibration& c = r.calibration;
  std::ostringstream os;
  os << r.pairs.size() << " pairs at " << SizeText(c.size_px) << "\n";
  os << "  RMS reprojection error   " << Num(r.rms_px) << " px\n";
  os << "  epipolar error (rectified) mean " << Num(r.epipolar_mean_px) << " px, max "
     << Num(r.epipolar_max_px) << " px\n";
  os << "  baseline                 " << Num(r.baseline_mm, 2) << " mm\n";
  os << "  focal lengths            left " << Num(c.K1(0, 0), 1) << " x " << Num(c.K1(1, 1), 1)
     << " px, right " << Num(c.K2(0, 0), 1) << " x " << Num(c.K2(1, 1), 1) << " px, rectified "
     << Num(c.P1(0, 0), 1) << " px\n";
  for (const PairError& e : r.pairs)
    os << "  " << PairName(e.left_name, e.right_name) << ": RMS " << Num(e.rms_left_px) << " / "
       << Num(e.rms_right_px) << " px, epipolar mean " << Num(e.epipolar_mean_px) << " max "
       << Num(e.epipolar_max_px) << " px\n";
  for (const std::string& s : r.rejected) os << "  rejected: " << s << "\n";
  return os.str();
}

}  // namespace heed::hw
