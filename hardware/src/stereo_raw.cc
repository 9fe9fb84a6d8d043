#include "heed/hardware/stereo_raw.h"

#include <array>
#include <stdexcept>
#include <vector>

#include <dc1394/conversions.h>
#include <opencv2/imgproc.hpp>

namespace heed::hw {

namespace {

template <typename Enum, size_t N>
Enum ParseName(const std::string& name, const std::array<std::pair<const char*, Enum>, N>& table,
               const char* what) {
  std::string accepted;
  for (const auto& [key, value] : table) {
    if (name == key) return value;
    accepted += accepted.empty() ? "" : ", ";
    accepted += key;
  }
  throw std::invalid_argument(std::string(what) + " '" + name + "' is not known; expected one of " +
                              accepted);
}

template <typename Enum, size_t N>
std::string NameOf(Enum value, const std::array<std::pair<const char*, Enum>, N>& table) {
  for (const auto& [key, v] : table)
    if (v == value) return key;
  return "?";
}

constexpr std::array<std::pair<const char*, StereoByteOrder>, 2> kOrders{{
    {"left-first", StereoByteOrder::kLeftFirst},
    {"right-first", StereoByteOrder::kRightFirst},
}};
constexpr std::array<std::pair<const char*, BayerTile>, 4> kTiles{{
    {"RGGB", BayerTile::kRGGB},
    {"GBRG", BayerTile::kGBRG},
    {"GRBG", BayerTile::kGRBG},
    {"BGGR", BayerTile::kBGGR},
}};
constexpr std::array<std::pair<const char*, BayerMethod>, 7> kMethods{{
    {"nearest", BayerMethod::kNearest},
    {"simple", BayerMethod::kSimple},
    {"bilinear", BayerMethod::kBilinear},
    {"hqlinear", BayerMethod::kHqLinear},
    {"edgesense", BayerMethod::kEdgeSense},
    {"vng", BayerMethod::kVng},
    {"ahd", BayerMethod::kAhd},
}};
constexpr std::array<std::pair<const char*, ColorMode>, 3> kColorModes{{
    {"auto", ColorMode::kAuto},
    {"color", ColorMode::kColor},
    {"mono", ColorMode::kMono},
}};

dc1394color_filter_t ToDc1394(BayerTile tile) {
  switch (tile) {
    case BayerTile::kRGGB:
      return DC1394_COLOR_FILTER_RGGB;
    case BayerTile::kGBRG:
      return DC1394_COLOR_FILTER_GBRG;
    case BayerTile::kGRBG:
      return DC1394_COLOR_FILTER_GRBG;
    case BayerTile::kBGGR:
      return DC1394_COLOR_FILTER_BGGR;
  }
  return DC1394_COLOR_FILTER_RGGB;
}

dc1394bayer_method_t ToDc1394(BayerMethod method) {
  switch (method) {
    case BayerMethod::kNearest:
      return DC1394_BAYER_METHOD_NEAREST;
    case BayerMethod::kSimple:
      return DC1394_BAYER_METHOD_SIMPLE;
    case BayerMethod::kBilinear:
      return DC1394_BAYER_METHOD_BILINEAR;
    case BayerMethod::kHqLinear:
      return DC1394_BAYER_METHOD_HQLINEAR;
    case BayerMethod::kEdgeSense:
      return DC1394_BAYER_METHOD_EDGESENSE;
    case BayerMethod::kVng:
      return DC1394_BAYER_METHOD_VNG;
    case BayerMethod::kAhd:
      return DC1394_BAYER_METHOD_AHD;
  }
  return DC1394_BAYER_METHOD_BILINEAR;
}

}  // namespace

StereoByteOrder ParseStereoByteOrder(const std::string& name) {
  return ParseName(name, kOrders, "stereo byte order");
}
BayerTile ParseBayerTile(const std::string& name) { return ParseName(name, kTiles, "Bayer tile"); }
BayerMethod ParseBayerMethod(const std::string& name) {
  return ParseName(name, kMethods, "Bayer method");
}
ColorMode ParseColorMode(const std::string& name) {
  return ParseName(name, kColorModes, "colour mode");
}
std::string ToString(StereoByteOrder order) { return NameOf(order, kOrders); }
std::string ToString(BayerTile tile) { return NameOf(tile, kTiles); }
std::string ToString(BayerMethod method) { return NameOf(method, kMethods); }

void DeinterlaceStereo(const uint8_t* raw, int width_px, int height_px, int stride_bytes,
                       StereoByteOrder order, cv::Mat* left_raw, cv::Mat* right_raw) {
  if (raw == nullptr) throw std::invalid_argument("DeinterlaceStereo: raw buffer is null");
  if (width_px <= 0 || height_px <= 0)
    throw std::invalid_argument("DeinterlaceStereo: size " + std::to_string(width_px) + "x" +
                                std::to_string(height_px) + " is not positive");
  if (stride_bytes < 2 * width_px)
    throw std::invalid_argument("DeinterlaceStereo: stride " + std::to_string(stride_bytes) +
                                " bytes is less than 2 * width = " + std::to_string(2 * width_px));
  left_raw->create(height_px, width_px, CV_8UC1);
  right_raw->create(height_px, width_px, CV_8UC1);
  // Byte 0 of each 2-byte pixel belongs to the first imager, byte 1 to the second.
  const int first = order == StereoByteOrder::kLeftFirst ? 0 : 1;
  for (int v = 0; v < height_px; ++v) {
    const uint8_t* row = raw + static_cast<size_t>(v) * stride_bytes;
    uint8_t* l = left_raw->ptr<uint8_t>(v);
    uint8_t* r = right_raw->ptr<uint8_t>(v);
    for (int u = 0; u < width_px; ++u) {
      l[u] = row[2 * u + first];
      r[u] = row[2 * u + 1 - first];
    }
  }
}

int BayerChannelAt(BayerTile tile, int u_px, int v_px) {
  // Channels of the top-left 2x2 block in reading order, BGR indices (0 B, 1 G, 2 R).
  static constexpr int kBlocks[4][4] = {
      {2, 1, 1, 0},  // RGGB
      {1, 0, 2, 1},  // GBRG
      {1, 2, 0, 1},  // GRBG
      {0, 1, 1, 2},  // BGGR
  };
  return kBlocks[static_cast<int>(tile)][(v_px & 1) * 2 + (u_px & 1)];
}

cv::Mat DecodeBayerToBgr(const cv::Mat& mosaic, BayerTile tile, BayerMethod method) {
  if (mosaic.type() != CV_8UC1)
    throw std::invalid_argument("DecodeBayerToBgr: mosaic must be CV_8UC1");
  if (mosaic.cols < 4 || mosaic.rows < 4 || mosaic.cols % 2 || mosaic.rows % 2)
    throw std::invalid_argument("DecodeBayerToBgr: mosaic size " + std::to_string(mosaic.cols) +
                                "x" + std::to_string(mosaic.rows) +
                                " must be even and at least 4x4");
  cv::Mat continuous = mosaic.isContinuous() ? mosaic : mosaic.clone();
  cv::Mat rgb(mosaic.rows, mosaic.cols, CV_8UC3);
  const dc1394error_t err = dc1394_bayer_decoding_8bit(
      continuous.ptr<uint8_t>(), rgb.ptr<uint8_t>(), static_cast<uint32_t>(mosaic.cols),
      static_cast<uint32_t>(mosaic.rows), ToDc1394(tile), ToDc1394(method));
  if (err != DC1394_SUCCESS)
    throw std::runtime_error("dc1394_bayer_decoding_8bit failed (" + ToString(method) + ", " +
                             ToString(tile) + "): error " + std::to_string(err));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

}  // namespace heed::hw
