// A frame's ground truth survives a trip through its JSON line exactly, and a malformed line
// names the key.
#include "heed/io/frame_truth.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace heed::io {
namespace frame_truth_test {

using ::testing::HasSubstr;

TEST(FrameTruthTest, RoundTrips) {
  FrameTruth t;
  t.t_s = 1.0 / 3.0;
  t.pantilt_true = {0.1, -0.2, true};
  t.people.push_back({7, true, true, 0.75, {10.25, 20.5, 30.125, 40.0}, {1, 2, 3, 4}, {1, 2, 3}});
  const FrameTruth back = FrameTruthFromJson(nlohmann::json::parse(ToJson(t).dump()), "x");
  EXPECT_EQ(back.t_s, t.t_s);  // exact: JSON numbers keep every bit of a double
  EXPECT_EQ(back.pantilt_true.tilt_rad, -0.2);
  EXPECT_TRUE(back.pantilt_true.moving);
  ASSERT_EQ(back.people.size(), 1u);
  EXPECT_EQ(back.people[0].id, 7);
  EXPECT_EQ(back.people[0].head_box_px, cv::Rect2d(10.25, 20.5, 30.125, 40.0));
  EXPECT_EQ(back.people[0].p_WoH_W_mm, Eigen::Vector3d(1, 2, 3));
}

TEST(FrameTruthTest, MissingKeyIsNamed) {
  FrameTruth t;
  t.people.push_back({7, true, true, 0.75, {1, 2, 3, 4}, {1, 2, 3, 4}, {1, 2, 3}});
  nlohmann::json bad = ToJson(t);
  bad["people"][0].erase("intent");
  try {
    FrameTruthFromJson(bad, "f:9");
    FAIL() << "accepted a person without intent";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("f:9.people[0]: missing key 'intent'"));
  }
  nlohmann::json no_people = ToJson(t);
  no_people["people"] = 3;
  EXPECT_THROW(FrameTruthFromJson(no_people, "f:1"), std::invalid_argument);
}

// Pictures come back as they went; a line without them (a session recorded before they were
// part of the ground truth) reads as none, and a malformed one names the key.
TEST(FrameTruthTest, PicturesRoundTripAndAreOptional) {
  FrameTruth t;
  t.pictures.push_back({"picture_0", 812, true});
  t.pictures.push_back({"picture_1", 0, false});
  const FrameTruth back = FrameTruthFromJson(nlohmann::json::parse(ToJson(t).dump()), "x");
  ASSERT_EQ(back.pictures.size(), 2u);
  EXPECT_EQ(back.pictures[0].name, "picture_0");
  EXPECT_EQ(back.pictures[0].pixels_visible, 812);
  EXPECT_TRUE(back.pictures[0].wholly_in_view);
  EXPECT_FALSE(back.pictures[1].wholly_in_view);
  FrameTruth none;
  EXPECT_FALSE(ToJson(none).contains("pictures"));
  EXPECT_TRUE(FrameTruthFromJson(ToJson(none), "x").pictures.empty());
  nlohmann::json bad = ToJson(t);
  bad["pictures"][1].erase("wholly_in_view");
  try {
    FrameTruthFromJson(bad, "g:4");
    FAIL() << "accepted a picture without wholly_in_view";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("g:4.pictures[1]: missing key 'wholly_in_view'"));
  }
  bad["pictures"] = "poster";
  EXPECT_THROW(FrameTruthFromJson(bad, "g:4"), std::invalid_argument);
}

}  // namespace frame_truth_test
}  // namespace heed::io
