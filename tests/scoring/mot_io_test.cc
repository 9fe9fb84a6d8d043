#include "heed/scoring/mot_io.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace heed::scoring {
namespace mot_io_test {

using ::testing::HasSubstr;

std::vector<MotRecord> Parse(const std::string& text) {
  std::istringstream in(text);
  return ParseMot(in, "gt.txt");
}

std::string ParseError(const std::string& text) {
  try {
    Parse(text);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "no error";
}

TEST(MotIoTest, ParsesTheTenColumnLayout) {
  const auto r = Parse(
      "1,3,10.5,20,30,40,0.9,100,-200,2500\r\n"
      "\n"
      " 2 , 3 , 11 , 21 , 30 , 40 , 1 , -1 , -1 , -1 \n"
      "2,+4,1e1,0,5,5,1,-1,-1,-1");  // no final newline
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[0].frame, 1);
  EXPECT_EQ(r[0].id, 3);
  EXPECT_DOUBLE_EQ(r[0].box_px.left_px, 10.5);
  EXPECT_DOUBLE_EQ(r[0].box_px.height_px, 40.0);
  EXPECT_DOUBLE_EQ(r[0].confidence, 0.9);
  EXPECT_EQ(r[0].p_WoH_W_mm, Eigen::Vector3d(100, -200, 2500));
  EXPECT_EQ(r[1].frame, 2);
  EXPECT_DOUBLE_EQ(r[1].box_px.left_px, 11.0);
  EXPECT_EQ(r[2].id, 4);
  EXPECT_DOUBLE_EQ(r[2].box_px.left_px, 10.0);
}

TEST(MotIoTest, ErrorsNameFileLineAndField) {
  EXPECT_THAT(ParseError("1,1,0,0,1,1,1,-1,-1,-1\n1,2,0,0,1,1,1,-1,-1\n"),
              HasSubstr("gt.txt:2: expected 10 comma-separated fields "
                        "(frame,id,left,top,width,height,conf,x,y,z), got 9"));
  EXPECT_THAT(ParseError("one,1,0,0,1,1,1,-1,-1,-1\n"),
              HasSubstr("gt.txt:1: frame 'one' is not an integer"));
  EXPECT_THAT(ParseError("1,2.5,0,0,1,1,1,-1,-1,-1\n"),
              HasSubstr("gt.txt:1: id '2.5' is not an integer"));
  EXPECT_THAT(ParseError("1,1,0,0,1,1x,1,-1,-1,-1\n"),
              HasSubstr("gt.txt:1: height '1x' is not a number"));
  EXPECT_THAT(ParseError("1,1,0,0,1,,1,-1,-1,-1\n"), HasSubstr("height '' is not a number"));
  EXPECT_THAT(ParseError("0,1,0,0,1,1,1,-1,-1,-1\n"),
              HasSubstr("gt.txt:1: frame = 0, expected >= 1"));
  EXPECT_THAT(ParseError("1,1,0,0,-3,1,1,-1,-1,-1\n"), HasSubstr("gt.txt:1: width = -3 < 0"));
  EXPECT_THAT(ParseError("1,1,0,0,1,1,1,nan,-1,-1\n"), HasSubstr("gt.txt:1: x is not finite"));
  EXPECT_THAT(ParseError("1,7,0,0,1,1,1,-1,-1,-1\n\n1,7,5,5,1,1,1,-1,-1,-1\n"),
              HasSubstr("gt.txt:3: frame 1 has id 7 again (first on line 1)"));
  EXPECT_THAT(ParseError("1,1,0,0,1,1,1,-1,-1,-1,\n"), HasSubstr("got 11"));
}

TEST(MotIoTest, WriteThenReadIsExact) {
  std::vector<MotRecord> records(2);
  records[0] = MotRecord{1, 5, Box2d{0.1, 1.0 / 3.0, 12.25, 1e-7}, 0.75,
                         Eigen::Vector3d(123456.789, -0.5, 3000.0)};
  records[1] = MotRecord{4, 6, Box2d{-2.0, 7.0, 8.0, 9.0}, 1.0, Eigen::Vector3d::Constant(-1.0)};
  std::ostringstream out;
  WriteMot(out, records);
  EXPECT_THAT(out.str(), HasSubstr("4,6,-2,7,8,9,1,-1,-1,-1\n"));
  const auto back = Parse(out.str());
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].box_px.top_px, 1.0 / 3.0);  // bit-identical
  EXPECT_EQ(back[0].box_px.height_px, 1e-7);
  EXPECT_EQ(back[0].p_WoH_W_mm, records[0].p_WoH_W_mm);
  EXPECT_EQ(back[1].frame, 4);
}

TEST(MotIoTest, FilesAndSequences) {
  const std::filesystem::path path =
      std::filesystem::path(::testing::TempDir()) / "heed_scoring_mot_io_test.txt";
  HeadSequence seq;
  seq.frames.resize(3);
  seq.frames[0].push_back(HeadObservation{2, Box2d{1, 2, 3, 4}, Eigen::Vector3d(1, 2, 3), 0.5});
  seq.frames[2].push_back(HeadObservation{2, Box2d{5, 6, 7, 8}, Eigen::Vector3d(4, 5, 6), 1.0});
  seq.frames[2].push_back(HeadObservation{9, Box2d{0, 0, 1, 1}, Eigen::Vector3d::Zero(), 1.0});
  WriteMotFile(path, ToMotRecords(seq));
  const auto records = ReadMotFile(path);
  ASSERT_EQ(records.size(), 3u);
  EXPECT_EQ(records[1].frame, 3);
  const HeadSequence back = ToSequence(records, 3);
  ASSERT_EQ(back.frames.size(), 3u);
  EXPECT_TRUE(back.frames[1].empty());
  ASSERT_EQ(back.frames[2].size(), 2u);
  EXPECT_EQ(back.frames[2][1].id, 9);
  EXPECT_EQ(back.frames[0][0].p_WoH_W_mm, Eigen::Vector3d(1, 2, 3));
  std::filesystem::remove(path);

  try {
    ToSequence(records, 2);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("record 1 has frame 3, expected 1..2"));
  }
  try {
    ReadMotFile(path);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("heed_scoring_mot_io_test.txt: cannot open for reading"));
  }
  std::vector<MotRecord> bad(1);
  bad[0].frame = 0;
  std::ostringstream out;
  try {
    WriteMot(out, bad);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("WriteMot: record 0: frame = 0, expected >= 1"));
  }
}

// A file written a frame at a time (the scorer's gt.txt and tracks.txt) is the file written
// whole, and a bad record is named by its index in the whole file.
TEST(MotIoTest, WrittenInPiecesAsWhole) {
  HeadSequence seq;
  seq.frames = {{{3, {1, 2, 3, 4}, {5, 6, 7}, 1.0}, {9, {0.5, 0, 1e-3, 2}, {0, 0, 0}, 1.0}},
                {},
                {{3, {1.25, 2, 3, 4}, {-5, 6, 7e9}, 1.0}}};
  const std::vector<MotRecord> all = ToMotRecords(seq);
  std::ostringstream whole, pieces;
  WriteMot(whole, all);
  WriteMot(pieces, {all[0], all[1]}, 0);
  WriteMot(pieces, {}, 2);
  WriteMot(pieces, {all[2]}, 2);
  EXPECT_EQ(pieces.str(), whole.str());
  std::vector<MotRecord> bad = {all[2]};
  bad[0].box_px.width_px = -1.0;
  try {
    WriteMot(pieces, bad, 7);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("WriteMot: record 7: "));
  }
}

}  // namespace mot_io_test
}  // namespace heed::scoring
