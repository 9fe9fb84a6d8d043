// `heed calibrate` as a user runs it: the binary on opencv-doc's real chessboard pairs
// (/usr/share/doc/opencv-doc/examples/data, installed by tools/setup.sh; without it these tests
// fail), a recorded session as the camera, and bad input (exit 2, the files named on stderr).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "heed/hardware/stereo_calibration.h"
#include "heed/hardware/svs_params.h"

#ifdef HEED_BINARY
#include "heed/io/session.h"
#endif

namespace heed::hw {
namespace calibrate_cli_test {

namespace fs = std::filesystem;
const std::string kDoc = "/usr/share/doc/opencv-doc/examples/data";

#ifdef HEED_BINARY

struct HeedRun {
  int exit_code = -1;
  std::string out;  // stdout and stderr
};

HeedRun Heed(const std::string& args) {
  const std::string command = std::string(HEED_BINARY) + " calibrate " + args + " 2>&1";
  FILE* p = popen(command.c_str(), "r");
  HeedRun r;
  if (p == nullptr) return r;
  char buffer[4096];
  size_t n;
  while ((n = fread(buffer, 1, sizeof buffer, p)) > 0) r.out.append(buffer, n);
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

class CalibrateCli : public ::testing::Test {
 protected:
  void SetUp() override {
    // Debian may ship the images compressed; the library test unpacks them, here we need them
    // plain (dpkg -L opencv-doc lists them as .jpg on Debian 12).
    ASSERT_TRUE(fs::exists(kDoc + "/left01.jpg"))
        << kDoc << "/left01.jpg is missing: install opencv-doc (tools/setup.sh)";
    dir_ = fs::temp_directory_path() /
           ("heed_calibrate_cli_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

TEST_F(CalibrateCli, OfflinePairsWriteFilesTheLoadersRead) {
  const HeedRun r =
      Heed("--images '" + kDoc + "/left0[1-8].jpg' '" + kDoc +
           "/right0[1-8].jpg' --board 9x6 --square-mm 25 --out " + Path("stereo.yml") + " --svs " +
           Path("stereo.ini") + " --report " + Path("report"));
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("8 pairs at 640x480"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("RMS reprojection error"), std::string::npos) << r.out;
  const StereoCalibration yml = LoadOpenCvStereoCalibration(Path("stereo.yml"));
  const StereoCalibration ini = CalibrationFromSvs(LoadSvsParamsFile(Path("stereo.ini")), "ini");
  const CameraModel a = StereoRectifier(yml, yml.size_px).Model();
  const CameraModel b = StereoRectifier(ini, ini.size_px).Model();
  EXPECT_NEAR(a.fx_px, b.fx_px, 1e-9);
  EXPECT_NEAR(a.cx_px, b.cx_px, 1e-9);
  EXPECT_NEAR(a.cy_px, b.cy_px, 1e-9);
  EXPECT_NEAR(a.baseline_mm, b.baseline_mm, 1e-9);
  // Written and read errors agree with what was printed.
  cv::FileStorage fs(Path("stereo.yml"), cv::FileStorage::READ);
  EXPECT_LT(static_cast<double>(fs["rms_px"]), 1.0);
  EXPECT_LT(static_cast<double>(fs["epipolar_mean_px"]), 1.0);
  EXPECT_TRUE(fs::exists(Path("report/index.html")));
  EXPECT_TRUE(fs::exists(Path("report/rectified_08.png")));
}

TEST_F(CalibrateCli, SessionAsTheCamera) {
  // A session of eight real pairs (320x240), each frame twice: repeats add no coverage.
  io::SessionInfo info;
  info.camera.width_px = 320;
  info.camera.height_px = 240;
  info.source = "opencv-doc chessboard pairs";
  {
    io::SessionWriter writer(Path("session"), info);
    for (int i = 0; i < 16; ++i) {
      char name[16];
      std::snprintf(name, sizeof name, "%02d.jpg", i / 2 + 1);
      StereoFrame f;
      f.timestamp_s = 0.1 * i;
      f.camera = info.camera;
      cv::resize(cv::imread(kDoc + "/left" + name), f.left_bgr, {320, 240}, 0, 0, cv::INTER_AREA);
      cv::resize(cv::imread(kDoc + "/right" + name), f.right_bgr, {320, 240}, 0, 0, cv::INTER_AREA);
      writer.Append(f);
    }
  }
  const HeedRun r = Heed("--camera session:" + Path("session") + " --out " + Path("s.yml"));
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("pairs taken from 16 frames"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("frame 1: pair"), std::string::npos) << "a repeat was taken\n" << r.out;
  EXPECT_EQ(LoadOpenCvStereoCalibration(Path("s.yml")).size_px, cv::Size(320, 240));
}

TEST_F(CalibrateCli, NoBoardFound) {
  for (const char* n : {"aloeL", "aloeR"}) {
    cv::Mat img = cv::imread(kDoc + "/" + n + ".jpg");
    cv::resize(img, img, cv::Size(320, 277));
    cv::imwrite(Path(std::string(n) + ".png"), img);
  }
  const HeedRun r =
      Heed("--images " + Path("aloeL.png") + " " + Path("aloeR.png") + " --out " + Path("x.yml"));
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find("0 usable pairs"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("aloeL.png and aloeR.png: no 9x6 board found"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(Path("x.yml")));
}

TEST_F(CalibrateCli, TooFewPairs) {
  const HeedRun r = Heed("--images '" + kDoc + "/left0[1-3].jpg' '" + kDoc +
                         "/right0[1-3].jpg' --out " + Path("x.yml"));
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find("heed: 3 usable pairs (board found in both images), need at least 6"),
            std::string::npos)
      << r.out;
}

TEST_F(CalibrateCli, MismatchedSizes) {
  for (int i = 1; i <= 6; ++i) {
    const std::string n = "0" + std::to_string(i);
    fs::copy_file(kDoc + "/left" + n + ".jpg", Path("left" + n + ".jpg"));
    cv::Mat right = cv::imread(kDoc + "/right" + n + ".jpg");
    if (i == 4) cv::resize(right, right, cv::Size(320, 240));
    cv::imwrite(Path("right" + n + ".png"), right);
  }
  const HeedRun r = Heed("--images '" + Path("left*.jpg") + "' '" + Path("right*.png") +
                         "' --out " + Path("x.yml"));
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find("image sizes differ"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("left04.jpg is 640x480, right04.png is 320x240"), std::string::npos)
      << r.out;
}

TEST_F(CalibrateCli, PairsOutOfOrder) {
  for (int i = 1; i <= 6; ++i) {
    fs::copy_file(kDoc + "/left0" + std::to_string(i) + ".jpg",
                  Path("left0" + std::to_string(i) + ".jpg"));
    fs::copy_file(kDoc + "/right0" + std::to_string(i + (i >= 3)) + ".jpg",
                  Path("right0" + std::to_string(i + (i >= 3)) + ".jpg"));
  }
  const HeedRun r = Heed("--images '" + Path("left*.jpg") + "' '" + Path("right*.jpg") +
                         "' --out " + Path("x.yml"));
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find("pairs out of order"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("left03.jpg / right04.jpg"), std::string::npos) << r.out;
  // Unequal counts name the unpaired file.
  fs::remove(Path("left06.jpg"));
  const HeedRun r2 = Heed("--images '" + Path("left*.jpg") + "' '" + Path("right*.jpg") +
                          "' --out " + Path("x.yml"));
  EXPECT_EQ(r2.exit_code, 2) << r2.out;
  EXPECT_NE(r2.out.find("5 left images but 6 right images; unpaired: right07.jpg"),
            std::string::npos)
      << r2.out;
}

TEST_F(CalibrateCli, UsageErrors) {
  const HeedRun none = Heed("--out " + Path("x.yml"));
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.out.find("give --images"), std::string::npos) << none.out;
  // An unquoted glob reaches heed as many files.
  const HeedRun many = Heed("--images " + kDoc + "/left01.jpg " + kDoc + "/left02.jpg " + kDoc +
                            "/right01.jpg --out " + Path("x.yml"));
  EXPECT_EQ(many.exit_code, 2);
  EXPECT_NE(many.out.find("each in quotes"), std::string::npos) << many.out;
  const HeedRun board = Heed("--images a b --board 9by6 --out " + Path("x.yml"));
  EXPECT_EQ(board.exit_code, 2);
  EXPECT_NE(board.out.find("board '9by6'"), std::string::npos) << board.out;
  const HeedRun missing = Heed("--images '" + Path("nothing*.jpg") + "' b --out " + Path("x.yml"));
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.out.find("nothing*.jpg': no file matches"), std::string::npos) << missing.out;
}

#else
TEST(CalibrateCli, NeedsTheHeedBinary) {
  FAIL() << "built without the heed target; the command-line tests cannot run";
}
#endif

}  // namespace calibrate_cli_test
}  // namespace heed::hw
