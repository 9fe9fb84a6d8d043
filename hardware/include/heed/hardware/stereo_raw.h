#pragma once
// Pure functions on the MEGA-DCS raw stream: splitting the pixel-interlaced pair and decoding the
// Bayer colour mosaic. No libdc1394 types appear here; tests feed synthetic raw frames.

#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

namespace heed::hw {

/// Which imager's byte comes first in each 2-byte YUV422 "pixel" of the interlaced pair.
/// Videre's manuals say left first; the Willow Garage dcam driver puts byte 0 in the right image.
enum class StereoByteOrder { kLeftFirst, kRightFirst };

/// The 2x2 Bayer tile, named by its top-left 2x2 block read row by row (RGGB = R G / G B).
enum class BayerTile { kRGGB, kGBRG, kGRBG, kBGGR };

/// Demosaicing methods (libdc1394's, without DOWNSAMPLE which halves the size).
enum class BayerMethod { kNearest, kSimple, kBilinear, kHqLinear, kEdgeSense, kVng, kAhd };

/// Whether the head delivers colour (Bayer) or monochrome images; kAuto asks the camera.
enum class ColorMode { kAuto, kColor, kMono };

/// Parsers for the names used in options and device strings ("left-first", "GBRG", "bilinear",
/// "auto"); throw std::invalid_argument listing the accepted names.
StereoByteOrder ParseStereoByteOrder(const std::string& name);
BayerTile ParseBayerTile(const std::string& name);
BayerMethod ParseBayerMethod(const std::string& name);
ColorMode ParseColorMode(const std::string& name);
std::string ToString(StereoByteOrder order);
std::string ToString(BayerTile tile);
std::string ToString(BayerMethod method);

/// Splits a pixel-interlaced stereo frame (width x height 2-byte pixels, `stride_bytes` per row,
/// at least 2 * width) into two CV_8UC1 images of width x height. Throws std::invalid_argument on
/// a null buffer or a stride/size that does not fit.
void DeinterlaceStereo(const uint8_t* raw, int width_px, int height_px, int stride_bytes,
                       StereoByteOrder order, cv::Mat* left_raw, cv::Mat* right_raw);

/// Decodes an 8-bit Bayer mosaic (CV_8UC1, even width and height) to CV_8UC3 BGR.
cv::Mat DecodeBayerToBgr(const cv::Mat& mosaic, BayerTile tile, BayerMethod method);

/// The colour channel (0 = B, 1 = G, 2 = R, as in BGR) sampled at pixel (u, v) by `tile`.
int BayerChannelAt(BayerTile tile, int u_px, int v_px);

}  // namespace heed::hw
