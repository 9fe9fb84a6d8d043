#include "heed/cli/tracker_params_io.h"

#include <algorithm>
#include <fstream>
#include <regex>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace heed::cli {
namespace {

using ::testing::HasSubstr;

TEST(TrackerParamsIoTest, SetsFieldsByName) {
  TrackerParams p;
  ApplyTrackerOverrides({{"alpha_f", 0.4}, {"max_heads", 3}}, "s.yaml", &p);
  EXPECT_DOUBLE_EQ(p.alpha_f, 0.4);
  EXPECT_EQ(p.max_heads, 3);
}

TEST(TrackerParamsIoTest, UnknownFieldAndBadValuesAreNamed) {
  TrackerParams p;
  try {
    ApplyTrackerOverrides({{"alpha_z", 0.4}}, "s.yaml", &p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("s.yaml: tracker.alpha_z: not a TrackerParams field"));
  }
  try {
    ApplyTrackerOverrides({{"max_heads", 2.5}}, "s.yaml", &p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("tracker.max_heads: expected an integer"));
  }
  try {
    ApplyTrackerOverrides({{"alpha_v", 7}}, "s.yaml", &p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("s.yaml: tracker: TrackerParams.alpha_v"));
  }
}

// Every int or double field declared in params.h can be overridden: the table cannot fall behind.
TEST(TrackerParamsIoTest, CoversEveryNumericFieldOfParamsHeader) {
  std::ifstream header(HEED_SOURCE_DIR "/tracker/include/heed/tracker/params.h");
  ASSERT_TRUE(header.good());
  const std::regex field(R"(^\s+(int|double)\s+([a-z_0-9]+)\s*=)");
  const std::vector<std::string> names = TrackerParamNames();
  int checked = 0;
  for (std::string line; std::getline(header, line);) {
    std::smatch m;
    if (!std::regex_search(line, m, field)) continue;
    ++checked;
    EXPECT_NE(std::find(names.begin(), names.end(), m[2].str()), names.end())
        << "TrackerParams." << m[2] << " is missing from tracker_params_io.cc";
  }
  EXPECT_GT(checked, 40);
}

}  // namespace
}  // namespace heed::cli
