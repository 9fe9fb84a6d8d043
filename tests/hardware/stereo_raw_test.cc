#include "heed/hardware/stereo_raw.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <vector>

namespace heed::hw {
namespace stereo_raw_test {

using ::testing::HasSubstr;

// A raw interlaced frame whose left byte at (u, v) is L(u, v) and right byte R(u, v).
uint8_t L(int u, int v) { return static_cast<uint8_t>((u * 7 + v * 13) & 0xFF); }
uint8_t R(int u, int v) { return static_cast<uint8_t>((u * 3 + v * 29 + 101) & 0xFF); }

std::vector<uint8_t> Interlaced(int w, int h, int stride, bool left_first) {
  std::vector<uint8_t> raw(static_cast<size_t>(stride) * h, 0xEE);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      raw[v * stride + 2 * u + (left_first ? 0 : 1)] = L(u, v);
      raw[v * stride + 2 * u + (left_first ? 1 : 0)] = R(u, v);
    }
  return raw;
}

TEST(DeinterlaceStereo, SplitsLeftFirstPair) {
  const int w = 8, h = 6;
  const std::vector<uint8_t> raw = Interlaced(w, h, 2 * w, true);
  cv::Mat l, r;
  DeinterlaceStereo(raw.data(), w, h, 2 * w, StereoByteOrder::kLeftFirst, &l, &r);
  ASSERT_EQ(l.size(), cv::Size(w, h));
  ASSERT_EQ(r.type(), CV_8UC1);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      EXPECT_EQ(l.at<uint8_t>(v, u), L(u, v));
      EXPECT_EQ(r.at<uint8_t>(v, u), R(u, v));
    }
}

TEST(DeinterlaceStereo, RightFirstOrderAndRowPadding) {
  const int w = 6, h = 4, stride = 2 * w + 4;  // padded rows
  const std::vector<uint8_t> raw = Interlaced(w, h, stride, false);
  cv::Mat l, r;
  DeinterlaceStereo(raw.data(), w, h, stride, StereoByteOrder::kRightFirst, &l, &r);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      ASSERT_EQ(l.at<uint8_t>(v, u), L(u, v)) << u << "," << v;
      ASSERT_EQ(r.at<uint8_t>(v, u), R(u, v)) << u << "," << v;
    }
  // The wrong order swaps the images.
  DeinterlaceStereo(raw.data(), w, h, stride, StereoByteOrder::kLeftFirst, &l, &r);
  EXPECT_EQ(l.at<uint8_t>(1, 2), R(2, 1));
}

TEST(DeinterlaceStereo, RejectsBadInput) {
  cv::Mat l, r;
  std::vector<uint8_t> raw(100);
  EXPECT_THAT([&] { DeinterlaceStereo(nullptr, 4, 4, 8, StereoByteOrder::kLeftFirst, &l, &r); },
              testing::ThrowsMessage<std::invalid_argument>(HasSubstr("null")));
  EXPECT_THAT([&] { DeinterlaceStereo(raw.data(), 8, 4, 10, StereoByteOrder::kLeftFirst, &l, &r); },
              testing::ThrowsMessage<std::invalid_argument>(HasSubstr("stride 10")));
}

// A mosaic of an image that is (b, g, r) on the left half and (b2, g2, r2) on the right half,
// sampled with `tile`.
cv::Mat Mosaic(int w, int h, BayerTile tile, cv::Vec3b left, cv::Vec3b right) {
  cv::Mat m(h, w, CV_8UC1);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u)
      m.at<uint8_t>(v, u) = (u < w / 2 ? left : right)[BayerChannelAt(tile, u, v)];
  return m;
}

TEST(BayerChannelAt, NamesTheTopLeftBlockInReadingOrder) {
  EXPECT_EQ(BayerChannelAt(BayerTile::kRGGB, 0, 0), 2);  // R
  EXPECT_EQ(BayerChannelAt(BayerTile::kRGGB, 1, 1), 0);  // B
  EXPECT_EQ(BayerChannelAt(BayerTile::kGBRG, 1, 0), 0);  // B
  EXPECT_EQ(BayerChannelAt(BayerTile::kGBRG, 0, 1), 2);  // R
  EXPECT_EQ(BayerChannelAt(BayerTile::kGRBG, 1, 0), 2);
  EXPECT_EQ(BayerChannelAt(BayerTile::kBGGR, 2, 2), 0);
  EXPECT_EQ(BayerChannelAt(BayerTile::kBGGR, 3, 2), 1);
}

struct DecodeCase {
  BayerTile tile;
  BayerMethod method;
};

class BayerDecode : public testing::TestWithParam<DecodeCase> {};

TEST_P(BayerDecode, UniformRegionsDecodeToTheirColour) {
  const auto [tile, method] = GetParam();
  const cv::Vec3b left(30, 140, 220), right(200, 90, 40);  // BGR
  const int w = 32, h = 16;
  const cv::Mat bgr = DecodeBayerToBgr(Mosaic(w, h, tile, left, right), tile, method);
  ASSERT_EQ(bgr.type(), CV_8UC3);
  ASSERT_EQ(bgr.size(), cv::Size(w, h));
  // Away from the image border and the colour edge, every method gives the colour back.
  for (int v = 4; v < h - 4; ++v) {
    for (int u = 4; u < w / 2 - 4; ++u)
      for (int c = 0; c < 3; ++c)
        ASSERT_NEAR(bgr.at<cv::Vec3b>(v, u)[c], left[c], 2)
            << "u=" << u << " v=" << v << " c=" << c;
    for (int u = w / 2 + 4; u < w - 4; ++u)
      for (int c = 0; c < 3; ++c)
        ASSERT_NEAR(bgr.at<cv::Vec3b>(v, u)[c], right[c], 2)
            << "u=" << u << " v=" << v << " c=" << c;
  }
}

INSTANTIATE_TEST_SUITE_P(AllTilesAndMethods, BayerDecode,
                         testing::Values(DecodeCase{BayerTile::kRGGB, BayerMethod::kBilinear},
                                         DecodeCase{BayerTile::kGBRG, BayerMethod::kBilinear},
                                         DecodeCase{BayerTile::kGRBG, BayerMethod::kBilinear},
                                         DecodeCase{BayerTile::kBGGR, BayerMethod::kBilinear},
                                         DecodeCase{BayerTile::kGBRG, BayerMethod::kNearest},
                                         DecodeCase{BayerTile::kGBRG, BayerMethod::kSimple},
                                         DecodeCase{BayerTile::kGBRG, BayerMethod::kHqLinear},
                                         DecodeCase{BayerTile::kGBRG, BayerMethod::kEdgeSense},
                                         DecodeCase{BayerTile::kGBRG, BayerMethod::kVng},
                                         DecodeCase{BayerTile::kGBRG, BayerMethod::kAhd}));

TEST(BayerDecode, WrongTileSwapsRedAndBlue) {
  const cv::Vec3b colour(30, 140, 220);
  const cv::Mat mosaic = Mosaic(16, 16, BayerTile::kRGGB, colour, colour);
  const cv::Mat bgr = DecodeBayerToBgr(mosaic, BayerTile::kBGGR, BayerMethod::kBilinear);
  const cv::Vec3b p = bgr.at<cv::Vec3b>(8, 8);
  EXPECT_NEAR(p[0], 220, 2);
  EXPECT_NEAR(p[1], 140, 2);
  EXPECT_NEAR(p[2], 30, 2);
}

TEST(BayerDecode, RejectsOddSizesAndWrongTypes) {
  EXPECT_THAT(
      [] { DecodeBayerToBgr(cv::Mat(5, 8, CV_8UC1), BayerTile::kRGGB, BayerMethod::kBilinear); },
      testing::ThrowsMessage<std::invalid_argument>(HasSubstr("must be even")));
  EXPECT_THAT(
      [] { DecodeBayerToBgr(cv::Mat(8, 8, CV_8UC3), BayerTile::kRGGB, BayerMethod::kBilinear); },
      testing::ThrowsMessage<std::invalid_argument>(HasSubstr("CV_8UC1")));
}

TEST(StereoRawNames, ParseAndListAcceptedNames) {
  EXPECT_EQ(ParseStereoByteOrder("right-first"), StereoByteOrder::kRightFirst);
  EXPECT_EQ(ParseBayerTile("GRBG"), BayerTile::kGRBG);
  EXPECT_EQ(ParseBayerMethod("vng"), BayerMethod::kVng);
  EXPECT_EQ(ParseColorMode("mono"), ColorMode::kMono);
  EXPECT_EQ(ToString(BayerTile::kGBRG), "GBRG");
  EXPECT_THAT([] { ParseBayerTile("RGBG"); },
              testing::ThrowsMessage<std::invalid_argument>(
                  HasSubstr("Bayer tile 'RGBG' is not known; expected one of RGGB, GBRG")));
  EXPECT_THAT([] { ParseStereoByteOrder("left"); },
              testing::ThrowsMessage<std::invalid_argument>(HasSubstr("left-first, right-first")));
}

}  // namespace stereo_raw_test
}  // namespace heed::hw
