#include "heed/hardware/devices.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "heed/hardware/megadcs_camera.h"

namespace heed::hw {
namespace devices_test {

using ::testing::AllOf;
using ::testing::HasSubstr;

TEST(DeviceStrings, ParsesCameraForms) {
  CameraDevice d = ParseCameraDevice("megadcs");
  EXPECT_EQ(d.kind, CameraDevice::Kind::kMegaDcs);
  EXPECT_EQ(d.guid, 0u);
  d = ParseCameraDevice("megadcs:00b09d01006fb1c2");
  EXPECT_EQ(d.guid, 0x00b09d01006fb1c2u);
  EXPECT_EQ(MegaDcsDeviceString(d.guid), "megadcs:00b09d01006fb1c2");
  d = ParseCameraDevice("uvc:0,/dev/video2");
  EXPECT_EQ(d.kind, CameraDevice::Kind::kUvcPair);
  EXPECT_EQ(d.left, "0");
  EXPECT_EQ(d.right, "/dev/video2");
  d = ParseCameraDevice("uvc-sbs:1");
  EXPECT_EQ(d.kind, CameraDevice::Kind::kUvcSideBySide);
  EXPECT_EQ(d.left, "1");
}

TEST(DeviceStrings, UnknownOrMalformedListsTheAcceptedForms) {
  for (const char* bad : {"firewire", "megadcs:xyz", "uvc:0", "uvc:0,0", "uvc-sbs:", ""}) {
    EXPECT_THAT(
        [&] { ParseCameraDevice(bad); },
        testing::ThrowsMessage<std::invalid_argument>(AllOf(
            HasSubstr(std::string("camera device '") + bad + "'"), HasSubstr("accepted forms:"),
            HasSubstr("megadcs:GUID"), HasSubstr("uvc:LEFT,RIGHT"), HasSubstr("uvc-sbs:N"))))
        << bad;
  }
  EXPECT_THAT([] { OpenStereoCamera("sim", {}); },
              testing::ThrowsMessage<std::invalid_argument>(HasSubstr("the caller opens")));
  EXPECT_THAT([] { OpenPanTilt("pantilt9000", {}); },
              testing::ThrowsMessage<std::invalid_argument>(
                  AllOf(HasSubstr("pan/tilt device 'pantilt9000' is not known"),
                        HasSubstr("trackerpod"), HasSubstr("ptu46:PATH"))));
  EXPECT_THAT([] { ParsePanTiltDevice("ptu46:"); },
              testing::ThrowsMessage<std::invalid_argument>(HasSubstr("needs a serial port path")));
  EXPECT_EQ(ParsePanTiltDevice("ptu46:/dev/ttyUSB0").port, "/dev/ttyUSB0");
}

TEST(MegaDcs, NoCameraGivesAClearMessage) {
  // libdc1394 starts without a camera here and enumerates none.
  EXPECT_TRUE(EnumerateDc1394Cameras().empty());
  EXPECT_THAT(
      [] { OpenStereoCamera("megadcs", {}); },
      testing::ThrowsMessage<std::runtime_error>(HasSubstr("megadcs: no IEEE 1394 camera found")));
  EXPECT_THAT([] { OpenStereoCamera("megadcs:0123456789abcdef", {}); },
              testing::ThrowsMessage<std::runtime_error>(HasSubstr("no IEEE 1394 camera found")));
}

TEST(MegaDcs, PicksTheStereoModeAndRate) {
  const std::vector<VideoModeInfo> modes = {{64, 160, 120, true},
                                            {65, 320, 240, true},
                                            {67, 640, 480, true},
                                            {69, 640, 480, false},
                                            {80, 1280, 960, true}};
  EXPECT_EQ(PickStereoVideoMode(modes, 320, 240, "megadcs:1"), 65);
  EXPECT_EQ(PickStereoVideoMode(modes, 640, 480, "megadcs:1"), 67);
  EXPECT_THAT([&] { PickStereoVideoMode(modes, 800, 600, "megadcs:1"); },
              testing::ThrowsMessage<std::runtime_error>(HasSubstr(
                  "megadcs:1: no YUV422 (stereo) video mode of 800x600; the camera offers "
                  "160x120, 320x240, 640x480, 1280x960")));
  const std::vector<std::pair<int, double>> rates = {{33, 7.5}, {34, 15}, {35, 30}};
  EXPECT_EQ(PickFramerate(rates, 30, "m"), 35);
  EXPECT_EQ(PickFramerate(rates, 10, "m"), 33);
  EXPECT_EQ(PickFramerate(rates, 12, "m"), 34);
  EXPECT_THAT([] { PickFramerate({}, 30, "megadcs:1"); },
              testing::ThrowsMessage<std::runtime_error>(HasSubstr("offers no frame rate")));
}

TEST(ListDevices, SaysPlainlyWhenNothingIsFound) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("heed_hw_dev_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string text = ListDevices({.dev_dir = dir.string(), .ieee1394 = true, .usb = false});
  EXPECT_THAT(text,
              HasSubstr("IEEE 1394 cameras (libdc1394) -> --camera megadcs:GUID\n  none found"));
  EXPECT_THAT(text, HasSubstr("Serial ports -> --pantilt ptu46:PATH\n  none found"));
  EXPECT_THAT(text, HasSubstr("Video devices -> --camera uvc:L,R or uvc-sbs:N\n  none found"));
  EXPECT_THAT(text, HasSubstr("Nothing found: no camera, pan/tilt unit"));
  // Serial and video nodes are listed in name order with the string to use.
  for (const char* n : {"ttyUSB1", "ttyACM0", "ttyUSB0", "video2", "video0", "ttyS0"})
    std::ofstream(dir / n).put('x');
  const std::string some = ListDevices({.dev_dir = dir.string(), .ieee1394 = false, .usb = false});
  const std::string d = dir.string();
  EXPECT_THAT(some, HasSubstr("ptu46:PATH\n  " + d + "/ttyACM0\n  " + d + "/ttyUSB0\n  " + d +
                              "/ttyUSB1\nVideo"));
  EXPECT_THAT(some, HasSubstr("  " + d + "/video0\n  " + d + "/video2\n"));
  EXPECT_THAT(some, testing::Not(HasSubstr("ttyS0")));
  EXPECT_THAT(some, testing::Not(HasSubstr("Nothing found")));
  std::filesystem::remove_all(dir);
}

}  // namespace devices_test
}  // namespace heed::hw
