// outputs.jsonl lines read back equal what was written, and malformed lines name file and key.
#include "heed/io/tracker_output_json.h"

#include <filesystem>
#include <fstream>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "heed/io/json.h"

namespace heed::io {
namespace tracker_output_json_test {

TrackerOutput Sample() {
  TrackerOutput o;
  o.timestamp_s = 1.25;
  HeadReport h;
  h.id = 7;
  h.p_LoH_L_mm = {1, 2, 3};
  h.p_PoH_P_mm = {4, 5, 6};
  h.height_above_floor_mm = 1500;
  h.v_L_mm_s = {7, 8, 9};
  h.v_hat_L_mm_s = {10, 11, 12};
  h.f_hat = 0.75;
  h.m_hat = 0.5;
  h.age_s = 3.0;
  h.since_face_s = std::numeric_limits<double>::infinity();  // never
  h.since_motion_s = 0.5;
  h.since_face_try_s = 0.1;
  h.invisible_s = 0.0;
  h.face_rect_px = {10, 20, 30, 40};
  h.search_rect_px = {5, 15, 40, 50};
  h.updated = true;
  h.face_tried = true;
  o.heads.push_back(h);
  o.interested_id = 7;
  o.tracked_id = 7;
  o.tracked_reason = TrackReason::kInterested;
  o.command = {true, 0.1, -0.2};
  o.horopter_offset_px = 4;
  o.explored_depth_mm = 900;
  o.new_heads = 1;
  return o;
}

TEST(TrackerOutputJson, RoundTripsEveryField) {
  const TrackerOutput o = Sample();
  const nlohmann::json j = nlohmann::json::parse(ToJson(o).dump());  // as a file holds it
  const TrackerOutput r = TrackerOutputFromJson(j, "x");
  EXPECT_EQ(ToJson(r).dump(), ToJson(o).dump());
  ASSERT_EQ(r.heads.size(), 1u);
  EXPECT_TRUE(std::isinf(r.heads[0].since_face_s));
  EXPECT_EQ(r.heads[0].face_rect_px, cv::Rect(10, 20, 30, 40));
  EXPECT_EQ(r.interested_id, 7);
  EXPECT_EQ(r.tracked_reason, TrackReason::kInterested);
}

TEST(TrackerOutputJson, SincePersonIsOptional) {
  // Absent (the tracker does not tell, older recordings): not written, read back empty.
  TrackerOutput o = Sample();
  EXPECT_FALSE(ToJson(o)["heads"][0].contains("since_person_s"));
  EXPECT_FALSE(TrackerOutputFromJson(ToJson(o), "x").heads[0].person_told);
  // A number, and null for never.
  o.heads[0].person_told = true;
  o.heads[0].since_person_s = 0.25;
  const nlohmann::json j = nlohmann::json::parse(ToJson(o).dump());
  EXPECT_EQ(TrackerOutputFromJson(j, "x").heads[0].SincePerson(), 0.25);
  o.heads[0].since_person_s = std::numeric_limits<double>::infinity();
  const nlohmann::json never = nlohmann::json::parse(ToJson(o).dump());
  EXPECT_TRUE(never["heads"][0]["since_person_s"].is_null());
  const auto r = TrackerOutputFromJson(never, "x").heads[0].SincePerson();
  ASSERT_TRUE(r.has_value());
  EXPECT_TRUE(std::isinf(*r));
}

TEST(TrackerOutputJson, NamesFileLineAndKey) {
  const auto path = std::filesystem::temp_directory_path() / "heed_outputs_bad.jsonl";
  nlohmann::json bad = ToJson(Sample());
  bad["heads"][0]["f_hat"] = "high";
  {
    std::ofstream out(path);
    out << ToJson(Sample()).dump() << "\n" << bad.dump() << "\n";
  }
  EXPECT_THAT([&] { ReadTrackerOutputs(path.string()); },
              testing::ThrowsMessage<std::invalid_argument>(
                  testing::HasSubstr(path.string() + ":2.heads[0].f_hat: expected a number")));
  EXPECT_THAT([&] { ReadTrackerOutputs("/nonexistent/outputs.jsonl"); },
              testing::ThrowsMessage<std::runtime_error>(
                  testing::HasSubstr("/nonexistent/outputs.jsonl: cannot open")));
}

}  // namespace tracker_output_json_test
}  // namespace heed::io
