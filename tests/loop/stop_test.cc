// Every way a run ends leaves the pan/tilt stopped: the four stop signals (after the current
// frame, exit 128 + signal), a second signal (at once, even while a command is in progress or
// hangs), std::terminate, a camera or pan/tilt failing mid-run, an exception, the stream's end.
// Signals and std::terminate end the process, so those cases run in a child (death tests,
// "threadsafe" style: the child re-executes this binary and installs the handlers itself).

#include "heed/loop/stop.h"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "heed/loop/loop.h"

namespace heed::loop {
namespace {

using ::testing::ExitedWithCode;
using ::testing::HasSubstr;
using ::testing::KilledBySignal;

// Grey frames; `fail_at` > 0 throws on that grab (1-based), as a camera that is unplugged.
class FakeCamera final : public StereoCamera {
 public:
  explicit FakeCamera(int frames, int fail_at = 0) : frames_(frames), fail_at_(fail_at) {}
  bool Grab(StereoFrame* f) override {
    ++grabs_;
    if (fail_at_ > 0 && grabs_ == fail_at_) throw std::runtime_error("fake: camera unplugged");
    if (grabs_ > frames_) return false;
    f->camera = CameraModel::MegaDcs320x240();
    f->timestamp_s = 0.1 * grabs_;
    f->left_bgr = cv::Mat(f->camera.height_px, f->camera.width_px, CV_8UC3, cv::Scalar::all(90));
    f->right_bgr = f->left_bgr.clone();
    return true;
  }
  CameraModel Model() const override { return CameraModel::MegaDcs320x240(); }
  std::string Describe() const override { return "fake"; }

 private:
  int frames_, fail_at_, grabs_ = 0;
};

// Counts stops (and says so on stderr, which the death tests read). `fail_read_at` > 0 throws on
// that Read (1-based), as a unit that stops answering; MoveTo takes `move_ms`.
class FakePanTilt final : public PanTiltUnit {
 public:
  explicit FakePanTilt(int fail_read_at = 0, int move_ms = 0)
      : fail_read_at_(fail_read_at), move_ms_(move_ms) {}
  PanTiltLimits Limits() const override { return {}; }
  PanTiltState Read() override {
    if (++reads_ == fail_read_at_) throw std::runtime_error("fake pan/tilt: no reply");
    return {};
  }
  MoveResult MoveTo(double p, double t) override {
    std::fprintf(stderr, "move begins\n");
    std::this_thread::sleep_for(std::chrono::milliseconds(move_ms_));
    std::fprintf(stderr, "move ends\n");
    return {p, t, false};
  }
  void Stop() noexcept override {
    ++stops;
    std::fprintf(stderr, "fake unit stopped\n");
  }
  std::string Describe() const override { return "fake pan/tilt"; }
  std::atomic<int> stops{0};

 private:
  int fail_read_at_, move_ms_, reads_ = 0;
};

// Raises `sig` in the sink of frame `at` (from 0): a signal arriving mid-frame.
class RaiseSink final : public Sink {
 public:
  RaiseSink(std::int64_t at, int sig) : at_(at), sig_(sig) {}
  void OnFrame(const FrameEvent& e) override {
    if (e.index == at_) std::raise(sig_);
  }

 private:
  std::int64_t at_;
  int sig_;
};

Tracker MakeTracker() { return Tracker(TrackerParams{}, RigGeometry{}); }

class StopTest : public ::testing::Test {
 protected:
  void SetUp() override { GTEST_FLAG_SET(death_test_style, "threadsafe"); }
};

// The child: a run of 1000 frames, the signal raised during frame 3, the unit guarded. It exits
// as heed does, with StopExitCode, after printing what it saw.
[[noreturn]] void RunUntilSignal(int sig) {
  Config config;
  config.stop = &CatchStopSignals();
  config.read_pantilt = true;
  FakePanTilt unit;
  Result r;
  {
    PanTiltGuard guard(&unit);
    FakeCamera camera(1000);
    Tracker tracker = MakeTracker();
    Loop loop(camera, guard.unit(), tracker, config);
    RaiseSink raise_at_3(3, sig);
    loop.AddSink(&raise_at_3);
    r = loop.Run();
  }
  std::fprintf(stderr, "ran %lld frames (%s), unit stopped %d time(s)\n",
               static_cast<long long>(r.frames), r.message.c_str(), unit.stops.load());
  std::fflush(stderr);
  std::_Exit(StopExitCode(0));
}

TEST_F(StopTest, EachStopSignalEndsTheRunAfterTheFrameAndStopsTheUnit) {
  for (const int sig : {SIGINT, SIGTERM, SIGHUP, SIGQUIT}) {
    EXPECT_EXIT(RunUntilSignal(sig), ExitedWithCode(128 + sig),
                "ran 4 frames \\(stopped\\), unit stopped 1 time")
        << "signal " << sig;
  }
}

TEST_F(StopTest, NoSignalMeansTheCallersExitCode) {
  CatchStopSignals();
  EXPECT_EQ(StopSignal(), 0);
  EXPECT_EQ(StopExitCode(7), 7);
  EXPECT_FALSE(CatchStopSignals().load());
}

// A second signal does not wait for the frame: here the main thread never comes back.
[[noreturn]] void SecondSignalWhileStuck(int move_ms) {
  CatchStopSignals();
  FakePanTilt unit(0, move_ms);
  PanTiltGuard guard(&unit);
  std::thread signals([] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    std::raise(SIGINT);
    std::raise(SIGINT);
  });
  signals.detach();
  guard.unit()->MoveTo(0.1, 0.0);  // in progress when the signals come
  for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));
}

TEST_F(StopTest, SecondSignalStopsTheUnitAfterTheCommandInProgressAndExitsAtOnce) {
  // The command ends 300 ms in, within the wait: the halt comes after it, never inside it.
  EXPECT_EXIT(SecondSignalWhileStuck(300), ExitedWithCode(130),
              "move begins(.|\n)*move ends(.|\n)*fake unit stopped(.|\n)*SIGINT again: 1 pan/tilt "
              "unit stopped; exiting now");
}

TEST_F(StopTest, SecondSignalStopsAUnitStuckInACommand) {
  // The command would take 20 s: the unit is stopped after kEmergencyWait regardless.
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EXIT(SecondSignalWhileStuck(20000), ExitedWithCode(130),
              "move begins\n(.|\n)*fake unit stopped(.|\n)*exiting now");
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(15));
}

TEST_F(StopTest, TerminateStopsTheUnit) {
  EXPECT_EXIT(
      {
        FakePanTilt unit;
        PanTiltGuard guard(&unit);
        std::terminate();
      },
      KilledBySignal(SIGABRT), "fake unit stopped\nheed: terminating: 1 pan/tilt unit stopped");
}

void ThrowEscaped() { throw std::runtime_error("escaped"); }

TEST_F(StopTest, ExceptionFromNoexceptCodeStopsTheUnit) {
  EXPECT_EXIT(
      {
        FakePanTilt unit;
        PanTiltGuard guard(&unit);
        [&]() noexcept { ThrowEscaped(); }();
      },
      KilledBySignal(SIGABRT), "fake unit stopped\nheed: terminating");
}

TEST_F(StopTest, CameraFailingMidRunStopsTheUnit) {
  FakePanTilt unit;
  {
    PanTiltGuard guard(&unit);
    FakeCamera camera(10, 3);
    Tracker tracker = MakeTracker();
    Config config;
    config.device_errors_end_run = true;
    config.read_pantilt = true;
    Loop loop(camera, guard.unit(), tracker, config);
    const Result r = loop.Run();
    EXPECT_EQ(r.reason, EndReason::kDeviceError);
    EXPECT_EQ(r.frames, 2);
    EXPECT_EQ(unit.stops, 0);  // not before the run is over
  }
  EXPECT_EQ(unit.stops, 1);
}

TEST_F(StopTest, PanTiltFailingMidRunStopsTheUnit) {
  FakePanTilt unit(4);
  {
    PanTiltGuard guard(&unit);
    FakeCamera camera(10);
    Tracker tracker = MakeTracker();
    Config config;
    config.device_errors_end_run = true;
    config.read_pantilt = true;
    Loop loop(camera, guard.unit(), tracker, config);
    const Result r = loop.Run();
    EXPECT_EQ(r.reason, EndReason::kDeviceError);
    EXPECT_THAT(r.message, HasSubstr("no reply"));
    EXPECT_EQ(r.frames, 3);
  }
  EXPECT_EQ(unit.stops, 1);
}

TEST_F(StopTest, ExceptionLeavingTheRunStopsTheUnit) {
  FakePanTilt unit;
  try {
    PanTiltGuard guard(&unit);
    FakeCamera camera(10, 2);
    Tracker tracker = MakeTracker();
    Loop loop(camera, guard.unit(), tracker, {});  // device errors propagate
    loop.Run();
    ADD_FAILURE() << "the camera's error did not propagate";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("camera unplugged"));
  }
  EXPECT_EQ(unit.stops, 1);
}

TEST_F(StopTest, EndOfStreamStopsTheUnitOnce) {
  FakePanTilt unit;
  {
    PanTiltGuard guard(&unit);
    FakeCamera camera(3);
    Tracker tracker = MakeTracker();
    Loop loop(camera, guard.unit(), tracker, {});
    EXPECT_EQ(loop.Run().reason, EndReason::kEndOfStream);
    EXPECT_EQ(guard.unit()->Describe(), "fake pan/tilt");
  }
  EXPECT_EQ(unit.stops, 1);
  EXPECT_EQ(EmergencyStopAll(), 0);  // released: nothing left to stop
}

TEST_F(StopTest, GuardWithoutAUnitDoesNothing) {
  PanTiltGuard guard(static_cast<PanTiltUnit*>(nullptr));
  EXPECT_EQ(guard.unit(), nullptr);
  EXPECT_EQ(guard.shared(), nullptr);
}

}  // namespace
}  // namespace heed::loop
