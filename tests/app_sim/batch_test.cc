// heed batch through the heed binary: a sweep run as four shards and merged (--merge) equals
// the same sweep run as one batch (timing and folders aside). And a rerun into a folder leaves
// no file of an earlier run. Scenarios of 5 frames keep it short (8 runs of about 1 s each).

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../app/temp_files.h"
#include "heed/app/batch.h"
#include "heed/app/run.h"

namespace heed::app {
namespace batch_test {

namespace fs = std::filesystem;
using testing::ReadFile;
using testing::TempDir;

// Half a second at 10 Hz; with a person standing in front of the rig, or an empty room.
fs::path WriteTinyScenario(const fs::path& dir, const std::string& name, bool person) {
  const fs::path path = dir / (name + ".yaml");
  std::ofstream f(path);
  f << "name: " << name << "\nduration_s: 0.5\nframe_rate_hz: 10\nseed: 2\n"
    << "room: {size_m: [6, 5, 2.8]}\n";
  if (person) {
    f << "people:\n  - id: 1\n    start_m: [1.6, 0.2]\n    script:\n"
      << "      - {at_s: 0, do: face_robot}\n    intent: [[0.2, 0.5]]\n";
  } else {
    f << "props:\n  - {type: box, position_m: [2, 0.5, 0.4], size_m: [0.5, 0.5, 0.8]}\n";
  }
  f << "expect:\n  - {metric: interest.attention_unmatched_s, op: \"<=\", value: 10}\n";
  return path;
}

// summary.json without what differs between two runs of the same thing: wall times, timing
// and the folders written to.
nlohmann::json Comparable(const fs::path& summary) {
  nlohmann::json j = nlohmann::json::parse(ReadFile(summary));
  for (nlohmann::json& row : j) {
    row.erase("wall_s");
    row.erase("out_dir");
    if (row["metrics"].is_object()) row["metrics"].erase("timing");
  }
  return j;
}

TEST(BatchTest, FourShardsMergedEqualOneBatch) {
  const fs::path dir = TempDir("shards");
  const fs::path scenes = dir / "scenes";
  fs::create_directories(scenes);
  WriteTinyScenario(scenes, "a", true);
  WriteTinyScenario(scenes, "b", false);
  WriteTinyScenario(scenes, "c", true);
  WriteTinyScenario(scenes, "d", false);
  BatchOptions o;
  o.paths = {scenes.string()};
  o.heed_binary = HEED_BINARY;
  o.jobs = 2;
  o.out_dir = (dir / "whole").string();
  const std::vector<BatchRow> whole = RunBatch(o);
  ASSERT_EQ(whole.size(), 4u);
  std::vector<std::string> shards;
  for (int k = 0; k < 4; ++k) {
    BatchOptions s = o;
    s.jobs = 1;
    s.shard_index = k;
    s.shard_count = 4;
    s.out_dir = (dir / ("shard" + std::to_string(k))).string();
    EXPECT_EQ(RunBatch(s).size(), 1u);
    shards.push_back(s.out_dir);
  }
  const std::vector<BatchRow> merged = MergeBatches(shards, (dir / "merged").string());
  ASSERT_EQ(merged.size(), 4u);
  for (const BatchRow& r : merged) EXPECT_EQ(r.exit_code, 0) << r.scenario;
  EXPECT_EQ(Comparable(dir / "merged" / "summary.json"),
            Comparable(dir / "whole" / "summary.json"));
  EXPECT_EQ(ReadFile(dir / "merged" / "summary.md").size(),
            ReadFile(dir / "whole" / "summary.md").size());
  EXPECT_TRUE(fs::exists(dir / "merged" / "summary.html"));
  fs::remove_all(dir);
}

TEST(BatchTest, RerunLeavesNoFileOfAnEarlierRun) {
  const fs::path dir = TempDir("rerun");
  const fs::path out = dir / "out";
  fs::create_directories(out / "seed_9");
  std::ofstream(out / "run.mp4") << "an earlier run's video";
  std::ofstream(out / "seed_9" / "metrics.json") << "{}";
  fs::create_directories(out / "characters" / "old");
  std::ofstream(out / "notes.txt") << "mine";
  RunOptions o;
  o.scenario_path = WriteTinyScenario(dir, "a", true).string();
  o.out_dir = out.string();
  RunScenarioOverSeeds(o);
  EXPECT_FALSE(fs::exists(out / "run.mp4"));  // no --video this time
  EXPECT_FALSE(fs::exists(out / "seed_9"));
  EXPECT_FALSE(fs::exists(out / "characters" / "old"));
  EXPECT_TRUE(fs::exists(out / "metrics.json"));
  EXPECT_EQ(ReadFile(out / "notes.txt"), "mine");  // not heed's
  // The report: the plan view, and a key frame at the intent's onset (t = 0 is the first
  // frame: intent [0.2, 0.5) here starts at frame 3) besides the evenly spaced ones.
  const std::string report = ReadFile(out / "report.html");
  EXPECT_NE(report.find("<section id=\"plan-view\">"), std::string::npos);
  EXPECT_NE(report.find("frame 3: intent onset: person 1"), std::string::npos);
  fs::remove_all(dir);
}

}  // namespace batch_test
}  // namespace heed::app
