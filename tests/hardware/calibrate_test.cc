// heed calibrate's library part on real chessboard pairs that no one here made: the 9x6 stereo
// set Debian's opencv-doc ships (examples/data/left01.jpg ... right14.jpg, 13 pairs; 10 is
// absent). Install it with tools/setup.sh; without it these tests fail (they do not skip).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "heed/hardware/stereo_calibrate.h"
#include "heed/hardware/stereo_calibration.h"
#include "heed/hardware/svs_params.h"

namespace heed::hw {
namespace calibrate_test {

namespace fs = std::filesystem;
const char* const kDocData = "/usr/share/doc/opencv-doc/examples/data";

// The folder holding leftNN.jpg / rightNN.jpg. Debian may compress shipped docs (.jpg.gz); then
// they are unpacked once into a temporary folder.
std::string DataDir() {
  static const std::string dir = [] {
    const fs::path doc(kDocData);
    if (fs::exists(doc / "left01.jpg")) return doc.string();
    if (!fs::exists(doc / "left01.jpg.gz")) return std::string();
    const fs::path tmp = fs::temp_directory_path() / "heed_calibrate_opencv_doc";
    fs::create_directories(tmp);
    for (const auto& e : fs::directory_iterator(doc)) {
      const std::string name = e.path().filename().string();
      if (name.size() > 7 && name.substr(name.size() - 7) == ".jpg.gz") {
        const std::string out = (tmp / name.substr(0, name.size() - 3)).string();
        const std::string cmd = "gunzip -c '" + e.path().string() + "' > '" + out + "'";
        if (std::system(cmd.c_str()) != 0) return std::string();
      }
    }
    return tmp.string();
  }();
  return dir;
}

std::vector<std::string> Files(const std::string& side) {
  return GlobFiles(DataDir() + "/" + side + "[0-9][0-9].jpg");
}

const ChessboardSpec kBoard{{9, 6}, 25.0};

class CalibrateOnOpenCvPairs : public ::testing::Test {
 protected:
  // Detection is the slow part (the sector-based detector): done at most once per process, and
  // only by the tests that need it (ctest runs each test in its own process).
  static void TearDownTestSuite() {
    delete pairs_;
    delete detected_;
    delete result_;
    pairs_ = nullptr;
    detected_ = nullptr;
    result_ = nullptr;
  }
  static const std::vector<CalibrationPair>& Pairs() {
    if (!pairs_)
      pairs_ = new std::vector<CalibrationPair>(ReadImagePairs(Files("left"), Files("right")));
    return *pairs_;
  }
  static const std::vector<DetectedPair>& Detected() {
    if (!detected_) {
      std::vector<std::string> rejected;
      cv::Size size;
      detected_ = new std::vector<DetectedPair>(DetectPairs(Pairs(), kBoard, &size, &rejected));
      result_ = new StereoCalibrateResult(CalibrateStereo(*detected_, kBoard, size, {}, rejected));
    }
    return *detected_;
  }
  static const StereoCalibrateResult& Result() {
    Detected();
    return *result_;
  }
  void SetUp() override {
    ASSERT_FALSE(DataDir().empty())
        << kDocData << "/left01.jpg is missing: install opencv-doc (tools/setup.sh)";
    dir_ = fs::temp_directory_path() /
           ("heed_calibrate_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  static std::vector<CalibrationPair>* pairs_;
  static std::vector<DetectedPair>* detected_;
  static StereoCalibrateResult* result_;
  fs::path dir_;
};
std::vector<CalibrationPair>* CalibrateOnOpenCvPairs::pairs_ = nullptr;
std::vector<DetectedPair>* CalibrateOnOpenCvPairs::detected_ = nullptr;
StereoCalibrateResult* CalibrateOnOpenCvPairs::result_ = nullptr;

// Rows of the board corners in a rectified pair.
double RectifiedRowError(const StereoRectifier& rectifier, const CalibrationPair& p) {
  cv::Mat l, r;
  rectifier.Rectify(p.left, p.right, &l, &r);
  const auto cl = FindChessboard(l, kBoard.inner_corners);
  auto cr = FindChessboard(r, kBoard.inner_corners);
  EXPECT_FALSE(cl.empty() || cr.empty()) << p.left_name << ": board lost after rectification";
  if (cl.empty() || cr.empty()) return 1e9;
  if ((cl.back() - cl.front()).dot(cr.back() - cr.front()) < 0) std::reverse(cr.begin(), cr.end());
  double worst = 0;
  for (size_t i = 0; i < cl.size(); ++i)
    worst = std::max(worst, std::abs(static_cast<double>(cl[i].y) - cr[i].y));
  return worst;
}

TEST_F(CalibrateOnOpenCvPairs, ErrorsStayBelowOnePixel) {
  const StereoCalibrateResult& r = Result();
  EXPECT_EQ(Pairs().size(), 13u);
  EXPECT_GE(r.pairs.size(), 12u) << CalibrationSummary(r);
  EXPECT_LT(r.rms_px, 1.0) << CalibrationSummary(r);
  EXPECT_LT(r.epipolar_mean_px, 1.0) << CalibrationSummary(r);
  // The worst single corner of the 702 (1.2 px measured) is bounded at 2 px.
  EXPECT_LT(r.epipolar_max_px, 2.0) << CalibrationSummary(r);
  for (const PairError& e : r.pairs) {
    EXPECT_LT(std::max(e.rms_left_px, e.rms_right_px), 1.0) << e.left_name;
    EXPECT_LT(e.epipolar_mean_px, 1.0) << e.left_name;
  }
  // A horizontal rig: right camera to the left's right, so T[0] < 0; the baseline is |T|
  // within the rectification's rounding.
  EXPECT_LT(r.T_mm[0], 0.0);
  EXPECT_NEAR(r.baseline_mm, cv::norm(r.T_mm), 1e-6 * cv::norm(r.T_mm));
  EXPECT_GT(r.calibration.K1(0, 0), 100.0);
  EXPECT_NEAR(r.calibration.K1(0, 0), r.calibration.K2(0, 0), 0.05 * r.calibration.K1(0, 0));
}

TEST_F(CalibrateOnOpenCvPairs, WrittenFileLoadsToTheSameCameraModel) {
  const std::string path = (dir_ / "stereo.yml").string();
  WriteOpenCvStereoCalibration(Result(), path);
  const StereoCalibration loaded = LoadOpenCvStereoCalibration(path);
  const StereoCalibration& c = Result().calibration;
  EXPECT_EQ(loaded.size_px, c.size_px);
  EXPECT_LT(cv::norm(loaded.K1, c.K1, cv::NORM_INF), 1e-9);
  EXPECT_LT(cv::norm(loaded.K2, c.K2, cv::NORM_INF), 1e-9);
  EXPECT_LT(cv::norm(loaded.D1, c.D1, cv::NORM_INF), 1e-12);
  EXPECT_LT(cv::norm(loaded.D2, c.D2, cv::NORM_INF), 1e-12);
  EXPECT_LT(cv::norm(loaded.R1, c.R1, cv::NORM_INF), 1e-12);
  EXPECT_LT(cv::norm(loaded.R2, c.R2, cv::NORM_INF), 1e-12);
  EXPECT_LT(cv::norm(loaded.P1, c.P1, cv::NORM_INF), 1e-9);
  EXPECT_LT(cv::norm(loaded.P2, c.P2, cv::NORM_INF), 1e-9);
  const CameraModel a = StereoRectifier(c, c.size_px).Model();
  const CameraModel b = StereoRectifier(loaded, loaded.size_px).Model();
  EXPECT_EQ(a.width_px, b.width_px);
  EXPECT_EQ(a.height_px, b.height_px);
  EXPECT_DOUBLE_EQ(a.fx_px, b.fx_px);
  EXPECT_DOUBLE_EQ(a.fy_px, b.fy_px);
  EXPECT_DOUBLE_EQ(a.cx_px, b.cx_px);
  EXPECT_DOUBLE_EQ(a.cy_px, b.cy_px);
  EXPECT_NEAR(a.baseline_mm, b.baseline_mm, 1e-9);
  EXPECT_NEAR(b.baseline_mm, Result().baseline_mm, 1e-9);
  EXPECT_TRUE(b.rectified);

  // The loader also accepts the file without R1..P2 (it rectifies from R, T itself): same rows.
  const StereoRectifier rectifier(loaded, loaded.size_px);
  for (size_t i : {size_t{6}})
    EXPECT_LT(RectifiedRowError(rectifier, Pairs()[i]), 1.0) << Pairs()[i].left_name;
}

TEST_F(CalibrateOnOpenCvPairs, SvsFileReadsBackToTheSameCameraModel) {
  const std::string path = (dir_ / "stereo.ini").string();
  SaveSvsParamsFile(SvsParamsFromCalibration(Result()), path);
  const StereoCalibration svs = CalibrationFromSvs(LoadSvsParamsFile(path), path);
  const StereoCalibration& c = Result().calibration;
  EXPECT_EQ(svs.size_px, c.size_px);
  // %.17g text: the doubles come back exactly.
  EXPECT_EQ(cv::norm(svs.K1, c.K1, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(svs.K2, c.K2, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(svs.D1, c.D1, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(svs.D2, c.D2, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(svs.R1, c.R1, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(svs.R2, c.R2, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(svs.P1, c.P1, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(svs.P2, c.P2, cv::NORM_INF), 0.0);
  const CameraModel a = StereoRectifier(c, c.size_px).Model();
  const CameraModel b = StereoRectifier(svs, svs.size_px).Model();
  EXPECT_DOUBLE_EQ(a.fx_px, b.fx_px);
  EXPECT_DOUBLE_EQ(a.cx_px, b.cx_px);
  EXPECT_DOUBLE_EQ(a.cy_px, b.cy_px);
  EXPECT_DOUBLE_EQ(a.baseline_mm, b.baseline_mm);
  // [external] holds R and T.
  const SvsParams p = LoadSvsParamsFile(path);
  EXPECT_EQ(p.external.tx_mm, Result().T_mm[0]);
  cv::Mat R;
  cv::Rodrigues(cv::Vec3d(p.external.rx_rad, p.external.ry_rad, p.external.rz_rad), R);
  EXPECT_LT(cv::norm(cv::Matx33d(R), Result().R, cv::NORM_INF), 1e-12);
  EXPECT_LT(RectifiedRowError(StereoRectifier(svs, svs.size_px), Pairs()[3]), 1.0);
}

TEST_F(CalibrateOnOpenCvPairs, ReportHasThePageAndOneImagePerPair) {
  WriteCalibrationReport(Result(), Pairs(), kBoard, (dir_ / "report").string());
  std::ifstream in(dir_ / "report" / "index.html");
  const std::string html((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(html.find("RMS reprojection error"), std::string::npos);
  EXPECT_NE(html.find("left01.jpg"), std::string::npos);
  for (size_t i = 1; i <= Result().pairs.size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "rectified_%02zu.png", i);
    const cv::Mat img = cv::imread((dir_ / "report" / name).string());
    ASSERT_FALSE(img.empty()) << name;
    EXPECT_EQ(img.cols, 2 * Result().calibration.size_px.width);
    EXPECT_NE(html.find(name), std::string::npos);
  }
  EXPECT_FALSE(cv::imread((dir_ / "report" / "coverage.png").string()).empty());
}

TEST_F(CalibrateOnOpenCvPairs, ReportEscapesTheNamesItShows) {
  // A rejected pair's message quotes a file name, which may hold any character HTML gives a
  // meaning: the page shows it as text.
  StereoCalibrateResult result = Result();
  result.rejected.push_back("pairs/<a&b>'s.jpg: no chessboard");
  WriteCalibrationReport(result, Pairs(), kBoard, (dir_ / "escaped").string());
  std::ifstream in(dir_ / "escaped" / "index.html");
  const std::string html((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(html.find("<li>pairs/&lt;a&amp;b&gt;&#39;s.jpg: no chessboard</li>"),
            std::string::npos);
  EXPECT_EQ(html.find("<a&b>"), std::string::npos);
}

// ---- Bad input: each a clear error naming the files ----

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

std::string JoinForTest(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += s + "\n";
  return out;
}

StereoCalibrateResult Calibrate(const std::vector<CalibrationPair>& pairs,
                                const ChessboardSpec& board = kBoard) {
  std::vector<std::string> rejected;
  cv::Size size;
  const auto detected = DetectPairs(pairs, board, &size, &rejected);
  return CalibrateStereo(detected, board, size, {}, rejected);
}

TEST_F(CalibrateOnOpenCvPairs, NoBoardNamesTheFiles) {
  // A real stereo pair without a board (aloeL/aloeR.jpg), shrunk so the search is quick.
  const std::string doc = DataDir();
  for (const char* n : {"aloeL", "aloeR"}) {
    cv::Mat img = cv::imread(doc + "/" + n + ".jpg");
    ASSERT_FALSE(img.empty()) << n;
    cv::resize(img, img, cv::Size(320, 277));
    cv::imwrite((dir_ / (std::string(n) + ".png")).string(), img);
  }
  const auto pairs =
      ReadImagePairs({(dir_ / "aloeL.png").string()}, {(dir_ / "aloeR.png").string()});
  const std::string e = ErrorOf([&] { Calibrate(pairs); });
  EXPECT_NE(e.find("0 usable pairs"), std::string::npos) << e;
  EXPECT_NE(e.find("aloeL.png and aloeR.png: no 9x6 board found"), std::string::npos) << e;
  // A wrong board size finds nothing either, and says which size it looked for.
  const std::string e2 = ErrorOf([&] { Calibrate({Pairs()[0]}, ChessboardSpec{{10, 7}, 25.0}); });
  EXPECT_NE(e2.find("left01.jpg and right01.jpg: no 10x7 board found"), std::string::npos) << e2;
}

TEST_F(CalibrateOnOpenCvPairs, TooFewPairs) {
  const std::vector<CalibrationPair> pairs(Pairs().begin(), Pairs().begin() + 3);
  cv::Size size;
  const std::vector<DetectedPair> three = DetectPairs(pairs, kBoard, &size, nullptr);
  ASSERT_EQ(three.size(), 3u);
  const std::string e = ErrorOf([&] {
    CalibrateStereo(three, kBoard, {640, 480}, {}, {"left10.jpg: no 9x6 board found"});
  });
  EXPECT_NE(e.find("3 usable pairs (board found in both images), need at least 6; rejected: "
                   "left10.jpg: no 9x6 board found"),
            std::string::npos)
      << e;
}

TEST_F(CalibrateOnOpenCvPairs, MismatchedSizesNameTheFiles) {
  std::vector<CalibrationPair> pairs = Pairs();
  cv::resize(pairs[4].right, pairs[4].right, cv::Size(320, 240));
  const std::string e = ErrorOf([&] { Calibrate(pairs); });
  EXPECT_NE(e.find("image sizes differ"), std::string::npos) << e;
  EXPECT_NE(e.find("left05.jpg is 640x480, right05.jpg is 320x240"), std::string::npos) << e;
}

TEST_F(CalibrateOnOpenCvPairs, PairsOutOfOrderByNameNameTheFiles) {
  const std::string doc = DataDir();
  auto left = Files("left"), right = Files("right");
  right.erase(right.begin() + 2);  // right04 now meets left03 ...
  left.pop_back();
  const std::string e = ErrorOf([&] { Calibrate(ReadImagePairs(left, right)); });
  EXPECT_NE(e.find("pairs out of order"), std::string::npos) << e;
  EXPECT_NE(e.find("left03.jpg / right04.jpg"), std::string::npos) << e;
  // Unequal counts name the unpaired files.
  const std::string e2 = ErrorOf([&] { ReadImagePairs(Files("left"), right); });
  EXPECT_NE(e2.find("13 left images but 12 right images; unpaired: left14.jpg"), std::string::npos)
      << e2;
}

TEST_F(CalibrateOnOpenCvPairs, PairsOutOfOrderByContentAreCaught) {
  // Names agree but the right images are one shot late: no single rig explains the pairs.
  std::vector<DetectedPair> shifted = Detected();
  for (size_t i = 0; i + 1 < shifted.size(); ++i)
    shifted[i].right_corners = Detected()[i + 1].right_corners;
  shifted.pop_back();
  const std::string e = ErrorOf([&] { CalibrateStereo(shifted, kBoard, {640, 480}, {}); });
  EXPECT_NE(e.find("do not agree with the others on one stereo rig"), std::string::npos) << e;
  EXPECT_NE(e.find("out of order"), std::string::npos) << e;
  EXPECT_NE(e.find(".jpg / right"), std::string::npos) << e;  // names pairs

  // One swapped pair among good ones is named as the outlier ...
  std::vector<DetectedPair> one = Detected();
  std::swap(one[5].right_corners, one[6].right_corners);
  const std::string e1 = ErrorOf([&] { CalibrateStereo(one, kBoard, {640, 480}, {}); });
  EXPECT_NE(e1.find("left06.jpg / right06.jpg"), std::string::npos) << e1;
  // ... or, for live capture, dropped and listed, and the rest still calibrates.
  StereoCalibrateOptions drop;
  drop.drop_outliers = true;
  const StereoCalibrateResult r = CalibrateStereo(one, kBoard, {640, 480}, drop);
  EXPECT_LT(r.rms_px, 1.0);
  ASSERT_FALSE(r.rejected.empty());
  EXPECT_NE(JoinForTest(r.rejected).find("left06.jpg / right06.jpg (right camera"),
            std::string::npos)
      << JoinForTest(r.rejected);
}

TEST(CalibrateInput, BoardSizeText) {
  EXPECT_EQ(ParseBoardSize("9x6"), cv::Size(9, 6));
  EXPECT_NE(ErrorOf([] { ParseBoardSize("9*6"); }).find("board '9*6': expected inner corners"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { ParseBoardSize("9x6x"); }).find("board '9x6x'"), std::string::npos);
  EXPECT_NE(ErrorOf([] {
              ChessboardSpec{{6, 6}, 25}.Validate();
            }).find("ambiguous"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] {
              ChessboardSpec{{9, 6}, -1}.Validate();
            }).find("square size"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { GlobFiles("/nonexistent/left*.jpg"); }).find("no file matches"),
            std::string::npos);
}

TEST(CalibrateInput, GlobIsInNaturalOrder) {
  const fs::path dir = fs::temp_directory_path() / "heed_calibrate_glob";
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const char* n : {"l10.png", "l2.png", "l1.png"}) std::ofstream(dir / n) << "x";
  const auto files = GlobFiles((dir / "l*.png").string());
  ASSERT_EQ(files.size(), 3u);
  EXPECT_EQ(fs::path(files[0]).filename(), "l1.png");
  EXPECT_EQ(fs::path(files[1]).filename(), "l2.png");
  EXPECT_EQ(fs::path(files[2]).filename(), "l10.png");
  fs::remove_all(dir);
}

TEST(SvsWriter, TextParsesBackToTheSameValues) {
  SvsParams p;
  p.version = "4.4";
  p.stereo.ndisp = 48;
  p.stereo.corrxsize = 11;
  p.external = {-88.123456789012345, 0.25, -0.125, 0.001, -0.002, 0.003};
  for (SvsCamera* c : {&p.left, &p.right}) {
    c->pwidth_px = 640;
    c->pheight_px = 480;
    c->f_px = 531.123456789;
    c->fy_px = 530.987654321;
    c->cx_px = 319.1 + (c == &p.right);
    c->cy_px = 241.7;
    c->kappa1 = -0.28;
    c->kappa2 = 0.1;
    c->kappa3 = 1e-17;
    c->tau1 = 1.5e-3;
    c->tau2 = -2.5e-4;
    c->proj = cv::Matx34d(530, 0, 320, c == &p.right ? -46640.5 : 0, 0, 530, 240, 0, 0, 0, 1, 0);
    c->rect = cv::Matx33d(0.99, 0.01, -0.1, -0.01, 1, 0.003, 0.1, -0.002, 0.99);
  }
  p.other["image/color"] = "1";
  p.other["global/GTx"] = "0";
  const SvsParams q = ParseSvsParams(SvsParamsText(p), "written");
  EXPECT_EQ(q.version, "4.4");
  EXPECT_EQ(q.stereo.ndisp, 48);
  EXPECT_EQ(q.stereo.corrxsize, 11);
  EXPECT_EQ(q.external.tx_mm, p.external.tx_mm);
  EXPECT_EQ(q.external.rz_rad, p.external.rz_rad);
  for (const auto& [a, b] : {std::pair{&p.left, &q.left}, {&p.right, &q.right}}) {
    EXPECT_EQ(b->pwidth_px, 640);
    EXPECT_EQ(b->f_px, a->f_px);
    EXPECT_EQ(b->fy_px, a->fy_px);
    EXPECT_EQ(b->cx_px, a->cx_px);
    EXPECT_EQ(b->kappa3, a->kappa3);
    EXPECT_EQ(b->tau2, a->tau2);
    EXPECT_EQ(cv::norm(b->proj, a->proj, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(b->rect, a->rect, cv::NORM_INF), 0.0);
  }
  EXPECT_EQ(q.other.at("image/color"), "1");
  EXPECT_EQ(q.other.at("global/GTx"), "0");
  EXPECT_NE(ErrorOf([&] {
              SaveSvsParamsFile(p, "/nonexistent/dir/x.ini");
            }).find("cannot write SVS parameter file '/nonexistent/dir/x.ini'"),
            std::string::npos);
}

TEST(Coverage, RepeatedBoardAddsNothingNewPlaceDoes) {
  CoverageGrid grid(cv::Size(640, 480), 4, 3);
  std::vector<cv::Point2f> board;
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 9; ++c) board.emplace_back(20.0f + 12 * c, 20.0f + 12 * r);
  EXPECT_TRUE(grid.Offer(board, {9, 6}));
  EXPECT_FALSE(grid.Offer(board, {9, 6}));  // the same view again
  EXPECT_NEAR(grid.CoveredFraction(), 1.0 / 12, 1e-12);
  std::vector<cv::Point2f> moved = board;
  for (auto& p : moved) p += cv::Point2f(340, 340);
  EXPECT_TRUE(grid.Offer(moved, {9, 6}));
  EXPECT_NEAR(grid.CoveredFraction(), 2.0 / 12, 1e-12);
  // Same cell, board twice as large: a new distance.
  std::vector<cv::Point2f> near = board;
  for (auto& p : near) p = cv::Point2f(20, 20) + (p - cv::Point2f(20, 20)) * 1.4f;
  EXPECT_TRUE(grid.Offer(near, {9, 6}));
  EXPECT_NEAR(grid.CoveredFraction(), 2.0 / 12, 1e-12);  // no new cell
  EXPECT_FALSE(grid.Offer(near, {9, 6}));
  EXPECT_EQ(cv::countNonZero(grid.Mask()), 2 * 160 * 160);
}

// The capture path on a raw video pair (uvc:FILE,FILE is how heed replays a webcam pair): eight
// real pairs (shrunk to 320x240 to keep the search quick), each twice; a repeat adds no
// coverage, so it is not taken.
TEST_F(CalibrateOnOpenCvPairs, CaptureFromARawVideoPairTakesPairsThatAddCoverage) {
  const std::string lpath = (dir_ / "left.avi").string(), rpath = (dir_ / "right.avi").string();
  const cv::Size small(320, 240);
  {
    cv::VideoWriter wl(lpath, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('F', 'F', 'V', '1'), 10,
                       small);
    cv::VideoWriter wr(rpath, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('F', 'F', 'V', '1'), 10,
                       small);
    ASSERT_TRUE(wl.isOpened() && wr.isOpened());
    for (size_t i = 0; i < 8; ++i) {
      cv::Mat l, r;
      cv::resize(Pairs()[i].left, l, small, 0, 0, cv::INTER_AREA);
      cv::resize(Pairs()[i].right, r, small, 0, 0, cv::INTER_AREA);
      for (int k = 0; k < 2; ++k) {
        wl.write(l);
        wr.write(r);
      }
    }
  }
  StereoCameraOptions options;
  options.width_px = 320;
  options.height_px = 240;
  double t = 0;
  options.clock_s = [&t] { return t += 0.1; };
  auto camera = OpenRawStereoCamera("uvc:" + lpath + "," + rpath, options);
  EXPECT_FALSE(camera->Model().rectified);
  int seen = 0;
  std::vector<bool> taken_at;
  CaptureOptions capture;
  capture.target_pairs = 50;
  const CapturedPairs got = CapturePairs(*camera, kBoard, capture,
                                         [&](const StereoFrame&, int, bool taken) {
                                           ++seen;
                                           taken_at.push_back(taken);
                                         },
                                         {});
  EXPECT_EQ(seen, 16);
  ASSERT_EQ(taken_at.size(), 16u);
  for (size_t i = 1; i < 16; i += 2) EXPECT_FALSE(taken_at[i]) << "repeat of frame " << i - 1;
  EXPECT_GE(got.pairs.size(), 6u);
  EXPECT_EQ(got.pairs.size(), got.detected.size());
  EXPECT_GT(got.coverage.CoveredFraction(), 0.5);
  StereoCalibrateOptions o;
  o.drop_outliers = true;
  const StereoCalibrateResult r = CalibrateStereo(got.detected, kBoard, got.image_size, o);
  EXPECT_EQ(r.calibration.size_px, small);
  EXPECT_LT(r.rms_px, 1.0) << CalibrationSummary(r);
  EXPECT_LT(r.epipolar_mean_px, 1.0) << CalibrationSummary(r);
}

}  // namespace calibrate_test
}  // namespace heed::hw
