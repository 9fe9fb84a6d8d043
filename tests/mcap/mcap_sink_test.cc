// The loop's MCAP sink: a run written while it happens is a whole MCAP file (header and footer
// magic, one frame per loop frame), with ground-truth channels only when the source has truth,
// and is finished when the run is stopped. (The full read-back of `heed run --mcap` is
// mcap.read_back_with_mcap_core.)
#include "heed/mcap/mcap_sink.h"

#include <atomic>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

#include "../loop/fakes.h"

namespace heed::mcap {
namespace mcap_sink_test {

using testing_fakes::FakeCamera;

std::string Temp(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "heed_mcap_sink_test";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

std::string Bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

constexpr char kMagic[] = "\x89MCAP0\r\n";

RunInfo Info() {
  RunInfo info;
  info.camera = CameraModel::MegaDcs320x240();
  return info;
}

struct Written {
  std::int64_t frames_written = 0;
  std::string bytes;
};

Written RunLoop(const std::string& path, int frames, loop::Config config) {
  FakeCamera camera(frames);
  Tracker tracker{TrackerParams{}, RigGeometry{}};
  McapSink sink(path, Info());
  loop::Loop loop(camera, nullptr, tracker, config);
  loop.AddSink(&sink);
  loop.Run();
  return {sink.frames_written(), Bytes(path)};
}

TEST(McapSink, WritesAWholeFileWithOneFramePerLoopFrame) {
  const std::string path = Temp("three.mcap");
  const Written run = RunLoop(path, 3, {});
  EXPECT_EQ(run.frames_written, 3);
  ASSERT_GT(run.bytes.size(), 16u);
  EXPECT_EQ(run.bytes.substr(0, 8), std::string(kMagic, 8));
  EXPECT_EQ(run.bytes.substr(run.bytes.size() - 8), std::string(kMagic, 8));
  // The same run twice: the same bytes (the sink adds no wall-clock time).
  EXPECT_EQ(RunLoop(Temp("three_again.mcap"), 3, {}).bytes, run.bytes);
}

TEST(McapSink, GroundTruthAddsItsChannels) {
  loop::Config with_truth;
  with_truth.truth = [](std::int64_t index) -> std::optional<io::FrameTruth> {
    io::FrameTruth t;
    t.t_s = 0.1 * (index + 1);
    io::PersonTruth p;
    p.id = 1;
    p.intent = true;
    p.in_front = true;
    p.visible_fraction = 1.0;
    p.head_box_px = {100, 50, 30, 40};
    p.face_box_px = {105, 60, 20, 25};
    p.p_WoH_W_mm = {2000, 0, 1600};
    t.people.push_back(p);
    return t;
  };
  const Written plain = RunLoop(Temp("plain.mcap"), 2, {});
  const Written truth = RunLoop(Temp("truth.mcap"), 2, with_truth);
  EXPECT_EQ(truth.frames_written, 2);
  EXPECT_NE(truth.bytes, plain.bytes);
  EXPECT_GT(truth.bytes.size(), plain.bytes.size());
}

TEST(McapSink, AStoppedRunIsStillAWholeFile) {
  std::atomic<bool> stop{true};  // set before the first frame: the loop runs none
  loop::Config config;
  config.stop = &stop;
  const Written run = RunLoop(Temp("stopped.mcap"), 5, config);
  EXPECT_EQ(run.frames_written, 0);
  ASSERT_GT(run.bytes.size(), 16u);
  EXPECT_EQ(run.bytes.substr(run.bytes.size() - 8), std::string(kMagic, 8));
}

TEST(McapSink, AFileThatCannotBeCreatedIsNamed) {
  try {
    McapSink sink("/nonexistent-dir/x/run.mcap", Info());
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/x/run.mcap"), std::string::npos)
        << e.what();
  }
}

}  // namespace mcap_sink_test
}  // namespace heed::mcap
