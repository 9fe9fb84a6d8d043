// heed batch's summary.html and --merge, and heed compare, on output folders written here (no
// scenario is run: tests/app_sim has the sweep run as shards and merged).

#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "heed/app/batch.h"
#include "heed/app/compare.h"
#include "temp_files.h"

namespace heed::app {
namespace summaries_test {

namespace fs = std::filesystem;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::Not;
using testing::ReadFile;
using testing::TempDir;

nlohmann::json Metrics(double idf1, double f1, bool pass) {
  return {{"pass", pass},
          {"frames", 20},
          {"tracking_3d", {{"identity", {{"idf1", idf1}}}}},
          {"interest", {{"f1", f1}, {"median_latency_s", 0.4}}}};
}

BatchRow Row(const std::string& scenario, const std::string& seed, int exit_code,
             const std::string& out_dir, double idf1) {
  BatchRow r;
  r.scenario = scenario;
  r.seed = seed;
  r.exit_code = exit_code;
  r.out_dir = out_dir;
  r.metrics = Metrics(idf1, 0.5, exit_code == 0);
  return r;
}

TEST(BatchSummaryTest, HtmlHasEveryRunItsResultAndALinkToItsReport) {
  const fs::path dir = TempDir("summary_html");
  const std::vector<BatchRow> rows = {
      Row("scenes/a.yaml", "1", 0, (dir / "a_seed1").string(), 0.9),
      Row("scenes/b.yaml", "1", 1, (dir / "b_seed1").string(), 0.4)};
  WriteBatchSummaries(rows, dir.string());
  const std::string html = ReadFile(dir / "summary.html");
  EXPECT_THAT(html, HasSubstr("FAIL: 1 of 2 runs met their expectations, 1 failed"));
  EXPECT_THAT(html, HasSubstr("<a href=\"a_seed1/report.html\">"));
  EXPECT_THAT(html, HasSubstr("<a href=\"b_seed1/report.html\">"));
  EXPECT_THAT(html, HasSubstr("<td class=\"fail\">FAIL</td>"));
  EXPECT_THAT(html, HasSubstr("<td class=\"num\">0.900</td>"));
  EXPECT_TRUE(fs::exists(dir / "summary.json"));
  EXPECT_TRUE(fs::exists(dir / "summary.md"));
  EXPECT_FALSE(fs::exists(dir / "compare.md"));  // one profile only
  fs::remove_all(dir);
}

TEST(BatchSummaryTest, MergeJoinsShardsInTheOrderOfOneBatch) {
  const fs::path dir = TempDir("merge");
  // Four scenarios, two seeds, as two shards (i % 2): shard 0 has a and c, shard 1 b and d.
  std::vector<BatchRow> shard0, shard1;
  for (const char* s : {"a", "b", "c", "d"}) {
    for (const char* seed : {"3", "1"}) {
      const std::string scenario = std::string("scenes/") + s + ".yaml";
      auto& shard = (s[0] - 'a') % 2 == 0 ? shard0 : shard1;
      shard.push_back(Row(scenario, seed, 0, (dir / s).string() + seed, 0.5));
    }
  }
  WriteBatchSummaries(shard0, (dir / "0").string());
  WriteBatchSummaries(shard1, (dir / "1").string());
  const std::vector<BatchRow> merged =
      MergeBatches({(dir / "1").string(), (dir / "0").string()}, (dir / "all").string());
  ASSERT_EQ(merged.size(), 8u);
  std::vector<std::string> order;
  for (const BatchRow& r : merged) order.push_back(fs::path(r.scenario).stem().string() + r.seed);
  EXPECT_EQ(order, (std::vector<std::string>{"a3", "a1", "b3", "b1", "c3", "c1", "d3", "d1"}));
  const nlohmann::json j = nlohmann::json::parse(ReadFile(dir / "all" / "summary.json"));
  EXPECT_EQ(j.size(), 8u);
  EXPECT_THAT(ReadFile(dir / "all" / "summary.html"), HasSubstr("<a href=\"../a3/report.html\">"));
  // A run in two shards is not a sweep split in shards.
  EXPECT_THROW(MergeBatches({(dir / "0").string(), (dir / "0").string()}, (dir / "x").string()),
               std::invalid_argument);
  // A folder without summary.json is named.
  try {
    MergeBatches({(dir / "none").string()}, (dir / "x").string());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr((dir / "none" / "summary.json").string()));
  }
  fs::create_directories(dir / "bad");
  std::ofstream(dir / "bad" / "summary.json") << "[{\"scenario\": 3}]";
  try {
    MergeBatches({(dir / "bad").string()}, (dir / "x").string());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("summary.json: run 1: 'scenario' missing or not text"));
  }
  fs::remove_all(dir);
}

void WriteRun(const fs::path& dir, double idf1, double f1, bool pass, double pan_rad) {
  fs::create_directories(dir);
  std::ofstream(dir / "metrics.json") << Metrics(idf1, f1, pass).dump();
  std::ofstream t(dir / "timeline.jsonl");
  for (int i = 0; i < 10; ++i) {
    t << nlohmann::json{{"frame", i + 1},
                        {"t_s", i * 0.1},
                        {"intent", {{"1", i >= 3}}},
                        {"interested_id", i >= 5 ? nlohmann::json(7) : nlohmann::json()},
                        {"interested_gt_id", i >= 5 ? nlohmann::json(1) : nlohmann::json()},
                        {"pan_rad", pan_rad * i},
                        {"tilt_rad", 0.0}}
             .dump()
      << "\n";
  }
}

TEST(CompareTest, TwoRunsSideBySideWithDifferencesMarked) {
  const fs::path dir = TempDir("compare_runs");
  WriteRun(dir / "a", 0.8, 0.6, true, 0.01);
  WriteRun(dir / "b", 0.9, 0.5, false, 0.02);
  CompareOptions o{(dir / "a").string(), (dir / "b").string(), (dir / "cmp").string()};
  const CompareResult r = CompareOutputs(o);
  EXPECT_EQ(r.kind, "runs");
  EXPECT_EQ(r.different, 3);  // result, 3D IDF1, interest F1
  const std::string html = ReadFile(dir / "cmp" / "compare.html");
  EXPECT_THAT(html, HasSubstr("<td class=\"num better\">0.900</td>"));  // IDF1 up
  EXPECT_THAT(html, HasSubstr("<td class=\"num worse\">0.500</td>"));   // F1 down
  EXPECT_THAT(html, HasSubstr("<td class=\"worse\">FAIL</td>"));
  EXPECT_THAT(html, HasSubstr("<td class=\"num worse\">-0.100</td>"));
  EXPECT_THAT(html, HasSubstr("class=\"timeline\""));  // A's and B's timelines
  EXPECT_THAT(html, HasSubstr("class=\"pan-tilt\""));
  EXPECT_THAT(html, HasSubstr("href=\"../a/report.html\""));
  EXPECT_THAT(r.text, HasSubstr("3 of 21 figures differ"));
  // The timelines were read through spill files in the output folder; none is left.
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(dir / "cmp")) left.push_back(e.path().filename());
  EXPECT_THAT(left, ElementsAre("compare.html"));
  // The same run twice: nothing marked.
  const CompareResult same = CompareOutputs({o.a, o.a, o.out_dir});
  EXPECT_EQ(same.different, 0);
  const std::string same_html = ReadFile(dir / "cmp" / "compare.html");
  EXPECT_THAT(same_html, Not(HasSubstr(" better\">")));
  EXPECT_THAT(same_html, Not(HasSubstr(" worse\">")));
  fs::remove_all(dir);
}

TEST(CompareTest, TwoBatchesPairedByScenarioAndSeed) {
  const fs::path dir = TempDir("compare_batches");
  WriteBatchSummaries({Row("s/a.yaml", "1", 0, "x", 0.9), Row("s/b.yaml", "1", 0, "y", 0.7)},
                      (dir / "a").string());
  WriteBatchSummaries({Row("t/a.yaml", "1", 0, "x", 0.9), Row("t/b.yaml", "1", 1, "y", 0.6),
                       Row("t/c.yaml", "1", 0, "z", 0.6)},
                      (dir / "b").string());
  const CompareResult r =
      CompareOutputs({(dir / "a").string(), (dir / "b").string(), (dir / "cmp").string()});
  EXPECT_EQ(r.kind, "batches");
  EXPECT_EQ(r.compared, 3);
  EXPECT_EQ(r.different, 2);  // b got worse, c is only in B
  const std::string html = ReadFile(dir / "cmp" / "compare.html");
  EXPECT_THAT(html, HasSubstr("<td class=\"worse\">FAIL</td>"));
  EXPECT_THAT(html, HasSubstr("<td class=\"num worse\">0.600</td>"));
  EXPECT_THAT(html, HasSubstr("<td class=\"differs\">pass</td>"));
  // A run folder and a batch folder are not compared.
  WriteRun(dir / "run", 0.8, 0.6, true, 0.0);
  EXPECT_THROW(
      CompareOutputs({(dir / "a").string(), (dir / "run").string(), (dir / "c2").string()}),
      std::invalid_argument);
  EXPECT_THROW(
      CompareOutputs({(dir / "a").string(), (dir / "nothing").string(), (dir / "c2").string()}),
      std::invalid_argument);
  fs::remove_all(dir);
}

}  // namespace summaries_test
}  // namespace heed::app
