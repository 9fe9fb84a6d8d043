#include "heed/common/checked_number.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>

namespace heed {
namespace checked_number_test {

using ::testing::HasSubstr;
using ::testing::Not;

TEST(CheckedNumber, IntegersFromParsedNumbersStayInRange) {
  EXPECT_EQ(CheckedInteger<int>(640, "640", "f:1: width_px"), 640);
  EXPECT_EQ(CheckedInteger<int>(-5, "-5", "w"), -5);
  // 2^31 does not fit an int; 2^31 - 1 does.
  EXPECT_EQ(IntegerIn<int>(2147483647.0), std::optional<int>(2147483647));
  EXPECT_EQ(IntegerIn<int>(2147483648.0), std::nullopt);
  EXPECT_EQ(IntegerIn<int>(-2147483648.0), std::optional<int>(-2147483647 - 1));
  EXPECT_EQ(IntegerIn<int>(-2147483649.0), std::nullopt);
  // 2^64 rounds to the double max() would become: still refused.
  EXPECT_EQ(IntegerIn<std::uint64_t>(18446744073709551616.0), std::nullopt);
  EXPECT_EQ(IntegerIn<std::uint32_t>(-1.0), std::nullopt);
  EXPECT_EQ(IntegerIn<int>(1.5), std::nullopt);
  EXPECT_EQ(IntegerIn<int>(std::numeric_limits<double>::quiet_NaN()), std::nullopt);
  EXPECT_EQ(IntegerIn<int>(std::numeric_limits<double>::infinity()), std::nullopt);
  EXPECT_EQ(IntegerIn<int>(7.0, 1, 5), std::nullopt);
}

TEST(CheckedNumber, MessagesQuoteTheInputNeverACastOfIt) {
  EXPECT_THAT([] { CheckedInteger<int>(1e300, "1e300", "s.yaml:3:12: rig.camera.width_px"); },
              testing::ThrowsMessage<std::invalid_argument>(AllOf(
                  HasSubstr("s.yaml:3:12: rig.camera.width_px: expected an integer, got '1e300'"),
                  Not(HasSubstr("2147483648")))));
  EXPECT_THAT([] { CheckedInteger<int>(0, "0", "id", 1, std::numeric_limits<int>::max()); },
              testing::ThrowsMessage<std::invalid_argument>(
                  HasSubstr("id: expected an integer >= 1, got '0'")));
  EXPECT_THAT([] { CheckedInteger<std::uint32_t>(-5, "-5", "face_seed"); },
              testing::ThrowsMessage<std::invalid_argument>(
                  HasSubstr("face_seed: expected an integer in [0, 4294967295], got '-5'")));
  EXPECT_THAT([] { CheckedFinite(std::numeric_limits<double>::infinity(), "1e400", "t_s"); },
              testing::ThrowsMessage<std::invalid_argument>(
                  HasSubstr("t_s: expected a finite number, got '1e400'")));
}

TEST(CheckedNumber, TextIsOneWholeNumber) {
  EXPECT_EQ(ParseIntegerIn<int>("42"), std::optional<int>(42));
  EXPECT_EQ(ParseIntegerIn<int>("+42"), std::optional<int>(42));
  EXPECT_EQ(ParseIntegerIn<int>("-7"), std::optional<int>(-7));
  for (const char* bad : {"", "+", " 1", "1 ", "1.0", "1e3", "0x10", "99999999999", "--1"})
    EXPECT_EQ(ParseIntegerIn<int>(bad), std::nullopt) << bad;
  EXPECT_EQ(ParseIntegerIn<int>("12", 0, 10), std::nullopt);
  EXPECT_EQ(ParseFiniteIn("-2.5e-3"), std::optional<double>(-2.5e-3));
  EXPECT_EQ(ParseFiniteIn("185.1428"), std::optional<double>(185.1428));
  for (const char* bad : {"", "inf", "nan", "1e400", "1,5", "1.5.", "0x1p3", " 2"})
    EXPECT_EQ(ParseFiniteIn(bad), std::nullopt) << bad;
  EXPECT_THAT([] { ParseInteger<int>("7x", "cam.ini:9: key 'ndisp' in [stereo]"); },
              testing::ThrowsMessage<std::invalid_argument>(
                  HasSubstr("cam.ini:9: key 'ndisp' in [stereo]: expected an integer, got '7x'")));
  const std::string long_text(200, '9');
  EXPECT_THAT([&] { ParseFinite(long_text + "x", "w"); },
              testing::ThrowsMessage<std::invalid_argument>(HasSubstr("9999...'")));
}

}  // namespace checked_number_test
}  // namespace heed
