#include "heed/hardware/stereo_calibration.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include "source_tree.h"

namespace heed::hw {
namespace stereo_calibration_test {

using ::testing::HasSubstr;

// A known rig: two different lenses with distortion, the right camera rotated slightly and
// 90 mm to the right of the left one.
struct Rig {
  cv::Size size{640, 480};
  cv::Matx33d K1{560, 0, 318, 0, 563, 242, 0, 0, 1};
  cv::Matx33d K2{548, 0, 325, 0, 550, 236, 0, 0, 1};
  cv::Mat D1 = (cv::Mat_<double>(1, 5) << -0.12, 0.05, 0.001, -0.0008, 0.0);
  cv::Mat D2 = (cv::Mat_<double>(1, 5) << -0.10, 0.03, -0.0006, 0.0011, 0.0);
  cv::Vec3d rvec{0.004, -0.012, 0.003};  // right from left
  cv::Vec3d T_mm{-90.0, 0.6, 1.2};
  cv::Matx33d R() const {
    cv::Matx33d r;
    cv::Rodrigues(rvec, r);
    return r;
  }
};

std::string ParseOpenCvStereoCalibrationError(const std::string& text) {
  try {
    ParseOpenCvStereoCalibration(text, "c.yml");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("heed_hw_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

std::string WriteOpenCvFile(const Rig& rig, const std::string& name, bool with_rectify) {
  const std::string path = TempPath(name);
  cv::FileStorage fs(path, cv::FileStorage::WRITE);
  fs << "image_width" << rig.size.width << "image_height" << rig.size.height;
  fs << "M1" << cv::Mat(rig.K1) << "D1" << rig.D1 << "M2" << cv::Mat(rig.K2) << "D2" << rig.D2;
  fs << "R" << cv::Mat(rig.R()) << "T" << cv::Mat(rig.T_mm);
  if (with_rectify) {
    cv::Mat R1, R2, P1, P2, Q;
    cv::stereoRectify(cv::Mat(rig.K1), rig.D1, cv::Mat(rig.K2), rig.D2, rig.size, cv::Mat(rig.R()),
                      cv::Mat(rig.T_mm), R1, R2, P1, P2, Q, cv::CALIB_ZERO_DISPARITY, 0.0);
    // Shift P2's principal point: the rectifier must still use one projection for both.
    P2.at<double>(0, 2) += 7.0;
    fs << "R1" << R1 << "R2" << R2 << "P1" << P1 << "P2" << P2;
  }
  return path;
}

// Draws Gaussian dots (sigma 1.2 px) at the projections of `points` (left camera frame, mm).
cv::Mat Render(const std::vector<cv::Point3d>& points, const cv::Matx33d& R, const cv::Vec3d& t,
               const cv::Matx33d& K, const cv::Mat& D, cv::Size size) {
  cv::Vec3d rvec;
  cv::Rodrigues(R, rvec);
  std::vector<cv::Point2d> uv;
  cv::projectPoints(points, rvec, t, K, D, uv);
  cv::Mat acc(size, CV_32F, cv::Scalar(0));
  for (const cv::Point2d& p : uv)
    for (int v = static_cast<int>(p.y) - 5; v <= static_cast<int>(p.y) + 5; ++v)
      for (int u = static_cast<int>(p.x) - 5; u <= static_cast<int>(p.x) + 5; ++u)
        if (u >= 0 && v >= 0 && u < size.width && v < size.height) {
          const double d2 = (u - p.x) * (u - p.x) + (v - p.y) * (v - p.y);
          acc.at<float>(v, u) += static_cast<float>(250.0 * std::exp(-d2 / (2 * 1.2 * 1.2)));
        }
  cv::Mat gray, bgr;
  acc.convertTo(gray, CV_8U);
  cv::cvtColor(gray, bgr, cv::COLOR_GRAY2BGR);
  return bgr;
}

// Intensity centroid in a 9x9 window around `guess`.
cv::Point2d Centroid(const cv::Mat& bgr, cv::Point2d guess) {
  double sw = 0, su = 0, sv = 0;
  for (int v = static_cast<int>(std::lround(guess.y)) - 4; v <= std::lround(guess.y) + 4; ++v)
    for (int u = static_cast<int>(std::lround(guess.x)) - 4; u <= std::lround(guess.x) + 4; ++u) {
      const double w = bgr.at<cv::Vec3b>(v, u)[0];
      sw += w;
      su += w * u;
      sv += w * v;
    }
  return {su / sw, sv / sw};
}

// Points on three planes, well inside both views.
std::vector<cv::Point3d> Points() {
  std::vector<cv::Point3d> pts;
  // Each plane's dots sit at other viewing angles, so no two dots overlap in an image.
  const double depths_mm[3] = {700.0, 1100.0, 1800.0};
  for (int k = 0; k < 3; ++k)
    for (int i = -2; i <= 2; ++i)
      for (int j = -2; j <= 2; ++j) {
        const double z = depths_mm[k];
        pts.emplace_back((i * 0.12 + 0.04 * k) * z, (j * 0.1 + 0.033 * k) * z, z);
      }
  return pts;
}

void ExpectRectifiedGeometry(const StereoCalibration& cal, const Rig& rig) {
  const StereoRectifier rect(cal, rig.size);
  const CameraModel& m = rect.Model();
  EXPECT_NEAR(m.baseline_mm, cv::norm(rig.T_mm), 1e-6);
  const std::vector<cv::Point3d> pts = Points();
  const cv::Mat left_raw = Render(pts, cv::Matx33d::eye(), {0, 0, 0}, rig.K1, rig.D1, rig.size);
  const cv::Mat right_raw = Render(pts, rig.R(), rig.T_mm, rig.K2, rig.D2, rig.size);
  cv::Mat left, right;
  rect.Rectify(left_raw, right_raw, &left, &right);
  ASSERT_EQ(left.size(), rig.size);
  const cv::Matx33d R1 = rect.Calibration().R1;
  double worst_row = 0, worst_disp = 0, worst_pos = 0;
  for (const cv::Point3d& X : pts) {
    // The point in the rectified left frame, and where the common projection puts it.
    const cv::Vec3d Xr = R1 * cv::Vec3d(X.x, X.y, X.z);
    const cv::Point2d expected(m.cx_px + m.fx_px * Xr[0] / Xr[2],
                               m.cy_px + m.fy_px * Xr[1] / Xr[2]);
    const double d_expected = m.fx_px * m.baseline_mm / Xr[2];
    const cv::Point2d l = Centroid(left, expected);
    const cv::Point2d r = Centroid(right, {expected.x - d_expected, expected.y});
    worst_pos = std::max(worst_pos, cv::norm(l - expected));
    worst_row = std::max(worst_row, std::abs(l.y - r.y));
    worst_disp = std::max(worst_disp, std::abs((l.x - r.x) - d_expected));
  }
  // Rectified: same rows, disparity f B / z, left where the model projects it.
  EXPECT_LT(worst_pos, 0.25);
  EXPECT_LT(worst_row, 0.25);
  EXPECT_LT(worst_disp, 0.25);
}

TEST(OpenCvStereoCalibration, RectifiesSyntheticPairFromMDRT) {
  const Rig rig;
  const std::string path = WriteOpenCvFile(rig, "mdrt.yml", false);
  const StereoCalibration cal = LoadOpenCvStereoCalibration(path);
  EXPECT_EQ(cal.size_px, rig.size);
  EXPECT_EQ(cal.source, path);
  ExpectRectifiedGeometry(cal, rig);
  std::filesystem::remove(path);
}

TEST(OpenCvStereoCalibration, UsesGivenRectifyOutputsInXml) {
  const Rig rig;
  const std::string path = WriteOpenCvFile(rig, "rectified.xml", true);
  const StereoCalibration cal = LoadOpenCvStereoCalibration(path);
  EXPECT_GT(std::abs(cal.P2(0, 2) - cal.P1(0, 2)), 6.0);  // the file's P2 kept as it is
  ExpectRectifiedGeometry(cal, rig);
  std::filesystem::remove(path);
}

TEST(OpenCvStereoCalibration, SvsTextOfTheSameRigRectifiesTheSame) {
  // The SVS path (proj, rect, kappa/tau order) must describe the rig as OpenCV does.
  const Rig rig;
  cv::Mat R1, R2, P1, P2, Q;
  cv::stereoRectify(cv::Mat(rig.K1), rig.D1, cv::Mat(rig.K2), rig.D2, rig.size, cv::Mat(rig.R()),
                    cv::Mat(rig.T_mm), R1, R2, P1, P2, Q, cv::CALIB_ZERO_DISPARITY, 0.0);
  std::ostringstream s;
  s.precision(12);
  s << "# SVS Engine v 4.4 Stereo Camera Parameter File\n[stereo]\nndisp 48\n";
  const cv::Matx33d K[2] = {rig.K1, rig.K2};
  const cv::Mat D[2] = {rig.D1, rig.D2}, Rr[2] = {R1, R2}, Pp[2] = {P1, P2};
  for (int c = 0; c < 2; ++c) {
    s << (c == 0 ? "[left camera]\n" : "[right camera]\n") << "pwidth 640\npheight 480\n"
      << "Cx " << K[c](0, 2) << "\nCy " << K[c](1, 2) << "\nf " << K[c](0, 0) << "\nfy "
      << K[c](1, 1) << "\nkappa1 " << D[c].at<double>(0) << "\nkappa2 " << D[c].at<double>(1)
      << "\ntau1 " << D[c].at<double>(2) << "\ntau2 " << D[c].at<double>(3) << "\nkappa3 "
      << D[c].at<double>(4) << "\nproj\n";
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 4; ++j) s << " " << Pp[c].at<double>(i, j);
      s << "\n";
    }
    s << "rect\n";
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) s << " " << Rr[c].at<double>(i, j);
      s << "\n";
    }
  }
  const StereoCalibration cal = CalibrationFromSvs(ParseSvsParams(s.str(), "rig.ini"), "rig.ini");
  ExpectRectifiedGeometry(cal, rig);
}

TEST(OpenCvStereoCalibration, ScalingKeepsTheGeometry) {
  // Rendering at half size with the scaled intrinsics must rectify like the full size.
  Rig full;
  const StereoCalibration cal =
      LoadOpenCvStereoCalibration(WriteOpenCvFile(full, "half.yml", false));
  const StereoCalibration half = ScaleCalibration(cal, {320, 240});
  Rig rig = full;
  rig.size = {320, 240};
  rig.K1 = half.K1;
  rig.K2 = half.K2;
  EXPECT_DOUBLE_EQ(half.K1(0, 0), 280.0);
  EXPECT_DOUBLE_EQ(half.K1(0, 2), (318 + 0.5) * 0.5 - 0.5);
  ExpectRectifiedGeometry(cal, rig);
}

TEST(OpenCvStereoCalibration, ErrorsNameFileAndKey) {
  const Rig rig;
  const std::string path = TempPath("missing.yml");
  {
    cv::FileStorage fs(path, cv::FileStorage::WRITE);
    fs << "image_width" << 640 << "image_height" << 480 << "M1" << cv::Mat(rig.K1) << "D1" << rig.D1
       << "M2" << cv::Mat(rig.K2) << "D2" << rig.D2 << "R" << cv::Mat(rig.R());
  }
  EXPECT_THAT([&] { LoadOpenCvStereoCalibration(path); },
              testing::ThrowsMessage<std::invalid_argument>(HasSubstr(path + ": missing key 'T'")));
  {
    cv::FileStorage fs(path, cv::FileStorage::WRITE);
    fs << "M1" << cv::Mat(rig.K1);
  }
  EXPECT_THAT(
      [&] { LoadOpenCvStereoCalibration(path); },
      testing::ThrowsMessage<std::invalid_argument>(HasSubstr("missing key 'image_width'")));
  {
    cv::FileStorage fs(path, cv::FileStorage::WRITE);
    fs << "image_size" << cv::Size(640, 480) << "M1" << cv::Mat(cv::Matx22d::eye());
  }
  EXPECT_THAT([&] { LoadOpenCvStereoCalibration(path); },
              testing::ThrowsMessage<std::invalid_argument>(
                  HasSubstr(":4: key 'M1': is 2x2, expected 3x3")));
  {
    cv::FileStorage fs(path, cv::FileStorage::WRITE);
    Rig swapped = rig;
    swapped.T_mm[0] = 90;
    fs << "image_width" << 640 << "image_height" << 480 << "M1" << cv::Mat(rig.K1) << "D1" << rig.D1
       << "M2" << cv::Mat(rig.K2) << "D2" << rig.D2 << "R" << cv::Mat(rig.R()) << "T"
       << cv::Mat(swapped.T_mm);
  }
  EXPECT_THAT([&] { LoadOpenCvStereoCalibration(path); },
              testing::ThrowsMessage<std::invalid_argument>(HasSubstr("left and right swapped")));
  std::filesystem::remove(path);
  EXPECT_THAT([&] { LoadOpenCvStereoCalibration(path); },
              testing::ThrowsMessage<std::invalid_argument>(HasSubstr("cannot open")));
}

// Found by fuzzing cv::FileStorage: each crashed, hung, allocated 80 GB or threw an exception
// heed reported as an internal error. Read without it, each is a message naming file and line.
TEST(OpenCvStereoCalibration, DamagedFilesAreClearErrors) {
  const std::string dir = heed::test::SourceDir() + "/tests/hardware/data/repro/";
  const std::pair<const char*, const char*> cases[] = {
      {"stereo-opencv-xml-segv.xml", "stereo-opencv-xml-segv.xml:1: not valid XML"},
      {"stereo-opencv-yaml-hang-1.yml",
       "stereo-opencv-yaml-hang-1.yml:2: a NUL byte (offset 13): not a text file"},
      {"stereo-opencv-yaml-hang-2.yml",
       "stereo-opencv-yaml-hang-2.yml:4: a NUL byte (offset 26): not a text file"},
      {"stereo-yaml-huge-matrix.yml",
       "stereo-yaml-huge-matrix.yml:5: key 'M1': rows: expected an integer in [1, 16], got "
       "'100000'"},
      {"stereo-yaml-length-error.yml", "stereo-yaml-length-error.yml:9: a NUL byte"},
      {"stereo-yaml-root-is-a-list.yml",
       "stereo-yaml-root-is-a-list.yml: the top level must be a map of keys"},
  };
  for (const auto& c : cases) {
    const char* const file = c.first;  // (clang 14 lambdas cannot capture structured bindings)
    const char* const message = c.second;
    EXPECT_THAT([&] { LoadOpenCvStereoCalibration(dir + file); },
                testing::ThrowsMessage<std::invalid_argument>(HasSubstr(message)))
        << file;
  }
}

// The same damaged files without their NUL bytes reach the YAML parser: still clear errors.
TEST(OpenCvStereoCalibration, DamagedFilesWithoutNulAreClearErrorsToo) {
  const std::string dir = heed::test::SourceDir() + "/tests/hardware/data/repro/";
  for (const char* file : {"stereo-opencv-yaml-hang-1.yml", "stereo-opencv-yaml-hang-2.yml",
                           "stereo-yaml-length-error.yml"}) {
    std::ifstream in(dir + file, std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::replace(text.begin(), text.end(), '\0', ' ');
    EXPECT_THAT([&] { ParseOpenCvStereoCalibration(text, file); },
                testing::ThrowsMessage<std::invalid_argument>(HasSubstr(std::string(file) + ":")))
        << file;
  }
}

TEST(OpenCvStereoCalibration, MatricesAreCheckedBeforeUse) {
  const std::string head = "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n";
  auto error = [&](const std::string& body) {
    try {
      ParseOpenCvStereoCalibration(head + body, "c.yml");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string m = "M1: !!opencv-matrix\n  rows: 3\n  cols: 3\n  dt: d\n  data: ";
  EXPECT_THAT(error(m + "[1, 2, 3]\n"), HasSubstr("c.yml:5: key 'M1': data has 3 numbers for 3x3"));
  EXPECT_THAT(error(m + "[1, 0, 0, 0, 1, 0, 0, 0, .Nan]\n"),
              HasSubstr("key 'M1': data[8]: expected a finite number, got '.Nan'"));
  EXPECT_THAT(error(m + "[1, 0, 0, 0, 1, 0, 0, 0, 1e999]\n"), HasSubstr("got '1e999'"));
  EXPECT_THAT(error("M1: !!opencv-matrix\n  rows: -3\n  cols: 3\n  dt: d\n  data: []\n"),
              HasSubstr("key 'M1': rows: expected an integer in [1, 16], got '-3'"));
  EXPECT_THAT(error("M1: !!opencv-matrix\n  rows: 1\n  cols: 1\n  dt: 3d\n  data: [1]\n"),
              HasSubstr("key 'M1': dt '3d' is not a single-channel number type"));
  EXPECT_THAT(error("M1: [1, 2]\n"), HasSubstr("key 'M1': is not an opencv-matrix"));
  EXPECT_THAT(ParseOpenCvStereoCalibrationError("image_width: 1e300\nimage_height: 480\n"),
              HasSubstr("c.yml:1: key 'image_width': expected an integer in [1, 65536], got "
                        "'1e300'"));
  EXPECT_THAT(ParseOpenCvStereoCalibrationError("image_size: [640]\n"),
              HasSubstr("c.yml:1: key 'image_size': must be [width, height]"));
  EXPECT_THAT(ParseOpenCvStereoCalibrationError("a: [unclosed\n"),
              HasSubstr("c.yml:2: not valid YAML"));
  EXPECT_THAT(ParseOpenCvStereoCalibrationError("<opencv_storage><M1>"),
              HasSubstr("c.yml:1: not valid XML"));
  EXPECT_THAT(ParseOpenCvStereoCalibrationError("<other/>"),
              HasSubstr("c.yml: the top level must be <opencv_storage>"));
  EXPECT_THAT(ParseOpenCvStereoCalibrationError(std::string(2 << 20, '#')),
              HasSubstr("is 2097152 bytes; a stereo calibration is at most 1048576"));
}

}  // namespace stereo_calibration_test
}  // namespace heed::hw
