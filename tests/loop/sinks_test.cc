// The outputs sink: outputs.jsonl's header, then one line per frame with each head's ROS4HRI
// engagement level beside the tracker's output.

#include "heed/loop/sinks.h"

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace heed::loop {
namespace sinks_test {

TEST(OutputsSinkTest, EachLineHoldsEveryHeadsEngagementLevel) {
  const std::string path =
      (std::filesystem::path(testing::TempDir()) / "sinks_test" / "outputs.jsonl").string();
  {
    OutputsSink sink(path, TrackerParams{});
    StereoFrame frame;
    TrackerDebugImages debug;
    // Frame 1: head 4 appears (UNKNOWN -> DISENGAGED); frame 2: it is gone (UNKNOWN, listed
    // once); frame 3: no head at all.
    for (int i = 0; i < 3; ++i) {
      TrackerOutput out;
      out.timestamp_s = 0.1 * i;
      if (i == 0) {
        out.heads.emplace_back().id = 4;
      }
      sink.OnFrame(FrameEvent{i, frame, out, debug, nullptr});
    }
    sink.OnEnd(Result{});
  }
  std::ifstream in(path);
  std::vector<nlohmann::json> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_TRUE(lines[0].contains("header"));
  EXPECT_EQ(lines[1]["engagement"], nlohmann::json::parse(R"([{"id": 4, "level": "DISENGAGED"}])"));
  EXPECT_EQ(lines[2]["engagement"], nlohmann::json::parse(R"([{"id": 4, "level": "UNKNOWN"}])"));
  EXPECT_EQ(lines[3]["engagement"], nlohmann::json::array());
  EXPECT_EQ(lines[1]["heads"][0]["id"], 4);  // the tracker's output is all still there
}

}  // namespace sinks_test
}  // namespace heed::loop
