// The run writer's content: channels per kind of input, deterministic bytes, errors that name
// the ground-truth line and key. (The full read-back is mcap.read_back_with_mcap_core.)
#include "heed/mcap/run_writer.h"

#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace heed::mcap {
namespace run_writer_test {

std::filesystem::path Temp(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "heed_run_writer_test";
  std::filesystem::create_directories(dir);
  return dir / name;
}

StereoFrame Frame(double t_s) {
  StereoFrame f;
  f.timestamp_s = t_s;
  f.left_bgr = cv::Mat(240, 320, CV_8UC3, cv::Scalar(10, 20, 30));
  f.right_bgr = f.left_bgr.clone();
  f.disparity_px16 = cv::Mat(240, 320, CV_16S, cv::Scalar(16 * 20));  // 20 px: 2.6 m
  f.pantilt = {0.1, -0.05, false};
  return f;
}

TrackerOutput Output(double t_s, bool interested) {
  TrackerOutput o;
  o.timestamp_s = t_s;
  HeadReport h;
  h.id = 3;
  h.f_hat = 0.9;
  h.face_rect_px = {100, 50, 30, 40};
  h.search_rect_px = {90, 40, 50, 60};
  h.face_found = true;
  o.heads.push_back(h);
  if (interested) o.interested_id = o.tracked_id = 3;
  return o;
}

RunFrame Of(const StereoFrame& f) {
  RunFrame r;
  r.frame = &f;
  return r;
}

nlohmann::json Truth() {
  return {{"t_s", 0.0},
          {"people",
           {{{"id", 1},
             {"intent", true},
             {"in_front", true},
             {"visible_fraction", 1.0},
             {"head_box_px", {100.0, 50.0, 30.0, 40.0}},
             {"face_box_px", {105.0, 60.0, 20.0, 25.0}},
             {"p_WoH_W_mm", {2000.0, 0.0, 1600.0}}}}}};
}

std::string Write(const std::filesystem::path& path, int frames, bool outputs, bool truth) {
  RunWriter w;
  w.Open(path.string(), RunInfo{});
  const nlohmann::json gt = Truth();
  for (int i = 0; i < frames; ++i) {
    const StereoFrame f = Frame(i / 30.0);
    const TrackerOutput o = Output(i / 30.0, i >= 2);
    RunFrame rf;
    rf.frame = &f;
    if (outputs) rf.output = &o;
    if (truth) rf.ground_truth = &gt;
    w.WriteFrame(rf);
  }
  w.Close();
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(RunWriter, ChannelsFollowTheInputs) {
  {
    RunWriter w;
    w.Open(Temp("images.mcap").string(), RunInfo{});
    const StereoFrame f = Frame(0.0);
    w.WriteFrame(Of(f));
    w.Close();
    // left, right, two calibrations, depth, tf, pan/tilt state.
    EXPECT_EQ(w.statistics().channel_count, 7u);
    EXPECT_EQ(w.statistics().message_count, 7u);
  }
  RunWriter w;
  w.Open(Temp("all.mcap").string(), RunInfo{});
  const StereoFrame f = Frame(0.0);
  const TrackerOutput o = Output(0.0, true);
  const nlohmann::json gt = Truth();
  RunFrame rf = Of(f);
  rf.output = &o;
  rf.ground_truth = &gt;
  w.WriteFrame(rf);
  w.Close();
  // + heads, interest, command, tracker annotations, persons/tracked, p3 engagement,
  //   faces/tracked, f3 roi, ground-truth annotations and people.
  EXPECT_EQ(w.statistics().channel_count, 17u);
}

TEST(RunWriter, SameFramesSameBytes) {
  const std::string a = Write(Temp("a.mcap"), 5, true, true);
  const std::string b = Write(Temp("b.mcap"), 5, true, true);
  EXPECT_GT(a.size(), 1000u);
  EXPECT_EQ(a, b);
}

// Per frame with tracker outputs: the 7 image/pose messages and 8 tracker ones, among them one
// engagement level of the one person and one face region.
TEST(RunWriter, OneMessagePerTopicPerFrame) {
  RunWriter w;
  w.Open(Temp("engagement2.mcap").string(), RunInfo{});
  for (int i = 0; i < 4; ++i) {
    const StereoFrame f = Frame(i / 30.0);
    const TrackerOutput o = Output(i / 30.0, i >= 1);
    RunFrame rf = Of(f);
    rf.output = &o;
    w.WriteFrame(rf);
  }
  w.Close();
  EXPECT_EQ(w.statistics().message_count, 4u * 15u);
  EXPECT_EQ(w.statistics().channel_count, 15u);
}

TEST(RunWriter, BadGroundTruthNamesLineAndKey) {
  RunWriter w;
  w.Open(Temp("bad.mcap").string(), RunInfo{});
  const StereoFrame f = Frame(0.0);
  nlohmann::json gt = Truth();
  gt["people"][0]["head_box_px"] = {1.0, 2.0};
  RunFrame rf = Of(f);
  rf.ground_truth = &gt;
  rf.ground_truth_where = "S/ground_truth.jsonl:1";
  EXPECT_THAT([&] { w.WriteFrame(rf); },
              testing::ThrowsMessage<std::invalid_argument>(testing::HasSubstr(
                  "S/ground_truth.jsonl:1.people[0].head_box_px: expected an array of 4 numbers")));
}

TEST(RunWriter, TimeMustNotGoBack) {
  RunWriter w;
  w.Open(Temp("back.mcap").string(), RunInfo{});
  const StereoFrame a = Frame(1.0), b = Frame(0.5);
  w.WriteFrame(Of(a));
  EXPECT_THAT([&] { w.WriteFrame(Of(b)); },
              testing::ThrowsMessage<std::invalid_argument>(testing::HasSubstr("goes back")));
  EXPECT_THAT([] { ToNanoseconds(-1.0); },
              testing::ThrowsMessage<std::invalid_argument>(testing::HasSubstr("not a finite")));
  EXPECT_EQ(ToNanoseconds(1.5), 1500000000u);
}

}  // namespace run_writer_test
}  // namespace heed::mcap
