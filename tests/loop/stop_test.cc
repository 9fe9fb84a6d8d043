// Every way a run ends leaves the pan/tilt stopped: the four stop signals (after the current
// frame, exit 128 + signal), a second signal (at once, even while a command is in progress or
// hangs), std::terminate, a camera or pan/tilt failing mid-run, an exception, the stream's end.
// Signals and std::terminate end the process, so those cases run in a child (death tests,
// "threadsafe" style: the child re-executes this binary and installs the handlers itself).

#include "heed/loop/stop.h"

#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "fakes.h"
#include "heed/loop/loop.h"

namespace heed::loop {
namespace stop_test {

using ::testing::ExitedWithCode;
using ::testing::HasSubstr;
using ::testing::KilledBySignal;

using testing_fakes::FakeCamera;
using testing_fakes::FakePanTilt;
using testing_fakes::SignalSafeFakePanTilt;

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

// Sanitizer builds hand a fatal signal on to the sanitizer's handler, which reports it and
// exits with an error instead of dying of the signal (SIGABRT excepted).
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

// The process died of `sig` (or, under a sanitizer, of its report of it).
std::function<bool(int)> DiedOf(int sig) {
  return [sig](int status) {
    if (WIFSIGNALED(status) && WTERMSIG(status) == sig) return true;
    return kSanitized && sig != SIGABRT && WIFEXITED(status) && WEXITSTATUS(status) != 0;
  };
}

// The child: a run whose sink crashes with `sig` during frame 3, the unit guarded.
[[noreturn]] void CrashDuringARun(int sig) {
  CatchStopSignals();
  SignalSafeFakePanTilt unit;
  PanTiltGuard guard(&unit);
  FakeCamera camera(1000);
  Tracker tracker = MakeTracker();
  Loop loop(camera, guard.unit(), tracker, {});
  RaiseSink raise_at_3(3, sig);
  loop.AddSink(&raise_at_3);
  loop.Run();
  std::_Exit(0);  // not reached: the signal ends the process
}

TEST_F(StopTest, EachFatalSignalStopsTheUnitFromTheHandlerThenEndsTheProcess) {
  const std::pair<int, const char*> signals[] = {
      {SIGSEGV, "SIGSEGV"}, {SIGBUS, "SIGBUS"}, {SIGFPE, "SIGFPE"}, {SIGABRT, "SIGABRT"}};
  for (const auto& [sig, name] : signals) {
    EXPECT_EXIT(CrashDuringARun(sig), DiedOf(sig),
                std::string("fake unit stopped from a signal handler\n\nheed: ") + name +
                    ": 1 pan/tilt unit stopped\n")
        << name;
  }
}

// A real fault (a write to a page without access), not a raised signal: the handler runs on
// the faulting thread, stops the unit, and the fault then ends the process.
TEST_F(StopTest, AMemoryFaultStopsTheUnit) {
  EXPECT_EXIT(
      {
        CatchStopSignals();
        SignalSafeFakePanTilt unit;
        PanTiltGuard guard(&unit);
        void* page = mmap(nullptr, 4096, PROT_NONE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
        if (page == MAP_FAILED) std::_Exit(3);
        *static_cast<volatile int*>(page) = 1;
        std::_Exit(0);
      },
      DiedOf(SIGSEGV), "fake unit stopped from a signal handler\n\nheed: SIGSEGV: 1 pan/tilt");
}

// abort() through std::terminate: the ordinary emergency stop first, then the handler's.
TEST_F(StopTest, AbortAfterTerminateStopsTheUnitBothWays) {
  EXPECT_EXIT(
      {
        CatchStopSignals();
        SignalSafeFakePanTilt unit;
        PanTiltGuard guard(&unit);
        std::terminate();
      },
      DiedOf(SIGABRT),
      "fake unit stopped\nheed: terminating: 1 pan/tilt unit stopped\n(.|\n)*fake unit stopped "
      "from a signal handler\n\nheed: SIGABRT: 1 pan/tilt unit stopped");
}

// Only units held by a guard are stopped, and a unit that cannot be stopped from a handler is
// left alone (its Stop() may lock or allocate): the crash still ends the process.
TEST_F(StopTest, ACrashStopsOnlyGuardedSignalSafeUnits) {
  EXPECT_EXIT(
      {
        CatchStopSignals();
        SignalSafeFakePanTilt released;
        { PanTiltGuard guard(&released); }
        FakePanTilt plain;
        PanTiltGuard guard(&plain);
        std::raise(SIGSEGV);
        std::_Exit(0);
      },
      DiedOf(SIGSEGV), "fake unit stopped\n\nheed: SIGSEGV: 0 pan/tilt units stopped\n");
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

}  // namespace stop_test
}  // namespace heed::loop
