#include "heed/scenes/scenario.h"

#include <cmath>
#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "heed/tracker/params_fields.h"
#include "source_tree.h"

namespace heed::scenes {
namespace scenario_test {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;

constexpr const char* kValid = R"(name: two people
duration_s: 12
frame_rate_hz: 25
seed: 7
mode: oracle-depth
room: {size_m: [6, 5, 2.8], floor: skin}
rig:
  height_m: 1.3
  camera: {width_px: 640, height_px: 480}
  pantilt: {pan_range_deg: [-60, 60], tilt_range_deg: [-20, 30], max_speed_deg_s: 60}
people:
  - id: 3
    start_m: [4, 1]
    script:
      - {at_s: 0, do: walk_to, target_m: [2, 1], speed_m_s: 0.5}
      - {at_s: 6, do: face_robot}
      - {at_s: 8, do: drink, duration_s: 2}
    intent: [[6, 12]]
lights:
  - {type: point, position_m: [1, 0, 2.5], intensity: [[0, 1.0], [10, 0.5]]}
props:
  - {type: picture, image: cartoon, position_m: [2.2, 0.1, 1.4], size_m: [0.3, 0.35], yaw_deg: 180}
  - {type: box, position_m: [3, -1, 0.4], size_m: [0.6, 0.5, 0.8], material: skin}
expect:
  - {metric: interest.f1, op: ">=", value: 0.5}
)";

TEST(ScenarioTest, ParsesEveryKeyWithUnits) {
  const Scenario s = ParseScenario(kValid, "valid.yaml");
  EXPECT_EQ(s.name, "two people");
  EXPECT_DOUBLE_EQ(s.duration_s, 12);
  EXPECT_DOUBLE_EQ(s.frame_rate_hz, 25);
  EXPECT_EQ(s.seed, 7u);
  EXPECT_EQ(s.mode, "oracle-depth");
  EXPECT_EQ(s.room.floor_material, Material::kSkin);
  EXPECT_EQ(s.room.wall_material, Material::kPlaster);  // the default
  EXPECT_DOUBLE_EQ(s.room.size_mm.y(), 5000);
  EXPECT_DOUBLE_EQ(s.rig.geometry.base_height_mm, 1300);
  EXPECT_DOUBLE_EQ(ParseScenario("seed: 1\n", "d.yaml").rig.geometry.base_height_mm, 1450);
  EXPECT_EQ(s.rig.camera.width_px, 640);
  EXPECT_DOUBLE_EQ(s.rig.camera.fx_px, 1154);  // 577 px at 320 wide, scaled with the width
  EXPECT_NEAR(s.rig.pantilt.limits.pan_max_rad, M_PI / 3, 1e-12);
  ASSERT_EQ(s.people.size(), 1u);
  EXPECT_EQ(s.people[0].id, 3);
  ASSERT_EQ(s.people[0].script.size(), 3u);
  EXPECT_DOUBLE_EQ(s.people[0].script[0].speed_mm_s, 500);
  EXPECT_EQ(s.people[0].script[0].source_line, 15);
  EXPECT_TRUE(s.people[0].IntendsAt(6.0));
  EXPECT_FALSE(s.people[0].IntendsAt(5.99));
  EXPECT_FALSE(s.people[0].IntendsAt(12.0));
  ASSERT_EQ(s.lights.size(), 1u);
  EXPECT_DOUBLE_EQ(s.lights[0].intensity.At(5), 0.75);
  EXPECT_DOUBLE_EQ(s.lights[0].intensity.At(20), 0.5);
  ASSERT_EQ(s.props.size(), 2u);
  EXPECT_EQ(s.props[0].kind, PropSpec::Kind::kPicture);
  EXPECT_EQ(s.props[0].image, "cartoon");
  EXPECT_EQ(s.props[0].position_W_mm, Eigen::Vector3d(2200, 100, 1400));
  EXPECT_DOUBLE_EQ(s.props[0].size_mm.y(), 300);  // picture: (unused, width, height)
  EXPECT_DOUBLE_EQ(s.props[0].size_mm.z(), 350);
  EXPECT_NEAR(s.props[0].yaw_rad, M_PI, 1e-12);
  EXPECT_EQ(s.props[1].kind, PropSpec::Kind::kBox);
  EXPECT_EQ(s.props[1].material, Material::kSkin);
  EXPECT_EQ(s.props[1].size_mm, Eigen::Vector3d(600, 500, 800));
  ASSERT_EQ(s.expectations.size(), 1u);
  EXPECT_TRUE(s.expectations[0].Holds(0.5));
  EXPECT_TRUE(s.expectations[0].known_failure.empty());
  EXPECT_FALSE(s.expectations[0].Holds(0.49));
}

std::string ErrorOf(const std::string& text) {
  try {
    ParseScenario(text, "bad.yaml");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

TEST(ScenarioTest, SeedsListsRunsAndIsChecked) {
  const Scenario s = ParseScenario("seeds: [3, 1, 2]\n", "s.yaml");
  EXPECT_EQ(s.seeds, (std::vector<std::uint64_t>{3, 1, 2}));
  EXPECT_EQ(s.seed, 3u);
  EXPECT_TRUE(ParseScenario("seed: 4\n", "s.yaml").seeds.empty());
  EXPECT_THAT(ErrorOf("seed: 1\nseeds: [1, 2]\n"),
              HasSubstr("seeds: give seed or seeds, not both"));
  EXPECT_THAT(ErrorOf("seeds: []\n"), HasSubstr("seeds: expected a non-empty list"));
  EXPECT_THAT(ErrorOf("seeds: [1, 1]\n"), HasSubstr("seeds[1]: seed listed twice"));
  EXPECT_THAT(ErrorOf("seeds: [1, -2]\n"), HasSubstr("seeds[1]: expected an integer >= 0"));
}

TEST(ScenarioTest, UnknownKeyNamesFileLineAndKey) {
  EXPECT_THAT(ErrorOf("duration_s: 5\ndurration_s: 6\n"),
              HasSubstr("bad.yaml:2:1: durration_s: unknown key"));
  EXPECT_THAT(ErrorOf("people:\n  - id: 1\n    strat_m: [1, 2]\n"),
              HasSubstr("bad.yaml:3:5: people[0].strat_m: unknown key"));
}

TEST(ScenarioTest, WrongTypesAndRangesAreNamed) {
  EXPECT_THAT(ErrorOf("duration_s: long\n"),
              HasSubstr("bad.yaml:1:13: duration_s: expected a number, got 'long'"));
  EXPECT_THAT(ErrorOf("duration_s: -1\n"), HasSubstr("duration_s: expected a positive number"));
  EXPECT_THAT(
      ErrorOf("mode: fancy\n"),
      HasSubstr("mode: expected one of full, oracle-depth, oracle-faces, oracle, got 'fancy'"));
  EXPECT_THAT(ErrorOf("rig: {camera: {fx_px: -3}}\n"), HasSubstr("CameraModel.fx_px = -3"));
  EXPECT_THAT(ErrorOf("rig: {pantilt: {pan_range_deg: [10, -10]}}\n"),
              HasSubstr("rig.pantilt.pan_range_deg: expected [min, max] with min < max"));
  EXPECT_THAT(ErrorOf("people:\n  - {id: 1, start_m: [1]}\n"),
              HasSubstr("people[0].start_m: expected a list of 2 numbers"));
  EXPECT_THAT(ErrorOf("room: {floor: lava}\n"), HasSubstr("room.floor: expected one of"));
  EXPECT_THAT(ErrorOf("key: [unclosed\n"), HasSubstr("not valid YAML"));
}

// A metric path metrics.json does not have is bad input found when the file is read, with the
// nearest valid names; so are a person or interval the scenario does not have.
TEST(ScenarioTest, MetricPathsAreCheckedWhenTheFileIsRead) {
  EXPECT_THAT(ErrorOf("expect:\n  - {metric: tracking.motaa, op: \">=\", value: 0.5}\n"),
              HasSubstr("bad.yaml:2:14: expect[0].metric: no metric 'tracking.motaa' in "
                        "metrics.json; nearest: tracking.clear.mota, tracking.clear.motal, "
                        "tracking_3d.clear.mota"));
  EXPECT_THAT(ErrorOf("expect:\n  - {metric: tracking.mota, value: 0.5}\n"),
              HasSubstr("nearest: tracking.clear.mota"));
  const std::string people =
      "people:\n  - {id: 2, intent: [[1, 3], [5, 7]]}\n  - {id: 4, intent: [[2, 4]]}\n";
  EXPECT_THAT(ErrorOf(people + "expect:\n  - {metric: recal, person: 2, value: 0.5}\n"),
              HasSubstr("expect[0].metric: no metric 'recal' of a person; nearest: recall"));
  EXPECT_THAT(ErrorOf(people + "expect:\n  - {metric: interest.f1, person: 2, value: 0.5}\n"),
              HasSubstr("no metric 'interest.f1' of a person"));
  EXPECT_THAT(ErrorOf(people + "expect:\n  - {metric: recall, person: 3, value: 0.5}\n"),
              HasSubstr("expect[0].person: no person 3 in this scenario (ids: 2, 4)"));
  EXPECT_THAT(
      ErrorOf(people + "expect:\n  - {metric: latency_s, person: 4, interval: 2, value: 1}\n"),
      HasSubstr("expect[0].interval: interval 2, but person 4 has 1 intent interval(s)"));
  EXPECT_THAT(ErrorOf(people + "expect:\n  - {metric: latency_s, interval: 4, value: 1}\n"),
              HasSubstr("interval 4, but the scenario has 3 intent interval(s)"));
  EXPECT_THAT(ErrorOf("duration_s: 5\nexpect:\n  - {metric: interest.f1, during_s: [3, 6], "
                      "value: 1}\n"),
              HasSubstr("expect[0].during_s: expected [from, to] with 0 <= from < to <= "
                        "duration_s"));
  EXPECT_THAT(ErrorOf("expect:\n  - {metric: interest.f1, check: maybe, value: 1}\n"),
              HasSubstr("expect[0].check: expected one of pass, report, got 'maybe'"));
}

TEST(ScenarioTest, ExpectationsAddressPersonsIntervalsAndWindows) {
  const Scenario s = ParseScenario(R"(duration_s: 8
people:
  - {id: 2, intent: [[1, 3], [5, 7]]}
expect:
  - {metric: attention.attending_s, during_s: [0, 1], op: "==", value: 0}
  - {metric: attended_after_s, person: 2, during_s: [5, 8], op: "<=", value: 1.5}
  - {metric: off_latency_s, person: 2, interval: 2, op: "<=", value: 0.5}
  - {metric: interest.attention_without_intent_s, check: report}
  - {metric: interest.f1, check: report, op: ">=", value: 0.5}
)",
                                   "ok.yaml");
  ASSERT_EQ(s.expectations.size(), 5u);
  EXPECT_EQ(s.expectations[0].during_s, std::make_pair(0.0, 1.0));
  EXPECT_FALSE(s.expectations[0].person.has_value());
  EXPECT_EQ(s.expectations[1].person, 2);
  EXPECT_EQ(s.expectations[1].during_s, std::make_pair(5.0, 8.0));
  EXPECT_EQ(s.expectations[2].interval, 2);
  EXPECT_TRUE(s.expectations[3].report_only);
  EXPECT_EQ(s.expectations[3].op, "");  // report-only without a threshold
  EXPECT_TRUE(s.expectations[4].report_only);
  EXPECT_EQ(s.expectations[4].op, ">=");
  EXPECT_FALSE(s.expectations[0].report_only);
}

// Found by fuzzing: integers that do not fit were cast anyway (undefined behaviour; messages
// quoted INT_MIN), a negative face_seed wrapped, and negative sizes failed only in the simulator.
std::string ErrorOfFile(const std::string& name) {
  try {
    LoadScenario(heed::test::TestDataDir() + "/repro/" + name);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

TEST(ScenarioTest, IntegersAreWholeAndInRangeQuotingTheFile) {
  EXPECT_THAT(ErrorOfFile("scenario-ub-width.yaml"),
              AllOf(HasSubstr("scenario-ub-width.yaml:1:26: rig.camera.width_px: expected an "
                              "integer in [1, 65536], got '1e300'"),
                    Not(HasSubstr("2147483648"))));
  EXPECT_THAT(ErrorOfFile("scenario-ub-id.yaml"),
              HasSubstr("scenario-ub-id.yaml:2:10: people[0].id: expected an integer >= 1, "
                        "got '1e10'"));
  EXPECT_THAT(ErrorOfFile("scenario-ub-faceseed.yaml"),
              HasSubstr("scenario-ub-faceseed.yaml:2:36: people[0].character.face_seed: expected "
                        "an integer in [0, 4294967295], got '-5'"));
  EXPECT_THAT(ErrorOf("people:\n  - {id: 0}\n"), HasSubstr("people[0].id: expected an integer"));
  EXPECT_THAT(ErrorOf("people:\n  - {id: 1.5}\n"), HasSubstr("got '1.5'"));
  EXPECT_THAT(ErrorOf("rig: {camera: {height_px: -480}}\n"),
              HasSubstr("rig.camera.height_px: expected an integer in [1, 65536], got '-480'"));
  const Scenario s =
      ParseScenario("people:\n  - {id: 7, character: {face_seed: 4294967295}}\n", "s.yaml");
  EXPECT_EQ(s.people.at(0).id, 7);
  EXPECT_EQ(s.people.at(0).character.face_seed, 4294967295u);
}

// tracker: values are text until the tracker's field list converts them, through the same checked
// conversion: 1e300 for an int field was cast to INT_MIN.
TEST(ScenarioTest, TrackerIntegersAreCheckedNamingFileLineAndKey) {
  const Scenario s = LoadScenario(heed::test::TestDataDir() + "/repro/scenario-ub-maxheads.yaml");
  try {
    MakeTrackerParams(s.tracker_params);
    ADD_FAILURE() << "max_heads: 1e300 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr("scenario-ub-maxheads.yaml:1:22: tracker.max_heads: "
                                          "expected an integer, got \"1e300\""),
                                Not(HasSubstr("2.14748e+09"))));
  }
  for (const char* bad : {"2147483648", "-1e19", "nan", "inf", "1e400", "0x10"}) {
    const Scenario t = ParseScenario(std::string("tracker: {max_heads: ") + bad + "}\n", "t.yaml");
    EXPECT_THROW(MakeTrackerParams(t.tracker_params), std::invalid_argument) << bad;
  }
  const Scenario ok = ParseScenario("tracker: {max_heads: 7, alpha_v: .5}\n", "t.yaml");
  EXPECT_EQ(MakeTrackerParams(ok.tracker_params).max_heads, 7);
  EXPECT_EQ(MakeTrackerParams(ok.tracker_params).alpha_v, 0.5);
}

TEST(ScenarioTest, SizesArePositiveAtParseTime) {
  EXPECT_THAT(ErrorOfFile("scenario-late-error-negative-box.yaml"),
              HasSubstr("scenario-late-error-negative-box.yaml:26:52: props[0].size_m[0]: "
                        "expected a positive size, got '-100000'"));
  EXPECT_THAT(ErrorOfFile("scenario-late-error-negative-ball.yaml"),
              HasSubstr("scenario-late-error-negative-ball.yaml:29:27: distractors[0].size_m[0]: "
                        "expected a positive size, got '-1'"));
  EXPECT_THAT(ErrorOf("props:\n  - {type: picture, size_m: [0.3, 0]}\n"),
              HasSubstr("props[0].size_m[1]: expected a positive size, got '0'"));
}

// Every vocabulary is decided when the file is read: an unknown name is an error naming the file,
// line, key and the valid names (never a silent fallback).
TEST(ScenarioTest, UnknownNamesOfEveryVocabularyAreNamed) {
  EXPECT_THAT(ErrorOf("room: {floor: lava}\n"),
              HasSubstr("bad.yaml:1:15: room.floor: expected one of carpet, wood, tiles, plaster, "
                        "skin, got 'lava'"));
  EXPECT_THAT(ErrorOf("room: {walls: glass}\n"), HasSubstr("room.walls: expected one of carpet"));
  EXPECT_THAT(ErrorOf("props:\n  - {type: box, material: steel}\n"),
              HasSubstr("bad.yaml:2:27: props[0].material: expected one of carpet, wood"));
  EXPECT_THAT(ErrorOf("props:\n  - {type: sofa}\n"),
              HasSubstr("props[0].type: expected one of box, picture, mesh, got 'sofa'"));
  EXPECT_THAT(ErrorOf("lights:\n  - {type: spot}\n"),
              HasSubstr("lights[0].type: expected one of point, directional, got 'spot'"));
  EXPECT_THAT(ErrorOf("distractors:\n  - {type: cat, path: [[0, 1, 1, 0, 0]]}\n"),
              HasSubstr("distractors[0].type: expected one of ball, box, door, got 'cat'"));
  EXPECT_THAT(ErrorOf("people:\n  - {id: 1, character: {hair: blue}}\n"),
              HasSubstr("people[0].character.hair: expected one of none, short, long"));
  EXPECT_THAT(ErrorOf("people:\n  - {id: 1, character: {face: mask}}\n"),
              HasSubstr("people[0].character.face: expected one of photo, procedural"));
}

TEST(ScenarioTest, VocabularyNamesRoundTrip) {
  const Scenario s = ParseScenario(
      "room: {floor: tiles, walls: wood}\n"
      "lights:\n  - {type: directional}\n"
      "distractors:\n  - {type: door, path: [[0, 1, 1, 0, 0]]}\n"
      "people:\n  - {id: 1, character: {hair: long, face: procedural}}\n",
      "names.yaml");
  EXPECT_STREQ(ToString(s.room.floor_material), "tiles");
  EXPECT_STREQ(ToString(s.room.wall_material), "wood");
  EXPECT_EQ(s.lights[0].kind, LightSpec::Kind::kDirectional);
  EXPECT_STREQ(ToString(s.lights[0].kind), "directional");
  EXPECT_EQ(s.distractors[0].kind, DistractorSpec::Kind::kDoor);
  EXPECT_STREQ(ToString(s.distractors[0].kind), "door");
  EXPECT_EQ(s.people[0].character.hair, CharacterSpec::Hair::kLong);
  EXPECT_EQ(s.people[0].character.face, CharacterSpec::Face::kProcedural);
  EXPECT_STREQ(ToString(PropSpec::Kind::kMesh), "mesh");
}

TEST(ScenarioTest, ScriptMistakesAreNamed) {
  EXPECT_THAT(ErrorOf("people:\n  - id: 1\n    script:\n      - {at_s: 0, do: walk_to}\n"),
              HasSubstr("people[0].script[0].target_m: this action needs target_m"));
  EXPECT_THAT(ErrorOf("people:\n  - id: 1\n    script:\n      - {at_s: 2, do: stand}\n"
                      "      - {at_s: 1, do: stand}\n"),
              HasSubstr("bad.yaml:5:16: people[0].script[1].at_s: actions must be in time order"));
  EXPECT_THAT(ErrorOf("people:\n  - id: 1\n    script:\n      - {at_s: 0, do: dance}\n"),
              HasSubstr("people[0].script[0].do: expected one of walk_to"));
  EXPECT_THAT(ErrorOf("people:\n  - {id: 1}\n  - {id: 1}\n"), HasSubstr("id 1 is used twice"));
  EXPECT_THAT(ErrorOf("people:\n  - {id: 1, intent: [[5, 3]]}\n"),
              HasSubstr("people[0].intent[0]: expected start_s < end_s"));
}

TEST(ScenarioTest, MissingFileIsNamed) {
  try {
    LoadScenario("/nonexistent/scene.yaml");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/scene.yaml: cannot open scenario file"));
  }
}

TEST(ScenarioTest, WalkerMovesAtSpeedThenStops) {
  const Scenario s = ParseScenario(kValid, "valid.yaml");
  const PersonSpec& p = s.people[0];
  // Walks from (4, 1) m to (2, 1) m at 0.5 m/s: 4 s, heading -x (yaw pi).
  PersonPoseAt at = EvaluatePerson(p, 2.0);
  EXPECT_TRUE(at.present);
  EXPECT_NEAR(at.position_W_mm.x(), 3000, 1e-9);
  EXPECT_NEAR(at.position_W_mm.y(), 1000, 1e-9);
  EXPECT_NEAR(std::abs(at.yaw_rad), M_PI, 1e-9);
  EXPECT_EQ(at.clip, "walk");
  EXPECT_DOUBLE_EQ(at.speed_mm_s, 500);
  at = EvaluatePerson(p, 5.0);
  EXPECT_NEAR(at.position_W_mm.x(), 2000, 1e-9);
  EXPECT_EQ(at.clip, "idle");
  EXPECT_FALSE(at.intends);
  // face_robot at 6 s: turns towards the rig at the origin at 180 deg/s, then looks at it.
  at = EvaluatePerson(p, 7.5);
  EXPECT_NEAR(at.yaw_rad, std::atan2(-1000.0, -2000.0), 1e-9);
  EXPECT_TRUE(at.look_at_robot);
  EXPECT_TRUE(at.intends);
  // drink from 8 s for 2 s, then idle with the glass away.
  at = EvaluatePerson(p, 9.0);
  EXPECT_EQ(at.clip, "drink");
  EXPECT_TRUE(at.show_glass);
  EXPECT_NEAR(at.clip_time_s, 1.0, 1e-12);
  at = EvaluatePerson(p, 11.0);
  EXPECT_EQ(at.clip, "idle");
  EXPECT_FALSE(at.show_glass);
  EXPECT_TRUE(at.look_at_robot);
}

TEST(ScenarioTest, LeaveRemovesThePersonOnArrival) {
  const Scenario s = ParseScenario(R"(people:
  - id: 1
    start_m: [2, 0]
    enter_s: 1
    script:
      - {at_s: 1, do: leave, target_m: [2, 3], speed_m_s: 1}
)",
                                   "leave.yaml");
  EXPECT_FALSE(EvaluatePerson(s.people[0], 0.5).present);
  EXPECT_TRUE(EvaluatePerson(s.people[0], 2.0).present);
  EXPECT_NEAR(EvaluatePerson(s.people[0], 2.0).position_W_mm.y(), 1000, 1e-9);
  EXPECT_FALSE(EvaluatePerson(s.people[0], 4.5).present);
}

TEST(ScenarioTest, EveryShippedScenarioParses) {
  int count = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(heed::test::SourceDir() + "/scenes")) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    EXPECT_NO_THROW(LoadScenario(entry.path().string()));
    ++count;
  }
  EXPECT_GE(count, 12);  // the suite: the seed's six results and more (scenes/README.md)
}

TEST(ScenarioTest, SkinToneIsTheMonkScaleFromLightToDark) {
  const Scenario s = ParseScenario(
      "people:\n  - {id: 1, character: {skin_tone: 1}}\n  - {id: 2, character: {skin_tone: 10}}\n"
      "  - {id: 3, character: {skin: [0.5, 0.4, 0.3]}}\n  - {id: 4}\n",
      "tones.yaml");
  EXPECT_EQ(s.people[0].character.skin_tone, 1);
  EXPECT_TRUE(s.people[0].character.skin_given);
  EXPECT_NEAR(s.people[0].character.skin_rgb.x(), 0xf6 / 255.0, 1e-12);  // #f6ede4
  EXPECT_NEAR(s.people[1].character.skin_rgb.z(), 0x20 / 255.0, 1e-12);  // #292420
  EXPECT_TRUE(s.people[2].character.skin_given);
  EXPECT_EQ(s.people[2].character.skin_tone, 0);
  EXPECT_FALSE(s.people[3].character.skin_given);  // a photo keeps its own colours
  // Darker with every step of the scale (luminance).
  double previous = 2.0;
  for (int tone = 1; tone <= kSkinTones; ++tone) {
    const Eigen::Vector3d c = SkinToneRgb(tone);
    const double y = 0.2126 * c.x() + 0.7152 * c.y() + 0.0722 * c.z();
    if (tone != 3) {  // 3 is as light as 2, yellower
      EXPECT_LT(y, previous) << "tone " << tone;
    }
    previous = y;
  }
  EXPECT_THAT(ErrorOf("people:\n  - {id: 1, character: {skin_tone: 11}}\n"),
              HasSubstr("bad.yaml:2:36: people[0].character.skin_tone: expected an integer"));
  EXPECT_THAT(ErrorOf("people:\n  - {id: 1, character: {skin_tone: 0}}\n"),
              HasSubstr("people[0].character.skin_tone"));
  EXPECT_THAT(ErrorOf("people:\n  - {id: 1, character: {skin_tone: 3, skin: [1, 1, 1]}}\n"),
              HasSubstr("people[0].character.skin_tone: give skin or skin_tone, not both"));
  EXPECT_THROW(SkinToneRgb(0), std::invalid_argument);
}

TEST(ScenarioTest, AgeGlassesAndHeightRange) {
  const Scenario s = ParseScenario(
      "people:\n  - {id: 1, character: {height_m: 0.75, age_y: 1, glasses: true}}\n"
      "  - {id: 2, character: {height_m: 2.3}}\n",
      "ages.yaml");
  EXPECT_DOUBLE_EQ(s.people[0].character.height_mm, 750);
  EXPECT_DOUBLE_EQ(s.people[0].character.age_years, 1);
  EXPECT_TRUE(s.people[0].character.glasses);
  EXPECT_EQ(ParseScenario("people:\n  - {id: 1, character: {hair: afro}}\n", "h.yaml")
                .people[0]
                .character.hair,
            CharacterSpec::Hair::kAfro);
  EXPECT_STREQ(ToString(CharacterSpec::Hair::kBun), "bun");
  EXPECT_FALSE(s.people[1].character.glasses);
  EXPECT_DOUBLE_EQ(s.people[1].character.age_years, 0);  // from the height
  EXPECT_EQ(s.people[0].source_line, 2);
  EXPECT_EQ(s.people[1].source_line, 3);
  EXPECT_THAT(ErrorOf("people:\n  - {id: 1, character: {height_m: 0.7}}\n"),
              HasSubstr("bad.yaml:2:35: people[0].character.height_m: expected 0.75..2.3 m"));
  EXPECT_THAT(ErrorOf("people:\n  - {id: 1, character: {height_m: 2.4}}\n"),
              HasSubstr("people[0].character.height_m: expected 0.75..2.3 m"));
  EXPECT_THAT(ErrorOf("people:\n  - {id: 1, character: {age_y: 0.5}}\n"),
              HasSubstr("people[0].character.age_y: expected an age of 1..120 years"));
  EXPECT_THAT(ErrorOf("people:\n  - {id: 1, character: {glasses: maybe}}\n"),
              HasSubstr("people[0].character.glasses: expected true or false"));
}

TEST(ScenarioTest, AmbientAndColourTemperature) {
  const Scenario s = ParseScenario(
      "lights:\n  - {type: point, temperature_k: 2700}\n  - {type: point, temperature_k: 10000}\n"
      "  - {type: point, colour: [1, 0.5, 0.5]}\n"
      "ambient: {intensity: [[0, 1], [4, 0.3]], colour: [1, 0.9, 0.8]}\n",
      "light.yaml");
  const Eigen::Vector3d warm = s.lights[0].colour_rgb, cold = s.lights[1].colour_rgb;
  EXPECT_GT(warm.x(), warm.z() * 1.5);  // a tungsten bulb: red over blue
  EXPECT_GT(cold.z(), cold.x());        // a blue sky
  for (const Eigen::Vector3d& c : {warm, cold}) {
    EXPECT_NEAR(0.2126 * c.x() + 0.7152 * c.y() + 0.0722 * c.z(), 1.0, 1e-9);  // same power
  }
  const Eigen::Vector3d d65 = ColourTemperatureRgb(6504);
  EXPECT_NEAR(d65.x(), 1.0, 1e-9);
  EXPECT_NEAR(d65.z(), 1.0, 1e-9);
  EXPECT_EQ(s.lights[2].colour_rgb, Eigen::Vector3d(1, 0.5, 0.5));
  ASSERT_TRUE(s.ambient.has_value());
  EXPECT_DOUBLE_EQ(s.ambient->intensity.At(4), 0.3);
  EXPECT_DOUBLE_EQ(s.ambient->intensity.At(2), 0.65);
  EXPECT_EQ(s.ambient->colour_rgb, Eigen::Vector3d(1, 0.9, 0.8));
  EXPECT_FALSE(ParseScenario("seed: 1\n", "d.yaml").ambient.has_value());
  EXPECT_FALSE(ParseScenario("seed: 1\n", "d.yaml").shadows);
  EXPECT_TRUE(ParseScenario("shadows: true\n", "s.yaml").shadows);
  EXPECT_THAT(ErrorOf("shadows: soft\n"), HasSubstr("shadows: expected true or false"));
  EXPECT_THAT(ErrorOf("lights:\n  - {type: point, temperature_k: 1000}\n"),
              HasSubstr("bad.yaml:2:34: lights[0].temperature_k: expected a colour temperature"));
  EXPECT_THAT(ErrorOf("ambient: {intensity: -1}\n"),
              HasSubstr("ambient.intensity: expected intensities >= 0"));
  EXPECT_THAT(ErrorOf("ambient: {brightness: 1}\n"), HasSubstr("ambient"));
}

TEST(ScenarioTest, PeopleAndPropsOutsideTheRoomAreNamed) {
  // The default room: x in [-1, 7] m, y in [-3, 3] m, z in [0, 3] m.
  EXPECT_THAT(ErrorOf("props:\n  - {type: box, position_m: [9, 0, 0.5]}\n"),
              HasSubstr("bad.yaml:2:29: props[0].position_m: expected a position inside the "
                        "room: x in [-1, 7] m, y in [-3, 3] m, z in [0, 3] m"));
  EXPECT_THAT(ErrorOf("props:\n  - {type: picture, position_m: [2, 0, 3.5]}\n"),
              HasSubstr("props[0].position_m: expected a position inside the room"));
  EXPECT_THAT(ErrorOf("people:\n  - {id: 1, start_m: [2, -3.5]}\n"),
              HasSubstr("bad.yaml:2:22: people[0].start_m: expected a position inside the room"));
  EXPECT_THAT(ErrorOf("room: {size_m: [4, 4, 3]}\npeople:\n  - id: 1\n    script:\n"
                      "      - {at_s: 0, do: walk_to, target_m: [3.5, 0]}\n"),
              HasSubstr("bad.yaml:5:42: people[0].script[0].target_m: expected a position inside "
                        "the room: x in [-1, 3] m, y in [-2, 2] m"));
  // A point to face may lie outside (a window, a door beyond the wall); the room's edge is in.
  EXPECT_NO_THROW(
      ParseScenario("people:\n  - id: 1\n    start_m: [7, 3]\n    script:\n"
                    "      - {at_s: 0, do: face_point, target_m: [20, 0]}\n",
                    "ok.yaml"));
}

TEST(ScenarioTest, GainAndAutoExposureAreOffUnlessGiven) {
  const Scenario off = ParseScenario("seed: 1\n", "d.yaml");
  EXPECT_FALSE(off.rig.auto_exposure);
  EXPECT_DOUBLE_EQ(off.rig.gain_db, 0);
  const Scenario on = ParseScenario(
      "rig: {gain_db: 6, auto_exposure: {target_grey: 90, speed: 0.5, max_gain_db: 12}}\n",
      "ae.yaml");
  EXPECT_TRUE(on.rig.auto_exposure);
  EXPECT_DOUBLE_EQ(on.rig.gain_db, 6);
  EXPECT_DOUBLE_EQ(on.rig.ae_target_grey, 90);
  EXPECT_DOUBLE_EQ(on.rig.ae_speed, 0.5);
  EXPECT_DOUBLE_EQ(on.rig.ae_max_exposure, 2);  // the default
  EXPECT_DOUBLE_EQ(on.rig.ae_max_gain_db, 12);
  EXPECT_TRUE(ParseScenario("rig: {auto_exposure: {}}\n", "e.yaml").rig.auto_exposure);
  EXPECT_THAT(ErrorOf("rig: {auto_exposure: {speed: 0}}\n"),
              HasSubstr("bad.yaml:1:30: rig.auto_exposure.speed: expected (0, 1]"));
  EXPECT_THAT(ErrorOf("rig: {auto_exposure: {iso: 800}}\n"), HasSubstr("rig.auto_exposure"));
  EXPECT_THAT(ErrorOf("rig: {gain_db: 50}\n"), HasSubstr("rig.gain_db: expected -20..40 dB"));
}

TEST(ScenarioTest, SideStepTalkSitHeadKeysAndTimedWalks) {
  const Scenario s = ParseScenario(
      "people:\n"
      "  - id: 1\n    start_m: [2, 0]\n    script:\n"
      "      - {at_s: 0, do: face_robot}\n"
      "      - {at_s: 1, do: side_step, target_m: [2, 1], speed_m_s: 0.5}\n"
      "      - {at_s: 4, do: talk, duration_s: 2}\n"
      "      - {at_s: 7, do: sit}\n"
      "    head: [[8, 0, 0], [9, 40, -20], [10, 40, -20]]\n"
      "  - id: 2\n    start_m: [4, -1]\n    script:\n"
      "      - {at_s: 1, do: walk_to, target_m: [4, 1], arrive_s: 3}\n",
      "motion.yaml");
  const PersonSpec& p = s.people[0];
  EXPECT_STREQ(ToString(p.script[1].kind), "side_step");
  // The side step moves the person along +y without turning the body (still facing the rig).
  const PersonPoseAt mid = EvaluatePerson(p, 2.0);
  EXPECT_NEAR(mid.position_W_mm.y(), 500, 1e-6);
  EXPECT_NEAR(std::abs(mid.yaw_rad), M_PI, 1e-9);
  EXPECT_EQ(mid.clip, "walk");
  EXPECT_NEAR(EvaluatePerson(p, 3.5).position_W_mm.y(), 1000, 1e-6);
  // Talking moves the head a few degrees, and stops with its duration.
  double most = 0;
  for (double t = 4.0; t < 6.0; t += 0.05) {
    const PersonPoseAt a = EvaluatePerson(p, t);
    most = std::max({most, std::abs(a.talk_pitch_rad), std::abs(a.talk_yaw_rad)});
    EXPECT_LE(std::abs(a.talk_pitch_rad), 4.0 * M_PI / 180 + 1e-12);
  }
  EXPECT_GT(most, 2.0 * M_PI / 180);
  EXPECT_EQ(EvaluatePerson(p, 6.5).talk_pitch_rad, 0.0);
  // Sitting holds the crouch clip down.
  EXPECT_EQ(EvaluatePerson(p, 7.5).clip, "crouch");
  EXPECT_DOUBLE_EQ(EvaluatePerson(p, 7.5).clip_time_s, 0.5);
  EXPECT_DOUBLE_EQ(EvaluatePerson(p, 7.9).clip_time_s, 0.9);
  EXPECT_DOUBLE_EQ(EvaluatePerson(p, 12).clip_time_s, 1.5);
  // Head keys replace the script's head between their first and last key, linearly.
  EXPECT_TRUE(EvaluatePerson(p, 7.5).look_at_robot);  // face_robot's look, before the keys
  const PersonPoseAt k = EvaluatePerson(p, 8.5);
  EXPECT_FALSE(k.look_at_robot);
  EXPECT_NEAR(k.head_yaw_rad, 20 * M_PI / 180, 1e-9);
  EXPECT_NEAR(k.head_pitch_rad, -10 * M_PI / 180, 1e-9);
  EXPECT_TRUE(EvaluatePerson(p, 10.5).look_at_robot);  // after the last key
  // arrive_s: there exactly then, whatever the distance.
  EXPECT_NEAR(EvaluatePerson(s.people[1], 2.0).position_W_mm.y(), 0, 1e-6);
  EXPECT_NEAR(EvaluatePerson(s.people[1], 3.0).position_W_mm.y(), 1000, 1e-6);
  EXPECT_NEAR(EvaluatePerson(s.people[1], 2.0).speed_mm_s, 1000, 1e-6);
  EXPECT_THAT(ErrorOf("people:\n  - id: 1\n    script:\n"
                      "      - {at_s: 2, do: walk_to, target_m: [1, 0], arrive_s: 1}\n"),
              HasSubstr("people[0].script[0].arrive_s: expected a time after at_s"));
  EXPECT_THAT(ErrorOf("people:\n  - id: 1\n    script:\n"
                      "      - {at_s: 0, do: side_step, target_m: [1, 0], arrive_s: 1, "
                      "speed_m_s: 1}\n"),
              HasSubstr("give speed_m_s or arrive_s"));
  EXPECT_THAT(ErrorOf("people:\n  - {id: 1, head: [[0, 100, 0]]}\n"),
              HasSubstr("people[0].head[0]: expected |yaw_deg| <= 90"));
  EXPECT_THAT(ErrorOf("people:\n  - {id: 1, head: [[1, 0, 0], [1, 5, 0]]}\n"),
              HasSubstr("people[0].head[1]: key times must increase"));
}

}  // namespace scenario_test
}  // namespace heed::scenes
