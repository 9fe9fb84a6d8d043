// heed run's recording and heed replay: a recorded simulator session replays through the
// identical tracker and scores the same as the live run; a real pan/tilt in the loop is steered
// and paced; a malformed ground-truth line of a session fails clearly.

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../app/temp_files.h"
#include "heed/app/live.h"
#include "heed/app/replay.h"
#include "heed/app/run.h"
#include "heed/sim/pantilt.h"

namespace heed::app {
namespace replay_test {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

using testing::ReadFile;
using testing::TempDir;

// Two seconds of a person standing 1.6 m in front of the robot, facing it, wanting to interact.
fs::path WriteShortScenario(const fs::path& dir, const std::string& mode = "full") {
  const fs::path path = dir / "short.yaml";
  std::ofstream f(path);
  f << "name: short\nduration_s: 2\nframe_rate_hz: 10\nseed: 3\nmode: " << mode << "\n"
    << "room: {size_m: [6, 5, 2.8]}\n"
    << "people:\n"
    << "  - id: 1\n"
    << "    character: {height_m: 1.7, face: photo}\n"
    << "    start_m: [1.6, 0.2]\n"
    << "    script:\n"
    << "      - {at_s: 0, do: face_robot}\n"
    << "    intent: [[0, 2]]\n"
    << "expect:\n"
    << "  - {metric: tracking_3d.clear.mota, op: \">=\", value: -10}\n";
  return path;
}

// What ReplaySession fails with on bad input, or "no error".
std::string ReplayError(const std::string& session_dir, const fs::path& out_dir) {
  ReplayOptions replay;
  replay.session_dir = session_dir;
  replay.out_dir = out_dir.string();
  try {
    ReplaySession(replay);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

nlohmann::json WithoutTiming(nlohmann::json metrics) {
  metrics.erase("timing");
  return metrics;
}

TEST(ReplayTest, ReplayedSimulatorSessionScoresTheSameAsTheRun) {
  const fs::path dir = TempDir("same");
  RunOptions run;
  run.scenario_path = WriteShortScenario(dir).string();
  run.out_dir = (dir / "run").string();
  run.record_dir = (dir / "session").string();
  run.key_frames = 2;
  const RunResult live = RunScenario(run);
  ASSERT_EQ(live.frames, 20);
  EXPECT_TRUE(fs::exists(dir / "session" / "run.json"));
  EXPECT_TRUE(fs::exists(dir / "session" / "ground_truth.jsonl"));

  ReplayOptions replay;
  replay.session_dir = run.record_dir;
  replay.out_dir = (dir / "replay").string();
  replay.key_frames = 2;
  const ReplayResult again = ReplaySession(replay);
  ASSERT_TRUE(again.scored);
  EXPECT_EQ(again.run.frames, 20);
  // The person was tracked at all (so the equalities below compare something).
  EXPECT_GT(live.metrics["tracking_3d"]["clear"]["tp"].get<double>(), 0.0);
  EXPECT_EQ(WithoutTiming(live.metrics), WithoutTiming(again.run.metrics));
  for (const char* file : {"outputs.jsonl", "tracks.txt", "gt.txt", "timeline.jsonl"}) {
    const std::string a = ReadFile(dir / "run" / file);
    EXPECT_FALSE(a.empty()) << file;
    EXPECT_EQ(a, ReadFile(dir / "replay" / file)) << file;
  }
  fs::remove_all(dir);
}

// --tracker seed is kept in run.json, so the replay uses the run's profile without being told;
// the profile is named in metrics.json and in outputs.jsonl's header line.
TEST(ReplayTest, TheRunsTrackerProfileIsReplayedAndNamed) {
  const fs::path dir = TempDir("profile");
  RunOptions run;
  run.scenario_path = WriteShortScenario(dir).string();
  run.out_dir = (dir / "run").string();
  run.record_dir = (dir / "session").string();
  run.key_frames = 0;
  run.tracker_profile = TrackerProfile::kSeed;
  const RunResult seed_run = RunScenario(run);
  EXPECT_EQ(seed_run.metrics["tracker"]["profile"], "seed");
  EXPECT_EQ(seed_run.metrics["tracker"]["params"]["head_shape_score"], false);
  const std::string outputs = ReadFile(dir / "run" / "outputs.jsonl");
  const auto header = nlohmann::json::parse(outputs.substr(0, outputs.find('\n')));
  EXPECT_EQ(header["header"]["tracker"]["profile"], "seed");

  ReplayOptions replay;
  replay.session_dir = run.record_dir;
  replay.out_dir = (dir / "replay").string();
  replay.key_frames = 0;
  ASSERT_TRUE(ReplaySession(replay).scored);
  EXPECT_EQ(outputs, ReadFile(dir / "replay" / "outputs.jsonl"));

  // Told otherwise, the replay runs the other profile, and its decisions differ.
  replay.out_dir = (dir / "replay_heed").string();
  replay.tracker_profile = TrackerProfile::kHeed;
  const ReplayResult heed = ReplaySession(replay);
  EXPECT_EQ(heed.run.metrics["tracker"]["profile"], "heed");
  EXPECT_NE(outputs, ReadFile(dir / "replay_heed" / "outputs.jsonl"));
  fs::remove_all(dir);
}

TEST(ReplayTest, OracleModesReplayToo) {
  const fs::path dir = TempDir("oracle");
  RunOptions run;
  run.scenario_path = WriteShortScenario(dir, "oracle").string();
  run.out_dir = (dir / "run").string();
  run.record_dir = (dir / "session").string();
  run.key_frames = 0;
  RunScenario(run);
  ReplayOptions replay;
  replay.session_dir = run.record_dir;
  replay.out_dir = (dir / "replay").string();
  replay.key_frames = 0;
  ASSERT_TRUE(ReplaySession(replay).scored);
  EXPECT_EQ(ReadFile(dir / "run" / "outputs.jsonl"), ReadFile(dir / "replay" / "outputs.jsonl"));
  fs::remove_all(dir);
}

TEST(ReplayTest, MalformedGroundTruthLineNamesFileAndLine) {
  const fs::path dir = TempDir("badgt");
  RunOptions run;
  run.scenario_path = WriteShortScenario(dir).string();
  run.out_dir = (dir / "run").string();
  run.record_dir = (dir / "session").string();
  run.key_frames = 0;
  RunScenario(run);
  // Break the third line: a box with three numbers.
  const fs::path gt = dir / "session" / "ground_truth.jsonl";
  std::stringstream lines(ReadFile(gt));
  std::string text, line;
  for (int i = 1; std::getline(lines, line); ++i) {
    if (i == 3) {
      nlohmann::json j = nlohmann::json::parse(line);
      j["people"][0]["head_box_px"] = {1, 2, 3};
      line = j.dump();
    }
    text += line + "\n";
  }
  std::ofstream(gt) << text;
  const std::string error = ReplayError(run.record_dir, dir / "replay");
  EXPECT_THAT(error, HasSubstr("ground_truth.jsonl:3.people[0].head_box_px"));
  EXPECT_THAT(error, HasSubstr("expected an array of 4 numbers"));
  fs::remove_all(dir);
}

TEST(ReplayTest, ScenarioOverSeedsChecksTheMedian) {
  const fs::path dir = TempDir("seeds");
  const fs::path path = dir / "seeds.yaml";
  std::ofstream(path) << "name: over seeds\nduration_s: 1\nframe_rate_hz: 10\nseeds: [4, 5, 6]\n"
                      << "mode: oracle\nroom: {size_m: [6, 5, 2.8]}\n"
                      << "expect:\n  - {metric: frames, op: \"==\", value: 10}\n";
  RunOptions run;
  run.scenario_path = path.string();
  run.out_dir = (dir / "out").string();
  run.key_frames = 0;
  const RunResult r = RunScenarioOverSeeds(run);
  EXPECT_EQ(r.frames, 30);
  EXPECT_TRUE(r.expectations_hold);
  EXPECT_EQ(r.metrics["seeds"], nlohmann::json::array({4, 5, 6}));
  EXPECT_EQ(r.metrics["per_seed"].size(), 3u);
  EXPECT_EQ(r.metrics["per_seed"][1]["seed"], 5);
  for (const char* seed : {"seed_4", "seed_5", "seed_6"}) {
    EXPECT_TRUE(fs::exists(dir / "out" / seed / "metrics.json")) << seed;
  }
  EXPECT_TRUE(fs::exists(dir / "out" / "report.html"));
  EXPECT_EQ(nlohmann::json::parse(ReadFile(dir / "out" / "metrics.json"))["pass"], true);
  run.record_dir = (dir / "rec").string();  // one session per seed
  RunScenarioOverSeeds(run);
  EXPECT_TRUE(fs::exists(dir / "rec" / "seed_6" / "session.json"));
  EXPECT_THAT(ReplayError(run.record_dir, dir / "replay"),
              HasSubstr("holds one session per seed; replay one of them"));
  run.record_dir.clear();
  run.seed = 9;  // --seed: one run of that seed, into OUT itself
  EXPECT_EQ(RunScenarioOverSeeds(run).metrics["seed"], 9);
  fs::remove_all(dir);
}

// A "real" pan/tilt unit for hardware-in-the-loop runs: simulated dynamics on a fake clock that
// only the injected sleep advances, so the test runs at full speed and knows the time exactly.
class FakeRealPanTilt final : public PanTiltUnit {
 public:
  explicit FakeRealPanTilt(double* clock_s) : clock_s_(clock_s) {}
  PanTiltLimits Limits() const override { return unit_.Limits(); }
  PanTiltState Read() override {
    unit_.AdvanceTo(*clock_s_);
    readings.push_back(unit_.Read());
    return readings.back();
  }
  MoveResult MoveTo(double pan_rad, double tilt_rad) override {
    unit_.AdvanceTo(*clock_s_);
    ++moves;
    return unit_.MoveTo(pan_rad, tilt_rad);
  }
  void Stop() noexcept override { ++stops; }
  std::string Describe() const override { return "fake-real"; }
  std::vector<PanTiltState> readings;
  int moves = 0, stops = 0;

 private:
  double* clock_s_;
  sim::SimulatedPanTilt unit_;
};

TEST(ReplayTest, RealPanTiltInTheLoopIsSteeredPacedAndStopped) {
  const fs::path dir = TempDir("hil");
  const fs::path scenario = dir / "offset.yaml";
  // The person stands 12 degrees to the left (inside the 31-degree view, outside the centring
  // band): the tracker must pan the unit towards them.
  std::ofstream(scenario) << "name: offset\nduration_s: 3\nframe_rate_hz: 10\nseed: 2\n"
                          << "mode: oracle\nroom: {size_m: [6, 5, 2.8]}\n"
                          << "people:\n  - id: 1\n    character: {height_m: 1.7, face: photo}\n"
                          << "    start_m: [1.7, 0.36]\n    script:\n"
                          << "      - {at_s: 0, do: face_robot}\n    intent: [[0, 3]]\n";
  double clock_s = 100.0;
  double slept_s = 0.0;
  auto unit = std::make_shared<FakeRealPanTilt>(&clock_s);
  RunOptions run;
  run.scenario_path = scenario.string();
  run.out_dir = (dir / "run").string();
  run.key_frames = 0;
  run.pantilt = unit;
  run.clock_s = [&] { return clock_s; };
  run.sleep_s = [&](double s) {
    clock_s += s;
    slept_s += s;
  };
  const RunResult r = RunScenario(run);
  EXPECT_EQ(r.frames, 30);
  EXPECT_GT(unit->moves, 0);
  EXPECT_EQ(unit->stops, 1);  // released when the run ends
  // Paced: 30 frames at 0.1 s take 2.9 s of the clock after the start move (which waits 0.05 s).
  EXPECT_NEAR(slept_s, 2.9 + 0.05, 1e-9);
  EXPECT_TRUE(r.metrics["timing"]["paced"].get<bool>());
  // The head was rendered where the unit said it was: the timeline's angles are its readings;
  // and it turned left, towards the person (frame.h: pan > 0 turns right).
  std::ifstream timeline(dir / "run" / "timeline.jsonl");
  std::string line;
  std::vector<double> pans;
  while (std::getline(timeline, line)) pans.push_back(nlohmann::json::parse(line)["pan_rad"]);
  ASSERT_EQ(pans.size(), 30u);
  ASSERT_GE(unit->readings.size(), 30u);
  const std::size_t first = unit->readings.size() - 30;  // after the start-move polls
  for (std::size_t i = 0; i < 30; ++i) EXPECT_EQ(pans[i], unit->readings[first + i].pan_rad);
  EXPECT_LT(pans.back(), -0.1);  // about 12 degrees (0.21 rad) towards +y, the rig's left
  fs::remove_all(dir);
}

TEST(ReplayTest, ClockedSimPanTiltFollowsItsClock) {
  double t = 5.0;
  std::unique_ptr<PanTiltUnit> unit = MakeClockedSimPanTilt([&] { return t; });
  unit->MoveTo(0.5, 0.0);
  EXPECT_EQ(unit->Read().pan_rad, 0.0);  // no time has passed
  t += 2.0;
  EXPECT_NEAR(unit->Read().pan_rad, 0.5, 1e-3);
  EXPECT_FALSE(unit->Read().moving);
}

}  // namespace replay_test
}  // namespace heed::app
