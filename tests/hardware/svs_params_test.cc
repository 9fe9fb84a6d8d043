#include "heed/hardware/svs_params.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "heed/hardware/stereo_calibration.h"
#include "source_tree.h"

namespace heed::hw {
namespace svs_params_test {

using ::testing::AllOf;
using ::testing::HasSubstr;

const std::string kData = heed::test::SourceDir() + "/tests/hardware/data";

std::string Read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(SvsParams, ParsesTheSampleFile) {
  const SvsParams p = LoadSvsParamsFile(kData + "/svs_sample_640x480.ini");
  EXPECT_EQ(p.version, "4.0");
  EXPECT_EQ(p.stereo.ndisp, 48);
  EXPECT_EQ(p.stereo.dpp, 16);
  EXPECT_EQ(p.stereo.offx, 4);
  EXPECT_EQ(p.stereo.corrxsize, 11);
  EXPECT_EQ(p.stereo.thresh, 10);
  EXPECT_EQ(p.stereo.unique, 12);
  EXPECT_EQ(p.stereo.lr, 1);
  EXPECT_DOUBLE_EQ(p.external.tx_mm, -88.9);
  EXPECT_DOUBLE_EQ(p.external.ry_rad, -0.0045);
  EXPECT_EQ(p.left.pwidth_px, 640);
  EXPECT_EQ(p.left.pheight_px, 480);
  EXPECT_DOUBLE_EQ(p.left.f_px, 511.2);
  EXPECT_DOUBLE_EQ(p.left.fy_px, 512.6);
  EXPECT_DOUBLE_EQ(p.left.cx_px, 321.4);
  EXPECT_DOUBLE_EQ(p.left.tau1, 0.0011);
  EXPECT_DOUBLE_EQ(p.right.kappa1, -0.147);
  EXPECT_DOUBLE_EQ(p.left.proj(0, 2), 318.2);
  EXPECT_DOUBLE_EQ(p.right.proj(0, 3), -45694.6);
  EXPECT_DOUBLE_EQ(p.left.rect(0, 2), 9.999833e-03);
  EXPECT_DOUBLE_EQ(p.left.rect(2, 0), -9.999833e-03);
  EXPECT_DOUBLE_EQ(p.right.rect(2, 2), 9.9998e-01);
  // Keys not interpreted are kept, not dropped.
  EXPECT_EQ(p.other.at("image/gain"), "40");
  EXPECT_EQ(p.other.at("stereo/convx"), "11");
  EXPECT_EQ(p.other.at("global/GRz"), "0.000000");
}

TEST(SvsParams, ErrorsNameFileLineAndKey) {
  EXPECT_THAT([] { LoadSvsParamsFile(kData + "/svs_bad_number.ini"); },
              testing::ThrowsMessage<std::invalid_argument>(
                  AllOf(HasSubstr("svs_bad_number.ini:47:"), HasSubstr("key 'f' in [left camera]"),
                        HasSubstr("expected a number, got '511.2x'"))));
  EXPECT_THAT(
      [] { LoadSvsParamsFile(kData + "/svs_missing_key.ini"); },
      testing::ThrowsMessage<std::invalid_argument>(AllOf(
          HasSubstr("svs_missing_key.ini"), HasSubstr("[right camera] is missing key 'Cy'"))));
  EXPECT_THAT([] { LoadSvsParamsFile(kData + "/svs_short_matrix.ini"); },
              testing::ThrowsMessage<std::invalid_argument>(AllOf(
                  HasSubstr("svs_short_matrix.ini:64:"), HasSubstr("key 'rect' in [left camera]"),
                  HasSubstr("expected 9 numbers, got '[right' after 6"))));
  EXPECT_THAT([] { LoadSvsParamsFile(kData + "/svs_no_header.ini"); },
              testing::ThrowsMessage<std::invalid_argument>(
                  AllOf(HasSubstr("svs_no_header.ini:1:"), HasSubstr("'# SVS Engine v ...'"))));
  EXPECT_THAT(
      [] { LoadSvsParamsFile(kData + "/svs_unknown_section.ini"); },
      testing::ThrowsMessage<std::invalid_argument>(
          AllOf(HasSubstr("svs_unknown_section.ini:91:"), HasSubstr("unknown section [globals]"))));
  EXPECT_THAT(
      [] { LoadSvsParamsFile(kData + "/does_not_exist.ini"); },
      testing::ThrowsMessage<std::invalid_argument>(HasSubstr("cannot read SVS parameter file")));
}

TEST(SvsParams, MalformedTextCases) {
  const std::string head = "# SVS Engine v 4.0 Stereo Camera Parameter File\n";
  EXPECT_THAT([&] { ParseSvsParams(head + "ndisp 48\n", "t.ini"); },
              testing::ThrowsMessage<std::invalid_argument>(
                  HasSubstr("t.ini:2: key 'ndisp' before any [section]")));
  EXPECT_THAT([&] { ParseSvsParams(head + "[stereo]\nndisp 48\nndisp 32\n", "t.ini"); },
              testing::ThrowsMessage<std::invalid_argument>(
                  HasSubstr("t.ini:4: key 'ndisp' in [stereo]: appears twice")));
  EXPECT_THAT([&] { ParseSvsParams(head + "[stereo]\nndisp 4.5\n", "t.ini"); },
              testing::ThrowsMessage<std::invalid_argument>(
                  HasSubstr("t.ini:3: key 'ndisp' in [stereo]: expected an integer, got '4.5'")));
  EXPECT_THAT([&] { ParseSvsParams(head + "[stereo]\nndisp\n", "t.ini"); },
              testing::ThrowsMessage<std::invalid_argument>(
                  HasSubstr("key 'ndisp' in [stereo]: has no value")));
  EXPECT_THAT([&] { ParseSvsParams("# SVS Engine v 1.5 Stereo\n", "t.ini"); },
              testing::ThrowsMessage<std::invalid_argument>(HasSubstr("older than 2.1")));
  EXPECT_THAT([&] { ParseSvsParams("", "t.ini"); },
              testing::ThrowsMessage<std::invalid_argument>(HasSubstr("t.ini: empty")));
}

// Found by fuzzing: a line of only \v or \f was kept by the trimming but had no token (segfault).
TEST(SvsParams, LinesOfOtherWhiteSpaceAreBlank) {
  const std::string path = kData + "/repro/svs-empty-token-line.ini";
  EXPECT_THAT([&] { LoadSvsParamsFile(path); },
              testing::ThrowsMessage<std::invalid_argument>(
                  HasSubstr(path + ": [left camera] is missing key 'pwidth'")));
  const std::string head = "# SVS Engine v 4.0\n";
  for (const char* blank : {"\v", "\f", " \f\v\t ", "\f\r"}) {
    EXPECT_THAT([&] { ParseSvsParams(head + "[stereo]\n" + blank + "\n", "t.ini"); },
                testing::ThrowsMessage<std::invalid_argument>(
                    HasSubstr("t.ini: [left camera] is missing key 'pwidth'")));
  }
  // \f between key and value separates them like a space.
  std::string text = Read(kData + "/svs_sample_640x480.ini");
  text.replace(text.find("[image]\n"), 8, "[image]\nq\f7\n");
  const SvsParams p = ParseSvsParams(text, "t.ini");
  EXPECT_EQ(p.other.at("image/q"), "7");
}

// Numbers must be finite, integers whole and within int: no wrap, no infinity.
TEST(SvsParams, NumbersAreFiniteAndIntegersInRange) {
  const std::string head = "# SVS Engine v 4.0\n";
  for (const char* bad : {"99999999999", "-2147483649", "1e3", "0x10"}) {
    EXPECT_THAT([&] { ParseSvsParams(head + "[stereo]\nndisp " + bad + "\n", "t.ini"); },
                testing::ThrowsMessage<std::invalid_argument>(
                    HasSubstr(std::string("t.ini:3: key 'ndisp' in [stereo]: expected an integer, "
                                          "got '") +
                              bad + "'")));
  }
  for (const char* bad : {"inf", "nan", "1e400", "-1e999"}) {
    EXPECT_THAT([&] { ParseSvsParams(head + "[external]\nTx " + bad + "\n", "t.ini"); },
                testing::ThrowsMessage<std::invalid_argument>(
                    HasSubstr(std::string("t.ini:3: key 'Tx' in [external]: expected a number, "
                                          "got '") +
                              bad + "'")));
  }
  EXPECT_THAT([&] { ParseSvsParams(head + "[left camera]\nproj 1 2 nan\n", "t.ini"); },
              testing::ThrowsMessage<std::invalid_argument>(HasSubstr(
                  "key 'proj' in [left camera]: expected 12 numbers, got 'nan' after 2")));
}

// The camera stores the same text 4 bytes per register, most significant byte first.
std::vector<uint32_t> ToQuadlets(const std::string& text) {
  std::vector<uint32_t> q;
  for (size_t i = 0; i < text.size(); i += 4) {
    uint32_t v = 0;
    for (size_t k = 0; k < 4; ++k)
      v = (v << 8) | (i + k < text.size() ? static_cast<uint8_t>(text[i + k]) : 0);
    q.push_back(v);
  }
  q.push_back(0);           // end marker
  q.push_back(0x41424344);  // garbage after it is ignored
  return q;
}

TEST(SvsParams, QuadletsFromTheCameraGiveTheSameParameters) {
  const std::string text = Read(kData + "/svs_sample_640x480.ini");
  EXPECT_EQ(SvsTextFromQuadlets(ToQuadlets(text)), text);
  EXPECT_EQ(SvsTextFromQuadlets({0x41424344, 0x45000000}), "ABCDE");  // NUL ends the text
  EXPECT_EQ(SvsTextFromQuadlets({0xFFFFFFFF}), "");                   // unprogrammed flash
  const SvsParams p = ParseSvsParams(SvsTextFromQuadlets(ToQuadlets(text)), "camera");
  EXPECT_DOUBLE_EQ(p.right.proj(0, 3), -45694.6);
}

TEST(SvsCalibration, CameraModelScaledToTheCaptureSize) {
  const SvsParams p = LoadSvsParamsFile(kData + "/svs_sample_640x480.ini");
  const StereoCalibration cal = CalibrationFromSvs(p, "sample");
  EXPECT_NEAR(cal.BaselineMm(), 88.9, 1e-9);
  // OpenCV's distortion order k1 k2 p1 p2 k3 = kappa1 kappa2 tau1 tau2 kappa3.
  EXPECT_DOUBLE_EQ(cal.D1.at<double>(0, 0), -0.151);
  EXPECT_DOUBLE_EQ(cal.D1.at<double>(0, 2), 0.0011);
  EXPECT_DOUBLE_EQ(cal.D1.at<double>(0, 3), -0.0007);
  EXPECT_DOUBLE_EQ(cal.K2(1, 1), 516.9);

  const StereoRectifier full(cal, {640, 480});
  EXPECT_DOUBLE_EQ(full.Model().fx_px, 514.0);
  EXPECT_DOUBLE_EQ(full.Model().cx_px, 318.2);
  EXPECT_NEAR(full.Model().baseline_mm, 88.9, 1e-9);

  const StereoRectifier quarter(cal, {320, 240});
  const CameraModel& m = quarter.Model();
  EXPECT_EQ(m.width_px, 320);
  EXPECT_EQ(m.height_px, 240);
  EXPECT_DOUBLE_EQ(m.fx_px, 257.0);
  EXPECT_DOUBLE_EQ(m.fy_px, 257.0);
  EXPECT_NEAR(m.cx_px, (318.2 + 0.5) * 0.5 - 0.5, 1e-12);
  EXPECT_NEAR(m.cy_px, (240.6 + 0.5) * 0.5 - 0.5, 1e-12);
  EXPECT_NEAR(m.baseline_mm, 88.9, 1e-9);
  EXPECT_TRUE(m.rectified);
}

TEST(SvsCalibration, BaselineFromExternalWhenProjHasNone) {
  SvsParams p = LoadSvsParamsFile(kData + "/svs_sample_640x480.ini");
  p.right.proj(0, 3) = 0.0;
  const StereoCalibration cal = CalibrationFromSvs(p, "sample");
  EXPECT_NEAR(cal.BaselineMm(), std::sqrt(88.9 * 88.9 + 0.21 * 0.21 + 1.05 * 1.05), 1e-9);
}

TEST(SvsCalibration, RejectsInconsistentCameras) {
  SvsParams p = LoadSvsParamsFile(kData + "/svs_sample_640x480.ini");
  p.right.pwidth_px = 320;
  EXPECT_THAT([&] { CalibrationFromSvs(p, "sample.ini"); },
              testing::ThrowsMessage<std::invalid_argument>(
                  HasSubstr("sample.ini: left camera is 640x480 but right camera is 320x480")));
  p = LoadSvsParamsFile(kData + "/svs_sample_640x480.ini");
  p.right.proj(0, 3) = 45694.6;  // swapped cameras
  EXPECT_THAT(
      [&] { CalibrationFromSvs(p, "sample.ini"); },
      testing::ThrowsMessage<std::invalid_argument>(HasSubstr("are left and right swapped?")));
  p = LoadSvsParamsFile(kData + "/svs_sample_640x480.ini");
  const StereoCalibration cal = CalibrationFromSvs(p, "sample.ini");
  EXPECT_THAT(
      [&] {
        StereoRectifier(cal, {320, 200});
      },
      testing::ThrowsMessage<std::invalid_argument>(HasSubstr("another aspect ratio")));
}

}  // namespace svs_params_test
}  // namespace heed::hw
