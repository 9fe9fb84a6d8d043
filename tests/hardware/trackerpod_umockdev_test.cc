// The TrackerPod backend against an in-process fake USB device: libusb runs unmodified under
// umockdev (LD_PRELOAD via umockdev-wrapper), and a "handle-ioctl" handler answers the usbfs
// URBs the way the (UNVERIFIED) protocol in trackerpod_protocol.h says a TrackerPod would.
#include "heed/hardware/trackerpod.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cerrno>
#include <cstddef>
#include <cstring>
#include <fstream>
#include <mutex>
#include <vector>

#include <linux/usbdevice_fs.h>
#include <sys/ioctl.h>
#include <umockdev.h>

#include "heed/hardware/devices.h"
#include "heed/hardware/trackerpod_protocol.h"
#include "trackerpod_internal.h"

namespace heed::hw {
namespace trackerpod_umockdev_test {

namespace tp = trackerpod;
using ::testing::AllOf;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

constexpr double kDeg = 0.017453292519943295;

// One USB device of vendor 0x0c35, product 0x0001: device, configuration and one vendor-class
// interface without endpoints.
constexpr const char* kDescriptors =
    "1201000200000040350c010000010102"
    "0001"                   // device
    "090212000101008032"     // configuration
    "090400000000ff000000";  // interface 0

class FakeTrackerPod {
 public:
  enum class Fault { kNone, kStall, kTimeout, kIoError };

  struct Urb {
    UMockdevIoctlData* data = nullptr;  // our reference
    bool complete = true;               // false: never answered (timeout)
    int status = 0;
    int actual_length = 0;
    std::vector<uint8_t> reply;
  };

  explicit FakeTrackerPod(bool plugged = true) {
    testbed_ = umockdev_testbed_new();
    handler_ = umockdev_ioctl_base_new();
    g_signal_connect_after(handler_, "handle-ioctl", G_CALLBACK(&FakeTrackerPod::OnIoctl), this);
    if (!plugged) return;
    // Attach first, so libusb_open works as soon as the device appears.
    umockdev_testbed_attach_ioctl(testbed_, "/dev/bus/usb/001/001", handler_, nullptr);
    const std::string desc = std::string(
                                 "P: /devices/usb1\n"
                                 "N: bus/usb/001/001\n"
                                 "E: SUBSYSTEM=usb\n"
                                 "E: DRIVER=usb\n"
                                 "E: BUSNUM=001\n"
                                 "E: DEVNUM=001\n"
                                 "E: DEVNAME=/dev/bus/usb/001/001\n"
                                 "E: DEVTYPE=usb_device\n"
                                 "A: bConfigurationValue=1\\n\n"
                                 "A: busnum=1\\n\n"
                                 "A: devnum=1\\n\n"
                                 "A: speed=12\\n\n"
                                 "H: descriptors=") +
                             kDescriptors + "\n";
    umockdev_testbed_add_from_string(testbed_, desc.c_str(), nullptr);
  }

  ~FakeTrackerPod() {
    for (Urb& u : flying_) g_object_unref(u.data);
    for (Urb& u : discarded_) g_object_unref(u.data);
    g_object_unref(handler_);
    g_object_unref(testbed_);
  }

  /// Makes transfers with this bRequest fail (kNone clears).
  void SetFault(Fault fault, tp::Request request) {
    std::lock_guard<std::mutex> lock(mutex_);
    fault_ = fault;
    fault_request_ = static_cast<uint8_t>(request);
  }
  void Unplug() {
    std::lock_guard<std::mutex> lock(mutex_);
    unplugged_ = true;
  }
  /// Unplugs itself when the n-th control transfer (from 1) is submitted.
  void UnplugAtTransfer(int n) {
    std::lock_guard<std::mutex> lock(mutex_);
    unplug_at_ = n;
  }
  /// Answers position reads with these bytes instead of the position.
  void SetPositionReply(std::vector<uint8_t> bytes) {
    std::lock_guard<std::mutex> lock(mutex_);
    position_reply_ = std::move(bytes);
  }
  void SetMoving(bool moving) {
    std::lock_guard<std::mutex> lock(mutex_);
    moving_ = moving;
  }
  /// The setup bytes of every control transfer received, in order.
  std::vector<std::vector<uint8_t>> Setups() {
    std::lock_guard<std::mutex> lock(mutex_);
    return setups_;
  }
  std::vector<std::string> Requests() {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<std::string> names;
    for (const auto& s : setups_) names.push_back(tp::RequestName(s[1]));
    return names;
  }
  /// The setup bytes of each USBDEVFS_CONTROL (a synchronous transfer libusb never makes).
  std::vector<std::vector<uint8_t>> Controls() {
    std::lock_guard<std::mutex> lock(mutex_);
    return controls_;
  }
  int control_timeout_ms() {
    std::lock_guard<std::mutex> lock(mutex_);
    return control_timeout_ms_;
  }
  void Clear() {
    std::lock_guard<std::mutex> lock(mutex_);
    setups_.clear();
  }
  int pan() {
    std::lock_guard<std::mutex> l(mutex_);
    return pan_;
  }
  int tilt() {
    std::lock_guard<std::mutex> l(mutex_);
    return tilt_;
  }
  bool motors_on() {
    std::lock_guard<std::mutex> l(mutex_);
    return motors_on_;
  }
  bool led() {
    std::lock_guard<std::mutex> l(mutex_);
    return led_;
  }
  int step_size() {
    std::lock_guard<std::mutex> l(mutex_);
    return step_size_;
  }

 private:
  static gboolean OnIoctl(UMockdevIoctlBase*, UMockdevIoctlClient* client, gpointer self) {
    return static_cast<FakeTrackerPod*>(self)->Handle(client);
  }

  gboolean Handle(UMockdevIoctlClient* client) {
    std::lock_guard<std::mutex> lock(mutex_);
    const gulong request = umockdev_ioctl_client_get_request(client);
    UMockdevIoctlData* arg = umockdev_ioctl_client_get_arg(client);
    switch (request) {
      case USBDEVFS_GET_CAPABILITIES: {
        UMockdevIoctlData* d = umockdev_ioctl_data_resolve(arg, 0, sizeof(guint32), nullptr);
        *reinterpret_cast<guint32*>(d->data) =
            USBDEVFS_CAP_BULK_SCATTER_GATHER | USBDEVFS_CAP_BULK_CONTINUATION |
            USBDEVFS_CAP_NO_PACKET_SIZE_LIM | USBDEVFS_CAP_REAP_AFTER_DISCONNECT |
            USBDEVFS_CAP_ZERO_PACKET;
        umockdev_ioctl_client_complete(client, 0, 0);
        g_object_unref(d);
        return TRUE;
      }
      case USBDEVFS_GETDRIVER:  // no kernel driver bound
        umockdev_ioctl_client_complete(client, -1, ENODATA);
        return TRUE;
      case USBDEVFS_CLAIMINTERFACE:
      case USBDEVFS_RELEASEINTERFACE:
      case USBDEVFS_RESET:
        umockdev_ioctl_client_complete(client, unplugged_ ? -1 : 0, unplugged_ ? ENODEV : 0);
        return TRUE;
      case USBDEVFS_SUBMITURB:
        return Submit(client, arg);
      case USBDEVFS_CONTROL:  // a synchronous control transfer (the crash path's; not libusb's)
        return Control(client, arg);
      case USBDEVFS_REAPURB:
      case USBDEVFS_REAPURBNDELAY:
        return Reap(client, arg);
      case USBDEVFS_DISCARDURB: {
        const void* addr = *reinterpret_cast<void**>(arg->data);
        for (auto it = flying_.begin(); it != flying_.end(); ++it) {
          if (it->data->client_addr == reinterpret_cast<gulong>(addr)) {
            it->complete = true;
            it->status = -ENOENT;
            it->actual_length = 0;
            discarded_.push_back(*it);
            flying_.erase(it);
            umockdev_ioctl_client_complete(client, 0, 0);
            return TRUE;
          }
        }
        umockdev_ioctl_client_complete(client, -1, EINVAL);
        return TRUE;
      }
      default:
        return FALSE;
    }
  }

  gboolean Submit(UMockdevIoctlClient* client, UMockdevIoctlData* arg) {
    if (unplug_at_ > 0 && ++submitted_ >= unplug_at_) unplugged_ = true;
    if (unplugged_) {
      umockdev_ioctl_client_complete(client, -1, ENODEV);
      return TRUE;
    }
    UMockdevIoctlData* urb_data =
        umockdev_ioctl_data_resolve(arg, 0, sizeof(usbdevfs_urb), nullptr);
    auto* urb = reinterpret_cast<usbdevfs_urb*>(urb_data->data);
    UMockdevIoctlData* buffer = umockdev_ioctl_data_resolve(
        urb_data, offsetof(usbdevfs_urb, buffer), static_cast<gsize>(urb->buffer_length), nullptr);
    g_object_unref(buffer);  // stays resolved inside urb_data
    if (urb->type != USBDEVFS_URB_TYPE_CONTROL || urb->buffer_length < 8) {
      g_object_unref(urb_data);
      umockdev_ioctl_client_complete(client, -1, EINVAL);
      return TRUE;
    }
    const auto* setup = static_cast<const uint8_t*>(urb->buffer);
    setups_.emplace_back(setup, setup + 8);
    Urb u;
    u.data = urb_data;
    const uint8_t request = setup[1];
    const auto value = static_cast<int16_t>(setup[2] | (setup[3] << 8));
    const auto index = static_cast<int16_t>(setup[4] | (setup[5] << 8));
    if (fault_ != Fault::kNone && request == fault_request_) {
      if (fault_ == Fault::kStall) u.status = -EPIPE;
      if (fault_ == Fault::kTimeout) u.complete = false;
      if (fault_ == Fault::kIoError) u.status = -EPROTO;  // what a failing cable gives
    } else if (setup[0] == tp::kRequestTypeOut) {
      switch (static_cast<tp::Request>(request)) {
        case tp::Request::kMoveAbsolute:
          pan_ = value;
          tilt_ = index;
          motors_on_ = true;
          break;
        case tp::Request::kMoveRelative:
          pan_ += value;
          tilt_ += index;
          motors_on_ = true;
          break;
        case tp::Request::kSetStepSize:
          step_size_ = value;
          break;
        case tp::Request::kSetLed:
          led_ = value != 0;
          break;
        case tp::Request::kMotorsOff:
          motors_on_ = false;
          break;
        default:
          u.status = -EPIPE;  // unknown request: stall, as a device would
      }
    } else if (setup[0] == tp::kRequestTypeIn &&
               request == static_cast<uint8_t>(tp::Request::kGetPosition)) {
      u.reply = {static_cast<uint8_t>(pan_ & 0xFF), static_cast<uint8_t>((pan_ >> 8) & 0xFF),
                 static_cast<uint8_t>(tilt_ & 0xFF), static_cast<uint8_t>((tilt_ >> 8) & 0xFF),
                 static_cast<uint8_t>(moving_ ? 1 : 0)};
      if (!position_reply_.empty()) u.reply = position_reply_;
      // A device sends at most wLength bytes in the data stage (and the host's buffer holds
      // no more): a longer answer is cut there.
      const size_t w_length = static_cast<size_t>(setup[6] | (setup[7] << 8));
      const size_t room = static_cast<size_t>(urb->buffer_length) - 8;
      if (u.reply.size() > std::min(w_length, room)) u.reply.resize(std::min(w_length, room));
      u.actual_length = static_cast<int>(u.reply.size());
    } else {
      u.status = -EPIPE;
    }
    flying_.push_back(u);
    umockdev_ioctl_client_complete(client, 0, 0);
    return TRUE;
  }

  // Only OUT requests without data: what the crash path sends.
  gboolean Control(UMockdevIoctlClient* client, UMockdevIoctlData* arg) {
    UMockdevIoctlData* d =
        umockdev_ioctl_data_resolve(arg, 0, sizeof(usbdevfs_ctrltransfer), nullptr);
    const auto* t = reinterpret_cast<const usbdevfs_ctrltransfer*>(d->data);
    controls_.push_back(
        {t->bRequestType, t->bRequest, static_cast<uint8_t>(t->wValue & 0xFF),
         static_cast<uint8_t>(t->wValue >> 8), static_cast<uint8_t>(t->wIndex & 0xFF),
         static_cast<uint8_t>(t->wIndex >> 8), static_cast<uint8_t>(t->wLength & 0xFF),
         static_cast<uint8_t>(t->wLength >> 8)});
    control_timeout_ms_ = static_cast<int>(t->timeout);
    const bool ok = !unplugged_ && t->bRequestType == tp::kRequestTypeOut && t->wLength == 0 &&
                    t->bRequest == static_cast<uint8_t>(tp::Request::kMotorsOff);
    if (ok) motors_on_ = false;
    g_object_unref(d);
    umockdev_ioctl_client_complete(client, ok ? 0 : -1, ok ? 0 : (unplugged_ ? ENODEV : EPIPE));
    return TRUE;
  }

  gboolean Reap(UMockdevIoctlClient* client, UMockdevIoctlData* arg) {
    std::vector<Urb>* from = !discarded_.empty() ? &discarded_ : &flying_;
    auto it = std::find_if(from->begin(), from->end(), [](const Urb& u) { return u.complete; });
    if (it == from->end()) {
      umockdev_ioctl_client_complete(client, -1, EAGAIN);
      return TRUE;
    }
    Urb u = *it;
    from->erase(it);
    auto* urb = reinterpret_cast<usbdevfs_urb*>(u.data->data);
    urb->status = u.status;
    urb->actual_length = u.actual_length;  // data stage only, without the 8 setup bytes
    if (!u.reply.empty())
      std::memcpy(static_cast<uint8_t*>(urb->buffer) + 8, u.reply.data(), u.reply.size());
    UMockdevIoctlData* ptr = umockdev_ioctl_data_resolve(arg, 0, sizeof(gpointer), nullptr);
    umockdev_ioctl_data_set_ptr(ptr, 0, u.data);
    umockdev_ioctl_client_complete(client, 0, 0);
    g_object_unref(ptr);
    g_object_unref(u.data);
    return TRUE;
  }

  UMockdevTestbed* testbed_ = nullptr;
  UMockdevIoctlBase* handler_ = nullptr;
  std::mutex mutex_;
  std::vector<Urb> flying_, discarded_;
  std::vector<std::vector<uint8_t>> setups_;
  std::vector<std::vector<uint8_t>> controls_;  // USBDEVFS_CONTROL's setup fields
  int control_timeout_ms_ = 0;
  Fault fault_ = Fault::kNone;
  uint8_t fault_request_ = 0;
  bool unplugged_ = false;
  int unplug_at_ = 0, submitted_ = 0;
  std::vector<uint8_t> position_reply_;
  bool moving_ = false;
  int pan_ = 0, tilt_ = 0, step_size_ = 0;
  bool motors_on_ = false, led_ = false;
};

// Whether libumockdev-preload is mapped into this process (umockdev-wrapper puts it there).
bool PreloadActive() {
  std::ifstream maps("/proc/self/maps");
  std::string line;
  while (std::getline(maps, line))
    if (line.find("libumockdev-preload") != std::string::npos) return true;
  return false;
}

class TrackerPodTest : public testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(PreloadActive())
        << "not running under umockdev: run this binary through umockdev-wrapper (ctest does)";
  }
  static PanTiltOptions Options() {
    PanTiltOptions o;
    o.limits.pan_min_rad = -60 * kDeg;
    o.limits.pan_max_rad = 60 * kDeg;
    o.limits.tilt_min_rad = -40 * kDeg;
    o.limits.tilt_max_rad = 40 * kDeg;
    o.timeout_ms = 200;
    o.trackerpod.step_size = 2;
    return o;
  }
};

std::vector<uint8_t> Bytes(std::initializer_list<int> v) { return {v.begin(), v.end()}; }

TEST_F(TrackerPodTest, OpenEnumeratesClaimsSetsStepSizeAndReadsPosition) {
  FakeTrackerPod fake;
  auto pod = TrackerPod::Open(Options());
  EXPECT_EQ(pod->Describe(), "trackerpod (USB bus 1 device 1, 0c35:0001)");
  EXPECT_THAT(fake.Requests(), ElementsAre("set_step_size", "get_position"));
  EXPECT_EQ(fake.step_size(), 2);
  // Bytes on the wire (UNVERIFIED encoding): vendor OUT 0x40 / IN 0xC0 control transfers.
  EXPECT_EQ(fake.Setups()[0], Bytes({0x40, 0x04, 0x02, 0x00, 0x00, 0x00, 0x00, 0x00}));
  EXPECT_EQ(fake.Setups()[1], Bytes({0xC0, 0x03, 0x00, 0x00, 0x00, 0x00, 0x06, 0x00}));
}

TEST_F(TrackerPodTest, EachCommandsBytes) {
  FakeTrackerPod fake;
  auto pod = TrackerPod::Open(Options());
  fake.Clear();
  const MoveResult r = pod->MoveTo(29 * kDeg, -9 * kDeg);
  EXPECT_FALSE(r.clamped);
  EXPECT_NEAR(r.pan_rad, 29 * kDeg, 1e-12);
  pod->SetLed(true);
  pod->SetStepSize(5);
  pod->MotorsOff();
  const auto s = fake.Setups();
  ASSERT_EQ(s.size(), 4u);
  EXPECT_EQ(s[0], Bytes({0x40, 0x01, 0x1d, 0x00, 0xf7, 0xff, 0x00, 0x00}));  // pan 29, tilt -9
  EXPECT_EQ(s[1], Bytes({0x40, 0x05, 0x01, 0x00, 0x00, 0x00, 0x00, 0x00}));
  EXPECT_EQ(s[2], Bytes({0x40, 0x04, 0x05, 0x00, 0x00, 0x00, 0x00, 0x00}));
  EXPECT_EQ(s[3], Bytes({0x40, 0x06, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00}));
  EXPECT_EQ(fake.pan(), 29);
  EXPECT_EQ(fake.tilt(), -9);
  EXPECT_TRUE(fake.led());
  EXPECT_FALSE(fake.motors_on());
  EXPECT_THAT([&] { pod->SetStepSize(6); }, testing::ThrowsMessage<std::invalid_argument>(
                                                HasSubstr("step size 6 is outside 1..5")));
}

TEST_F(TrackerPodTest, ReadBackAndRelativeMoves) {
  FakeTrackerPod fake;
  auto pod = TrackerPod::Open(Options());
  pod->MoveTo(10 * kDeg, 5 * kDeg);
  fake.SetMoving(true);
  PanTiltState s = pod->Read();
  EXPECT_NEAR(s.pan_rad, 10 * kDeg, 1e-12);
  EXPECT_NEAR(s.tilt_rad, 5 * kDeg, 1e-12);
  EXPECT_TRUE(s.moving);
  fake.SetMoving(false);
  fake.Clear();
  const MoveResult r = pod->MoveBy(-3 * kDeg, 2 * kDeg);
  EXPECT_FALSE(r.clamped);
  EXPECT_THAT(fake.Requests(), ElementsAre("get_position", "move_relative"));
  EXPECT_EQ(fake.Setups()[1], Bytes({0x40, 0x02, 0xfd, 0xff, 0x02, 0x00, 0x00, 0x00}));
  s = pod->Read();
  EXPECT_NEAR(s.pan_rad, 7 * kDeg, 1e-12);
  EXPECT_NEAR(s.tilt_rad, 7 * kDeg, 1e-12);
  EXPECT_FALSE(s.moving);
}

TEST_F(TrackerPodTest, LimitsAreNeverExceeded) {
  FakeTrackerPod fake;
  PanTiltOptions o = Options();
  o.tilt_sign = -1;
  auto pod = TrackerPod::Open(o);
  MoveResult r = pod->MoveTo(3.0, -3.0);
  EXPECT_TRUE(r.clamped);
  EXPECT_EQ(fake.pan(), 60);
  EXPECT_EQ(fake.tilt(), 40);  // tilt sign flipped: -40 degrees is +40 steps
  EXPECT_NEAR(r.pan_rad, 60 * kDeg, 1e-9);
  EXPECT_NEAR(r.tilt_rad, -40 * kDeg, 1e-9);
  // Relative moves from the limit are clamped too.
  r = pod->MoveBy(1.0, 0.0);
  EXPECT_TRUE(r.clamped);
  EXPECT_EQ(fake.pan(), 60);
  // Limits wider than the device's range are refused before any transfer.
  o.limits.pan_max_rad = 80 * kDeg;
  EXPECT_THAT([&] { TrackerPod::Open(o); },
              testing::ThrowsMessage<std::invalid_argument>(
                  AllOf(HasSubstr("limits.pan_max_rad"), HasSubstr("device's pan range"))));
}

TEST_F(TrackerPodTest, DeviceAbsent) {
  FakeTrackerPod fake(/*plugged=*/false);
  EXPECT_THAT([] { TrackerPod::Open(TrackerPodTest::Options()); },
              testing::ThrowsMessage<std::runtime_error>(
                  HasSubstr("no TrackerPod found: no USB device with vendor id 0x0c35")));
  PanTiltOptions o = Options();
  o.trackerpod.product_id = 0x1234;
  EXPECT_THAT([&] { OpenPanTilt("trackerpod", o); },
              testing::ThrowsMessage<std::runtime_error>(HasSubstr("and product id 0x1234")));
  EXPECT_THAT(ListDevices({.dev_dir = "/nonexistent", .ieee1394 = false, .usb = true}),
              HasSubstr("USB devices of vendor 0x0c35 (Eagletron TrackerPod) -> --pantilt "
                        "trackerpod\n  none found"));
}

TEST_F(TrackerPodTest, ListedWhenPresent) {
  FakeTrackerPod fake;
  EXPECT_THAT(ListDevices({.dev_dir = "/nonexistent", .ieee1394 = false, .usb = true}),
              HasSubstr("bus 1 device 1  0c35:0001  (accessible)"));
}

TEST_F(TrackerPodTest, UnpluggedMidRun) {
  FakeTrackerPod fake;
  auto pod = TrackerPod::Open(Options());
  pod->MoveTo(0.1, 0.1);
  fake.Unplug();
  EXPECT_THAT([&] { pod->MoveTo(0.2, 0.2); },
              testing::ThrowsMessage<std::runtime_error>(
                  AllOf(HasSubstr("trackerpod (USB bus 1 device 1, 0c35:0001)"),
                        HasSubstr("the device disappeared (unplugged?)"))));
  EXPECT_THAT([&] { pod->Read(); },
              testing::ThrowsMessage<std::runtime_error>(HasSubstr("was disconnected")));
  pod->Stop();  // must not throw
  pod.reset();  // neither must the destructor
}

TEST_F(TrackerPodTest, Stall) {
  FakeTrackerPod fake;
  auto pod = TrackerPod::Open(Options());
  fake.SetFault(FakeTrackerPod::Fault::kStall, tp::Request::kMoveAbsolute);
  EXPECT_THAT([&] { pod->MoveTo(0.1, 0.1); },
              testing::ThrowsMessage<std::runtime_error>(AllOf(
                  HasSubstr("move_absolute"), HasSubstr("stalled"), HasSubstr("UNVERIFIED"))));
  // Other commands still work.
  EXPECT_NO_THROW(pod->Read());
}

TEST_F(TrackerPodTest, Timeout) {
  FakeTrackerPod fake;
  auto pod = TrackerPod::Open(Options());
  fake.SetFault(FakeTrackerPod::Fault::kTimeout, tp::Request::kGetPosition);
  EXPECT_THAT([&] { pod->Read(); },
              testing::ThrowsMessage<std::runtime_error>(
                  AllOf(HasSubstr("get_position"), HasSubstr("no answer within 200 ms"))));
  fake.SetFault(FakeTrackerPod::Fault::kNone, tp::Request::kGetPosition);
  EXPECT_NO_THROW(pod->Read());
}

TEST_F(TrackerPodTest, DestructorReleasesTheMotors) {
  FakeTrackerPod fake;
  {
    auto pod = TrackerPod::Open(Options());
    pod->MoveTo(0.2, 0.0);
    EXPECT_TRUE(fake.motors_on());
    fake.Clear();
  }
  EXPECT_THAT(fake.Requests(), ElementsAre("motors_off"));
  EXPECT_FALSE(fake.motors_on());
}

TEST_F(TrackerPodTest, StopNeverThrowsEvenWhenTheDeviceStalls) {
  FakeTrackerPod fake;
  auto pod = TrackerPod::Open(Options());
  fake.SetFault(FakeTrackerPod::Fault::kStall, tp::Request::kMotorsOff);
  pod->Stop();
  EXPECT_THAT(fake.Requests().back(), "motors_off");
}

// The crash path (heed/loop/stop.h): motors_off as one prepared usbfs control transfer on a
// descriptor opened at Open, without libusb; the signal handler itself is tested with a fake
// unit in tests/loop/stop_test.cc.
TEST_F(TrackerPodTest, TheSignalHandlersStopReleasesTheMotorsWithoutLibusb) {
  FakeTrackerPod fake;
  PanTiltOptions options = Options();
  options.timeout_ms = 5000;  // a crash waits at most 200 ms for the device
  auto pod = TrackerPod::Open(options);
  pod->MoveTo(0.2, 0.1);
  ASSERT_TRUE(fake.motors_on());
  fake.Clear();
  pod->StopFromSignalHandler();
  EXPECT_FALSE(fake.motors_on());
  EXPECT_TRUE(fake.Setups().empty()) << "an URB went through libusb";
  const std::vector<uint8_t> motors_off = tp::EncodeMotorsOff().SetupBytes();
  EXPECT_THAT(fake.Controls(), ElementsAre(motors_off));
  EXPECT_EQ(fake.control_timeout_ms(), 200);
  // A unit already gone: the transfer fails, nothing throws or waits.
  fake.Unplug();
  pod->StopFromSignalHandler();
  EXPECT_EQ(fake.Controls().size(), 2u);
}

TEST_F(TrackerPodTest, PermissionDeniedMessageExplainsTheUdevRule) {
  // (An EACCES open cannot be provoked as root under umockdev; the message is checked directly.)
  const std::string m =
      internal::TrackerPodOpenError(-3 /* LIBUSB_ERROR_ACCESS */, 1, 7, 0x0c35, 1);
  EXPECT_THAT(
      m, AllOf(HasSubstr("USB bus 1 device 7, 0c35:0001"), HasSubstr("Permission denied"),
               HasSubstr("60-heed-trackerpod.rules"), HasSubstr("udevadm control --reload-rules")));
}

TEST_F(TrackerPodTest, UnpluggedDuringOpen) {
  FakeTrackerPod fake;
  fake.UnplugAtTransfer(2);  // set_step_size goes through, the first position read does not
  EXPECT_THAT([] { TrackerPod::Open(TrackerPodTest::Options()); },
              testing::ThrowsMessage<std::runtime_error>(
                  AllOf(HasSubstr("trackerpod (USB bus 1 device 1, 0c35:0001)"),
                        HasSubstr("get_position"), HasSubstr("the device disappeared"))));
  // The read never reached the device, and nothing more is tried on a device that is gone
  // (no motors_off on the way out).
  EXPECT_THAT(fake.Requests(), ElementsAre("set_step_size"));
}

TEST_F(TrackerPodTest, AnIoErrorIsReportedAsSuch) {
  FakeTrackerPod fake;
  auto pod = TrackerPod::Open(Options());
  fake.SetFault(FakeTrackerPod::Fault::kIoError, tp::Request::kGetPosition);
  EXPECT_THAT([&] { pod->Read(); },
              testing::ThrowsMessage<std::runtime_error>(
                  AllOf(HasSubstr("get_position"),
                        HasSubstr("I/O error (a cable fault, or the device being unplugged)"))));
  // An I/O error is not taken as "gone": once the cable holds, the device works again.
  fake.SetFault(FakeTrackerPod::Fault::kNone, tp::Request::kGetPosition);
  EXPECT_NO_THROW(pod->Read());
}

TEST_F(TrackerPodTest, ImpossibleReadingsOfTheRightLengthAreRejected) {
  FakeTrackerPod fake;
  auto pod = TrackerPod::Open(Options());
  // pan 30000 steps: 5 bytes, but far outside the +-70 steps of the device.
  fake.SetPositionReply({0x30, 0x75, 0x00, 0x00, 0x00});
  EXPECT_THAT([&] { pod->Read(); },
              testing::ThrowsMessage<std::runtime_error>(
                  AllOf(HasSubstr("position reply pan 30000, tilt 0 steps is outside the "
                                  "device's range (+-70, +-50)"),
                        HasSubstr("trackerpod (USB bus 1 device 1"))));
  fake.SetPositionReply({0x00, 0x00, 0x00, 0x00, 0x80});  // a flag bit that does not exist
  EXPECT_THAT([&] { pod->Read(); }, testing::ThrowsMessage<std::runtime_error>(
                                        HasSubstr("has flags 0x80, expected only bit 0")));
  fake.SetPositionReply({});
  EXPECT_NO_THROW(pod->Read());
  // Relative moves start from a read-back: an impossible one moves nothing.
  fake.SetPositionReply({0x00, 0x00, 0xff, 0x7f, 0x00});  // tilt 32767
  fake.Clear();
  EXPECT_THROW(pod->MoveBy(0.01, 0.0), std::runtime_error);
  EXPECT_THAT(fake.Requests(), ElementsAre("get_position"));
}

// The read asks for one byte more than the 5-byte reply (wLength 6), so a reply of the wrong
// length is refused however long it is: one short, one long, or longer than wLength (which the
// device cuts to 6 bytes). The driver's buffer is the one it announced: nothing is written
// past it (ASan would say so).
TEST_F(TrackerPodTest, RepliesOfTheWrongLengthAreRejectedCleanly) {
  FakeTrackerPod fake;
  auto pod = TrackerPod::Open(Options());
  fake.Clear();
  fake.SetPositionReply({0x00, 0x00, 0x00, 0x00});  // one byte short
  EXPECT_THAT([&] { pod->Read(); }, testing::ThrowsMessage<std::runtime_error>(AllOf(
                                        HasSubstr("trackerpod (USB bus 1 device 1"),
                                        HasSubstr("position reply has 4 bytes, expected 5"))));
  const std::vector<std::vector<uint8_t>> setups = fake.Setups();
  ASSERT_EQ(setups.size(), 1u);
  EXPECT_EQ(setups[0], Bytes({0xC0, 0x03, 0x00, 0x00, 0x00, 0x00, 0x06, 0x00}));
  fake.SetPositionReply({0x00, 0x00, 0x00, 0x00, 0x00, 0x00});  // one byte too many
  EXPECT_THAT([&] { pod->Read(); },
              testing::ThrowsMessage<std::runtime_error>(HasSubstr("has 6 bytes, expected 5")));
  fake.SetPositionReply(std::vector<uint8_t>(64, 0));  // far more than wLength: cut to 6
  EXPECT_THAT([&] { pod->Read(); },
              testing::ThrowsMessage<std::runtime_error>(HasSubstr("has 6 bytes, expected 5")));
  // A reply of the right length after all of these reads as usual.
  fake.SetPositionReply({0x0a, 0x00, 0xfb, 0xff, 0x00});
  const PanTiltState state = pod->Read();
  EXPECT_NEAR(state.pan_rad, 10 * Options().trackerpod.pan_rad_per_step, 1e-12);
}

}  // namespace trackerpod_umockdev_test
}  // namespace heed::hw
