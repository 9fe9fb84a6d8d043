// The scoring policy: which heads count, the median over seeds, metric look-up and the checking
// of a scenario's expectations.
#include "heed/scoring/policy.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace heed::scoring {
namespace {

using ::testing::HasSubstr;

TEST(PolicyTest, WhatCounts) {
  const ScoringPolicy p = PolicyFor(20.0);
  EXPECT_DOUBLE_EQ(p.min_visible_fraction, 0.25);
  EXPECT_TRUE(GroundTruthHeadCounts(p, true, 0.25));
  EXPECT_FALSE(GroundTruthHeadCounts(p, true, 0.2499));
  EXPECT_FALSE(GroundTruthHeadCounts(p, false, 1.0));
  EXPECT_TRUE(CountsAsPerson(p, 19.9));
  EXPECT_FALSE(CountsAsPerson(p, 20.0));  // gamma_face itself: the face is too old
}

TEST(PolicyTest, UpperMedian) {
  EXPECT_EQ(UpperMedian({}), 0.0);
  EXPECT_EQ(UpperMedian({3, 1, 2}), 2.0);
  EXPECT_EQ(UpperMedian({4, 1, 3, 2}), 3.0);  // element n/2 of the sorted values
}

TEST(PolicyTest, MetricAtFollowsDottedPaths) {
  const nlohmann::json m = {{"interest", {{"f1", 0.5}, {"latency", nullptr}}}, {"pass", true}};
  EXPECT_EQ(MetricAt(m, "interest.f1"), 0.5);
  EXPECT_EQ(MetricAt(m, "pass"), 1.0);
  EXPECT_FALSE(MetricAt(m, "interest.latency").has_value());
  EXPECT_FALSE(MetricAt(m, "interest.f2").has_value());
  EXPECT_FALSE(MetricAt(m, "interest").has_value());
}

TEST(PolicyTest, MedianOfRunsTakesEachNumbersMedian) {
  const auto run = [](double f1, double latency, const char* name, int n) {
    return nlohmann::json{{"scenario", name},
                          {"interest", {{"f1", f1}, {"latency_s", latency}}},
                          {"per_person", nlohmann::json::array({{{"id", 1}, {"f1", f1}}})},
                          {"lanes", std::vector<int>(n, 1)},
                          {"pass", f1 > 0.5}};
  };
  const nlohmann::json m =
      MedianOfRuns({run(0.9, 1.0, "a", 2), run(0.2, 3.0, "b", 2), run(0.6, 2.0, "c", 3)});
  EXPECT_DOUBLE_EQ(m["interest"]["f1"].get<double>(), 0.6);
  EXPECT_DOUBLE_EQ(m["interest"]["latency_s"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(m["per_person"][0]["f1"].get<double>(), 0.6);  // element by element
  EXPECT_EQ(m["per_person"][0]["id"].get<double>(), 1.0);
  EXPECT_EQ(m["lanes"].size(), 2u);  // lengths differ: the first run's
  EXPECT_EQ(m["scenario"], "a");     // strings: the first run's
  EXPECT_EQ(m["pass"], true);        // booleans: the first run's
  nlohmann::json missing = run(0.1, 9.0, "d", 2);
  missing["interest"]["latency_s"] = nullptr;  // a metric one run could not produce
  EXPECT_DOUBLE_EQ(MedianOfRuns({run(0.9, 1.0, "a", 2), missing})["interest"]["latency_s"], 1.0);
  EXPECT_THROW(MedianOfRuns({}), std::invalid_argument);
}

TEST(PolicyTest, CheckExpectationsCountsOnlyFailuresThatAreNotKnown) {
  nlohmann::json metrics = {{"interest", {{"f1", 0.5}}}, {"frames", 10}};
  const std::vector<ExpectationSpec> specs = {
      {"a.yaml:3", "interest.f1", ">=", 0.4, ""},
      {"a.yaml:4", "interest.f1", ">=", 0.9, ""},
      {"a.yaml:5", "frames", "==", 11, "the last frame is dropped"},
      {"a.yaml:6", "interest.recall", ">", 0.0, ""},  // absent: fails
  };
  int failed = -1;
  const std::vector<Expectation> checked = CheckExpectations(specs, &metrics, &failed);
  EXPECT_EQ(failed, 2);
  ASSERT_EQ(checked.size(), 4u);
  EXPECT_TRUE(checked[0].pass);
  EXPECT_FALSE(checked[2].pass);
  EXPECT_THAT(checked[2].name, HasSubstr("known failure: the last frame is dropped"));
  EXPECT_FALSE(checked[3].value.has_value());
  EXPECT_EQ(metrics["pass"], false);
  ASSERT_EQ(metrics["expectations"].size(), 4u);
  EXPECT_EQ(metrics["expectations"][2]["known_failure"], "the last frame is dropped");
}

}  // namespace
}  // namespace heed::scoring
