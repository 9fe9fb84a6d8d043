// The field list of TrackerParams (params_fields.h): overrides by name, profiles, and coverage
// of every field declared in params.h.
#include "heed/tracker/params_fields.h"

#include <algorithm>
#include <fstream>
#include <regex>
#include <set>
#include <string>
#include <variant>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include "source_tree.h"

namespace heed {
namespace params_fields_test {

using ::testing::HasSubstr;

std::string Error(const std::vector<TrackerParamOverride>& o,
                  std::optional<TrackerProfile> profile = std::nullopt) {
  try {
    MakeTrackerParams(o, profile);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(TrackerParamFields, SetsEveryKindByName) {
  const TrackerParams p = MakeTrackerParams({{"alpha_f", "0.4", "s.yaml:3:5"},
                                             {"max_heads", "3", "s.yaml:4:5"},
                                             {"stereo_pad_left", "false", "s.yaml:5:5"},
                                             {"face_cascade_path", "/x.xml", "s.yaml:6:5"}});
  EXPECT_EQ(p.alpha_f, 0.4);
  EXPECT_EQ(p.max_heads, 3);
  EXPECT_FALSE(p.stereo_pad_left);
  EXPECT_EQ(p.face_cascade_path, "/x.xml");
  EXPECT_EQ(p.profile, TrackerProfile::kHeed);  // the default
}

TEST(TrackerParamFields, ProfileFirstThenOverridesWhateverTheOrder) {
  // `profile` resets every field, so it applies first even when written last.
  const TrackerParams p = MakeTrackerParams(
      {{"head_shape_score", "true", "s.yaml:3:5"}, {"profile", "seed", "s.yaml:4:5"}});
  EXPECT_EQ(p.profile, TrackerProfile::kSeed);
  EXPECT_TRUE(p.head_shape_score);
  EXPECT_FALSE(p.robust_prediction);
  // A profile given by the caller (--tracker) wins over the scenario's.
  const TrackerParams q =
      MakeTrackerParams({{"profile", "seed", "s.yaml:4:5"}}, TrackerProfile::kHeed);
  EXPECT_EQ(q.profile, TrackerProfile::kHeed);
  EXPECT_TRUE(q.robust_prediction);
}

TEST(TrackerParamFields, SeedProfileTurnsEverySwitchOff) {
  const TrackerParams s = TrackerParams::ForProfile(TrackerProfile::kSeed);
  const TrackerParams h = TrackerParams::ForProfile(TrackerProfile::kHeed);
  // Every boolean field is a heed switch (on in heed, off in the seed profile) except these,
  // the same in both (tracker/README.md says why for each).
  const std::set<std::string> on_in_both = {"interest_front_abs", "stereo_pad_left",
                                            "t2_skin_depth_mask"};
  const std::set<std::string> off_in_both = {
      "background_surface_test", "blazeface_faces",       "explore_fast_unseen", "follow_hold",
      "seed_face_counts",        "seed_revisit_at_place", "velocity_same_source"};
  int switches = 0;
  for (const TrackerParamField& f : TrackerParamFields()) {
    const auto* member = std::get_if<bool TrackerParams::*>(&f.member);
    if (!member) continue;
    const std::string name = f.name;
    if (on_in_both.count(name)) {
      EXPECT_TRUE(s.**member && h.**member) << name;
    } else if (off_in_both.count(name)) {
      EXPECT_FALSE(s.**member || h.**member) << name;
    } else {
      EXPECT_TRUE(h.**member) << name << ": a heed switch, on in the heed profile";
      EXPECT_FALSE(s.**member) << name << ": a heed switch, off in the seed profile";
      ++switches;
    }
  }
  EXPECT_GE(switches, 44);  // the switch table of tracker/README.md
  // Spot checks by name, so the loop above cannot pass on an empty field list.
  EXPECT_TRUE(h.head_shape_score && h.interest_fit_front && h.cover_gap_per_posture &&
              h.lost_face_box_from_top);
  EXPECT_FALSE(s.head_shape_score || s.interest_fit_front || s.cover_gap_per_posture ||
               s.lost_face_box_from_top);
  EXPECT_NO_THROW(s.Validate());
  EXPECT_NO_THROW(h.Validate());
  // The seed's numbers are shared: only the switches differ.
  EXPECT_EQ(s.alpha_v, 0.05);
  EXPECT_EQ(h.alpha_v, 0.05);
  EXPECT_EQ(s.search_border_mm, h.search_border_mm);
}

TEST(TrackerParamFields, ErrorsNameTheFileLineAndKey) {
  EXPECT_THAT(Error({{"alpha_z", "0.4", "s.yaml:7:3"}}),
              HasSubstr("s.yaml:7:3: tracker.alpha_z: not a TrackerParams field"));
  EXPECT_THAT(Error({{"max_heads", "2.5", "s.yaml:8:3"}}),
              HasSubstr("s.yaml:8:3: tracker.max_heads: expected an integer, got \"2.5\""));
  EXPECT_THAT(Error({{"alpha_v", "fast", "s.yaml:9:3"}}),
              HasSubstr("s.yaml:9:3: tracker.alpha_v: expected a number, got \"fast\""));
  EXPECT_THAT(Error({{"stereo_pad_left", "yes", "s.yaml:9:3"}}),
              HasSubstr("s.yaml:9:3: tracker.stereo_pad_left: expected true or false"));
  EXPECT_THAT(Error({{"profile", "fancy", "s.yaml:2:3"}}),
              HasSubstr("s.yaml:2:3: tracker.profile: expected seed or heed"));
  // A value Validate rejects names the override that set it.
  EXPECT_THAT(Error({{"max_heads", "3", "s.yaml:4:3"}, {"alpha_v", "7", "s.yaml:5:3"}}),
              HasSubstr("s.yaml:5:3: tracker: TrackerParams.alpha_v = 7"));
}

TEST(TrackerParamFields, PrintedValuesRoundTrip) {
  TrackerParams p = TrackerParams::ForProfile(TrackerProfile::kSeed);
  p.alpha_v = 0.125;
  p.max_heads = 4;
  std::vector<TrackerParamOverride> all;
  for (const auto& [name, value] : TrackerParamsToStrings(p)) all.push_back({name, value, "x"});
  const TrackerParams q = MakeTrackerParams(all);
  EXPECT_EQ(TrackerParamsToStrings(q), TrackerParamsToStrings(p));
  EXPECT_EQ(q.profile, TrackerProfile::kSeed);
  EXPECT_EQ(q.alpha_v, 0.125);
}

// Every field declared in params.h is in the list, once, with its kind: it cannot fall behind.
TEST(TrackerParamFields, CoversEveryFieldOfParamsHeader) {
  std::ifstream header(heed::test::SourceDir() + "/tracker/include/heed/tracker/params.h");
  ASSERT_TRUE(header.good());
  const std::regex field(R"(^\s+(int|double|bool|std::string|TrackerProfile)\s+([a-z_0-9]+)\s*=)");
  const auto& fields = TrackerParamFields();
  int checked = 0;
  for (std::string line; std::getline(header, line);) {
    std::smatch m;
    if (!std::regex_search(line, m, field)) continue;
    ++checked;
    const auto it = std::find_if(fields.begin(), fields.end(),
                                 [&](const TrackerParamField& f) { return f.name == m[2].str(); });
    ASSERT_NE(it, fields.end()) << "TrackerParams." << m[2] << " is missing from params_fields.cc";
    const std::string kind = m[1] == "std::string"      ? "string"
                             : m[1] == "TrackerProfile" ? "enum"
                                                        : m[1].str();
    EXPECT_EQ(it->Kind(), kind) << m[2];
  }
  EXPECT_GT(checked, 60);
  EXPECT_EQ(static_cast<int>(fields.size()), checked);
}

}  // namespace params_fields_test
}  // namespace heed
