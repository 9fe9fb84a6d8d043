#include "heed/io/session.h"

#include <filesystem>
#include <fstream>

#include <opencv2/imgcodecs.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "heed/io/json.h"
#include "source_tree.h"

namespace heed::io {
namespace session_test {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;

class SessionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("heed_session_test_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  StereoFrame MakeFrame(double t, int shade) {
    StereoFrame f;
    f.timestamp_s = t;
    f.left_bgr = cv::Mat(240, 320, CV_8UC3, cv::Scalar(shade, 10, 20));
    f.right_bgr = cv::Mat(240, 320, CV_8UC3, cv::Scalar(shade, 30, 40));
    f.disparity_px16 = cv::Mat(240, 320, CV_16S, cv::Scalar(16 * 20));
    f.disparity_px16.at<short>(0, 0) = -16;  // invalid: stored and read back as 0
    f.pantilt = {0.25, -0.125, true};
    f.known_faces = std::vector<KnownFace>{{cv::Rect(10, 20, 30, 40)}};
    return f;
  }

  // With partial_ground_truth, only the second frame gets a ground-truth line (an error).
  void WriteTwoFrames(bool partial_ground_truth = false) {
    SessionInfo info;
    info.camera.fx_px = 500;
    info.rig.base_height_mm = 1300;
    info.source = "test";
    SessionWriter w(dir_.string(), info);
    w.Append(MakeFrame(0.0, 100));
    const nlohmann::json gt = {{"people", nlohmann::json::array()}};
    w.Append(MakeFrame(0.1, 200), partial_ground_truth ? &gt : nullptr);
  }

  void RewriteIndexLine(int line, const std::string& text) {
    std::ifstream in(dir_ / "frames.jsonl");
    std::vector<std::string> lines;
    for (std::string s; std::getline(in, s);) lines.push_back(s);
    lines.at(line) = text;
    std::ofstream out(dir_ / "frames.jsonl");
    for (const auto& s : lines) out << s << "\n";
  }

  fs::path dir_;
};

TEST_F(SessionTest, RoundTripKeepsImagesStateAndCamera) {
  WriteTwoFrames();
  SessionReader r(dir_.string());
  EXPECT_EQ(r.frame_count(), 2u);
  EXPECT_EQ(r.info().camera.fx_px, 500);
  EXPECT_EQ(r.info().rig.base_height_mm, 1300);
  StereoFrame f;
  ASSERT_TRUE(r.Grab(&f));
  EXPECT_EQ(f.timestamp_s, 0.0);
  EXPECT_EQ(f.left_bgr.at<cv::Vec3b>(5, 5), cv::Vec3b(100, 10, 20));
  EXPECT_EQ(f.right_bgr.at<cv::Vec3b>(5, 5), cv::Vec3b(100, 30, 40));
  EXPECT_EQ(f.disparity_px16.type(), CV_16S);
  EXPECT_EQ(f.disparity_px16.at<short>(1, 1), 16 * 20);
  EXPECT_EQ(f.disparity_px16.at<short>(0, 0), 0);
  EXPECT_DOUBLE_EQ(f.pantilt.pan_rad, 0.25);
  EXPECT_DOUBLE_EQ(f.pantilt.tilt_rad, -0.125);
  EXPECT_TRUE(f.pantilt.moving);
  ASSERT_TRUE(f.known_faces.has_value());
  EXPECT_EQ(f.known_faces->at(0).box_px, cv::Rect(10, 20, 30, 40));
  EXPECT_EQ(f.camera.fx_px, 500);
  ASSERT_TRUE(r.Grab(&f));
  EXPECT_EQ(f.left_bgr.at<cv::Vec3b>(5, 5), cv::Vec3b(200, 10, 20));
  EXPECT_FALSE(r.Grab(&f));
}

TEST_F(SessionTest, GroundTruthMustCoverEveryFrame) {
  WriteTwoFrames(/*partial_ground_truth=*/true);
  try {
    SessionReader r(dir_.string());
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("ground_truth.jsonl: has 1 lines for 2 frames"));
  }
}

TEST_F(SessionTest, WriterRefusesToOverwriteASession) {
  fs::create_directories(dir_);
  std::ofstream(dir_ / "session.json") << "{}";
  EXPECT_THROW(
      {
        try {
          SessionWriter w(dir_.string(), SessionInfo{});
        } catch (const std::runtime_error& e) {
          EXPECT_THAT(e.what(), HasSubstr("already holds a session"));
          throw;
        }
      },
      std::runtime_error);
}

TEST_F(SessionTest, MissingFrameFileNamesLineAndFile) {
  WriteTwoFrames();
  fs::remove(dir_ / "left" / "000001.png");
  try {
    SessionReader r(dir_.string());
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("frames.jsonl:2: missing frame file"));
    EXPECT_THAT(e.what(), HasSubstr("000001.png"));
  }
}

// What an interrupted or damaged recording leaves. `frames` frames with ground truth (t_s).
class DamagedSessionTest : public SessionTest {
 protected:
  void WriteFrames(int frames) {
    SessionInfo info;
    SessionWriter w(dir_.string(), info);
    for (int i = 0; i < frames; ++i) {
      const nlohmann::json gt = {{"t_s", 0.1 * i}, {"people", nlohmann::json::array()}};
      w.Append(MakeFrame(0.1 * i, 10 * i), &gt);
    }
  }
  std::string Error() {
    try {
      SessionReader r(dir_.string());
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "no error";
  }
  // Cuts `bytes` bytes off the end of a file.
  void Cut(const fs::path& file, std::uintmax_t bytes) {
    fs::resize_file(file, fs::file_size(file) - bytes);
  }
  void DropLastLine(const fs::path& file) {
    std::ifstream in(file);
    std::vector<std::string> lines;
    for (std::string s; std::getline(in, s);) lines.push_back(s);
    lines.pop_back();
    std::ofstream out(file);
    for (const auto& s : lines) out << s << "\n";
  }
};

TEST_F(DamagedSessionTest, AnImageCutShortIsFoundWhenTheSessionIsOpened) {
  WriteFrames(4);
  Cut(dir_ / "right" / "000002.png", 100);
  EXPECT_THAT(Error(),
              AllOf(HasSubstr("frames.jsonl:3: "), HasSubstr("right/000002.png is cut short")));
}

TEST_F(DamagedSessionTest, AnImageOfTheWrongSizeNamesTheFileAndLine) {
  WriteFrames(3);
  cv::imwrite((dir_ / "left" / "000001.png").string(), cv::Mat(480, 640, CV_8UC3));
  EXPECT_THAT(Error(), AllOf(HasSubstr("frames.jsonl:2: "),
                             HasSubstr("left/000001.png is 640x480, expected the session "
                                       "camera's 320x240")));
  cv::imwrite((dir_ / "left" / "000001.png").string(), cv::Mat(240, 320, CV_8UC3));
  cv::imwrite((dir_ / "disparity" / "000002.png").string(), cv::Mat(240, 320, CV_8UC3));
  EXPECT_THAT(Error(), AllOf(HasSubstr("frames.jsonl:3: "),
                             HasSubstr("disparity/000002.png: expected a 16-bit grey PNG")));
  std::ofstream(dir_ / "left" / "000000.png") << "not a png at all, but long enough to read";
  EXPECT_THAT(Error(), AllOf(HasSubstr("frames.jsonl:1: "), HasSubstr("is not a PNG image")));
}

TEST_F(DamagedSessionTest, ALastIndexLineCutShortIsLeftOutWithAWarning) {
  WriteFrames(3);
  Cut(dir_ / "frames.jsonl", 30);  // the newline and the end of the third line
  SessionReader r(dir_.string());
  EXPECT_EQ(r.frame_count(), 2u);
  ASSERT_EQ(r.warnings().size(), 2u);
  EXPECT_THAT(r.warnings()[0],
              HasSubstr("frames.jsonl:3: the last line is cut short (the recording was "
                        "interrupted); its frame is left out"));
  // The ground truth of the frame left out is one line more than the frames: left out too.
  EXPECT_THAT(r.warnings()[1], HasSubstr("ground_truth.jsonl: has 3 lines for 2 frames"));
  StereoFrame f;
  int grabbed = 0;
  while (r.Grab(&f)) {
    ASSERT_NE(r.LastGroundTruth(), nullptr);
    EXPECT_EQ((*r.LastGroundTruth())["t_s"].get<double>(), f.timestamp_s);
    ++grabbed;
  }
  EXPECT_EQ(grabbed, 2);
}

TEST_F(DamagedSessionTest, ALineCutShortElsewhereIsStillAnError) {
  WriteFrames(3);
  RewriteIndexLine(1, R"({"index": 1, "t_s": 0.1, "left": "left/00)");
  EXPECT_THAT(Error(), HasSubstr("frames.jsonl:2: not valid JSON"));
}

TEST_F(DamagedSessionTest, AFinalLineWithoutNewlineButWholeIsKept) {
  WriteFrames(2);
  Cut(dir_ / "frames.jsonl", 1);
  SessionReader r(dir_.string());
  EXPECT_EQ(r.frame_count(), 2u);
  EXPECT_TRUE(r.warnings().empty());
}

TEST_F(DamagedSessionTest, GroundTruthOneLineShortLeavesOutTheLastFrame) {
  WriteFrames(3);
  DropLastLine(dir_ / "ground_truth.jsonl");
  SessionReader r(dir_.string());
  EXPECT_EQ(r.frame_count(), 2u);
  ASSERT_EQ(r.warnings().size(), 1u);
  EXPECT_THAT(r.warnings()[0], HasSubstr("ground_truth.jsonl: has 2 lines for 3 frames (the "
                                         "recording was interrupted): the last frame"));
  // A cut last truth line is the same case.
  fs::remove_all(dir_);
  WriteFrames(3);
  Cut(dir_ / "ground_truth.jsonl", 10);
  SessionReader cut(dir_.string());
  EXPECT_EQ(cut.frame_count(), 2u);
  EXPECT_EQ(cut.warnings().size(), 2u);
}

TEST_F(DamagedSessionTest, GroundTruthOfOtherFramesIsStillAnError) {
  WriteFrames(3);
  // Two lines short, or one short but not the last frame's: no guessing.
  DropLastLine(dir_ / "ground_truth.jsonl");
  DropLastLine(dir_ / "ground_truth.jsonl");
  EXPECT_THAT(Error(), HasSubstr("ground_truth.jsonl: has 1 lines for 3 frames"));
  fs::remove_all(dir_);
  WriteFrames(3);
  std::ofstream(dir_ / "ground_truth.jsonl") << R"({"t_s": 0.0, "people": []})"
                                             << "\n"
                                             << R"({"t_s": 0.2, "people": []})"
                                             << "\n";
  EXPECT_THAT(Error(), HasSubstr("ground_truth.jsonl: has 2 lines for 3 frames"));
}

TEST_F(SessionTest, TimestampsMustIncrease) {
  WriteTwoFrames();
  RewriteIndexLine(1, R"({"t_s": 0.0, "left": "left/000001.png", "right": "right/000001.png"})");
  try {
    SessionReader r(dir_.string());
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("frames.jsonl:2: t_s 0.000000 is not after"));
  }
}

TEST_F(SessionTest, WrongTypeNamesTheKey) {
  WriteTwoFrames();
  RewriteIndexLine(0, R"({"t_s": "zero", "left": "left/000000.png"})");
  try {
    SessionReader r(dir_.string());
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("frames.jsonl:1.t_s: expected a number, got \"zero\""));
  }
}

TEST_F(SessionTest, BadCameraInHeaderNamesTheField) {
  WriteTwoFrames();
  std::ofstream(dir_ / "session.json")
      << R"({"format": "heed-session", "version": 1, "camera": {"width_px": 320,
      "height_px": 240, "fx_px": -5, "fy_px": 500, "cx_px": 160, "cy_px": 120,
      "baseline_mm": 90}})";
  try {
    SessionReader r(dir_.string());
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("camera: CameraModel.fx_px = -5"));
  }
}

// What a session reader throws for bad input, and that it is one of the two kinds heed turns
// into exit 2 (std::invalid_argument, std::runtime_error); anything else is an exit-3 bug.
std::string OpenError(const fs::path& dir) {
  try {
    SessionReader r(dir.string());
  } catch (const std::invalid_argument& e) {
    return e.what();
  } catch (const std::runtime_error& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("wrong exception type: ") + e.what();
  }
  return "no error";
}

// Found by fuzzing: 1e400 threw nlohmann's out_of_range (exit 3), wrong known_faces types threw
// type_error, and an error message dump()ed a value nested 200,000 deep (stack overflow).
TEST_F(SessionTest, NumbersNoDoubleHoldsNameFileAndLine) {
  WriteTwoFrames();
  RewriteIndexLine(1, R"({"t_s": 1e400, "left": "left/000001.png", "right": "right/000001.png"})");
  EXPECT_THAT(OpenError(dir_), AllOf(HasSubstr("frames.jsonl:2: not valid JSON"),
                                     HasSubstr("number overflow parsing '1e400'")));
  std::ofstream(dir_ / "session.json") << R"({"format": "heed-session", "version": 1e400})";
  EXPECT_THAT(OpenError(dir_), AllOf(HasSubstr("session.json: not valid JSON"),
                                     HasSubstr("number overflow parsing '1e400'")));
}

TEST_F(SessionTest, DeepNestingIsRefusedWithoutRecursion) {
  WriteTwoFrames();
  const std::string deep = std::string(200000, '[') + std::string(200000, ']');
  RewriteIndexLine(0, R"({"t_s": )" + deep + R"(, "left": "left/000000.png"})");
  EXPECT_THAT(OpenError(dir_),
              HasSubstr("frames.jsonl:1: not valid JSON here: nested deeper than 64 levels"));
  // Shallow enough to parse, a container in a message is named by kind, never printed.
  RewriteIndexLine(0, R"({"t_s": [[[[1]]]], "left": "left/000000.png"})");
  EXPECT_THAT(OpenError(dir_),
              HasSubstr("frames.jsonl:1.t_s: expected a number, got an array of 1"));
}

TEST_F(SessionTest, KnownFacesAreBoxesOfIntegersInRange) {
  WriteTwoFrames();
  const std::string head = R"({"t_s": 0, "left": "left/000000.png", "right": "right/000000.png", )";
  RewriteIndexLine(0, head + R"("known_faces": "none"})");
  EXPECT_THAT(OpenError(dir_),
              HasSubstr("frames.jsonl:1.known_faces: expected an array of [x, y, w, h] boxes, "
                        "got \"none\""));
  RewriteIndexLine(0, head + R"("known_faces": [[1e300, 0, 10, 10]]})");
  EXPECT_THAT(OpenError(dir_), HasSubstr("frames.jsonl:1.known_faces[0][0]: expected an integer "
                                         "in [-1048576, 1048576], got 1e+300"));
  RewriteIndexLine(0, head + R"("known_faces": [[0, 0, "w", 10]]})");
  EXPECT_THAT(OpenError(dir_), HasSubstr("known_faces[0][2]: expected an integer"));
  RewriteIndexLine(0, head + R"("known_faces": [[0, 0, -4, 10]]})");
  EXPECT_THAT(OpenError(dir_), HasSubstr("known_faces[0][2]: expected an integer in [0, "));
  RewriteIndexLine(0, head + R"("known_faces": [[1, 2]]})");
  EXPECT_THAT(OpenError(dir_),
              HasSubstr("known_faces[0]: expected an [x, y, w, h] box, got an array of 2"));
}

TEST_F(SessionTest, IntegersMustFit) {
  WriteTwoFrames();
  std::ofstream(dir_ / "session.json")
      << R"({"format": "heed-session", "version": 4294967297, "camera": {}})";
  EXPECT_THAT(OpenError(dir_),
              HasSubstr("session.json.version: expected an integer, got 4294967297"));
}

// Ground truth is checked when the session opens, not after the whole replay.
TEST_F(SessionTest, GroundTruthMagnitudesAreCheckedAtOpen) {
  SessionInfo info;
  info.camera.fx_px = 500;
  {
    SessionWriter w(dir_.string(), info);
    for (int i = 0; i < 12; ++i) w.Append(MakeFrame(i / 15.0, 10 * i));
  }
  fs::copy_file(fs::path(heed::test::TestDataDir()) / "repro" /
                    "session-late-error-gt-1e308.ground_truth.jsonl",
                dir_ / "ground_truth.jsonl");
  EXPECT_THAT(
      OpenError(dir_),
      HasSubstr("ground_truth.jsonl:8: pan_true_rad: expected an angle within [-2 pi, 2 pi] "
                "rad, got 1e+308"));
  std::ofstream(dir_ / "ground_truth.jsonl")
      << R"({"t_s": 0, "people": [{"id": 1, "head_box_px": [0, 0, 1e300, 1]}]})"
         "\n";
  EXPECT_THAT(OpenError(dir_), HasSubstr("ground_truth.jsonl:1: people[0].head_box_px[2]: expected "
                                         "a pixel coordinate within 1e9 px, got 1e+300"));
  std::ofstream(dir_ / "ground_truth.jsonl") << R"({"people": [{"id": -3}]})"
                                                "\n";
  EXPECT_THAT(OpenError(dir_),
              HasSubstr("ground_truth.jsonl:1: people[0].id: expected an integer id"));
  std::ofstream(dir_ / "ground_truth.jsonl") << "[1, 2]\n";
  EXPECT_THAT(OpenError(dir_),
              HasSubstr("ground_truth.jsonl:1: expected an object, got an array of 2"));
  std::ofstream(dir_ / "ground_truth.jsonl") << R"({"t_s": 1e400})"
                                                "\n";
  EXPECT_THAT(OpenError(dir_), HasSubstr("ground_truth.jsonl:1: not valid JSON"));
}

TEST_F(SessionTest, NotASessionFolder) {
  fs::create_directories(dir_);
  try {
    SessionReader r(dir_.string());
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("not a session folder (no session.json)"));
  }
}

}  // namespace session_test
}  // namespace heed::io
