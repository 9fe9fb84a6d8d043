// The placeholder TrackerPod encoding (UNVERIFIED against a device): these tests pin the bytes so
// that a correction after a capture is a deliberate, visible change.
#include "heed/hardware/trackerpod_protocol.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace heed::hw::trackerpod {
namespace trackerpod_protocol_test {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

TEST(TrackerPodProtocol, EncodesCommandsAsVendorControlTransfers) {
  EXPECT_THAT(EncodeMoveAbsolute(300, -2).SetupBytes(),
              ElementsAre(0x40, 0x01, 0x2c, 0x01, 0xfe, 0xff, 0x00, 0x00));
  EXPECT_THAT(EncodeMoveRelative(-1, 1).SetupBytes(),
              ElementsAre(0x40, 0x02, 0xff, 0xff, 0x01, 0x00, 0x00, 0x00));
  EXPECT_THAT(EncodeGetPosition().SetupBytes(),
              ElementsAre(0xC0, 0x03, 0x00, 0x00, 0x00, 0x00, 0x06, 0x00));
  // wLength one more than the 5-byte reply: an over-long reply arrives as 6 bytes, not cut to 5.
  EXPECT_EQ(EncodeGetPosition().length, kPositionReplyBytes + 1);
  EXPECT_TRUE(EncodeGetPosition().IsIn());
  EXPECT_FALSE(EncodeSetLed(true).IsIn());
  EXPECT_THAT(EncodeSetStepSize(3).SetupBytes(), ElementsAre(0x40, 0x04, 3, 0, 0, 0, 0, 0));
  EXPECT_THAT(EncodeSetLed(false).SetupBytes(), ElementsAre(0x40, 0x05, 0, 0, 0, 0, 0, 0));
  EXPECT_THAT(EncodeMotorsOff().SetupBytes(), ElementsAre(0x40, 0x06, 0, 0, 0, 0, 0, 0));
  EXPECT_EQ(EncodeMoveAbsolute(5, -7).Describe(), "move_absolute(wValue=5, wIndex=-7)");
}

TEST(TrackerPodProtocol, RejectsArgumentsThatDoNotFit) {
  EXPECT_THAT([] { EncodeMoveAbsolute(40000, 0); },
              testing::ThrowsMessage<std::out_of_range>(HasSubstr("pan steps = 40000")));
  EXPECT_THAT([] { EncodeMoveRelative(0, -40000); },
              testing::ThrowsMessage<std::out_of_range>(HasSubstr("tilt delta = -40000")));
  EXPECT_THAT([] { EncodeSetStepSize(0); },
              testing::ThrowsMessage<std::out_of_range>(HasSubstr("step size 0 is outside 1..5")));
}

TEST(TrackerPodProtocol, DecodesPositionReplies) {
  const uint8_t reply[5] = {0x2c, 0x01, 0xfe, 0xff, 0x01};
  const Position p = DecodePosition(reply, 5);
  EXPECT_EQ(p.pan_steps, 300);
  EXPECT_EQ(p.tilt_steps, -2);
  EXPECT_TRUE(p.moving);
  EXPECT_THAT([&] { DecodePosition(reply, 3); },
              testing::ThrowsMessage<std::runtime_error>(HasSubstr("has 3 bytes, expected 5")));
  const uint8_t flagged[5] = {0, 0, 0, 0, 0x03};
  EXPECT_THAT([&] { DecodePosition(flagged, 5); },
              testing::ThrowsMessage<std::runtime_error>(HasSubstr("has flags 0x3")));
  EXPECT_THAT([&] { DecodePosition(reply, 6); },
              testing::ThrowsMessage<std::runtime_error>(HasSubstr("has 6 bytes, expected 5")));
  EXPECT_EQ(RequestName(0x06), "motors_off");
  EXPECT_EQ(RequestName(0x42), "unknown(0x42)");
}

}  // namespace trackerpod_protocol_test
}  // namespace heed::hw::trackerpod
