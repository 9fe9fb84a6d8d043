// Face textures: a photo aligned on its eye centres, or a procedurally drawn face
// (docs/notes.md, "People to render").

#include "heed/sim/humans/face.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "text.h"

namespace heed::sim {
namespace {

[[noreturn]] void Bad(const std::string& field, const std::string& what) {
  throw std::invalid_argument("FaceParams." + field + ": " + what);
}

using internal::Num;

// Uniform in [lo, hi) from the raw mt19937 output (its sequence is fixed by the standard, unlike
// std::uniform_real_distribution's mapping), so textures are the same on every library.
class Draw {
 public:
  explicit Draw(std::uint32_t seed) : gen_(seed) {}
  double U(double lo, double hi) {
    const double u = static_cast<double>(gen_() >> 8) * (1.0 / 16777216.0);
    return lo + (hi - lo) * u;
  }

 private:
  std::mt19937 gen_;
};

double Smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

// Geometry shared by both kinds of face (pixels of the texture).
struct Layout {
  int w = 0, h = 0;
  double px_per_mm = 0;
  double cx = 0, cy = 0;  // image centre = head ellipse centre
  double eye_y = 0;       // eye line
  double eye_dx = 0;      // half the eye spacing
};

Layout MakeLayout(const FaceParams& p, double eye_spacing_mm) {
  Layout l;
  l.w = p.width_px;
  l.h = FaceTextureHeightPx(p);
  l.px_per_mm = l.w / p.head_width_mm;
  l.cx = 0.5 * l.w;
  l.cy = 0.5 * l.h;
  l.eye_y = p.eye_line_from_top * l.h;
  l.eye_dx = 0.5 * eye_spacing_mm * l.px_per_mm;
  return l;
}

// Normalised radius of pixel (x, y) in the inscribed head ellipse (1 on its outline).
double EllipseRadius(const Layout& l, double x, double y) {
  const double dx = (x + 0.5 - l.cx) / (0.5 * l.w), dy = (y + 0.5 - l.cy) / (0.5 * l.h);
  return std::sqrt(dx * dx + dy * dy);
}

// Darkens towards the head's outline (a darker outline helps the cascade) and fills outside
// the ellipse with plain skin (seen on the back of the head).
void ShadeOutline(const Layout& l, const cv::Vec3f& skin, cv::Mat3f* img) {
  for (int y = 0; y < l.h; ++y) {
    for (int x = 0; x < l.w; ++x) {
      const double r = EllipseRadius(l, x, y);
      cv::Vec3f& px = (*img)(y, x);
      if (r >= 1.0) {
        px = skin;
      } else {
        const double shade = 1.0 - 0.45 * Smoothstep(0.72, 1.0, r);
        px *= static_cast<float>(shade);
      }
    }
  }
}

cv::Vec3f Scaled(const cv::Vec3f& c, double k) {
  cv::Vec3f o;
  for (int i = 0; i < 3; ++i) o[i] = static_cast<float>(std::clamp(c[i] * k, 0.0, 1.0));
  return o;
}

cv::Scalar S(const cv::Vec3f& c) { return cv::Scalar(c[0], c[1], c[2]); }

// Filled anti-aliased ellipse at sub-pixel precision (4 fractional bits).
void FillEllipse(cv::Mat3f* img, double x, double y, double ax, double ay, double angle_deg,
                 const cv::Vec3f& colour) {
  constexpr int kShift = 4;
  constexpr double kOne = 1 << kShift;
  cv::ellipse(*img, cv::Point(cvRound(x * kOne), cvRound(y * kOne)),
              cv::Size(std::max(1, cvRound(ax * kOne)), std::max(1, cvRound(ay * kOne))), angle_deg,
              0, 360, S(colour), cv::FILLED, cv::LINE_AA, kShift);
}

cv::Mat ToRgb8(const cv::Mat3f& img) {
  cv::Mat out;
  img.convertTo(out, CV_8UC3, 255.0);
  return out;
}

cv::Mat MakeProcedural(const FaceParams& p) {
  Draw rng(p.seed);
  // Draw every random number first, in a fixed order, so overrides do not shift the others.
  const double tone = rng.U(0.0, 0.8);
  const double spacing_mm = rng.U(59.0, 65.0);
  const double brow_thick_mm = rng.U(4.0, 8.0);
  const double brow_raise_mm = rng.U(9.0, 14.0);
  const double brow_tilt_deg = rng.U(-8.0, 8.0);
  const double brow_dark = rng.U(0.25, 0.45);
  const double socket_w_mm = rng.U(27.0, 33.0);
  const double socket_h_mm = rng.U(11.0, 15.0);
  const double socket_dark = rng.U(0.50, 0.65);
  const double nose_len_mm = rng.U(38.0, 48.0);
  const double nose_w_mm = rng.U(28.0, 36.0);
  const double mouth_drop_mm = rng.U(62.0, 70.0);
  const double mouth_w_mm = rng.U(42.0, 56.0);
  const double lip_h_mm = rng.U(7.0, 12.0);
  const double lip_red = rng.U(0.0, 1.0);
  const double cheek_glow = rng.U(1.03, 1.10);

  const cv::Vec3f light(0.93f, 0.78f, 0.68f), dark(0.45f, 0.30f, 0.22f);
  cv::Vec3f skin = light * static_cast<float>(1.0 - tone) + dark * static_cast<float>(tone);
  if (p.skin_rgb) skin = cv::Vec3f((*p.skin_rgb)[0], (*p.skin_rgb)[1], (*p.skin_rgb)[2]);
  const Layout l = MakeLayout(p, p.eye_spacing_mm.value_or(spacing_mm));
  const double mm = l.px_per_mm;
  // Proportions scale with the head (the random sizes are for a 228 mm head).
  const double k = p.head_height_mm / 228.0 * mm;

  cv::Mat3f img(l.h, l.w, skin);
  // Brighter forehead and cheeks.
  FillEllipse(&img, l.cx, l.eye_y - 45 * k, 48 * k, 22 * k, 0, Scaled(skin, cheek_glow));
  for (int side : {-1, 1}) {
    FillEllipse(&img, l.cx + side * (l.eye_dx + 4 * k), l.eye_y + 30 * k, 20 * k, 15 * k, 0,
                Scaled(skin, cheek_glow));
  }
  // The dark band across the eyes, then darker sockets, dark iris and pupils (no bright white).
  FillEllipse(&img, l.cx, l.eye_y, l.eye_dx + 0.55 * socket_w_mm * k, 0.55 * socket_h_mm * k, 0,
              Scaled(skin, 0.78));
  for (int side : {-1, 1}) {
    const double ex = l.cx + side * l.eye_dx;
    FillEllipse(&img, ex, l.eye_y, 0.5 * socket_w_mm * k, 0.5 * socket_h_mm * k, 0,
                Scaled(skin, socket_dark));
    FillEllipse(&img, ex, l.eye_y, 0.30 * socket_w_mm * k, 0.22 * socket_h_mm * k, 0,
                Scaled(skin, 0.85));
    FillEllipse(&img, ex, l.eye_y, 5.5 * k, 5.5 * k, 0, Scaled(skin, 0.30));
    FillEllipse(&img, ex, l.eye_y, 2.5 * k, 2.5 * k, 0, cv::Vec3f(0.06f, 0.05f, 0.05f));
    // Brows: dark bars above the eyes, tilted outwards.
    FillEllipse(&img, ex, l.eye_y - brow_raise_mm * k, 0.6 * socket_w_mm * k,
                0.5 * brow_thick_mm * k, side * brow_tilt_deg, Scaled(skin, brow_dark));
  }
  // Bright nose bridge from between the brows to the tip, shadows under it.
  FillEllipse(&img, l.cx, l.eye_y + 0.45 * nose_len_mm * k, 7 * k, 0.6 * nose_len_mm * k, 0,
              Scaled(skin, 1.16));
  const double nose_y = l.eye_y + nose_len_mm * k;
  FillEllipse(&img, l.cx, nose_y + 2 * k, 0.5 * nose_w_mm * k, 4 * k, 0, Scaled(skin, 0.72));
  for (int side : {-1, 1}) {
    FillEllipse(&img, l.cx + side * 0.22 * nose_w_mm * k, nose_y, 3.5 * k, 2.5 * k, 0,
                Scaled(skin, 0.40));
  }
  FillEllipse(&img, l.cx, nose_y - 4 * k, 6 * k, 5 * k, 0, Scaled(skin, 1.12));
  // Mouth: darker lips, a dark line between them.
  const double mouth_y = l.eye_y + mouth_drop_mm * k;
  const cv::Vec3f lip(static_cast<float>(skin[0] * (0.70 + 0.15 * lip_red)),
                      static_cast<float>(skin[1] * 0.50), static_cast<float>(skin[2] * 0.52));
  FillEllipse(&img, l.cx, mouth_y, 0.5 * mouth_w_mm * k, 0.5 * lip_h_mm * k, 0, lip);
  FillEllipse(&img, l.cx, mouth_y, 0.48 * mouth_w_mm * k, 1.0 * k, 0, Scaled(skin, 0.30));
  // Shadow under the lower lip and the chin's outline.
  FillEllipse(&img, l.cx, mouth_y + 0.5 * lip_h_mm * k + 5 * k, 0.3 * mouth_w_mm * k, 3 * k, 0,
              Scaled(skin, 0.85));

  cv::GaussianBlur(img, img, cv::Size(0, 0), std::max(0.6, 1.0 * mm));
  ShadeOutline(l, skin, &img);
  return ToRgb8(img);
}

cv::Mat MakeFromPhoto(const FaceParams& p) {
  cv::Mat bgr = cv::imread(p.photo_path, cv::IMREAD_COLOR);
  if (bgr.empty()) {
    throw std::runtime_error("MakeFaceTexture: cannot read the photo '" + p.photo_path +
                             "' (missing, unreadable or not an image)");
  }
  const Eigen::Vector2d& le = p.photo_left_eye_px;
  const Eigen::Vector2d& re = p.photo_right_eye_px;
  if (le.x() >= bgr.cols || le.y() >= bgr.rows || re.x() >= bgr.cols || re.y() >= bgr.rows) {
    throw std::invalid_argument("FaceParams.photo_left_eye_px/photo_right_eye_px: outside the " +
                                std::to_string(bgr.cols) + "x" + std::to_string(bgr.rows) +
                                " photo '" + p.photo_path + "'");
  }
  const Layout l = MakeLayout(p, p.eye_spacing_mm.value_or(62.0));
  // Similarity transform taking the photo's eyes (subject's right eye on the image's left) to
  // the texture's eye positions.
  const Eigen::Vector2d src_d = le - re;
  const Eigen::Vector2d dst_r(l.cx - l.eye_dx, l.eye_y), dst_l(l.cx + l.eye_dx, l.eye_y);
  const Eigen::Vector2d dst_d = dst_l - dst_r;
  const double scale = dst_d.norm() / src_d.norm();
  const double angle = std::atan2(dst_d.y(), dst_d.x()) - std::atan2(src_d.y(), src_d.x());
  Eigen::Matrix2d A;
  A << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
  A *= scale;
  const Eigen::Vector2d t = dst_r - A * re;
  cv::Mat M = (cv::Mat_<double>(2, 3) << A(0, 0), A(0, 1), t.x(), A(1, 0), A(1, 1), t.y());
  cv::Mat warped;
  cv::warpAffine(bgr, warped, M, cv::Size(l.w, l.h), cv::INTER_AREA, cv::BORDER_REPLICATE);
  cv::Mat3f img;
  cv::Mat rgb;
  cv::cvtColor(warped, rgb, cv::COLOR_BGR2RGB);
  rgb.convertTo(img, CV_32FC3, 1.0 / 255.0);

  // Skin for outside the head: the mean of both cheeks, below the eyes.
  cv::Vec3f skin(0, 0, 0);
  const int half = std::max(1, cvRound(5 * l.px_per_mm));
  for (int side : {-1, 1}) {
    const int x = cvRound(l.cx + side * l.eye_dx), y = cvRound(l.eye_y + 28 * l.px_per_mm);
    const cv::Rect r = cv::Rect(x - half, y - half, 2 * half, 2 * half) & cv::Rect(0, 0, l.w, l.h);
    if (r.area() > 0) {
      const cv::Scalar m = cv::mean(img(r));
      skin +=
          cv::Vec3f(static_cast<float>(m[0]), static_cast<float>(m[1]), static_cast<float>(m[2])) *
          0.5f;
    }
  }
  if (p.skin_rgb) {
    // Another skin tone: every channel scaled so that the cheeks take the tone's colour (the
    // photo's shading, features and contrast ratios kept; a darker tone has less contrast in
    // grey levels, as a real face of that tone has).
    const cv::Vec3f target((*p.skin_rgb)[0], (*p.skin_rgb)[1], (*p.skin_rgb)[2]);
    cv::Vec3f gain;
    for (int c = 0; c < 3; ++c) gain[c] = skin[c] > 1e-3f ? target[c] / skin[c] : 1.0f;
    img.forEach([&](cv::Vec3f& px, const int*) {
      for (int c = 0; c < 3; ++c) px[c] = std::min(1.0f, px[c] * gain[c]);
    });
    skin = target;
  }
  // Blend into skin at the head's outline, then the outline shading.
  for (int y = 0; y < l.h; ++y) {
    for (int x = 0; x < l.w; ++x) {
      const float a = static_cast<float>(Smoothstep(0.90, 1.0, EllipseRadius(l, x, y)));
      img(y, x) = img(y, x) * (1.0f - a) + skin * a;
    }
  }
  ShadeOutline(l, skin, &img);
  return ToRgb8(img);
}

}  // namespace

void FaceParams::Validate() const {
  auto positive = [](const char* name, double v, double lo, double hi) {
    if (!(v >= lo && v <= hi)) {
      Bad(name, "must be in [" + Num(lo) + ", " + Num(hi) + "], got " + Num(v));
    }
  };
  positive("head_width_mm", head_width_mm, 50.0, 400.0);
  positive("head_height_mm", head_height_mm, 50.0, 500.0);
  positive("eye_line_from_top", eye_line_from_top, 0.2, 0.7);
  if (width_px < 16 || width_px > 4096) {
    Bad("width_px", "must be in [16, 4096], got " + std::to_string(width_px));
  }
  if (eye_spacing_mm) {
    if (!(*eye_spacing_mm > 0.0 && *eye_spacing_mm < 0.8 * head_width_mm)) {
      Bad("eye_spacing_mm", "must be in (0, 0.8 * head_width_mm), got " + Num(*eye_spacing_mm));
    }
  }
  if (skin_rgb) {
    for (int i = 0; i < 3; ++i) {
      if (!((*skin_rgb)[i] >= 0.0f && (*skin_rgb)[i] <= 1.0f)) {
        Bad("skin_rgb", "components must be in [0, 1], got " + Num((*skin_rgb)[i]));
      }
    }
  }
  if (source == FaceSource::kPhoto) {
    if (photo_path.empty()) Bad("photo_path", "must name an image file for source kPhoto");
    if (!photo_left_eye_px.allFinite() || !photo_right_eye_px.allFinite() ||
        photo_left_eye_px.minCoeff() < 0 || photo_right_eye_px.minCoeff() < 0) {
      Bad("photo_left_eye_px/photo_right_eye_px", "must be finite, non-negative pixels");
    }
    if ((photo_left_eye_px - photo_right_eye_px).norm() < 4.0) {
      Bad("photo_left_eye_px/photo_right_eye_px",
          "the eye centres must be at least 4 px apart (both set?)");
    }
  }
}

FaceParams FaceParams::GraceHopper() {
  FaceParams p;
  p.source = FaceSource::kPhoto;
  p.photo_path = kGraceHopperPath;
  // Pupil centres measured on the 512x600 image (4x zoom): her left eye on the image's right.
  p.photo_left_eye_px = Eigen::Vector2d(305.0, 187.0);
  p.photo_right_eye_px = Eigen::Vector2d(222.0, 190.0);
  return p;
}

int FaceTextureHeightPx(const FaceParams& p) {
  return std::max(1,
                  static_cast<int>(std::lround(p.width_px * p.head_height_mm / p.head_width_mm)));
}

namespace {
double EyeSpacingMm(const FaceParams& p) {
  if (p.eye_spacing_mm) return *p.eye_spacing_mm;
  if (p.source == FaceSource::kPhoto) return 62.0;
  Draw rng(p.seed);
  rng.U(0, 1);  // tone, drawn first in MakeProcedural
  return rng.U(59.0, 65.0);
}
}  // namespace

Eigen::Vector2d FaceTextureLeftEyePx(const FaceParams& p) {
  const Layout l = MakeLayout(p, EyeSpacingMm(p));
  return Eigen::Vector2d(l.cx + l.eye_dx, l.eye_y);
}

Eigen::Vector2d FaceTextureRightEyePx(const FaceParams& p) {
  const Layout l = MakeLayout(p, EyeSpacingMm(p));
  return Eigen::Vector2d(l.cx - l.eye_dx, l.eye_y);
}

namespace {
// Glasses drawn on the face: a dark rim around each eye (rounded rectangle, 2.5 mm wide), a
// bridge over the nose and the temples out to the head's sides; the lenses are clear.
void DrawGlasses(const FaceParams& p, cv::Mat* rgb8) {
  const Layout l = MakeLayout(p, EyeSpacingMm(p));
  const double k = l.px_per_mm;
  const cv::Scalar rim(25, 22, 20);
  const int t = std::max(1, static_cast<int>(std::lround(2.5 * k)));
  const double half_w = std::min(24.0, 0.5 * EyeSpacingMm(p) - 4.0) * k, half_h = 15.0 * k;
  for (int side : {-1, 1}) {
    const double ex = l.cx + side * l.eye_dx;
    const cv::Rect box(
        static_cast<int>(std::lround(ex - half_w)), static_cast<int>(std::lround(l.eye_y - half_h)),
        static_cast<int>(std::lround(2 * half_w)), static_cast<int>(std::lround(2 * half_h)));
    cv::rectangle(*rgb8, box, rim, t, cv::LINE_AA);
    const double outer = ex + side * half_w;
    const double edge =
        l.cx + side * 0.5 * l.w * std::sqrt(1.0 - std::pow((l.eye_y - l.cy) / (0.5 * l.h), 2));
    cv::line(*rgb8,
             cv::Point(static_cast<int>(std::lround(outer)), cvRound(l.eye_y - 0.6 * half_h)),
             cv::Point(static_cast<int>(std::lround(edge)), cvRound(l.eye_y - 0.7 * half_h)), rim,
             t, cv::LINE_AA);
  }
  cv::line(*rgb8, cv::Point(cvRound(l.cx - l.eye_dx + half_w), cvRound(l.eye_y - 0.3 * half_h)),
           cv::Point(cvRound(l.cx + l.eye_dx - half_w), cvRound(l.eye_y - 0.3 * half_h)), rim, t,
           cv::LINE_AA);
}
}  // namespace

cv::Mat MakeFaceTexture(const FaceParams& params) {
  params.Validate();
  cv::Mat rgb =
      params.source == FaceSource::kPhoto ? MakeFromPhoto(params) : MakeProcedural(params);
  if (params.glasses) DrawGlasses(params, &rgb);
  return rgb;
}

}  // namespace heed::sim
