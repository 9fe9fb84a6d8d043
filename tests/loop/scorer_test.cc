// The scorer's summary over seeds: each expectation checked on the median of the seeds that
// measured it (a seed without a value is left out, not replaced by seed 1's), with the count,
// and the report's spread table, links and per-seed plots.

#include "heed/loop/scorer.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace heed::loop {
namespace scorer_test {

using ::testing::HasSubstr;

std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Seeds 1-5 with centring.time_to_acquire_s 3.13, 0.87, 3.13, 1.33 and null (the case the
// median used to report as seed 1's 3.13): the median of the four present is 2.23.
TEST(WriteOverSeedsTest, MedianOfThePresentValuesWithTheirCount) {
  const scenes::Scenario s = scenes::ParseScenario(R"(name: over seeds
seeds: [1, 2, 3, 4, 5]
people:
  - {id: 1, intent: [[1, 3]]}
expect:
  - {metric: centring.time_to_acquire_s, op: "<=", value: 2.5}
  - {metric: recall, person: 1, op: ">=", value: 0.5}
)",
                                                   "over.yaml");
  const std::vector<std::optional<double>> acquire = {3.13, 0.87, 3.13, 1.33, std::nullopt};
  std::vector<SeedRun> runs;
  for (int i = 0; i < 5; ++i) {
    SeedRun r;
    r.seed = static_cast<std::uint64_t>(i + 1);
    r.name = "seed_" + std::to_string(i + 1);
    const nlohmann::json t = acquire[i] ? nlohmann::json(*acquire[i]) : nlohmann::json();
    r.result.metrics = {{"scenario", "over seeds"},
                        {"seed", i + 1},
                        {"centring", {{"time_to_acquire_s", t}}},
                        {"persons", {{"1", {{"recall", 0.2 * i}}}}}};
    r.result.metrics["expectations"] = {{{"value", t}}, {{"value", 0.2 * i}}};
    r.result.frames = 10;
    scoring::ReportSample sample;
    sample.time_s = 0.0;
    sample.pan_deg = 1.0;
    auto spill = std::make_shared<scoring::SampleSpill>("");  // in memory
    spill->Add(sample);
    r.result.samples = spill;
    runs.push_back(r);
  }
  const std::filesystem::path out = std::filesystem::path(testing::TempDir()) / "over_seeds";
  std::filesystem::create_directories(out);
  const RunResult result = WriteOverSeeds(s, runs, out.string());

  const nlohmann::json& m = result.metrics;
  EXPECT_NEAR(m["centring"]["time_to_acquire_s"].get<double>(), 2.23, 1e-12);
  EXPECT_EQ(m["over_seeds"]["centring.time_to_acquire_s"]["present"], 4);
  EXPECT_EQ(m["over_seeds"]["centring.time_to_acquire_s"]["runs"], 5);
  const nlohmann::json& e = m["expectations"];
  EXPECT_NEAR(e[0]["value"].get<double>(), 2.23, 1e-12);
  EXPECT_EQ(e[0]["pass"], true);
  EXPECT_EQ(e[0]["over_seeds"]["present"], 4);
  EXPECT_NEAR(e[1]["value"].get<double>(), 0.4, 1e-12);  // median of 0, 0.2, ..., 0.8
  EXPECT_EQ(e[1]["scope"], "person 1");
  EXPECT_EQ(e[1]["pass"], false);
  EXPECT_FALSE(result.expectations_hold);

  const std::string html = ReadFile(out / "report.html");
  EXPECT_THAT(html, HasSubstr("median of 4 of 5 seeds (the others did not produce it)"));
  EXPECT_THAT(html, HasSubstr("<a href=\"seed_3/report.html\">"));
  EXPECT_THAT(html, HasSubstr("Spread over seeds"));
  EXPECT_THAT(html, HasSubstr("<h3>seed 5 <a href=\"seed_5/report.html\">(its report)</a></h3>"));
  EXPECT_THAT(html, HasSubstr("FAIL: 1 expectation of 2 failed"));
  EXPECT_EQ(ReadFile(out / "metrics.json"), m.dump(2) + "\n");
}

}  // namespace scorer_test
}  // namespace heed::loop
