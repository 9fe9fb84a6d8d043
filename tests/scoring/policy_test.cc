// The scoring policy: which heads count, the median over seeds, metric look-up and the checking
// of a scenario's expectations.
#include "heed/scoring/policy.h"

#include <limits>
#include <optional>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace heed::scoring {
namespace policy_test {

using ::testing::HasSubstr;

TEST(PolicyTest, WhatCounts) {
  const ScoringPolicy p = PolicyFor(20.0);
  EXPECT_DOUBLE_EQ(p.min_visible_fraction, 0.25);
  EXPECT_TRUE(GroundTruthHeadCounts(p, true, 0.25));
  EXPECT_FALSE(GroundTruthHeadCounts(p, true, 0.2499));
  EXPECT_FALSE(GroundTruthHeadCounts(p, false, 1.0));
  EXPECT_TRUE(CountsAsPerson(p, 19.9));
  EXPECT_FALSE(CountsAsPerson(p, 20.0));  // gamma_face itself: the face is too old
  // The tracker's since_person_s (body_silhouette): a head without a face shown to be a
  // person's otherwise counts within gamma_face too; not reported, the face alone decides.
  const double never = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(CountsAsPerson(p, never, 0.0));
  EXPECT_TRUE(CountsAsPerson(p, never, 19.9));
  EXPECT_FALSE(CountsAsPerson(p, never, 20.0));
  EXPECT_FALSE(CountsAsPerson(p, never, never));
  EXPECT_FALSE(CountsAsPerson(p, never, std::nullopt));
  EXPECT_TRUE(CountsAsPerson(p, 1.0, never));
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

TEST(PolicyTest, MedianIsTheMiddleOrTheMeanOfTheTwoMiddleValues) {
  EXPECT_FALSE(Median({}).has_value());
  EXPECT_EQ(Median({3, 1, 2}), 2.0);
  EXPECT_EQ(Median({4, 1, 3, 2}), 2.5);
}

// The bug seen on centring.time_to_acquire_s: seeds 3.13, 0.87, 3.13, 1.33 and one null gave
// seed 1's 3.13. The median of the four present values is (1.33 + 3.13) / 2 = 2.23, over 4 of 5.
TEST(PolicyTest, MedianOfRunsLeavesOutNullsAndAbsentKeys) {
  const auto run = [](nlohmann::json t) {
    return nlohmann::json{{"centring", {{"time_to_acquire_s", t}}}};
  };
  const std::vector<nlohmann::json> runs = {run(3.13), run(0.87), run(3.13), run(1.33),
                                            run(nullptr)};
  EXPECT_NEAR(MedianOfRuns(runs)["centring"]["time_to_acquire_s"].get<double>(), 2.23, 1e-12);
  // The null first: still the median of the others (the first run does not decide).
  const std::vector<nlohmann::json> null_first = {run(nullptr), run(5.0), run(1.0), run(2.0)};
  EXPECT_DOUBLE_EQ(MedianOfRuns(null_first)["centring"]["time_to_acquire_s"].get<double>(), 2.0);
  // A key one run lacks entirely is left out the same way.
  const std::vector<nlohmann::json> absent = {
      nlohmann::json{{"centring", nlohmann::json::object()}}, run(4.0), run(6.0)};
  EXPECT_DOUBLE_EQ(MedianOfRuns(absent)["centring"]["time_to_acquire_s"].get<double>(), 5.0);
  // No run has it: null.
  EXPECT_TRUE(
      MedianOfRuns({run(nullptr), run(nullptr)})["centring"]["time_to_acquire_s"].is_null());

  const nlohmann::json spread = SpreadOfRuns(runs)["centring.time_to_acquire_s"];
  EXPECT_DOUBLE_EQ(spread["min"].get<double>(), 0.87);
  EXPECT_NEAR(spread["median"].get<double>(), 2.23, 1e-12);
  EXPECT_DOUBLE_EQ(spread["max"].get<double>(), 3.13);
  EXPECT_EQ(spread["present"], 4);
  EXPECT_EQ(spread["runs"], 5);
}

TEST(PolicyTest, AnExpectationOnAMetricSomeSeedsLackSaysSo) {
  nlohmann::json metrics = nlohmann::json::object();
  const std::vector<ExpectationSpec> specs = {
      {"a.yaml:3", "centring.time_to_acquire_s", "<=", 2.5, ""}};
  const Measured m = Summarise({3.13, 0.87, 3.13, 1.33, std::nullopt});
  int failed = -1;
  const std::vector<Expectation> checked = CheckExpectations(specs, {m}, &metrics, &failed);
  ASSERT_EQ(checked.size(), 1u);
  EXPECT_NEAR(*checked[0].value, 2.23, 1e-12);
  EXPECT_TRUE(checked[0].pass);
  EXPECT_EQ(checked[0].present, 4);
  EXPECT_EQ(checked[0].runs, 5);
  EXPECT_EQ(metrics["expectations"][0]["over_seeds"]["present"], 4);
  EXPECT_EQ(metrics["expectations"][0]["over_seeds"]["runs"], 5);
  EXPECT_EQ(failed, 0);
  // One value per expectation, or it is a programming error.
  EXPECT_THROW(CheckExpectations(specs, {}, &metrics, &failed), std::invalid_argument);
}

TEST(PolicyTest, ReportOnlyExpectationsAreShownButNeverFail) {
  nlohmann::json metrics = {{"interest", {{"f1", 0.2}}}};
  ExpectationSpec report{"a.yaml:3", "interest.f1", ">=", 0.9, ""};
  report.report_only = true;
  ExpectationSpec scoped{"a.yaml:4", "recall", ">=", 0.5, ""};
  scoped.person = 2;
  scoped.during_s = std::make_pair(0.0, 4.5);
  int failed = -1;
  const std::vector<Expectation> checked =
      CheckExpectations({report, scoped}, {Summarise({0.2}), Summarise({0.75})}, &metrics, &failed);
  EXPECT_EQ(failed, 0);
  EXPECT_FALSE(checked[0].pass);
  EXPECT_FALSE(checked[0].Fails());
  EXPECT_EQ(checked[0].Outcome(), "REPORT");
  EXPECT_EQ(checked[1].scope, "person 2, 0.00-4.50 s");
  EXPECT_EQ(checked[1].Outcome(), "PASS");
  EXPECT_EQ(metrics["pass"], true);
  EXPECT_EQ(metrics["expectations"][0]["report_only"], true);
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
  EXPECT_EQ(checked[2].known_failure, "the last frame is dropped");
  EXPECT_EQ(checked[2].Outcome(), "KNOWN FAILURE");
  EXPECT_EQ(checked[0].Outcome(), "PASS");
  EXPECT_EQ(checked[1].Outcome(), "FAIL");
  EXPECT_FALSE(checked[3].value.has_value());
  EXPECT_EQ(metrics["pass"], false);
  ASSERT_EQ(metrics["expectations"].size(), 4u);
  EXPECT_EQ(metrics["expectations"][2]["known_failure"], "the last frame is dropped");
}

}  // namespace policy_test
}  // namespace heed::scoring
