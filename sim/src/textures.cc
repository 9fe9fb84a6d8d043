#include "heed/sim/textures.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace heed::sim {

namespace {

void CheckSize(const char* fn, int size_px) {
  if (size_px < 16 || size_px > 4096) {
    std::ostringstream os;
    os << fn << ": size_px = " << size_px << ": expected 16..4096";
    throw std::invalid_argument(os.str());
  }
}

// Smooth value noise in [0, 1]: `cells` x `cells` uniform values, bicubically enlarged.
cv::Mat SmoothNoise(cv::RNG* rng, int size_px, int cells) {
  cv::Mat coarse(cells, cells, CV_32F), fine;
  rng->fill(coarse, cv::RNG::UNIFORM, 0.0f, 1.0f);
  cv::resize(coarse, fine, cv::Size(size_px, size_px), 0, 0, cv::INTER_CUBIC);
  return cv::min(cv::max(fine, 0.0f), 1.0f);
}

cv::Mat WhiteNoise(cv::RNG* rng, int size_px) {
  cv::Mat m(size_px, size_px, CV_32F);
  rng->fill(m, cv::RNG::UNIFORM, 0.0f, 1.0f);
  return m;
}

std::uint8_t ToByte(double v) {
  return static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L));
}

// Makes an RGB texture by mixing two colours with a weight field in [0, 1] and scaling by a
// brightness field (both CV_32F).
Texture Mix(const cv::Vec3d& a, const cv::Vec3d& b, const cv::Mat& w, const cv::Mat& bright) {
  cv::Mat rgb(w.rows, w.cols, CV_8UC3);
  for (int y = 0; y < w.rows; ++y)
    for (int x = 0; x < w.cols; ++x) {
      const double t = w.at<float>(y, x), k = bright.at<float>(y, x);
      cv::Vec3b& px = rgb.at<cv::Vec3b>(y, x);
      for (int c = 0; c < 3; ++c) px[c] = ToByte(((1 - t) * a[c] + t * b[c]) * k);
    }
  return std::make_shared<const cv::Mat>(rgb);
}

// HSV (H degrees, S and V 0..255) to RGB, the usual definition.
cv::Vec3b HsvToRgb(double h_deg, double s, double v) {
  const double c = v * s / 255.0, hp = std::fmod(h_deg, 360.0) / 60.0;
  const double x = c * (1 - std::fabs(std::fmod(hp, 2.0) - 1)), m = v - c;
  double r = 0, g = 0, b = 0;
  if (hp < 1)
    r = c, g = x;
  else if (hp < 2)
    r = x, g = c;
  else if (hp < 3)
    g = c, b = x;
  else if (hp < 4)
    g = x, b = c;
  else if (hp < 5)
    r = x, b = c;
  else
    r = c, b = x;
  return {ToByte(r + m), ToByte(g + m), ToByte(b + m)};
}

}  // namespace

Texture MakeWoodTexture(std::uint64_t seed, int size_px) {
  CheckSize("MakeWoodTexture", size_px);
  cv::RNG rng(seed ^ 0x776f6f64ULL);
  const cv::Mat warp = SmoothNoise(&rng, size_px, 6), grain = WhiteNoise(&rng, size_px);
  const cv::Mat plank = SmoothNoise(&rng, size_px, 3);
  cv::Mat w(size_px, size_px, CV_32F), bright(size_px, size_px, CV_32F);
  const double rings = 9.0 + 4.0 * rng.uniform(0.0, 1.0);
  for (int y = 0; y < size_px; ++y)
    for (int x = 0; x < size_px; ++x) {
      // Rings along u, bent by the warp field; fine grain along v.
      const double u = static_cast<double>(x) / size_px + 0.15 * warp.at<float>(y, x);
      const double ring = 0.5 + 0.5 * std::sin(2 * M_PI * rings * u);
      w.at<float>(y, x) = static_cast<float>(std::pow(ring, 3.0));
      bright.at<float>(y, x) =
          static_cast<float>(0.85 + 0.1 * plank.at<float>(y, x) + 0.08 * grain.at<float>(y, x));
    }
  return Mix({176, 122, 70}, {110, 66, 34}, w, bright);
}

Texture MakeCarpetTexture(std::uint64_t seed, int size_px) {
  CheckSize("MakeCarpetTexture", size_px);
  cv::RNG rng(seed ^ 0x636172706574ULL);
  const cv::Mat blotch = SmoothNoise(&rng, size_px, 12), fibre = WhiteNoise(&rng, size_px);
  cv::Mat bright = 0.7f + 0.15f * blotch + 0.3f * fibre;
  return Mix({70, 84, 120}, {96, 70, 90}, blotch, bright);
}

Texture MakeTilesTexture(std::uint64_t seed, int size_px) {
  CheckSize("MakeTilesTexture", size_px);
  cv::RNG rng(seed ^ 0x74696c6573ULL);
  const int tiles = 4, grout = std::max(2, size_px / 64);
  const cv::Mat speckle = WhiteNoise(&rng, size_px);
  std::vector<float> shade(tiles * tiles);
  for (float& s : shade) s = static_cast<float>(rng.uniform(0.85, 1.0));
  cv::Mat w(size_px, size_px, CV_32F), bright(size_px, size_px, CV_32F);
  const int cell = size_px / tiles;
  for (int y = 0; y < size_px; ++y)
    for (int x = 0; x < size_px; ++x) {
      const bool is_grout = (x % cell) < grout || (y % cell) < grout;
      const int t = std::min(y / cell, tiles - 1) * tiles + std::min(x / cell, tiles - 1);
      w.at<float>(y, x) = is_grout ? 1.0f : 0.0f;
      bright.at<float>(y, x) =
          is_grout ? 1.0f : shade[t] * (0.94f + 0.06f * speckle.at<float>(y, x));
    }
  return Mix({225, 222, 210}, {90, 90, 88}, w, bright);
}

Texture MakePlasterTexture(std::uint64_t seed, int size_px) {
  CheckSize("MakePlasterTexture", size_px);
  cv::RNG rng(seed ^ 0x706c6173ULL);
  const cv::Mat low = SmoothNoise(&rng, size_px, 8), grit = WhiteNoise(&rng, size_px);
  cv::Mat bright = 0.8f + 0.1f * low + 0.12f * grit;
  return Mix({228, 224, 210}, {200, 205, 212}, low, bright);
}

Texture MakeSkinFloorTexture(std::uint64_t seed, int size_px) {
  CheckSize("MakeSkinFloorTexture", size_px);
  cv::RNG rng(seed ^ 0x736b696eULL);
  const cv::Mat nh = SmoothNoise(&rng, size_px, 10), ns = SmoothNoise(&rng, size_px, 10);
  const cv::Mat nv = SmoothNoise(&rng, size_px, 16), fine = WhiteNoise(&rng, size_px);
  cv::Mat rgb(size_px, size_px, CV_8UC3);
  for (int y = 0; y < size_px; ++y)
    for (int x = 0; x < size_px; ++x) {
      // seed 2.1.2's skin band with margin: H 16..36 deg, S 100..170, V 150..225.
      const double h = 16.0 + 20.0 * nh.at<float>(y, x);
      const double s = 100.0 + 70.0 * ns.at<float>(y, x);
      const double v = 150.0 + 55.0 * nv.at<float>(y, x) + 20.0 * fine.at<float>(y, x);
      rgb.at<cv::Vec3b>(y, x) = HsvToRgb(h, s, v);
    }
  return std::make_shared<const cv::Mat>(rgb);
}

Texture MakeCartoonFaceTexture(int size_px) {
  CheckSize("MakeCartoonFaceTexture", size_px);
  // White paper, a yellow disc with a black outline, two black dots, an arc for the mouth.
  cv::Mat rgb(size_px, size_px, CV_8UC3, cv::Scalar(245, 245, 240));
  const double s = size_px / 512.0;
  const cv::Point c(size_px / 2, size_px / 2);
  auto px = [s](double v) { return static_cast<int>(std::lround(v * s)); };
  // Small eyes and thin lines: with these proportions neither the alt nor the default frontal
  // cascade fires at any size from 30 to 230 px (a bolder drawing was found at some sizes).
  cv::circle(rgb, c, px(200), cv::Scalar(255, 214, 40), cv::FILLED, cv::LINE_AA);
  cv::circle(rgb, c, px(200), cv::Scalar(20, 20, 20), std::max(1, px(6)), cv::LINE_AA);
  for (int side : {-1, 1})
    cv::circle(rgb, c + cv::Point(side * px(85), px(-70)), std::max(1, px(12)),
               cv::Scalar(20, 20, 20), cv::FILLED, cv::LINE_AA);
  cv::ellipse(rgb, c + cv::Point(0, px(30)), cv::Size(px(110), px(80)), 0, 20, 160,
              cv::Scalar(20, 20, 20), std::max(1, px(6)), cv::LINE_AA);
  return std::make_shared<const cv::Mat>(rgb);
}

Texture LoadImageTexture(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw std::runtime_error("heed::sim::LoadImageTexture: " + path + ": no such file");
  const cv::Mat bgr = cv::imread(path, cv::IMREAD_COLOR);
  if (bgr.empty())
    throw std::runtime_error("heed::sim::LoadImageTexture: " + path +
                             ": not an image OpenCV can read (unsupported format or corrupt)");
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return std::make_shared<const cv::Mat>(rgb);
}

Texture LoadGraceHopperTexture() {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(kGraceHopperPath, ec))
    throw std::runtime_error(std::string("heed::sim::LoadGraceHopperTexture: ") + kGraceHopperPath +
                             ": no such file (install the Debian package python-matplotlib-data)");
  return LoadImageTexture(kGraceHopperPath);
}

bool IsSeedSkin(std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  const int v = std::max({r, g, b}), mn = std::min({r, g, b}), delta = v - mn;
  if (v == 0 || delta == 0) return false;  // grey: H undefined, S = 0 fails anyway
  const double s = 255.0 * delta / v;
  double h;
  if (v == r)
    h = 60.0 * (g - b) / delta;
  else if (v == g)
    h = 120.0 + 60.0 * (b - r) / delta;
  else
    h = 240.0 + 60.0 * (r - g) / delta;
  if (h < 0) h += 360.0;
  // seed 2.1.2: h_l = 8, h_u = 48 (Circ: [8, 48[), s 65..205, v 89..256.
  return h >= 8.0 && h < 48.0 && s >= 65.0 && s <= 205.0 && v >= 89;
}

}  // namespace heed::sim
