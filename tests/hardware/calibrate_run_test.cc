// hw::CalibrateFromImages (heed calibrate's procedure, calibrate_run.h) on a few of opencv-doc's
// real chessboard pairs (/usr/share/doc/opencv-doc/examples/data, installed by tools/setup.sh;
// without it the test fails): what it reports, the file it writes and reads back, and bad input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "heed/hardware/calibrate_run.h"
#include "heed/hardware/stereo_calibration.h"

namespace heed::hw {
namespace calibrate_run_test {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;

const std::string kDoc = "/usr/share/doc/opencv-doc/examples/data";

TEST(CalibrateRun, FromImagesReportsWritesAndReadsBack) {
  ASSERT_TRUE(fs::exists(kDoc + "/left01.jpg")) << "install opencv-doc (tools/setup.sh)";
  const fs::path dir = fs::temp_directory_path() / "heed_calibrate_run";
  fs::remove_all(dir);
  fs::create_directories(dir);
  CalibrateRunOptions o;
  o.out = (dir / "stereo.yml").string();
  o.min_pairs = 3;
  std::string log;
  CalibrateFromImages({kDoc + "/left0[1-4].jpg", kDoc + "/right0[1-4].jpg"}, o,
                      [&](const std::string& line) { log += line; });
  EXPECT_THAT(log, StartsWith("calibrate: 4 pairs, looking for a 9x6 board\n"));
  EXPECT_THAT(log, HasSubstr("wrote " + o.out + " (rectified: f "));
  const StereoCalibration reloaded = LoadOpenCvStereoCalibration(o.out);
  EXPECT_EQ(reloaded.size_px, cv::Size(640, 480));
  fs::remove_all(dir);
}

TEST(CalibrateRun, BadInputIsNamed) {
  CalibrateRunOptions o;
  o.out = "/nonexistent/stereo.yml";
  try {
    CalibrateFromImages({"left*.jpg"}, o, {});
    FAIL() << "one pattern accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("--images takes two patterns, left then right"));
    EXPECT_THAT(e.what(), HasSubstr("(got 1 arguments)"));
  }
  try {
    CalibrateFromImages({"/nonexistent/l*.jpg", "/nonexistent/r*.jpg"}, o, {});
    FAIL() << "a pattern matching nothing accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("'/nonexistent/l*.jpg': no file matches"));
  }
  o.board = "9by6";
  EXPECT_THROW(CalibrateFromImages({"a", "b"}, o, {}), std::invalid_argument);
}

}  // namespace calibrate_run_test
}  // namespace heed::hw
