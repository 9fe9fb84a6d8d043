// The heed command line's pieces: shards, the synthetic sequence through the tracker, and
// live-with-recording then replay giving the identical tracker outputs.

#include <atomic>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "heed/cli/batch.h"
#include "heed/cli/live.h"
#include "heed/cli/replay.h"
#include "heed/cli/run.h"
#include "heed/cli/synthetic_sequence.h"
#include "heed/io/session.h"
#include "temp_files.h"

namespace heed::cli {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

using testing::ReadFile;
using testing::TempDir;

TEST(CliTest, ParseShard) {
  int k = -1, n = -1;
  ParseShard("2/5", &k, &n);
  EXPECT_EQ(k, 2);
  EXPECT_EQ(n, 5);
  for (const char* bad : {"5/5", "-1/3", "1/0", "a/b", "1", "1/2x"}) {
    try {
      ParseShard(bad, &k, &n);
      FAIL() << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), HasSubstr("expected K/N with 0 <= K < N"));
    }
  }
}

TEST(CliTest, ShardsPartitionTheScenarios) {
  BatchOptions o;
  o.paths = {HEED_SOURCE_DIR "/scenes"};
  const std::vector<std::string> all = ListScenarios(o);
  ASSERT_GE(all.size(), 12u);
  std::multiset<std::string> seen;
  for (int k = 0; k < 3; ++k) {
    o.shard_index = k;
    o.shard_count = 3;
    for (const auto& s : ListScenarios(o)) seen.insert(s);
  }
  EXPECT_EQ(seen, std::multiset<std::string>(all.begin(), all.end()));
  o.paths = {"/nonexistent.txt"};
  EXPECT_THROW(ListScenarios(o), std::invalid_argument);
}

TEST(CliTest, SummaryTableShowsBoxAndCentreMetrics) {
  BatchRow ok;
  ok.scenario = "scenes/default.yaml";
  ok.metrics = nlohmann::json::parse(R"({"tracking": {"clear": {"mota": -0.8214}},
      "tracking_3d": {"clear": {"mota": 0.912}, "identity": {"idf1": 0.9404}},
      "interest": {"f1": 0.6461}, "timing": {"realtime_factor": 5.33}})");
  BatchRow bad;
  bad.scenario = "scenes/broken.yaml";
  bad.seed = "3";
  bad.exit_code = 2;
  const std::string md = SummaryMarkdown({ok, bad});
  EXPECT_THAT(md,
              HasSubstr("| scenario | seed | result | MOTA | IDF1 | HOTA | 3D MOTA | 3D IDF1 |"));
  EXPECT_THAT(md, HasSubstr("| default | - | pass | -0.821 | - | - | 0.912 | 0.940 | 0.646 |"));
  EXPECT_THAT(md, HasSubstr("| 5.3 |\n"));
  EXPECT_THAT(md, HasSubstr("| broken | 3 | bad input | - |"));
}

// The synthetic visitor (a face photo on a head at 1.8 m) is found and judged interested once
// they stand still, and two runs give the same bytes.
TEST(CliTest, SyntheticSequenceIsTrackedDeterministically) {
  const fs::path dir = TempDir("synthetic");
  SyntheticSequenceOptions o;
  o.duration_s = 6.0;
  o.frame_rate_hz = 15.0;
  ASSERT_EQ(WriteSyntheticSequence((dir / "seq").string(), o), 90);
  TrackResult first, second;
  {
    io::SessionReader reader((dir / "seq").string());
    first = RunTrack(reader, 90, TrackerParams{}, reader.info().rig, (dir / "a").string(), {});
  }
  {
    io::SessionReader reader((dir / "seq").string());
    second = RunTrack(reader, 90, TrackerParams{}, reader.info().rig, (dir / "b").string(), {});
  }
  EXPECT_EQ(first.summary.frames, 90);
  EXPECT_GT(first.summary.frames_with_heads, 45);
  EXPECT_GT(first.summary.frames_interested, 0);
  EXPECT_EQ(first.summary.distinct_ids, second.summary.distinct_ids);
  EXPECT_EQ(ReadFile(dir / "a" / "outputs.jsonl"), ReadFile(dir / "b" / "outputs.jsonl"));
  EXPECT_EQ(ReadFile(dir / "a" / "tracks.txt"), ReadFile(dir / "b" / "tracks.txt"));
  fs::remove_all(dir);
}

// heed live with --record, then heed replay on the recording: the identical tracker outputs.
TEST(CliTest, RecordThenReplayGivesIdenticalOutputs) {
  const fs::path dir = TempDir("record");
  SyntheticSequenceOptions o;
  o.duration_s = 3.0;
  o.frame_rate_hz = 10.0;
  WriteSyntheticSequence((dir / "seq").string(), o);
  std::atomic<bool> stop{false};
  LiveOptions live;
  live.out_dir = (dir / "live").string();
  live.record_dir = (dir / "recorded").string();
  live.calibration_path = (dir / "stereo.yml").string();
  std::ofstream(live.calibration_path) << "%YAML:1.0\nsize: [320, 240]\n";
  io::SessionReader source((dir / "seq").string());
  const LiveSummary s = RunLive(source, nullptr, live, stop);
  EXPECT_EQ(s.frames, 30);
  EXPECT_EQ(ReadFile(dir / "recorded" / "calibration.yml"), "%YAML:1.0\nsize: [320, 240]\n");
  EXPECT_EQ(s.frames_recorded, 30);
  EXPECT_EQ(s.ended_because, loop::EndReason::kEndOfStream);
  EXPECT_EQ(s.message, "end of stream");
  io::SessionReader replay((dir / "recorded").string());
  RunTrack(replay, 30, TrackerParams{}, replay.info().rig, (dir / "replay").string(), {});
  const std::string a = ReadFile(dir / "live" / "outputs.jsonl");
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, ReadFile(dir / "replay" / "outputs.jsonl"));
  fs::remove_all(dir);
}

// A camera that fails mid-run ends the run with its message; what was recorded is kept, and
// the pan/tilt is stopped.
class FailingCamera final : public StereoCamera {
 public:
  explicit FailingCamera(StereoCamera* inner) : inner_(inner) {}
  bool Grab(StereoFrame* f) override {
    if (++grabs_ > 5) throw std::runtime_error("megadcs:0001: camera disappeared");
    return inner_->Grab(f);
  }
  CameraModel Model() const override { return inner_->Model(); }
  std::string Describe() const override { return "failing"; }

 private:
  StereoCamera* inner_;
  int grabs_ = 0;
};

class RecordingPanTilt final : public PanTiltUnit {
 public:
  PanTiltLimits Limits() const override { return {}; }
  PanTiltState Read() override { return {}; }
  MoveResult MoveTo(double p, double t) override { return {p, t, false}; }
  void Stop() noexcept override { ++stops; }
  std::string Describe() const override { return "fake"; }
  int stops = 0;
};

TEST(CliTest, DeviceErrorEndsRunKeepsRecordingAndStopsPanTilt) {
  const fs::path dir = TempDir("failing");
  SyntheticSequenceOptions o;
  o.duration_s = 1.0;
  o.frame_rate_hz = 10.0;
  WriteSyntheticSequence((dir / "seq").string(), o);
  io::SessionReader source((dir / "seq").string());
  FailingCamera camera(&source);
  RecordingPanTilt pantilt;
  std::atomic<bool> stop{false};
  LiveOptions live;
  live.out_dir = (dir / "live").string();
  live.record_dir = (dir / "recorded").string();
  const LiveSummary s = RunLive(camera, &pantilt, live, stop);
  EXPECT_EQ(s.frames, 5);
  EXPECT_EQ(s.ended_because, loop::EndReason::kDeviceError);
  EXPECT_THAT(s.message, HasSubstr("camera disappeared"));
  EXPECT_EQ(pantilt.stops, 1);
  EXPECT_EQ(io::SessionReader((dir / "recorded").string()).frame_count(), 5u);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace heed::cli
