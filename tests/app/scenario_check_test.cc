// heed check and heed new: a scenario read and drawn without running it; the starting scenario
// heed new writes is one heed check accepts. And the command line's helpers: did-you-mean, the
// time left of a progress line.

#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "heed/app/progress.h"
#include "heed/app/scenario_check.h"
#include "heed/app/suggest.h"
#include "source_tree.h"
#include "temp_files.h"

namespace heed::app {
namespace scenario_check_test {

namespace fs = std::filesystem;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using testing::ReadFile;
using testing::TempDir;

// How many pixels of the image have exactly this BGR colour.
int CountColour(const cv::Mat& img, const cv::Vec3b& bgr) {
  int n = 0;
  for (int y = 0; y < img.rows; ++y) {
    for (int x = 0; x < img.cols; ++x) n += img.at<cv::Vec3b>(y, x) == bgr;
  }
  return n;
}

TEST(ScenarioCheckTest, NewScenarioIsAcceptedByCheckAndDrawn) {
  const fs::path dir = TempDir("check_new");
  const std::string path = (dir / "visit.yaml").string();
  WriteNewScenario(path, false);
  EXPECT_THAT(ReadFile(path), HasSubstr("# "));  // commented
  const CheckResult r = CheckScenario(path, (dir / "out" / "plan.png").string());
  EXPECT_EQ(r.scenario.name, "visit");
  ASSERT_EQ(r.scenario.people.size(), 1u);
  EXPECT_EQ(r.scenario.props.size(), 2u);
  const cv::Mat plan = cv::imread((dir / "out" / "plan.png").string());
  ASSERT_FALSE(plan.empty());
  EXPECT_GE(plan.cols, 480);
  EXPECT_GE(plan.rows, 480);
  // The person's path is drawn in the first person colour (BGR 180, 100, 30).
  EXPECT_GT(CountColour(plan, {180, 100, 30}), 200);
  // The rig (BGR 30, 30, 200) is drawn.
  EXPECT_GT(CountColour(plan, {30, 30, 200}), 50);
  const std::string text = CheckSummaryText(r);
  EXPECT_THAT(text, HasSubstr(path + ": ok"));
  EXPECT_THAT(text, HasSubstr("person 1: 4 actions, intent 5.0-9.0 s"));
  EXPECT_THAT(text, HasSubstr("plan view: "));
  fs::remove_all(dir);
}

TEST(ScenarioCheckTest, PlanViewIsDeterministicAndFollowsTheScript) {
  const scenes::Scenario s = scenes::ParseScenario(NewScenarioText("a"), "a.yaml");
  EXPECT_EQ(PlanViewPng(s), PlanViewPng(s));
  // Moving the person's start moves pixels: the drawing follows the scenario.
  scenes::Scenario moved = s;
  moved.people[0].start_W_mm.y() -= 1500;
  EXPECT_NE(PlanViewPng(s), PlanViewPng(moved));
  // Turning the rig's start pan moves its field of view.
  scenes::Scenario panned = s;
  panned.rig.initial_pan_rad = 0.5;
  EXPECT_NE(PlanViewPng(s), PlanViewPng(panned));
}

TEST(ScenarioCheckTest, BadScenarioNamesFileLineAndKeyAndDrawsNothing) {
  const fs::path dir = TempDir("check_bad");
  const fs::path path = dir / "bad.yaml";
  std::ofstream(path) << "name: bad\nduration_s: 5\npeople:\n  - id: 1\n    start_m: [2, 0]\n"
                         "    script:\n      - {at_s: 3, do: stand}\n      - {at_s: 1, do: "
                         "face_robot}\n";
  try {
    CheckScenario(path.string(), (dir / "plan.png").string());
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr(path.string() + ":8:"));
    EXPECT_THAT(e.what(), HasSubstr("people[0].script[1].at_s"));
  }
  EXPECT_FALSE(fs::exists(dir / "plan.png"));
  fs::remove_all(dir);
}

// A tracker: value a run refuses (max_heads: 1e300 once became INT_MIN) is refused by check too.
TEST(ScenarioCheckTest, TrackerOverridesAreConvertedNamingFileLineAndKey) {
  const std::string path = heed::test::TestDataDir() + "/repro/scenario-ub-maxheads.yaml";
  EXPECT_THAT([&] { CheckScenario(path, ""); },
              ::testing::ThrowsMessage<std::invalid_argument>(
                  HasSubstr("scenario-ub-maxheads.yaml:1:22: tracker.max_heads: expected an "
                            "integer, got \"1e300\"")));
}

TEST(ScenarioCheckTest, NewRefusesToOverwriteOrAName) {
  const fs::path dir = TempDir("new_refuses");
  const std::string path = (dir / "s.yaml").string();
  std::ofstream(path) << "mine\n";
  EXPECT_THROW(WriteNewScenario(path, false), std::invalid_argument);
  EXPECT_EQ(ReadFile(path), "mine\n");
  WriteNewScenario(path, true);
  EXPECT_THAT(ReadFile(path), HasSubstr("name: s\n"));
  EXPECT_THROW(WriteNewScenario((dir / "s.txt").string(), false), std::invalid_argument);
  fs::remove_all(dir);
}

TEST(SuggestTest, NearestNamesByEditDistance) {
  EXPECT_EQ(EditDistance("run", "run"), 0);
  EXPECT_EQ(EditDistance("runn", "run"), 1);
  EXPECT_EQ(EditDistance("--sede", "--seed"), 1);  // a swap counts once
  EXPECT_EQ(EditDistance("", "abc"), 3);
  const std::vector<std::string> commands = {"run",    "batch",   "replay",
                                             "record", "compare", "check"};
  EXPECT_THAT(NearestNames("runn", commands), ElementsAre("run"));
  EXPECT_THAT(NearestNames("recrod", commands), ElementsAre("record"));
  EXPECT_THAT(NearestNames("chek", commands), ElementsAre("check"));
  EXPECT_THAT(NearestNames("comp", commands), ElementsAre("compare"));  // a prefix
  EXPECT_TRUE(NearestNames("xyzzy", commands).empty());
  const std::vector<std::string> flags = {"--seed", "--seeds", "--out", "--video", "--view"};
  EXPECT_THAT(NearestNames("--sed", flags), ElementsAre("--seed"));
  EXPECT_THAT(NearestNames("--vide", flags), ElementsAre("--video"));
  EXPECT_THAT(NearestNames("--seedz", flags), ElementsAre("--seed", "--seeds"));
  EXPECT_EQ(DidYouMeanText({"--seed", "--seeds"}), "; did you mean '--seed' or '--seeds'?");
  EXPECT_EQ(DidYouMeanText({"a", "b", "c"}), "; did you mean 'a', 'b' or 'c'?");
  EXPECT_EQ(DidYouMeanText({}), "");
}

TEST(ProgressTest, TimeLeftFromWhatIsDone) {
  EXPECT_EQ(EtaText(10.0, 50, 100), "ETA 10 s");
  EXPECT_EQ(EtaText(30.0, 10, 100), "ETA 4 min 30 s");
  EXPECT_EQ(EtaText(3600.0, 1, 3), "ETA 2 h 00 min");
  EXPECT_EQ(EtaText(10.0, 0, 100), "");    // nothing done yet
  EXPECT_EQ(EtaText(0.5, 10, 100), "");    // too early to tell
  EXPECT_EQ(EtaText(10.0, 100, 100), "");  // done
}

}  // namespace scenario_check_test
}  // namespace heed::app
