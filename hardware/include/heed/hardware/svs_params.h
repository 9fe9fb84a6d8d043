#pragma once
// The SVS (SRI Small Vision System) stereo parameter text: what a MEGA-DCS stores in the camera
// (register offset 0xF0800, 4 KB) and what SVS writes to .ini files. Format:
//
//   # SVS Engine v 4.0 Stereo Camera Parameter File      (header, version 2.1 or later)
//   [image]          free "key value" lines (width, height, color, gain, exposure, ...)
//   [stereo]         ndisp, dpp, offx, corrxsize, corrysize, thresh, unique, lr, ...
//   [external]       Tx Ty Tz (mm) and Rx Ry Rz (rad) of the right camera from the left
//   [left camera]    pwidth pheight dpx dpy sx Cx Cy f fy alpha kappa1 kappa2 kappa3 tau1 tau2,
//   [right camera]   then "proj" followed by 3 lines of 4 numbers and "rect" by 3 lines of 3
//   [global]         GTx GTy GTz GRx GRy GRz
//
// f, fy, Cx, Cy are in pixels at pwidth x pheight; kappa1..3 and tau1..2 are the radial and
// tangential coefficients in OpenCV's order (k1 k2 p1 p2 k3) = (kappa1 kappa2 tau1 tau2 kappa3);
// rect is the rectifying rotation and proj the rectified projection (OpenCV's R1/R2, P1/P2).
// pwidth, pheight, Cx, Cy, f, proj and rect are required in both camera sections; fy defaults to f
// when absent (older files); every other key is optional.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace heed::hw {

struct SvsCamera {
  int pwidth_px = 0;  ///< image size the values refer to
  int pheight_px = 0;
  double dpx_mm = 0.0;  ///< effective pixel size
  double dpy_mm = 0.0;
  double sx = 1.0;  ///< aspect ratio (analog cameras)
  double cx_px = 0.0;
  double cy_px = 0.0;
  double f_px = 0.0;
  double fy_px = 0.0;
  double alpha = 0.0;  ///< skew
  double kappa1 = 0.0, kappa2 = 0.0, kappa3 = 0.0;
  double tau1 = 0.0, tau2 = 0.0;
  cv::Matx34d proj = cv::Matx34d::zeros();
  cv::Matx33d rect = cv::Matx33d::eye();
};

struct SvsStereo {
  int ndisp = 0;      ///< number of disparities searched
  int dpp = 16;       ///< disparities per pixel (16 = 1/16 px units)
  int offx = 0;       ///< x offset for the horopter
  int corrxsize = 0;  ///< correlation window width
  int corrysize = 0;
  int thresh = 0;  ///< confidence threshold
  int unique = 0;  ///< uniqueness threshold
  int lr = 0;      ///< left/right check on (1) or off (0)
};

struct SvsExternal {
  double tx_mm = 0.0, ty_mm = 0.0, tz_mm = 0.0;
  double rx_rad = 0.0, ry_rad = 0.0, rz_rad = 0.0;
};

/// A parsed parameter text. Keys the parser does not interpret are kept, as text, in `other`
/// ("section/key" -> value) so nothing is lost silently.
struct SvsParams {
  std::string version;  ///< from the header, e.g. "4.0"
  SvsStereo stereo;
  SvsExternal external;
  SvsCamera left;
  SvsCamera right;
  std::map<std::string, std::string> other;
};

/// Parses SVS parameter text. `source` names the text in error messages (a path, or
/// "camera megadcs:GUID"). Throws std::invalid_argument "SOURCE:LINE: key 'K' in [SECTION]: ..."
/// for a malformed line or value, and "SOURCE: [SECTION] is missing key 'K'" for a missing one.
SvsParams ParseSvsParams(const std::string& text, const std::string& source);

/// Reads and parses an SVS .ini file; throws naming the path when it cannot be read.
SvsParams LoadSvsParamsFile(const std::string& path);

/// Turns the camera's parameter quadlets (read 4 bytes at a time from 0xF0800, most significant
/// byte first) into text; stops at the first quadlet that is 0 or 0xFFFFFFFF, or at a NUL byte.
std::string SvsTextFromQuadlets(const std::vector<uint32_t>& quadlets);

/// SVS parameter text of `params` in the layout above (header "# SVS Engine v VERSION ...",
/// version "4.4" when empty; every number with 17 significant digits, so ParseSvsParams reads
/// back the same values). Keys kept in `other` are written into their sections.
std::string SvsParamsText(const SvsParams& params);

/// Writes SvsParamsText(params) to `path`; throws std::invalid_argument naming the path when it
/// cannot be written.
void SaveSvsParamsFile(const SvsParams& params, const std::string& path);

}  // namespace heed::hw
