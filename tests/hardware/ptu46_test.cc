// The PTU-D46 backend against a scripted serial peer on a pseudo-terminal pair.
#include "heed/hardware/ptu46.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <map>
#include <mutex>
#include <numbers>
#include <thread>

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include "heed/hardware/devices.h"
#include "ptu46_reply.h"

namespace heed::hw {
namespace ptu46_test {

using ::testing::AllOf;
using ::testing::AnyOf;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

constexpr double kArcSec = 185.1428;  // PTU-D46-17 resolution, both axes
const double kRadPerStep = kArcSec * std::numbers::pi / (180.0 * 3600.0);

// A PTU-D46 emulated on the master side of a pty: it echoes until "ED", answers verbosely
// until "FT", and keeps positions within PN..PX / TN..TX.
class FakePtu {
 public:
  enum class Mode { kNormal, kSilent };

  explicit FakePtu(Mode mode = Mode::kNormal) : mode_(mode) {
    master_ = posix_openpt(O_RDWR | O_NOCTTY);
    if (master_ < 0 || grantpt(master_) != 0 || unlockpt(master_) != 0) std::abort();
    slave_path_ = ptsname(master_);
    thread_ = std::thread([this] { Loop(); });
  }
  ~FakePtu() {
    stop_ = true;
    thread_.join();
    close(master_);
  }
  const std::string& Path() const { return slave_path_; }
  std::vector<std::string> Commands() {
    std::lock_guard<std::mutex> lock(mutex_);
    return commands_;
  }
  void ClearCommands() {
    std::lock_guard<std::mutex> lock(mutex_);
    commands_.clear();
  }
  void FailCommand(const std::string& cmd) {
    std::lock_guard<std::mutex> lock(mutex_);
    fail_ = cmd;
  }
  int pan() {
    std::lock_guard<std::mutex> lock(mutex_);
    return pan_;
  }
  /// Answers `cmd` with these raw bytes instead (each time).
  void SetRawReply(const std::string& cmd, const std::string& bytes) {
    std::lock_guard<std::mutex> lock(mutex_);
    raw_[cmd] = bytes;
  }
  /// Answers the next `cmd` only after `ms` milliseconds.
  void DelayOnce(const std::string& cmd, int ms) {
    std::lock_guard<std::mutex> lock(mutex_);
    delay_[cmd] = ms;
  }
  /// From now on sends bytes without a line end, unasked, every 10 ms.
  void Babble(bool on) { babble_ = on; }

 private:
  void Loop() {
    std::string buffer;
    while (!stop_) {
      pollfd p{master_, POLLIN, 0};
      const int r = poll(&p, 1, 10);
      if (babble_ && write(master_, "7777777777777777", 16) < 0) continue;
      if (r <= 0) continue;
      if (!(p.revents & POLLIN)) {  // slave not open (yet or any more)
        usleep(2000);
        continue;
      }
      char buf[256];
      const ssize_t n = read(master_, buf, sizeof buf);
      if (n <= 0) {
        usleep(2000);
        continue;
      }
      buffer.append(buf, static_cast<size_t>(n));
      size_t end;
      while ((end = buffer.find_first_of(" \r\n")) != std::string::npos) {
        const std::string cmd = buffer.substr(0, end);
        buffer.erase(0, end + 1);
        if (cmd.empty()) continue;
        std::string reply;
        int delay_ms = 0;
        {
          std::lock_guard<std::mutex> lock(mutex_);
          commands_.push_back(cmd);
          reply = (echo_ ? cmd + " " : std::string()) + Handle(cmd) + "\r\n";
          if (raw_.count(cmd)) reply = raw_[cmd];
          if (delay_.count(cmd)) {
            delay_ms = delay_[cmd];
            delay_.erase(cmd);
          }
        }
        if (mode_ == Mode::kSilent) continue;
        if (delay_ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
        if (write(master_, reply.data(), reply.size()) < 0) continue;
      }
    }
  }

  std::string Value(const char* label, int v) const {
    return terse_ ? "* " + std::to_string(v)
                  : std::string("* Current ") + label + " is " + std::to_string(v);
  }

  std::string Handle(const std::string& cmd) {
    if (cmd == fail_) return "! Illegal Command";
    if (cmd == "ED") {
      echo_ = false;
      return "*";
    }
    if (cmd == "FT") {
      terse_ = true;
      return "*";
    }
    if (cmd == "PR" || cmd == "TR")
      return terse_ ? "* 185.1428" : "* 185.1428 seconds arc per position";
    if (cmd == "PN") return Value("Pan minimum", -3090);
    if (cmd == "PX") return Value("Pan maximum", 3090);
    if (cmd == "TN") return Value("Tilt minimum", -907);
    if (cmd == "TX") return Value("Tilt maximum", 604);
    if (cmd == "PP") return Value("Pan position", pan_);
    if (cmd == "TP") return Value("Tilt position", tilt_);
    if (cmd == "H" || cmd == "PHO" || cmd == "THO" || cmd == "PHL" || cmd == "THL") return "*";
    if (cmd.size() > 2 && (cmd.rfind("PS", 0) == 0 || cmd.rfind("TS", 0) == 0)) return "*";
    if (cmd.size() > 2) {
      const std::string op = cmd.substr(0, 2);
      char* end = nullptr;
      const long v = std::strtol(cmd.c_str() + 2, &end, 10);
      if (*end != '\0') return "! Illegal Command Argument";
      auto set = [](int* axis, long target, int lo, int hi, const char* name) -> std::string {
        if (target > hi)
          return std::string("! Maximum allowable ") + name + " position is " + std::to_string(hi);
        if (target < lo)
          return std::string("! Minimum allowable ") + name + " position is " + std::to_string(lo);
        *axis = static_cast<int>(target);
        return "*";
      };
      if (op == "PP") return set(&pan_, v, -3090, 3090, "Pan");
      if (op == "TP") return set(&tilt_, v, -907, 604, "Tilt");
      if (op == "PO") return set(&pan_, pan_ + v, -3090, 3090, "Pan");
      if (op == "TO") return set(&tilt_, tilt_ + v, -907, 604, "Tilt");
    }
    return "! Illegal Command";
  }

  Mode mode_;
  int master_ = -1;
  std::string slave_path_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::mutex mutex_;
  std::vector<std::string> commands_;
  std::string fail_;
  std::map<std::string, std::string> raw_;
  std::map<std::string, int> delay_;
  std::atomic<bool> babble_{false};
  bool echo_ = true, terse_ = false;
  int pan_ = 0, tilt_ = 0;
};

PanTiltOptions Options() {
  PanTiltOptions o;
  o.limits.pan_min_rad = -1.2;
  o.limits.pan_max_rad = 1.2;
  o.limits.tilt_min_rad = -0.5;
  o.limits.tilt_max_rad = 0.5;
  o.limits.max_speed_rad_s = 1.0;
  o.timeout_ms = 500;
  return o;
}

TEST(Ptu46, OpenConfiguresThePort) {
  FakePtu fake;
  auto ptu = Ptu46::Open(fake.Path(), Options());
  EXPECT_NEAR(ptu->PanRadPerStep(), kRadPerStep, 1e-12);
  EXPECT_NEAR(ptu->TiltRadPerStep(), kRadPerStep, 1e-12);
  EXPECT_EQ(ptu->Describe(), "ptu46:" + fake.Path());
  // Echo off, terse, resolution, range, speed = 1 rad/s in positions per second.
  const int speed = static_cast<int>(1.0 / kRadPerStep);
  EXPECT_THAT(fake.Commands(),
              ElementsAre("ED", "FT", "PR", "TR", "PN", "PX", "TN", "TX",
                          "PS" + std::to_string(speed), "TS" + std::to_string(speed)));
}

TEST(Ptu46, AbsoluteMovesAndReadBack) {
  FakePtu fake;
  auto ptu = Ptu46::Open(fake.Path(), Options());
  fake.ClearCommands();
  const MoveResult r = ptu->MoveTo(0.5, 0.2);
  EXPECT_FALSE(r.clamped);
  EXPECT_THAT(fake.Commands(), ElementsAre("PP557", "TP223"));
  EXPECT_NEAR(r.pan_rad, 557 * kRadPerStep, 1e-12);
  EXPECT_NEAR(r.tilt_rad, 223 * kRadPerStep, 1e-12);
  const PanTiltState s = ptu->Read();
  EXPECT_NEAR(s.pan_rad, 557 * kRadPerStep, 1e-12);
  EXPECT_NEAR(s.tilt_rad, 223 * kRadPerStep, 1e-12);
  EXPECT_FALSE(s.moving);  // the fake arrives at once
}

TEST(Ptu46, TargetsOutsideTheLimitsAreClampedNeverExceeded) {
  FakePtu fake;
  PanTiltOptions o = Options();
  o.pan_sign = -1;  // device steps run the other way
  auto ptu = Ptu46::Open(fake.Path(), o);
  fake.ClearCommands();
  const MoveResult r = ptu->MoveTo(2.0, -1.0);
  EXPECT_TRUE(r.clamped);
  // 1.2 rad is 1336.9 steps: 1337 would exceed the limit, so 1336; sign flipped.
  EXPECT_THAT(fake.Commands(), ElementsAre("PP-1336", "TP-557"));
  EXPECT_LE(r.pan_rad, 1.2);
  EXPECT_GE(r.tilt_rad, -0.5);
  EXPECT_NEAR(r.pan_rad, 1336 * kRadPerStep, 1e-12);
  EXPECT_EQ(fake.pan(), -1336);
  EXPECT_THAT([&] { ptu->MoveTo(std::nan(""), 0.0); },
              testing::ThrowsMessage<std::invalid_argument>(HasSubstr("not finite")));
}

TEST(Ptu46, RelativeMovesUseOffsetsAndStayInside) {
  FakePtu fake;
  auto ptu = Ptu46::Open(fake.Path(), Options());
  ptu->MoveTo(1.0, 0.0);
  fake.ClearCommands();
  const MoveResult r = ptu->MoveBy(0.5, 0.1);  // pan would reach 1.5 rad: clamped to 1.2
  EXPECT_TRUE(r.clamped);
  const int pan_now = static_cast<int>(std::lround(1.0 / kRadPerStep));
  EXPECT_THAT(fake.Commands(),
              ElementsAre("PP", "TP", "PO" + std::to_string(1336 - pan_now), "TO111"));
  EXPECT_EQ(fake.pan(), 1336);
}

TEST(Ptu46, ErrorRepliesAreReportedWithTheCommand) {
  FakePtu fake;
  auto ptu = Ptu46::Open(fake.Path(), Options());
  EXPECT_THAT([&] { ptu->Command("PP99999"); },
              testing::ThrowsMessage<std::runtime_error>(
                  AllOf(HasSubstr("ptu46:" + fake.Path() + " rejected 'PP99999'"),
                        HasSubstr("! Maximum allowable Pan position is 3090"))));
  // The port still works after an error.
  EXPECT_EQ(ptu->Command("PP"), "0");
}

TEST(Ptu46, OpenFailsOnAnErrorReply) {
  FakePtu fake;
  fake.FailCommand("PR");
  EXPECT_THAT(
      [&] { Ptu46::Open(fake.Path(), Options()); },
      testing::ThrowsMessage<std::runtime_error>(HasSubstr("rejected 'PR': ! Illegal Command")));
}

TEST(Ptu46, LimitsOutsideTheDeviceRangeAreRefused) {
  FakePtu fake;
  PanTiltOptions o = Options();
  o.limits.tilt_max_rad = 0.8;  // TX 604 steps is 0.542 rad
  EXPECT_THAT(
      [&] { Ptu46::Open(fake.Path(), o); },
      testing::ThrowsMessage<std::invalid_argument>(AllOf(
          HasSubstr("limits.tilt_max_rad = 0.8"), HasSubstr("within the device's tilt range"))));
}

TEST(Ptu46, StopHaltsAndReleasesTheMotors) {
  FakePtu fake;
  {
    auto ptu = Ptu46::Open(fake.Path(), Options());
    fake.ClearCommands();
    ptu->Stop();
    EXPECT_THAT(fake.Commands(), ElementsAre("H", "PHO", "THO"));
    fake.ClearCommands();
  }  // the destructor stops too
  EXPECT_THAT(fake.Commands(), ElementsAre("H", "PHO", "THO"));
}

// The crash path (heed/loop/stop.h): the same halt and hold power, written at once from a
// signal handler without waiting for replies; the leading space ends a command cut short.
TEST(Ptu46, TheSignalHandlersStopHaltsAndReleasesTheMotors) {
  FakePtu fake;
  {
    auto ptu = Ptu46::Open(fake.Path(), Options());
    fake.ClearCommands();
    ptu->StopFromSignalHandler();
    for (int i = 0; i < 200 && fake.Commands().size() < 3; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    EXPECT_THAT(fake.Commands(), ElementsAre("H", "PHO", "THO"));
  }
  PanTiltOptions o = Options();
  o.ptu46.hold_power_on_stop = HoldPower::kRegular;
  auto regular = Ptu46::Open(fake.Path(), o);
  fake.ClearCommands();
  regular->StopFromSignalHandler();
  for (int i = 0; i < 200 && fake.Commands().empty(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_THAT(fake.Commands(), ElementsAre("H"));
}

TEST(Ptu46, LowHoldPowerOnStopWhenAsked) {
  FakePtu fake;
  PanTiltOptions o = Options();
  o.ptu46.hold_power_on_stop = HoldPower::kLow;
  auto ptu = Ptu46::Open(fake.Path(), o);
  fake.ClearCommands();
  ptu->Stop();
  EXPECT_THAT(fake.Commands(), ElementsAre("H", "PHL", "THL"));
}

TEST(Ptu46, SilentPortTimesOutWithAClearMessage) {
  FakePtu fake(FakePtu::Mode::kSilent);
  PanTiltOptions o = Options();
  o.timeout_ms = 100;
  EXPECT_THAT([&] { Ptu46::Open(fake.Path(), o); },
              testing::ThrowsMessage<std::runtime_error>(
                  AllOf(HasSubstr("ptu46:" + fake.Path() + ": no answer to 'ED' within 100 ms"),
                        HasSubstr("9600 baud"))));
}

TEST(Ptu46, MissingPortAndFactory) {
  EXPECT_THAT([] { OpenPanTilt("ptu46:/dev/heed-no-such-port", PanTiltOptions{}); },
              testing::ThrowsMessage<std::runtime_error>(
                  HasSubstr("ptu46:/dev/heed-no-such-port: cannot open: No such file")));
  FakePtu fake;
  auto unit = OpenPanTilt("ptu46:" + fake.Path(), Options());
  EXPECT_EQ(unit->Describe(), "ptu46:" + fake.Path());
  EXPECT_DOUBLE_EQ(unit->Limits().tilt_max_rad, 0.5);
}

// --- Faulty units (found by fuzzing the reply decoder and a faulty unit on a pty) ---

TEST(Ptu46Reply, DecodesOneNumberAndRejectsGarbledReplies) {
  EXPECT_EQ(ptu46::ReplyNumber("185.1428"), std::optional<double>(185.1428));
  EXPECT_EQ(ptu46::ReplyNumber("Current Pan position is -100"), std::optional<double>(-100));
  EXPECT_EQ(ptu46::ReplyNumber("185.1428 seconds arc per position"),
            std::optional<double>(185.1428));
  for (const char* bad :
       {"", "Current", "1e999", "12#4", "3 4", "1.2.3", "0x10", "nan", "inf", "12abc", "-"})
    EXPECT_EQ(ptu46::ReplyNumber(bad), std::nullopt) << bad;
  // A line of 100,000 digits is refused by length before anything parses it.
  std::string pending = "* " + std::string(100000, '9') + "\r\n";
  EXPECT_THAT([&] { ptu46::TakeReplyLine(&pending); },
              testing::ThrowsMessage<std::runtime_error>(HasSubstr("longer than 256")));
  pending = "PP echo\r\n\r\n* 12 \r\n! Illegal\r\npartial";
  EXPECT_EQ(ptu46::TakeReplyLine(&pending), std::optional<std::string>("* 12"));
  EXPECT_EQ(ptu46::TakeReplyLine(&pending), std::optional<std::string>("! Illegal"));
  EXPECT_EQ(ptu46::TakeReplyLine(&pending), std::nullopt);
  EXPECT_EQ(pending, "partial");
}

TEST(Ptu46, ALongReplyLineIsRefusedNotParsed) {
  FakePtu fake;
  auto ptu = Ptu46::Open(fake.Path(), Options());
  fake.SetRawReply("PP", "* " + std::string(100000, '9') + "\r\n");
  EXPECT_THAT([&] { ptu->Read(); },
              testing::ThrowsMessage<std::runtime_error>(AllOf(HasSubstr("ptu46:" + fake.Path()),
                                                               HasSubstr("longer than 256"),
                                                               HasSubstr("waiting for 'PP'"))));
  // Once the unit behaves again, so does the port.
  fake.SetRawReply("PP", "* 5\r\n");
  EXPECT_EQ(ptu->Command("PP"), "5");
}

TEST(Ptu46, ABabblingUnitEndsWithinTheTimeout) {
  FakePtu fake;
  PanTiltOptions o = Options();
  // Long enough that the fake's babble (every 10 ms) never pauses for a whole timeout on a busy
  // machine: a pause that long would read as the line going quiet (seen once at 100 ms, with
  // eight processes on two cores).
  o.timeout_ms = 300;
  auto ptu = Ptu46::Open(fake.Path(), o);
  fake.SetRawReply("PP", "");  // no reply line at all, only the babble
  fake.Babble(true);
  const auto t0 = std::chrono::steady_clock::now();
  // The babble has no line end: within the timeout it can also outgrow a reply line.
  EXPECT_THAT([&] { ptu->Read(); }, testing::ThrowsMessage<std::runtime_error>(AnyOf(
                                        HasSubstr("no complete reply to 'PP' within 300 ms"),
                                        HasSubstr("longer than 256"), HasSubstr("keeps sending"))));
  // And the next command refuses to talk over it, instead of hanging.
  EXPECT_THAT([&] { ptu->Command("TP"); },
              testing::ThrowsMessage<std::runtime_error>(HasSubstr("keeps sending")));
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(s, 5.0);  // bounded (a hang would never return), not a speed target
  // Stop sends the halt at once, without waiting for the line to go quiet.
  fake.ClearCommands();
  ptu->Stop();
  ASSERT_FALSE(fake.Commands().empty());
  EXPECT_EQ(fake.Commands().front(), "H");
  fake.Babble(false);
}

TEST(Ptu46, AReplyAfterATimeoutIsNotTakenAsTheNextAnswer) {
  FakePtu fake;
  PanTiltOptions o = Options();
  o.timeout_ms = 100;
  auto ptu = Ptu46::Open(fake.Path(), o);
  ptu->MoveTo(0.5, 0.2);  // pan 557, tilt 223 steps
  fake.DelayOnce("PP", 150);
  EXPECT_THAT([&] { ptu->Read(); }, testing::ThrowsMessage<std::runtime_error>(
                                        HasSubstr("no answer to 'PP' within 100 ms")));
  // The late "* 557" arrives while heed waits for quiet; the tilt query gets its own answer.
  EXPECT_EQ(ptu->Command("TP"), "223");
  const PanTiltState s = ptu->Read();
  EXPECT_NEAR(s.pan_rad, 557 * kRadPerStep, 1e-12);
  EXPECT_NEAR(s.tilt_rad, 223 * kRadPerStep, 1e-12);
}

TEST(Ptu46, GarbledAndImpossibleRepliesAreRejected) {
  FakePtu fake;
  auto ptu = Ptu46::Open(fake.Path(), Options());
  const std::pair<const char*, const char*> cases[] = {
      {"* 1e999\r\n", "reply '* 1e999' to 'PP' is not one finite number"},
      {"* 3#1@4 5\r\n", "reply '* 3#1@4 5' to 'PP' is not one finite number"},
      {"* 12 34\r\n", "is not one finite number"},
      {"* 99999999999\r\n", "reply to 'PP' is not a position in [-100000, 100000] steps"},
      {"* 12.5\r\n", "is not a position"},
  };
  for (const auto& [reply, message] : cases) {
    fake.SetRawReply("PP", reply);
    EXPECT_THAT([&] { ptu->Read(); },
                testing::ThrowsMessage<std::runtime_error>(HasSubstr(message)))
        << reply;
  }
}

TEST(Ptu46, AnImpossibleResolutionFailsTheOpen) {
  FakePtu fake;
  fake.SetRawReply("PR", "* 0\r\n");
  EXPECT_THAT([&] { Ptu46::Open(fake.Path(), Options()); },
              testing::ThrowsMessage<std::runtime_error>(
                  HasSubstr("resolution 0.000000 from 'PR' is not in (0, 3600]")));
}

}  // namespace ptu46_test
}  // namespace heed::hw
