// The one loop: how it ends (enum and message), pacing on an injected clock, the pan/tilt read
// into frames, truth reaching the sinks, and the order of sinks.

#include "heed/loop/loop.h"

#include <atomic>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "fakes.h"

namespace heed::loop {
namespace loop_test {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

using testing_fakes::FakeCamera;
using testing_fakes::FakePanTilt;

// Keeps what it saw.
class RecordSink final : public Sink {
 public:
  void OnFrame(const FrameEvent& e) override {
    indices.push_back(e.index);
    pans.push_back(e.frame.pantilt.pan_rad);
    truth_t.push_back(e.truth ? e.truth->t_s : -1.0);
    if (stop_after > 0 && e.index + 1 == stop_after) stop->store(true);
  }
  void OnEnd(const Result& r) override {
    ++ends;
    end_reason = r.reason;
  }
  std::vector<std::int64_t> indices;
  std::vector<double> pans, truth_t;
  int ends = 0;
  EndReason end_reason = EndReason::kDeviceError;
  std::int64_t stop_after = 0;
  std::atomic<bool>* stop = nullptr;
};

struct Rig {
  Tracker tracker{TrackerParams{}, RigGeometry{}};
  RecordSink sink;
};

TEST(LoopTest, EndsWithTheStreamAndTellsEverySink) {
  FakeCamera camera(4);
  Rig rig;
  Loop loop(camera, nullptr, rig.tracker, {});
  loop.AddSink(&rig.sink);
  const Result r = loop.Run();
  EXPECT_EQ(r.reason, EndReason::kEndOfStream);
  EXPECT_EQ(r.message, "end of stream");
  EXPECT_EQ(r.frames, 4);
  EXPECT_THAT(rig.sink.indices, ElementsAre(0, 1, 2, 3));
  EXPECT_EQ(rig.sink.ends, 1);
  EXPECT_EQ(rig.sink.end_reason, EndReason::kEndOfStream);
  EXPECT_EQ(r.timing.tracker_ms.size(), 4u);
  EXPECT_FALSE(r.timing.paced);
}

TEST(LoopTest, TimingsSpilledAreNotHeldAndGoWithTheResult) {
  const std::string stem = ::testing::TempDir() + "/loop_test_timing";
  for (int frames : {100, 400}) {
    FakeCamera camera(frames);
    Rig rig;
    Config config;
    config.timing_spill_stem = stem;
    {
      const Result r = Loop(camera, nullptr, rig.tracker, config).Run();
      EXPECT_EQ(r.timing.tracker_ms.size(), static_cast<std::size_t>(frames));
      EXPECT_EQ(r.timing.tracker_ms.retained(), 0u);  // whatever the run's length
      EXPECT_EQ(r.timing.source_ms.retained(), 0u);
      EXPECT_GE(r.timing.tracker_ms.UpperMedian(), 0.0);
      EXPECT_TRUE(std::filesystem::exists(stem + "-tracker-ms.spill"));
      EXPECT_TRUE(std::filesystem::exists(stem + "-source-ms.spill"));
    }
    EXPECT_FALSE(std::filesystem::exists(stem + "-tracker-ms.spill"));
    EXPECT_FALSE(std::filesystem::exists(stem + "-source-ms.spill"));
  }
  FakeCamera camera(50);
  Rig rig;
  const Result held = Loop(camera, nullptr, rig.tracker, {}).Run();
  EXPECT_EQ(held.timing.tracker_ms.retained(), 50u);  // no stem: in memory
}

TEST(LoopTest, FrameLimitComesBeforeTheNextGrab) {
  FakeCamera camera(10);
  Rig rig;
  Config config;
  config.max_frames = 3;
  Loop loop(camera, nullptr, rig.tracker, config);
  const Result r = loop.Run();
  EXPECT_EQ(r.reason, EndReason::kFrameLimit);
  EXPECT_EQ(r.frames, 3);
  EXPECT_EQ(camera.grabs, 3);
}

TEST(LoopTest, StopFlagEndsAfterTheCurrentFrame) {
  FakeCamera camera(10);
  Rig rig;
  std::atomic<bool> stop{false};
  rig.sink.stop = &stop;
  rig.sink.stop_after = 2;
  Config config;
  config.stop = &stop;
  Loop loop(camera, nullptr, rig.tracker, config);
  loop.AddSink(&rig.sink);
  const Result r = loop.Run();
  EXPECT_EQ(r.reason, EndReason::kStopped);
  EXPECT_EQ(r.message, "stopped");
  EXPECT_EQ(r.frames, 2);
}

TEST(LoopTest, DeviceErrorEndsTheRunOnlyWhenAskedTo) {
  {
    FakeCamera camera(10, 3);
    Rig rig;
    Config config;
    config.device_errors_end_run = true;
    Loop loop(camera, nullptr, rig.tracker, config);
    loop.AddSink(&rig.sink);
    const Result r = loop.Run();
    EXPECT_EQ(r.reason, EndReason::kDeviceError);
    EXPECT_THAT(r.message, HasSubstr("camera unplugged"));
    EXPECT_EQ(r.frames, 2);
    EXPECT_EQ(rig.sink.ends, 1);
  }
  FakeCamera camera(10, 3);
  Rig rig;
  Loop loop(camera, nullptr, rig.tracker, {});
  EXPECT_THROW(loop.Run(), std::runtime_error);
}

TEST(LoopTest, PacesFramesOnTheInjectedClock) {
  FakeCamera camera(5);
  Rig rig;
  double now_s = 100.0;
  std::vector<double> sleeps;
  Config config;
  config.max_frames = 5;
  config.target_period_s = 0.2;
  config.clock_s = [&now_s] { return now_s; };
  config.sleep_s = [&](double s) {
    sleeps.push_back(s);
    now_s += s;
  };
  Loop loop(camera, nullptr, rig.tracker, config);
  const Result r = loop.Run();
  EXPECT_TRUE(r.timing.paced);
  // The fake clock only moves when the loop sleeps: each frame waits one full period.
  ASSERT_EQ(sleeps.size(), 4u);
  for (double s : sleeps) EXPECT_NEAR(s, 0.2, 1e-9);
  EXPECT_NEAR(now_s, 100.8, 1e-9);
  EXPECT_EQ(r.timing.late_frames, 0);
}

TEST(LoopTest, CountsFramesThatStartLate) {
  FakeCamera camera(4);
  Rig rig;
  double now_s = 0.0;
  Config config;
  config.target_period_s = 0.1;
  config.clock_s = [&now_s] { return now_s += 0.3; };  // every look at the clock costs 0.3 s
  config.sleep_s = [](double) {};
  Loop loop(camera, nullptr, rig.tracker, config);
  EXPECT_EQ(loop.Run().timing.late_frames, 3);  // frames 2..4; frame 1 is never late
}

TEST(LoopTest, PacingWithoutAClockIsRefused) {
  FakeCamera camera(1);
  Rig rig;
  Config config;
  config.target_period_s = 0.1;
  EXPECT_THROW(Loop(camera, nullptr, rig.tracker, config), std::invalid_argument);
}

TEST(LoopTest, ReadsThePanTiltIntoFramesAndPassesTruth) {
  FakeCamera camera(3);
  FakePanTilt pantilt;
  pantilt.reading = {0.25, -0.125, false};
  Rig rig;
  Config config;
  config.read_pantilt = true;
  config.truth = [](std::int64_t i) -> std::optional<io::FrameTruth> {
    if (i == 1) return std::nullopt;
    io::FrameTruth t;
    t.t_s = 10.0 + static_cast<double>(i);
    return t;
  };
  Loop loop(camera, &pantilt, rig.tracker, config);
  loop.AddSink(&rig.sink);
  loop.Run();
  EXPECT_EQ(pantilt.reads, 3);
  EXPECT_THAT(rig.sink.pans, ElementsAre(0.25, 0.25, 0.25));
  EXPECT_THAT(rig.sink.truth_t, ElementsAre(10.0, -1.0, 12.0));
}

TEST(LoopTest, SinksSeeEachFrameInTheOrderAdded) {
  FakeCamera camera(2);
  Rig rig;
  std::vector<int> order;
  class Tag final : public Sink {
   public:
    Tag(int tag, std::vector<int>* order) : tag_(tag), order_(order) {}
    void OnFrame(const FrameEvent&) override { order_->push_back(tag_); }

   private:
    int tag_;
    std::vector<int>* order_;
  };
  Tag a(1, &order), b(2, &order);
  Loop loop(camera, nullptr, rig.tracker, {});
  loop.AddSink(&a);
  loop.AddSink(&b);
  loop.Run();
  EXPECT_THAT(order, ElementsAre(1, 2, 1, 2));
}

TEST(LoopTest, EndReasonsHaveNames) {
  EXPECT_STREQ(ToString(EndReason::kEndOfStream), "end of stream");
  EXPECT_STREQ(ToString(EndReason::kFrameLimit), "frame limit");
  EXPECT_STREQ(ToString(EndReason::kStopped), "stopped");
  EXPECT_STREQ(ToString(EndReason::kDeviceError), "device error");
}

}  // namespace loop_test
}  // namespace heed::loop
