// The calibration report (HTML + PNG) and the raw source heed calibrate captures from.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "heed/common/html.h"
#include "heed/hardware/devices.h"
#include "heed/hardware/stereo_calibrate.h"

namespace heed::hw {

namespace {

std::string Fixed(double v, int precision) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", precision, v);
  return buf;
}

void WritePng(const std::string& path, const cv::Mat& image) {
  bool ok = false;
  try {
    ok = cv::imwrite(path, image);
  } catch (const cv::Exception& e) {
    throw std::invalid_argument(path + ": cannot write the image (" + e.what() + ")");
  }
  if (!ok) throw std::invalid_argument(path + ": cannot write the image");
}

cv::Mat BgrForReport(const cv::Mat& image) {
  if (image.channels() == 3) return image;
  cv::Mat bgr;
  cv::cvtColor(image, bgr, image.channels() == 4 ? cv::COLOR_BGRA2BGR : cv::COLOR_GRAY2BGR);
  return bgr;
}

}  // namespace

void WriteCalibrationReport(const StereoCalibrateResult& result,
                            const std::vector<CalibrationPair>& pairs, const ChessboardSpec& board,
                            const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::invalid_argument(dir + ": cannot create the report folder: " + ec.message());
  const StereoCalibration& cal = result.calibration;
  const StereoRectifier rectifier(cal, cal.size_px);

  // Rectified pairs side by side, green lines every 20 px: a point lies on the same line in both.
  std::vector<std::string> images;
  CoverageGrid coverage(cal.size_px);
  for (size_t i = 0; i < result.pairs.size(); ++i) {
    const PairError& e = result.pairs[i];
    const CalibrationPair* p = nullptr;
    for (const CalibrationPair& c : pairs)
      if (c.left_name == e.left_name && c.right_name == e.right_name) p = &c;
    if (p == nullptr)
      throw std::invalid_argument("report: the images of pair " + e.left_name + " / " +
                                  e.right_name + " were not given");
    coverage.Offer(e.left_corners, board.inner_corners);
    cv::Mat l, r;
    rectifier.Rectify(BgrForReport(p->left), BgrForReport(p->right), &l, &r);
    cv::Mat both;
    cv::hconcat(l, r, both);
    for (int y = 10; y < both.rows; y += 20)
      cv::line(both, {0, y}, {both.cols - 1, y}, cv::Scalar(0, 255, 0), 1);
    char name[48];
    std::snprintf(name, sizeof name, "rectified_%02zu.png", i + 1);
    WritePng(dir + "/" + name, both);
    images.push_back(name);
  }
  // Coverage: the cells the boards of the used pairs reached, over the first left image.
  if (!pairs.empty()) {
    cv::Mat base = BgrForReport(pairs.front().left).clone();
    cv::Mat tint(base.size(), CV_8UC3, cv::Scalar(0, 160, 0));
    cv::Mat blended;
    cv::addWeighted(base, 0.6, tint, 0.4, 0, blended);
    blended.copyTo(base, coverage.Mask());
    WritePng(dir + "/coverage.png", base);
  }

  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>heed calibrate</title>\n"
    << "<style>body{font-family:sans-serif;margin:1em}table{border-collapse:collapse}"
    << "td,th{border:1px solid #999;padding:2px 8px;text-align:right}"
    << "td:first-child{text-align:left}img{max-width:100%}</style></head><body>\n"
    << "<h1>Stereo calibration</h1>\n<table>\n"
    << "<tr><td>pairs used</td><td>" << result.pairs.size() << "</td></tr>\n"
    << "<tr><td>image size</td><td>" << cal.size_px.width << " x " << cal.size_px.height
    << "</td></tr>\n"
    << "<tr><td>board</td><td>" << board.inner_corners.width << " x " << board.inner_corners.height
    << " inner corners, " << Fixed(board.square_mm, 2) << " mm</td></tr>\n"
    << "<tr><td>RMS reprojection error</td><td>" << Fixed(result.rms_px, 3) << " px</td></tr>\n"
    << "<tr><td>epipolar error after rectification</td><td>mean "
    << Fixed(result.epipolar_mean_px, 3) << " px, max " << Fixed(result.epipolar_max_px, 3)
    << " px</td></tr>\n"
    << "<tr><td>baseline</td><td>" << Fixed(result.baseline_mm, 2) << " mm</td></tr>\n"
    << "<tr><td>focal length left (fx, fy)</td><td>" << Fixed(cal.K1(0, 0), 2) << ", "
    << Fixed(cal.K1(1, 1), 2) << " px</td></tr>\n"
    << "<tr><td>focal length right (fx, fy)</td><td>" << Fixed(cal.K2(0, 0), 2) << ", "
    << Fixed(cal.K2(1, 1), 2) << " px</td></tr>\n"
    << "<tr><td>rectified focal length</td><td>" << Fixed(cal.P1(0, 0), 2) << " px</td></tr>\n"
    << "</table>\n<h2>Per pair</h2>\n<table>\n<tr><th>pair</th><th>RMS left px</th>"
    << "<th>RMS right px</th><th>epipolar mean px</th><th>epipolar max px</th>"
    << "<th>rectified</th></tr>\n";
  for (size_t i = 0; i < result.pairs.size(); ++i) {
    const PairError& e = result.pairs[i];
    h << "<tr><td>" << EscapeHtml(e.left_name) << " / " << EscapeHtml(e.right_name) << "</td><td>"
      << Fixed(e.rms_left_px, 3) << "</td><td>" << Fixed(e.rms_right_px, 3) << "</td><td>"
      << Fixed(e.epipolar_mean_px, 3) << "</td><td>" << Fixed(e.epipolar_max_px, 3)
      << "</td><td><a href=\"" << images[i] << "\">" << images[i] << "</a></td></tr>\n";
  }
  h << "</table>\n";
  if (!result.rejected.empty()) {
    h << "<h2>Rejected</h2>\n<ul>\n";
    for (const std::string& s : result.rejected) h << "<li>" << EscapeHtml(s) << "</li>\n";
    h << "</ul>\n";
  }
  h << "<h2>Coverage of the left image</h2>\n<img src=\"coverage.png\" alt=\"coverage\">\n"
    << "<h2>Rectified pairs (lines every 20 px)</h2>\n";
  for (const std::string& name : images)
    h << "<p>" << name << "<br><img src=\"" << name << "\" alt=\"" << name << "\"></p>\n";
  h << "</body></html>\n";
  const std::string path = dir + "/index.html";
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << h.str();
  out.flush();
  if (!out) throw std::invalid_argument(path + ": cannot write the report");
}

std::unique_ptr<StereoCamera> OpenRawStereoCamera(const std::string& device,
                                                  const StereoCameraOptions& options) {
  StereoCameraOptions raw = options;
  raw.rectify = false;
  raw.calibration_path.clear();
  return OpenStereoCamera(device, raw);
}

}  // namespace heed::hw
