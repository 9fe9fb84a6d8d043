// The seed's tracker (Cogniron D3.3.1, section 2): one Step per frame runs compensation (2.2.4),
// the channels (2.1), updating (2.2.2), exploring (2.2.3) and controlling (2.2.4) in this order.
#include "heed/tracker/tracker.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <opencv2/core/check.hpp>
#include <opencv2/imgproc.hpp>

#include "heed/tracker/channels.h"
#include "heed/tracker/control.h"
#include "heed/tracker/explore.h"
#include "heed/tracker/face_detector.h"
#include "heed/tracker/head_state.h"
#include "heed/tracker/ordering.h"
#include "heed/tracker/reid.h"
#include "heed/tracker/search.h"
#include "heed/tracker/stereo_matcher.h"

namespace heed {

namespace {

const TrackerParams& Validated(const TrackerParams& p) {
  p.Validate();
  return p;
}
const RigGeometry& Validated(const RigGeometry& r) {
  r.Validate();
  return r;
}

std::string SizeString(const cv::Size& s) {
  std::ostringstream os;
  os << s.width << "x" << s.height;
  return os.str();
}

[[noreturn]] void BadFrame(const std::string& what) {
  throw std::invalid_argument("StereoFrame." + what);
}

void CheckImage(const cv::Mat& m, const char* name, int type, const cv::Size& size,
                const char* size_what) {
  if (m.empty()) BadFrame(std::string(name) + ": empty image");
  if (m.type() != type)
    BadFrame(std::string(name) + ": type " + cv::typeToString(m.type()) + ", expected " +
             cv::typeToString(type));
  if (m.size() != size)
    BadFrame(std::string(name) + ": size " + SizeString(m.size()) + ", expected " + size_what +
             " " + SizeString(size));
}

StereoMatcherConfig MainConfig(const TrackerParams& p) {
  StereoMatcherConfig c;
  c.window_px = p.stereo_window_px;
  c.disparities = p.stereo_disparities;
  c.texture_threshold = p.stereo_texture_threshold;
  c.uniqueness_ratio = p.stereo_uniqueness_ratio;
  c.pad_left = p.stereo_pad_left;
  return c;
}

StereoMatcherConfig CoarseConfig(const TrackerParams& p) {
  StereoMatcherConfig c = MainConfig(p);
  c.window_px = p.coarse_stereo_window_px;
  return c;
}

// The camera model of an image downscaled by 2 (pixel centres: u' = (u + 0.5) / 2 - 0.5).
CameraModel HalfResolution(const CameraModel& c) {
  CameraModel h = c;
  h.width_px = c.width_px / 2;
  h.height_px = c.height_px / 2;
  h.fx_px = c.fx_px / 2;
  h.fy_px = c.fy_px / 2;
  h.cx_px = (c.cx_px + 0.5) / 2 - 0.5;
  h.cy_px = (c.cy_px + 0.5) / 2 - 0.5;
  return h;
}

Eigen::Vector3d ClampNorm(const Eigen::Vector3d& v, double max_norm) {
  const double n = v.norm();
  return n > max_norm ? Eigen::Vector3d(v * (max_norm / n)) : v;
}

// body_silhouette (HeadTopMm, HeadSideU): from index `from`, stepping by `step` while within
// [lo, hi], the last index of the run for which `enough` holds; two in a row for which it does
// not end the run. -1 when none holds.
template <typename Enough>
int RunEnd(int from, int step, int lo, int hi, Enough enough) {
  int last = -1, misses = 0;
  for (int i = from; i >= lo && i <= hi; i += step) {
    if (enough(i)) {
      last = i;
      misses = 0;
    } else if (++misses >= 2) {
      break;
    }
  }
  return last;
}

}  // namespace

struct Tracker::Impl {
  Impl(const TrackerParams& p, const RigGeometry& r)
      : params(Validated(p)),
        rig(Validated(r)),
        skin(params),
        faces(params),
        main_matcher(MainConfig(params)),
        coarse_matcher(CoarseConfig(params)),
        depths(ExploreDepths(params)),
        horopter_offset(params.horopter_default_offset_px),
        search(params, PanTiltLimits()),
        path(params),
        reid(params) {}

  TrackerParams params;
  RigGeometry rig;
  SkinClassifier skin;
  FaceDetector faces;
  StereoMatcher main_matcher;
  StereoMatcher coarse_matcher;
  std::vector<double> depths;
  std::size_t next_depth = 0;
  // explore_after_turn: the view where the last fast cycle after a turn began (pan, tilt), and
  // the steps of that cycle left.
  std::optional<PanTiltAngles> explored_view;
  int turn_cycle_steps = 0;
  std::size_t turn_next_depth = 0;    // ... the next extra depth of that cycle
  int turn_extra_left = 0;            // ... and the extra depths it has still to scan
  bool turn_extra_exploring = false;  // ... Explore is scanning one of them
  bool InPersonsColumn(const Eigen::Vector3d& T) const;

  // The state (seed 2.2: "uniquely determined by a set of head states"), in the last order.
  std::vector<HeadState> heads;
  int next_id = 1;  // monotonic, never reused
  std::optional<int> interested_id;
  std::optional<int> tracked_id;  // the previous step's tracked head (follow_hold)
  double lead_s = -1;             // centre_lead_adapt: the lead for lead_head_id (-1: none)
  std::optional<int> lead_head_id;
  int horopter_offset = 0;

  // head_search: the search, and the path of the last head seen (base frame P).
  HeadSearch search;
  WalkerPath path;
  int path_id = 0;          // the head state last measured on the path
  bool path_faced = false;  // it showed a face within search_look_face_s before then

  // skin_face_model (each head's model is HeadState::skin_model): the exploration's last face try
  // on a candidate blob; this frame's candidate mask.
  double last_seed_try_s = -1e300;
  cv::Mat candidate_mask;
  cv::Mat moving_skin;  // explore_motion_depth: C_m AND M_m outside every head state's region
  cv::Mat half_mask;    // ... at half resolution
  cv::Mat half_left, half_right;  // grey and right_grey at half resolution (MatchCoarseOn)
  bool half_done = false;         // ... made this frame
  std::vector<int> motion_bins;
  bool candidate_done = false;
  double looked_for_s = -1e300;  // the sighting the search last looked for
  bool centre_found = false;     // centre the head the search found until one is tracked
  struct DullDir {
    Eigen::Vector3d dir;  // base frame P, unit
    double t_s = 0.0;
  };
  std::vector<DullDir> dull_dirs;  // where head states showed neither face nor motion

  // background_heads: where head states were found to be background (base frame P), and when.
  struct BackgroundPlace {
    Eigen::Vector3d p_P_mm;
    double t_s = 0.0;
  };
  std::vector<BackgroundPlace> background;
  bool BackgroundHead(const HeadState& h) const;
  void RemoveBackgroundHeads(int* removed);
  bool OnBackground(const Eigen::Vector3d& T, const Eigen::Isometry3d& X_PL_now) const;
  double last_background_try_s = -1e300;
  bool MovingAt(const Eigen::Vector3d& p_L, const cv::Rect& face_rect);

  // reidentify_heads (reid.h): the lost people, and the hooks of the head states' lifecycle.
  Reidentifier reid;
  void LoseHead(const HeadState& h, const Eigen::Isometry3d& X);
  void TryReidentify(HeadState* h, const Eigen::Isometry3d& X);
  void Reidentify();

  // The previous frame.
  bool have_prev = false;
  double prev_t_s = 0.0;
  PanTiltState prev_pantilt;
  cv::Size prev_size;
  cv::Mat prev_grey;

  // This frame's channels.
  const StereoFrame* frame = nullptr;
  CameraModel camera;
  cv::Mat grey, right_grey, skin_mask, motion_mask, disparity, depth;
  bool motion_valid = false;
  int motion_pixels = -1;  // pixels of motion_mask, counted at the first MotionPixels() of a frame
  bool matched = false;    // D came from our matcher (not supplied)
  TrackerDebugImages debug;

  int MotionPixels() {
    if (motion_pixels < 0) motion_pixels = motion_valid ? cv::countNonZero(motion_mask) : 0;
    return motion_pixels;
  }

  // forgetting_per_second: alpha = 1 - exp(-Delta / tau); else the seed's per-frame alpha.
  double Alpha(double per_frame, double tau_s, double dt_s) const {
    if (!params.forgetting_per_second) return per_frame;
    return std::clamp(1.0 - std::exp(-std::max(dt_s, 0.0) / tau_s), 1e-6, 1.0);
  }
  // report_head_centre: T moved back along its ray and raised to the head's centre.
  // shape_face_offset: a head whose shape rectangle the face's offset moves has T where face
  // detections place it, which lies nearer the head's centre: raised shape_face_raise_mm.
  Eigen::Vector3d HeadCentre(const HeadState& h) const {
    const Eigen::Vector3d& T = h.T_mm;
    const double n = T.norm();
    Eigen::Vector3d c = n > 0 ? Eigen::Vector3d(T * ((n + params.head_centre_depth_mm) / n)) : T;
    c.y() -= FaceOffsetHolds(h) ? params.shape_face_raise_mm : params.head_centre_raise_mm;
    return c;
  }
  // shape_face_offset: the centre of a relative to the centre of b, in B's width and height.
  static Eigen::Vector2d CentreOffset(const cv::Rect& a, const cv::Rect& b, const cv::Rect& B) {
    return Eigen::Vector2d(((a.x + a.width / 2.0) - (b.x + b.width / 2.0)) / B.width,
                           ((a.y + a.height / 2.0) - (b.y + b.height / 2.0)) / B.height);
  }
  // ... a rectangle's centre relative to faceRect(T')'s.
  static Eigen::Vector2d ShapeInBox(const cv::Rect& r, const cv::Rect& B) {
    return CentreOffset(r, B, B);
  }
  bool FaceOffsetHolds(const HeadState& h) const {
    return params.shape_face_offset && params.head_shape_score && h.shape_face_offset.initialised &&
           h.since_shape_face_offset_s <= params.shape_face_offset_hold_s;
  }
  // report_head_centre: the reported box's width at the head's centre c. walk_head_box: a head
  // without a frontal face moving across the ray is seen in profile, as wide as the horizontal
  // ellipse of its breadth and length at the angle between its motion and the ray (params.h).
  double ReportedBoxWidthMm(const HeadState& h, const Eigen::Vector3d& c) const {
    const double breadth = params.head_box_width_mm;
    if (!params.walk_head_box || (h.since_face_s < params.gamma_face_s && h.frontal_at_last_try))
      return breadth;
    const Eigen::Vector2d v(h.V_mm_s.x(), h.V_mm_s.z()), ray(c.x(), c.z());
    const double speed = v.norm(), range = ray.norm();
    if (!(speed >= params.walker_min_speed_mm_s) || !(range > 0)) return breadth;
    const double cos_t = std::min(std::abs(v.dot(ray)) / (speed * range), 1.0);
    const double sin_t = std::sqrt(1.0 - cos_t * cos_t);
    return 2.0 * std::hypot(0.5 * breadth * cos_t, 0.5 * params.head_box_length_mm * sin_t);
  }

  // Matching in regions (stereo_matcher.h): D and depth hold the whole-frame values wherever
  // the step reads them, and 0 elsewhere. EnsureDepth(r) matches what r still lacks.
  void EnsureDepth(const cv::Rect& r);
  void EnsureSkinDepth();  // every tile with a skin pixel (exploring on the main map)
  // Every tile with a pixel of mask, whose pixel (0, 0) is the image's `origin`.
  void EnsureMaskDepth(const cv::Mat& mask, const cv::Point& origin = cv::Point(0, 0));
  // The bounding boxes (pixels) of the connected groups of tiles holding a pixel of mask.
  void MaskTileBoxes(const cv::Mat& mask, const cv::Point& origin, std::vector<cv::Rect>* boxes);
  // The exploration's coarse half-resolution map, matched in regions as the main one is:
  // coarse_depth holds the whole-frame values wherever the exploration reads them (the skin
  // mask's tiles, each match's searchRect), 0 elsewhere.
  void EnsureCoarseDepth(const cv::Rect& r, const CameraModel& cam);
  // The coarse matcher begun at offset_px on this frame's half-resolution images and matched on
  // the tiles of half_mask (a mask at half resolution): coarse_depth holds their depths, 0
  // elsewhere.
  void MatchCoarseOn(const cv::Mat& half_mask, int offset_px, const CameraModel& half);
  cv::Mat coarse_depth;
  std::vector<cv::Rect> mask_boxes;
  bool full_debug_depth = false;
  double silhouette_clock_s = 0.0;  // silhouette_interval: time since the last silhouette frame
  bool silhouette_frame = false;    // ... this frame is one
  bool skin_depth_done = false;
  std::vector<cv::Rect> written;
  std::vector<std::uint8_t> tile_rows;  // EnsureMaskDepth's OR of a row of tiles' mask rows

  void ValidateFrame(const StereoFrame& f) const;
  void ComputeChannels(const StereoFrame& f);
  void UpdateHead(HeadState* h, double dt_s);
  cv::Mat HeadJ(const HeadState& h, const cv::Rect& J_rect, double z_mm, double band_mm);
  std::optional<cv::Rect> TryFace(HeadState* h, const cv::Rect& S_rect, const cv::Rect& B);
  bool ReseatAtFaceDepth(HeadState* h, const cv::Rect& F, const cv::Rect& B, double predicted_z_mm,
                         bool beyond_map);
  // True when depth z_mm's disparity lies outside the main map's range (the horopter offset's
  // disparities), so D cannot hold it.
  bool OutsideMainMap(double z_mm) const;
  bool FrontMotion(const HeadState& h, const cv::Rect& face_rect);
  struct DepthShare {
    double near = 0.0;   // of the region's pixels, those within the band of the depth
    double valid = 0.0;  // ... those with a depth
    int area = 0;
  };
  DepthShare ShareNear(const Eigen::Vector3d& T, double x0_mm, double y0_mm, double x1_mm,
                       double y1_mm, double band_mm, double min_area = 0.0);
  bool HeadOnBody(const HeadState& h, bool walking);
  double SilhouetteBand(double z_mm) const;
  std::optional<double> HeadTopMm(const Eigen::Vector3d& T, bool* at_limit = nullptr);
  int LowestShapeTopPx(const Eigen::Vector3d& T1, const cv::Rect& B);
  std::optional<double> HeadSideU(const Eigen::Vector3d& T, double top_mm, bool left);
  bool MovingAtDepth(const cv::Rect& region, double need, double z_lo_mm, double z_hi_mm);
  bool SeedTryDue() const;
  int Explore(double depth_mm);
  // explore_motion_depth: the depth (of `depths`) holding the most moving skin no head state
  // explains, when it holds explore_motion_min_pixels.
  std::optional<double> MotionDepth();
  enum class DepthMap { kMain, kCoarse };  // which map a candidate's depth_r is
  struct Candidate {
    Eigen::Vector3d T;
    cv::Rect search_rect, face_rect;  // searchRect(T'') in the matched image's pixels, faceRect(T)
  };
  std::optional<Candidate> MeasureCandidate(const ExploreMatch& m, const cv::Mat& depth_r,
                                            const CameraModel& cam, const cv::Mat& J,
                                            int min_pixels, DepthMap map,
                                            const Eigen::Isometry3d& X_PL_now);
  std::optional<cv::Rect> DetectFace(const cv::Rect& S_rect, const cv::Rect& B);
  bool FaceAt(const Candidate& c);
  void AddHead(const Eigen::Vector3d& T);
  bool Known(const Eigen::Vector3d& T, const cv::Rect& face_rect) const;
  int SeedFromFace(double r, const ExploreTemplate& t, const Eigen::Vector3d* near_P = nullptr);
  // seed_revisit_blobs: candidate blobs tried without a face (base frame P), tried again.
  struct PendingBlob {
    Eigen::Vector3d p_P_mm;
    double first_t_s = 0.0, last_try_s = 0.0;
  };
  std::vector<PendingBlob> pending_blobs;
  void RevisitBlob();
  void LearnSkin(HeadState* h, const cv::Rect& face);
  void Control(TrackerOutput* out, int* removed);
  void Search(TrackerOutput* out, int explored);
  TrackerOutput Step(const StereoFrame& f);
};

void Tracker::Impl::ValidateFrame(const StereoFrame& f) const {
  f.camera.Validate();
  if (!std::isfinite(f.timestamp_s)) {
    std::ostringstream os;
    os << "timestamp_s = " << f.timestamp_s << ": expected a finite time";
    BadFrame(os.str());
  }
  if (have_prev && !(f.timestamp_s > prev_t_s)) {
    std::ostringstream os;
    os.precision(17);
    os << "timestamp_s = " << f.timestamp_s << ": expected > the previous frame's " << prev_t_s
       << " (timestamps must strictly increase)";
    BadFrame(os.str());
  }
  if (!std::isfinite(f.pantilt.pan_rad) || !std::isfinite(f.pantilt.tilt_rad))
    BadFrame("pantilt: pan_rad and tilt_rad must be finite");
  const cv::Size size(f.camera.width_px, f.camera.height_px);
  CheckImage(f.left_bgr, "left_bgr", CV_8UC3, size, "the camera model's");
  if (have_prev && size != prev_size)
    BadFrame("camera: image size changed from " + SizeString(prev_size) + " to " +
             SizeString(size) + " within a stream");
  const bool supplied = !f.disparity_px16.empty() || !f.depth_mm.empty();
  if (!f.right_bgr.empty() || !supplied) {
    if (f.right_bgr.empty())
      BadFrame("right_bgr: empty image, and neither disparity_px16 nor depth_mm is given");
    CheckImage(f.right_bgr, "right_bgr", CV_8UC3, f.left_bgr.size(), "the left image's");
  }
  if (!f.disparity_px16.empty())
    CheckImage(f.disparity_px16, "disparity_px16", CV_16SC1, size, "the left image's");
  if (!f.depth_mm.empty()) CheckImage(f.depth_mm, "depth_mm", CV_32FC1, size, "the left image's");
}

void Tracker::Impl::ComputeChannels(const StereoFrame& f) {
  // Reuse a buffer only when nobody outside holds it, so images handed out by LastDebugImages
  // stay unchanged after later steps (and steady-state steps allocate nothing).
  debug = TrackerDebugImages();
  for (cv::Mat* m : {&grey, &skin_mask, &motion_mask, &disparity, &depth})
    if (m->u != nullptr && m->u->refcount > 1) m->release();
  cv::cvtColor(f.left_bgr, grey, cv::COLOR_BGR2GRAY);  // I(t)
  // skin_exposure_relative: V's lower bound follows the image's exposure (dim light).
  if (params.skin_exposure_relative) {
    const double k = std::min(1.0, ExposureLevel(f.left_bgr) / params.skin_exposure_ref);
    skin.SetValueLow(
        static_cast<int>(std::ceil(std::max(params.skin_val_min, params.skin_val_low * k))));
  }
  skin.Compute(f.left_bgr, &skin_mask);  // C_m (2.1.2)
  candidate_done = false;
  half_done = false;
  // seed 2.1.1: only while the pan/tilt is still, and was still at the previous frame.
  motion_valid = have_prev && !f.pantilt.moving && !prev_pantilt.moving;
  motion_pixels = -1;
  if (motion_valid)
    ComputeMotionMask(grey, prev_grey, params.motion_threshold_grey, &motion_mask);
  else
    motion_mask.release();
  matched = false;
  if (!f.disparity_px16.empty()) {
    f.disparity_px16.copyTo(disparity);
    DepthFromDisparity(disparity, camera, &depth);
  } else if (!f.depth_mm.empty()) {
    SanitizeDepth(f.depth_mm, &depth);
    DisparityFromDepth(depth, camera, &disparity);
  } else {
    // seed 2.1.3: block matching with the horopter offset, only where the step reads D
    // (EnsureDepth); the result there is the whole frame's.
    cv::cvtColor(f.right_bgr, right_grey, cv::COLOR_BGR2GRAY);
    main_matcher.Begin(grey, right_grey, horopter_offset);
    disparity = main_matcher.disparity();
    depth.create(disparity.size(), CV_32F);
    depth.setTo(0);
    skin_depth_done = false;
    matched = true;
  }
}

void Tracker::Impl::EnsureDepth(const cv::Rect& r) {
  if (!matched) return;
  written.clear();
  main_matcher.Ensure(r, &written);
  for (const cv::Rect& w : written) {
    cv::Mat z = depth(w);
    DepthFromDisparity(disparity(w), camera, &z);
  }
}

void Tracker::Impl::EnsureSkinDepth() {
  if (!matched || skin_depth_done) return;
  skin_depth_done = true;
  EnsureMaskDepth(skin_mask);
}

void Tracker::Impl::EnsureMaskDepth(const cv::Mat& mask, const cv::Point& origin) {
  if (!matched || mask.empty()) return;
  // The tiles holding a pixel of mask, matched as the bounding boxes of their connected groups.
  MaskTileBoxes(mask, origin, &mask_boxes);
  for (const cv::Rect& r : mask_boxes) EnsureDepth(r);
}

void Tracker::Impl::EnsureCoarseDepth(const cv::Rect& r, const CameraModel& cam) {
  written.clear();
  coarse_matcher.Ensure(r, &written);
  for (const cv::Rect& w : written) {
    cv::Mat z = coarse_depth(w);
    DepthFromDisparity(coarse_matcher.disparity()(w), cam, &z);
  }
}

void Tracker::Impl::MatchCoarseOn(const cv::Mat& half_mask, int offset_px,
                                  const CameraModel& half) {
  if (!half_done) {
    const cv::Size size(half.width_px, half.height_px);
    cv::resize(grey, half_left, size, 0, 0, cv::INTER_AREA);
    cv::resize(right_grey, half_right, size, 0, 0, cv::INTER_AREA);
    half_done = true;
  }
  coarse_matcher.Begin(half_left, half_right, offset_px);
  coarse_depth.create(half_left.size(), CV_32F);
  coarse_depth.setTo(0);
  MaskTileBoxes(half_mask, cv::Point(0, 0), &mask_boxes);
  for (const cv::Rect& b : mask_boxes) EnsureCoarseDepth(b, half);
}

void Tracker::Impl::MaskTileBoxes(const cv::Mat& mask, const cv::Point& origin,
                                  std::vector<cv::Rect>* boxes) {
  boxes->clear();
  constexpr int kTile = StereoMatcher::kTilePx;
  const int tx0 = origin.x / kTile, ty0 = origin.y / kTile;
  const int tx1 = (origin.x + mask.cols - 1) / kTile, ty1 = (origin.y + mask.rows - 1) / kTile;
  cv::Mat tiles(ty1 - ty0 + 1, tx1 - tx0 + 1, CV_8U, cv::Scalar(0));
  // A row of tiles at a time: the OR of its mask rows, then each tile's columns of that.
  tile_rows.resize(mask.cols);
  std::uint8_t* any = tile_rows.data();
  for (int i = 0; i < tiles.rows; ++i) {
    const int ya = std::max(0, (ty0 + i) * kTile - origin.y);
    const int yb = std::min(mask.rows, (ty0 + i + 1) * kTile - origin.y);
    std::copy_n(mask.ptr<std::uint8_t>(ya), mask.cols, any);
    for (int y = ya + 1; y < yb; ++y) {
      const std::uint8_t* s = mask.ptr<std::uint8_t>(y);
      for (int x = 0; x < mask.cols; ++x) any[x] |= s[x];
    }
    std::uint8_t* t = tiles.ptr<std::uint8_t>(i);
    for (int j = 0; j < tiles.cols; ++j) {
      const int xa = std::max(0, (tx0 + j) * kTile - origin.x);
      const int xb = std::min(mask.cols, (tx0 + j + 1) * kTile - origin.x);
      static_assert(kTile == sizeof(std::uint32_t));
      if (xb - xa == kTile) {
        std::uint32_t word;
        std::memcpy(&word, any + xa, 4);
        if (word != 0) t[j] = 255;
        continue;
      }
      for (int x = xa; x < xb; ++x)
        if (any[x] != 0) {
          t[j] = 255;
          break;
        }
    }
  }
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(tiles, labels, stats, centroids, 8, CV_32S);
  for (int i = 1; i < n; ++i) {
    boxes->emplace_back((tx0 + stats.at<int>(i, cv::CC_STAT_LEFT)) * kTile,
                        (ty0 + stats.at<int>(i, cv::CC_STAT_TOP)) * kTile,
                        stats.at<int>(i, cv::CC_STAT_WIDTH) * kTile,
                        stats.at<int>(i, cv::CC_STAT_HEIGHT) * kTile);
  }
}

// heed (face_size_depth): the face's width in pixels measures the head's depth (a face half the
// expected width is a head twice as far). A stereo mismatch can create a head state at a wrong
// depth that the horopter offset, which follows it, then keeps self-consistent (the true depth
// falls outside the matcher's range); such a state is re-seated on the face's ray at the depth
// its size gives, and the next frames measure it by stereo again. True when re-seated.
// reseat_beyond_map (`beyond_map`): a state whose depth the main map cannot hold is re-seated
// whatever the ratio (within the tolerance too), at the face's depth, not at the map's alias.
bool Tracker::Impl::ReseatAtFaceDepth(HeadState* h, const cv::Rect& F, const cv::Rect& B,
                                      double predicted_z_mm, bool beyond_map) {
  const TrackerParams& p = params;
  const double ratio = F.width / (B.width * p.face_width_ratio);
  if (!beyond_map && !(ratio < 1.0 / p.face_depth_tolerance || ratio > p.face_depth_tolerance))
    return false;
  const double u = F.x + (F.width - 1) / 2.0, v = F.y + (F.height - 1) / 2.0;
  h->T_mm = camera.BackProject(u, v, predicted_z_mm / ratio);
  h->V_mm_s.setZero();
  h->recent.Clear();  // the positions before measured another depth
  h->V_fit_mm_s.reset();
  h->V_fit_front_mm_s.reset();
  h->placed[0] = h->placed[1] = HeadState::Placed{};
  h->invisible_s = 0.0;
  h->updated = true;
  h->reseated = true;
  return true;
}

bool Tracker::Impl::OutsideMainMap(double z_mm) const {
  if (!matched || !(z_mm > 0)) return false;
  const double d = camera.DisparityPx(z_mm);
  return !(d >= horopter_offset && d < horopter_offset + main_matcher.disparities());
}

// seed 2.2.2: J = C_m AND filter(D, T'_z - d, T'_z + d) over J_rect; skin_face_model: C_m or
// this person's skin model. D is read (so matched) only where the skin mask is set: elsewhere J
// is 0 whatever D holds.
cv::Mat Tracker::Impl::HeadJ(const HeadState& h, const cv::Rect& J_rect, double z_mm,
                             double band_mm) {
  const TrackerParams& p = params;
  cv::Mat skin_j = skin_mask(J_rect);
  if (h.skin_model) {
    cv::Mat own;
    FaceSkinMask(*h.skin_model, frame->left_bgr, J_rect, p.skin_model_sigma, &own);
    cv::bitwise_or(own, skin_j, own);
    skin_j = own;
  }
  EnsureMaskDepth(skin_j, J_rect.tl());
  cv::Mat J = FilterDepth(depth, J_rect, z_mm - band_mm, z_mm + band_mm);
  cv::bitwise_and(J, skin_j, J);
  return J;
}

// seed 2.2.2: F_rect = detectFace(I, S_rect) every delta_faceTry; f-hat and Delta_face.
std::optional<cv::Rect> Tracker::Impl::TryFace(HeadState* h, const cv::Rect& S_rect,
                                               const cv::Rect& B) {
  const TrackerParams& p = params;
  h->face_tried = true;
  h->since_face_try_s = 0.0;
  const std::optional<cv::Rect> face = DetectFace(S_rect, B);
  h->f_hat.Add(face ? 1.0 : 0.0, p.alpha_f);
  h->frontal_at_last_try = face.has_value();
  h->face_run_misses = face ? 0 : h->face_run_misses + 1;  // interest_face_hold's run
  if (face && h->face_run_s < 0) h->face_run_s = 0.0;
  if (h->face_run_misses >= 2) h->face_run_s = -1.0;
  if (face) {
    h->face_found = true;
    h->since_face_s = 0.0;
  } else if (p.profile_faces && !frame->known_faces &&
             h->since_face_s > p.profile_face_interval_s &&
             h->since_profile_try_s >= p.profile_face_interval_s &&
             !UnderAPersonsHead(*h, heads, p)) {
    // heed: a face seen from the side is face evidence of the head, not interest (f-hat). One
    // face counts for gamma_face_s: a head with a face lately needs no profile try, and a head
    // turned away is tried once per profile_face_interval_s, not at every frontal try.
    h->since_profile_try_s = 0.0;
    if (faces.DetectProfile(grey, S_rect, B)) h->since_face_s = 0.0;
  }
  return face;
}

void Tracker::Impl::UpdateHead(HeadState* h, double dt_s) {
  const TrackerParams& p = params;
  h->updated = h->face_tried = h->face_found = false;
  h->age_s += dt_s;
  h->since_face_s += dt_s;
  h->since_face_try_s += dt_s;
  h->since_profile_try_s += dt_s;
  h->since_seed_scan_s += dt_s;
  h->since_shape_face_offset_s += dt_s;
  h->since_motion_s += dt_s;
  h->since_busy_s += dt_s;
  h->since_stop_s += dt_s;
  h->since_covered_s += dt_s;
  h->since_silhouette_s += dt_s;
  if (h->face_run_s >= 0) h->face_run_s += dt_s;
  // Time since the last successful update: Delta, plus the frames the head was invisible.
  const double dt_meas = h->invisible_s + dt_s;
  auto invisible = [&] {  // Delta_inv(t+1) = Delta_inv + Delta
    h->invisible_s += dt_s;
    h->silhouette_s = 0.0;  // body_silhouette: its updates must be successive
    h->walker_s = 0.0;
    h->silhouette_wait_s = 0.0;  // silhouette_interval: nor are they waited for
    h->silhouette_wait_still_s = 0.0;
    // walker_silhouette: a state told by its walk that is not measured (the walker left the
    // view, or the state lost them) no longer counts.
    if (h->walker_told && !(h->since_face_s < p.gamma_face_s)) {
      h->since_silhouette_s = kNever;
      h->walker_told = false;
    }
  };

  const bool moving = frame->pantilt.moving;
  const double b = moving ? 2.0 * p.search_border_mm : p.search_border_mm;
  // seed 2.2.2: T' = T + Delta V, B_rect = faceRect(T'), S_rect = searchRect(T').
  // robust_prediction: |V| and Delta' bounded, so one frame cannot push S_rect off the head.
  const Eigen::Vector3d T1 =
      p.robust_prediction
          ? Eigen::Vector3d(h->T_mm + std::min(dt_meas, p.max_prediction_s) *
                                          ClampNorm(h->V_mm_s, p.max_head_speed_mm_s))
          : Eigen::Vector3d(h->T_mm + dt_meas * h->V_mm_s);
  const auto B = FaceRect(camera, T1, p.head_width_mm, p.head_height_mm);
  const auto S = SearchRect(camera, T1, p.head_width_mm, p.head_height_mm, b);
  h->search_rect_px = S ? ClipRect(*S, camera.width_px, camera.height_px) : cv::Rect();
  h->in_view = B && InsideImage(*B, camera.width_px, camera.height_px);
  // body_silhouette: a faceless head shown to stand above a body, measured by its shape below
  // (shape_T2) when its skin fails, is measured while at least half of B_rect lies in the image
  // (someone standing at the view's edge), not only when all of it does.
  const bool by_shape = !(h->since_face_s < p.gamma_face_s) && ShownAboveBody(*h, p);
  const bool at_edge = !h->in_view && by_shape && B &&
                       2 * ClipRect(*B, camera.width_px, camera.height_px).area() >= B->area();
  if (!h->in_view && !at_edge) return invisible();
  const cv::Rect S_rect = h->search_rect_px;

  // seed 2.2.2: J = C_m AND filter(D, T'_z - d, T'_z + d) over S_rect. head_shape_score: also
  // over the template's strips beside and above S_rect (J_rect), which the shape score measures.
  const ExploreTemplate shape = MakeExploreTemplate(camera, p, T1.z());
  const cv::Rect J_rect =
      p.head_shape_score
          ? ClipRect(cv::Rect(S_rect.x - shape.side_margin_px, S_rect.y - shape.top_margin_px,
                              S_rect.width + 2 * shape.side_margin_px,
                              S_rect.height + shape.top_margin_px),
                     camera.width_px, camera.height_px)
          : S_rect;
  // D is read in searchRect(T'') (S2 below, about where searchRect(T') is), in F_rect (in
  // S_rect) and in J_rect where the skin mask is set (HeadJ), each matched before it is read;
  // searchRect(T') with S2's border is matched first, in one piece. With
  // moving_border_search_only that border is not the doubled one of S_rect while the pan/tilt
  // moves: the rest of S_rect is matched only where the skin mask or F_rect needs it.
  const double b2 = p.moving_border_search_only ? p.search_border_mm : b;
  if (b2 == b) {
    EnsureDepth(S_rect);
  } else if (const auto S1 = SearchRect(camera, T1, p.head_width_mm, p.head_height_mm, b2)) {
    EnsureDepth(ClipRect(*S1, camera.width_px, camera.height_px));
  }
  // reseat_wide_band: a state re-seated at the depth its face's width gives (within about 20 %)
  // looks for its skin within that uncertainty until it is measured again.
  const double band = p.reseat_wide_band && h->reseated
                          ? std::max(p.skin_depth_band_mm, p.reseat_band_fraction * T1.z())
                          : p.skin_depth_band_mm;
  cv::Mat J = HeadJ(*h, J_rect, T1.z(), band);

  std::optional<cv::Rect> F;
  if (h->since_face_try_s >= p.face_try_interval_s) {
    F = TryFace(h, S_rect, *B);
    if (F && p.skin_face_model) LearnSkin(h, *F);
  }
  const bool relocated = F.has_value();  // a face detection placed F_rect
  if (F && p.face_size_depth && ReseatAtFaceDepth(h, *F, *B, T1.z(), false)) return;
  const cv::Point2d centre(B->x + (B->width - 1) / 2.0 - J_rect.x,
                           B->y + (B->height - 1) / 2.0 - J_rect.y);
  const cv::Rect within(S_rect.x - J_rect.x, S_rect.y - J_rect.y, S_rect.width, S_rect.height);
  const auto best_shape = [&]() -> std::optional<cv::Rect> {
    ExploreTemplate t = shape;
    t.inner_w_px = B->width;
    t.inner_h_px = B->height;
    auto best = BestHeadShape(J, within, t, centre);
    // shape_below_crown: not hanging further below the head's top in depth than a head does.
    // Only when the rectangle lies below the predicted faceRect: a head sliding down (the depth
    // above it is matched then only).
    if (best && p.shape_below_crown && best->inner_px.y + J_rect.y > B->y) {
      const int lowest = LowestShapeTopPx(T1, *B) - J_rect.y;
      if (best->inner_px.y > std::max(lowest, within.y)) {
        cv::Rect high = within;  // its top row at least
        high.height = std::clamp(lowest - within.y + t.inner_h_px, t.inner_h_px, within.height);
        const auto best_high = BestHeadShape(J, high, t, centre);
        if (best_high && best_high->score > p.explore_match_threshold) best = best_high;
      }
    }
    if (!best) return std::nullopt;
    return best->inner_px + J_rect.tl();
  };
  if (F && p.shape_face_offset && p.head_shape_score) {
    // shape_face_offset: where the shape's rectangle lies relative to the face on this frame.
    if (const auto s = best_shape()) {
      const Eigen::Vector2d offset = CentreOffset(*F, *s, *B);
      if (!(h->since_shape_face_offset_s <= p.shape_face_offset_hold_s)) {  // stale: anew
        const ForgettingAverage<Eigen::Vector2d> none{Eigen::Vector2d::Zero(), false};
        h->shape_face_offset = none;
        h->shape_in_box = none;
      }
      h->shape_face_offset.Add(offset, p.shape_face_offset_alpha);
      h->shape_in_box.Add(ShapeInBox(*s, *B), p.shape_face_offset_alpha);
      h->since_shape_face_offset_s = 0.0;
    }
  }
  // body_silhouette: a faceless head shown to stand above a body, which its skin no longer
  // measures (turned further away, the hair covers the neck), is measured by its shape in depth:
  // the head's box below its top (HeadTopMm), over the pixels within the band of its depth.
  const auto shape_T2 = [&]() -> std::optional<Eigen::Vector3d> {
    if (!by_shape) return std::nullopt;
    const auto top = HeadTopMm(T1);
    if (!top) return std::nullopt;
    const auto fr = FaceRect(camera, Eigen::Vector3d(T1.x(), *top + p.head_height_mm / 2, T1.z()),
                             p.head_width_mm, p.head_height_mm);
    if (!fr) return std::nullopt;
    const cv::Rect r = ClipRect(*fr, camera.width_px, camera.height_px);
    if (r.area() <= 0) return std::nullopt;
    EnsureDepth(r);
    const double band = SilhouetteBand(T1.z());
    return Calc3DPosInBand(depth, camera, r, T1.z() - band, T1.z() + band, p.min_depth_pixels);
  };
  std::optional<Eigen::Vector3d> T2;
  if (!F) {
    // Not tried, or tried and failed: F_rect = maxRect(J, S_rect, width(B_rect), height(B_rect)).
    if (p.head_shape_score) {
      // heed: the rectangle of the best head shape, not the most pixels (neck, shirt).
      F = best_shape();
      if (F && FaceOffsetHolds(*h) &&
          (ShapeInBox(*F, *B) - h->shape_in_box.value).lpNorm<Eigen::Infinity>() <=
              p.shape_face_offset_tolerance) {
        // shape_face_offset: moved to where the face was relative to it, when it lies where it
        // lay then (not on another part of the head's J, where the face's offset is not its).
        const Eigen::Vector2d& o = h->shape_face_offset.value;
        F->x += static_cast<int>(std::lround(o.x() * B->width));
        F->y += static_cast<int>(std::lround(o.y() * B->height));
      }
      if (!F && !(T2 = shape_T2())) return invisible();
    } else {
      const auto best = MaxRect(J, within, B->width, B->height, centre);
      if (best)
        F = best->rect + J_rect.tl();
      else if (!(T2 = shape_T2()))
        return invisible();
    }
  }
  if (!T2) {
    // seed 2.2.2: T'' = calc3DPos(D, F_rect), over J's pixels (params.t2_skin_depth_mask).
    EnsureDepth(*F);
    T2 = p.t2_skin_depth_mask ? Calc3DPos(depth, camera, *F, &J, p.min_depth_pixels, J_rect.tl())
                              : Calc3DPos(depth, camera, *F, nullptr, p.min_depth_pixels);
    if (!T2) T2 = shape_T2();
    if (!T2) return invisible();
  }
  // K = filter(D, T''_z - d_closer, T''_z + d_further); T(t+1) = calc3DPos(D, searchRect(T''), K).
  // moving_border_search_only: the doubled border widens the search (S_rect) only; averaged
  // over it, T would take in more of the neck and shoulders while the unit moves.
  const auto S2 = SearchRect(camera, *T2, p.head_width_mm, p.head_height_mm, b2);
  if (!S2) return invisible();
  EnsureDepth(*S2);
  const auto T_new = Calc3DPosInBand(depth, camera, *S2, T2->z() - p.depth_closer_mm,
                                     T2->z() + p.depth_further_mm, p.min_depth_pixels);
  if (!T_new) return invisible();
  // shape_step_gate: a faceless update does not jump across the ray, away from V-hat's path.
  if (p.shape_step_gate && !relocated && h->age_s >= p.shape_gate_min_age_s &&
      dt_meas <= 1.5 * dt_s) {
    const Eigen::Vector3d off = *T_new - (h->T_mm + dt_meas * h->VHat());
    if (std::hypot(off.x(), off.y()) > p.shape_gate_mm) return invisible();
  }
  // reseat_beyond_map: the horopter offset follows another head (the first in the order, which
  // may be a state from a mismatch nearer than this one), and this head's predicted depth lies
  // outside the main map's disparities: the depth D just gave is a wrong match in the range, not
  // the head's. A face found here gives the depth by its width instead. (When D gives nothing,
  // the state stays where it was predicted, as before.)
  if (relocated && p.face_size_depth && p.reseat_beyond_map && OutsideMainMap(T1.z()) &&
      ReseatAtFaceDepth(h, *F, *B, T1.z(), true))
    return;
  if (p.busy_motion) {
    // busy_motion: T(t+1), averaged over searchRect(T'') in the band K, lies behind the face's
    // skin (T'') by the hair, neck and shoulders; an object held before the face (a glass at the
    // mouth) pulls it forward. Compared with the head's own usual gap, learnt while not busy.
    const double gap = T_new->z() - T2->z();
    // cover_gap_per_posture: the usual gap belongs to the posture it was learnt in; a head that
    // has since moved by more than cover_posture_mm (a person who sat down) learns it anew.
    if (p.cover_gap_per_posture && h->face_gap_mm.initialised &&
        (*T2 - h->face_gap_at_mm).norm() > p.cover_posture_mm)
      h->face_gap_mm = ForgettingAverage<double>{};
    const bool busy = h->since_busy_s <= p.busy_hold_s;
    h->covered = busy && h->face_gap_mm.initialised && gap < h->face_gap_mm.value - p.busy_cover_mm;
    if (h->covered) h->since_covered_s = 0.0;
    // cover_gap_per_posture: learnt where the head stands still (within the relaxed interest
    // bounds), not on the way to a new posture.
    const bool still = WithinVelocityBounds(h->VHat(), p, p.interest_hysteresis);
    if (!busy && (still || !p.cover_gap_per_posture)) {
      h->face_gap_mm.Add(gap, Alpha(p.alpha_v, p.tau_v_s * 10, dt_meas));
      h->face_gap_at_mm = *T2;
    }
  }
  // V(t+1) = (T(t+1) - T(t)) / Delta, Delta in seconds from the timestamps.
  // V(t+1) = (T(t+1) - T(t)) / Delta'. robust_prediction: |V| bounded, and a relocation by a
  // face detection is not motion, so the V that predicts is kept; V-hat still averages every
  // displacement (the drift between face detections and the correction by the next one cancel).
  Eigen::Vector3d V_meas = h->V_mm_s;
  if (dt_meas > 0) V_meas = (*T_new - h->T_mm) / dt_meas;
  if (p.robust_prediction) V_meas = ClampNorm(V_meas, p.max_head_speed_mm_s);
  if (!(p.robust_prediction && relocated)) h->V_mm_s = V_meas;
  // vhat_after_first_update: V-hat's first sample is the step between two updates whose F_rect
  // came from the same source (the exploration's match, a face, the shape): each places a
  // standing head tens of millimetres from the others, which is no velocity. Then every step.
  const int source = relocated ? 1 : 0;
  const bool vhat_sample =
      !p.vhat_after_first_update || h->vhat_sampled || h->last_source == source;
  h->last_source = source;
  if (vhat_sample) h->vhat_sampled = true;
  if (p.velocity_same_source) {
    // heed: V-hat's sample spans the positions of one source (face or shape), so the offset
    // between the two is not taken for motion.
    HeadState::Placed& same = h->placed[relocated ? 1 : 0];
    const double t = frame->timestamp_s, span = t - same.t_s;
    if (same.t_s >= 0 && span > 0 && span <= p.same_source_max_span_s) {
      Eigen::Vector3d v = (*T_new - same.T_mm) / span;
      if (p.robust_prediction) v = ClampNorm(v, p.max_head_speed_mm_s);
      if (vhat_sample) h->V_hat_mm_s.Add(v, Alpha(p.alpha_v, p.tau_v_s, dt_meas));
    } else if (!h->V_hat_mm_s.initialised) {
      h->V_hat_mm_s.Add(V_meas, Alpha(p.alpha_v, p.tau_v_s, dt_meas));
    }
    same.t_s = t;
    same.T_mm = *T_new;
  } else if (vhat_sample) {
    h->V_hat_mm_s.Add(V_meas, Alpha(p.alpha_v, p.tau_v_s, dt_meas));
  }
  h->T_mm = *T_new;
  const bool fit_velocity = p.interest_fit_velocity || p.interest_fit_front;
  if (p.stop_detector || fit_velocity) {
    // heed: the positions of the stop detector's two windows and the interest's fit (the longer).
    const double keep_s = std::max(p.stop_detector ? 2 * p.stop_window_s : 0.0,
                                   fit_velocity ? p.interest_fit_window_s : 0.0);
    h->recent.Add(frame->timestamp_s, h->T_mm, keep_s);
  }
  if (fit_velocity) {
    // interest_fit_velocity: T's slope over the window, unless the newest position lies off
    // the line by more than interest_fit_spread times the window's own scatter: a step out of
    // the noise (a walk that starts) is left to V-hat. interest_fit_front: the same along z.
    const auto fit = h->recent.FitLine(frame->timestamp_s, p.interest_fit_window_s);
    h->V_fit_mm_s.reset();
    h->V_fit_front_mm_s.reset();
    if (p.interest_fit_velocity && fit &&
        fit->newest_off_mm <= p.interest_fit_spread * fit->spread_mm)
      h->V_fit_mm_s = fit->v_mm_s;
    if (p.interest_fit_front && fit &&
        fit->newest_front_off_mm <= p.interest_fit_spread * fit->front_spread_mm)
      h->V_fit_front_mm_s = fit->v_mm_s.z();
  }
  if (p.stop_detector) {  // heed: a stop is told by the last stop_window_s of T (control.h)
    // interest_stop_hold: the walk ended about the middle of the window that told the stop; a
    // stop told again within two windows is the same stop. A head with something held before
    // its face within those windows has not walked: what it held moved T (busy_motion's cover
    // test; a walker's swinging arms make it busy, not covered).
    if (ResettleIfStopped(h, p) && p.interest_stop_hold &&
        !(h->since_stop_s <= 2 * p.stop_window_s) &&
        !(p.busy_motion && h->since_covered_s <= 2 * p.stop_window_s))
      h->since_stop_s = 0.5 * p.stop_window_s;
  }
  h->invisible_s = 0.0;
  h->updated = true;
  h->reseated = false;
  // Motion: count(M_m, faceRect(T(t+1))) > delta_m, only while the pan/tilt is still.
  bool moved = false;  // walker_silhouette: motion in faceRect(T) on this still frame
  if (motion_valid) {
    h->still_seen_s += dt_s;  // background_heads: motion could be seen on this frame
    const auto fr = FaceRect(camera, h->T_mm, p.head_width_mm, p.head_height_mm);
    const bool m = fr && CountInRect(motion_mask, *fr) > p.motion_pixels_min;
    h->m_hat.Add(m ? 1.0 : 0.0, Alpha(p.alpha_m, p.tau_m_s, dt_s));
    if (m) h->since_motion_s = 0.0;
    moved = m;
    if (fr && p.busy_motion) {
      // busy_motion: motion at the head's depth in the region below it, two frames running.
      const cv::Rect zone = ClipRect(
          cv::Rect(fr->x - fr->width, fr->y + fr->height, 3 * fr->width, 3 * fr->height / 2),
          camera.width_px, camera.height_px);
      const bool busy =
          MovingAtDepth(zone, p.busy_motion_fraction * zone.area(),
                        h->T_mm.z() - p.busy_depth_band_mm, h->T_mm.z() + p.busy_depth_band_mm);
      h->busy_frames = busy ? h->busy_frames + 1 : 0;
      if (h->busy_frames >= 2) h->since_busy_s = 0.0;
      if (p.busy_front_motion && FrontMotion(*h, *fr)) h->since_busy_s = 0.0;
    }
  }
  if (p.busy_motion && h->covered) h->since_busy_s = 0.0;  // still held before the face
  // body_silhouette: a faceless state shown to be a head above a body on successive updates.
  // silhouette_interval: a head whose shape is settled (a run of passes has lasted
  // silhouette_confirm_s, or it failed on still frames as long) is tested on the tracker's
  // silhouette frames only, each test standing for the measured updates since the last one
  // (dt_t: their time, dt_still: that of the still ones; without the switch every update is
  // tested, and they are this update's); any other at every update, so a head is counted, and
  // starts to lose the count, when it would be.
  const bool shape_tested = p.body_silhouette && !(h->since_face_s < p.gamma_face_s);
  if (!shape_tested) {
    h->silhouette_wait_s = 0.0;
    h->silhouette_wait_still_s = 0.0;
  } else {
    h->silhouette_wait_s += dt_s;
    if (motion_valid) h->silhouette_wait_still_s += dt_s;
  }
  // walker_silhouette: a head that walks is measured with the looser side strips and counts
  // sooner (params.h).
  // Steadily: V not against the smoothed V-hat (a state that slid back onto the room does not
  // walk).
  const Eigen::Vector3d vhat = h->VHat();
  const bool walking = shape_tested && p.walker_silhouette && moved &&
                       std::hypot(h->V_mm_s.x(), h->V_mm_s.z()) >= p.walker_min_speed_mm_s &&
                       h->V_mm_s.x() * vhat.x() + h->V_mm_s.z() * vhat.z() >= 0;
  // An update not tested breaks a walk as a tested one would (either way walker_s is 0).
  if (shape_tested && !walking) h->walker_s = 0.0;
  // Not one told by its walk: it loses the count at the first still failing update.
  const bool settled = !h->walker_told && (h->silhouette_s >= p.silhouette_confirm_s ||
                                           h->silhouette_fail_s >= p.silhouette_confirm_s);
  if (shape_tested && (!p.silhouette_interval || silhouette_frame || !settled)) {
    const double dt_t = h->silhouette_wait_s, dt_still = h->silhouette_wait_still_s;
    h->silhouette_wait_s = 0.0;
    h->silhouette_wait_still_s = 0.0;
    if (HeadOnBody(*h, walking)) {
      h->silhouette_s += dt_t;
      h->walker_s = walking ? h->walker_s + dt_s : 0.0;  // one walking update: not dt_t
      h->silhouette_fail_s = 0.0;
      // Half a frame's slack: the sums of dt_s reach a multiple of the frame time only nearly.
      const bool walked = walking && h->walker_s >= p.walker_confirm_s - 0.5 * dt_s;
      // Told by its walk: counted first by a walk, and walking on every pass since.
      if (!walking)
        h->walker_told = false;
      else if (walked && !(h->since_silhouette_s < p.gamma_face_s))
        h->walker_told = true;
      if (h->silhouette_s >= p.silhouette_confirm_s || walked) h->since_silhouette_s = 0.0;
    } else {
      h->silhouette_s = 0.0;
      h->walker_s = 0.0;
      // Measured on still frames for silhouette_confirm_s without the shape (a state that
      // drifted from the person onto furniture): no longer shown to be a head.
      h->silhouette_fail_s += dt_still;
      // walker_silhouette: a state told by its walk loses it as quickly as a walk gets it (the
      // walker left the view, the state stays on the room behind).
      // At once when it fails on a still frame without walking on.
      if (h->walker_told
              ? (motion_valid && !walking) || h->silhouette_fail_s >= p.walker_lose_s - 0.5 * dt_s
              : h->silhouette_fail_s >= p.silhouette_confirm_s) {
        h->since_silhouette_s = kNever;
        h->walker_told = false;
      }
    }
  }
}

// body_silhouette: the share of the pixels of the rectangle [x0, x1] x [y0, y1] (millimetres
// from T, at T's depth, camera frame: y down) whose depth lies within band_mm of T's, and of
// those with a depth. D is matched there first; not when less than min_area pixels of the
// rectangle lie in the image (the caller reads only the area then: the region tells nothing).
Tracker::Impl::DepthShare Tracker::Impl::ShareNear(const Eigen::Vector3d& T, double x0_mm,
                                                   double y0_mm, double x1_mm, double y1_mm,
                                                   double band_mm, double min_area) {
  DepthShare s;
  const cv::Rect r = ClipRect(RectFromCorners(camera.Project(T + Eigen::Vector3d(x0_mm, y0_mm, 0)),
                                              camera.Project(T + Eigen::Vector3d(x1_mm, y1_mm, 0))),
                              camera.width_px, camera.height_px);
  s.area = r.area();
  if (s.area <= 0 || s.area < min_area) return s;
  EnsureDepth(r);
  int valid = 0, near = 0;
  for (int y = r.y; y < r.y + r.height; ++y) {
    const float* d = depth.ptr<float>(y);
    for (int x = r.x; x < r.x + r.width; ++x) {
      if (!(d[x] > 0)) continue;
      ++valid;
      if (std::abs(d[x] - T.z()) <= band_mm) ++near;
    }
  }
  s.near = near / double(s.area);
  s.valid = valid / double(s.area);
  return s;
}

// body_silhouette: the depth band around a head: silhouette_band_mm, and at least 1.5 steps of
// the disparity at that depth (z^2 / (f B) a pixel): far away, where a step is longer than the
// band, a wall's noisy depth would fall outside it.
double Tracker::Impl::SilhouetteBand(double z_mm) const {
  return std::max(params.silhouette_band_mm,
                  1.5 * z_mm * z_mm / (camera.fx_px * camera.baseline_mm));
}

// body_silhouette: the top of the head above T (camera frame y, mm): going up from T's row in a
// column one head width wide, the last row of the run in which at least a quarter of the pixels
// lie within the band of T's depth (two rows below that end the run), at most two head heights
// above T. A state measured on the neck (hair, which is not skin, covers the back of the head)
// lies below the head's centre; the head's top does not.
std::optional<double> Tracker::Impl::HeadTopMm(const Eigen::Vector3d& T, bool* at_limit) {
  const TrackerParams& p = params;
  if (!(T.z() > 0)) return std::nullopt;
  const double band = SilhouetteBand(T.z());
  const cv::Rect r = ClipRect(
      RectFromCorners(
          camera.Project(T + Eigen::Vector3d(-p.head_width_mm / 2, -2 * p.head_height_mm, 0)),
          camera.Project(T + Eigen::Vector3d(p.head_width_mm / 2, 0, 0))),
      camera.width_px, camera.height_px);
  if (r.width <= 0 || r.height <= 0) return std::nullopt;
  EnsureDepth(r);
  int top = RunEnd(r.y + r.height - 1, -1, r.y, r.y + r.height - 1, [&](int y) {
    const float* d = depth.ptr<float>(y);
    int near = 0;
    for (int x = r.x; x < r.x + r.width; ++x) near += d[x] > 0 && std::abs(d[x] - T.z()) <= band;
    return 4 * near >= r.width;
  });
  if (top < 0) return std::nullopt;
  if (at_limit) *at_limit = top == r.y;  // two head heights above T, or the image's top row
  // The matcher's window spreads a near surface by half its side over what lies behind it.
  if (matched) top += p.stereo_window_px / 2;
  return (top - camera.cy_px) * T.z() / camera.fy_px;
}

// shape_below_crown: the lowest image row at which the top of the head-shaped F_rect of a head
// predicted at T1 (B: faceRect(T1)) may lie: crown_drop_heights of B's height below the top of
// the head found in depth. INT_MAX (no bound) when depth shows no top below the limit of the
// search (far away the band of depth takes in the wall behind the head).
int Tracker::Impl::LowestShapeTopPx(const Eigen::Vector3d& T1, const cv::Rect& B) {
  bool at_limit = false;
  const auto top = HeadTopMm(T1, &at_limit);
  if (!top || at_limit) return std::numeric_limits<int>::max();
  const double v = camera.Project(Eigen::Vector3d(T1.x(), *top, T1.z())).y();
  return static_cast<int>(std::lround(v + params.crown_drop_heights * B.height));
}

// silhouette_box_at_edge: one side of a head below its top top_mm (the image column of its
// boundary): going from T's column leftwards (`left`) or rightwards over the rows of the head's
// widest part (0.2-0.6 head heights below the top), the last column of the run in which at least
// half of the rows lie within the band of T's depth (two columns below that end the run), at
// most a head width from T. The caller takes the side away from an image edge the head reaches.
std::optional<double> Tracker::Impl::HeadSideU(const Eigen::Vector3d& T, double top_mm, bool left) {
  const TrackerParams& p = params;
  if (!(T.z() > 0)) return std::nullopt;
  const double band = SilhouetteBand(T.z());
  const double u0 = camera.Project(T).x();
  const double w_px = camera.PixelsAt(p.head_width_mm, T.z());
  const int y0 = static_cast<int>(
      std::lround(camera.cy_px + camera.fy_px * (top_mm + 0.2 * p.head_height_mm) / T.z()));
  const int y1 = static_cast<int>(
      std::lround(camera.cy_px + camera.fy_px * (top_mm + 0.6 * p.head_height_mm) / T.z()));
  const int x_from = static_cast<int>(std::lround(u0));
  const int x_to = static_cast<int>(std::lround(left ? u0 - w_px : u0 + w_px));
  const cv::Rect r = ClipRect(RectFromCorners(Eigen::Vector2d(std::min(x_from, x_to), y0),
                                              Eigen::Vector2d(std::max(x_from, x_to), y1)),
                              camera.width_px, camera.height_px);
  if (r.width <= 0 || r.height <= 0) return std::nullopt;
  EnsureDepth(r);
  const int side =
      RunEnd(left ? r.x + r.width - 1 : r.x, left ? -1 : 1, r.x, r.x + r.width - 1, [&](int x) {
        int near = 0;
        for (int y = r.y; y < r.y + r.height; ++y) {
          const float d = depth.ptr<float>(y)[x];
          near += d > 0 && std::abs(d - T.z()) <= band;
        }
        return 2 * near >= r.height;
      });
  if (side < 0) return std::nullopt;
  return static_cast<double>(side) + (left ? -0.5 : 0.5);
}

// body_silhouette: the head-and-shoulders test on this update's T (params.h). Each region must
// lie in the image for at least half of its area: a head at the image's edge shows nothing.
bool Tracker::Impl::HeadOnBody(const HeadState& h, bool walking) {
  const TrackerParams& p = params;
  const Eigen::Vector3d& T = h.T_mm;
  if (!(T.z() > 0)) return false;
  const double W = p.head_width_mm, H = p.head_height_mm, band = SilhouetteBand(T.z());
  // A state below (or on) a head that shows a face, at its depth, is that person's neck or body.
  for (const HeadState& k : heads)
    if (&k != &h && k.since_face_s < p.gamma_face_s && std::abs(k.T_mm.x() - T.x()) < W &&
        T.y() - k.T_mm.y() > -H && T.y() - k.T_mm.y() < 3 * H &&
        std::abs(k.T_mm.z() - T.z()) < band)
      return false;
  const auto full = [&](double w_mm, double h_mm) {
    return 0.5 * camera.PixelsAt(w_mm, T.z()) * camera.PixelsAt(h_mm, T.z());
  };
  const auto in_image = [&](const DepthShare& s, double w_mm, double h_mm) {
    return s.area >= full(w_mm, h_mm);
  };
  const auto free = [&](const DepthShare& s, double w_mm, double h_mm) {
    return in_image(s, w_mm, h_mm) && s.valid >= 0.5 && s.near <= p.silhouette_free_max * s.valid;
  };
  // The regions in turn, each matched only when the ones before pass and only when enough of
  // it lies in the image to tell (the matcher's disparity in a region does not depend on which
  // regions were matched, so skipping one changes nothing else): the body below, the strips
  // beside, the strip above.
  const DepthShare body = ShareNear(T, -W, H, W, 2.5 * H, band, full(2 * W, 1.5 * H));
  if (!(body.area >= full(2 * W, 1.5 * H) && body.near >= p.silhouette_body_min)) return false;
  // A side strip outside the image (the head at its edge) tells nothing; the other must be free.
  // walker_silhouette: while the head walks, neither does one with too little depth (params.h).
  const auto tells = [&](const DepthShare& s) {
    return in_image(s, W, 0.75 * H) && !(walking && s.valid < 0.5);
  };
  // The right strip is not matched when the left one tells and is not free (no sides then).
  const DepthShare left =
      ShareNear(T, -2.25 * W, -0.75 * H, -1.25 * W, 0.0, band, full(W, 0.75 * H));
  const bool left_in = tells(left);
  if (left_in && !free(left, W, 0.75 * H)) return false;
  const DepthShare right =
      ShareNear(T, 1.25 * W, -0.75 * H, 2.25 * W, 0.0, band, full(W, 0.75 * H));
  const bool right_in = tells(right);
  const bool sides = (left_in || right_in) && (!right_in || free(right, W, 0.75 * H));
  if (!sides) return false;
  // walker_silhouette: the strip above, outside the image (a walker near the robot) or with too
  // little depth, tells nothing either, while a side strip tells and is free.
  const DepthShare above =
      ShareNear(T, -0.75 * W, -2.5 * H, 0.75 * W, -1.5 * H, band, full(1.5 * W, H));
  return free(above, 1.5 * W, H) ||
         (walking && (!in_image(above, 1.5 * W, H) || above.valid < 0.5));
}

// busy_front_motion: motion before the body below the head, on this (still) frame. The body
// sways and changes its pose at its own depth; a hand raising something is nearer. The region
// reaches lower than busy_motion's (the hand enters the view from below), and the count needed
// is a fraction of busy_motion's region before clipping, so it does not shrink with the image.
bool Tracker::Impl::FrontMotion(const HeadState& h, const cv::Rect& fr) {
  const TrackerParams& p = params;
  const cv::Rect region =
      ClipRect(cv::Rect(fr.x - fr.width, fr.y + fr.height, 3 * fr.width,
                        static_cast<int>(std::lround(p.busy_front_heights * fr.height))),
               camera.width_px, camera.height_px);
  const double need = std::max(1.0, p.busy_front_fraction * 3 * fr.width * (3 * fr.height / 2));
  return MovingAtDepth(region, need, h.T_mm.z() - p.busy_depth_band_mm,
                       h.T_mm.z() - p.busy_front_mm);
}

// busy_motion, busy_front_motion: at least `need` pixels of `region` move (M_m) with D in
// [z_lo_mm, z_hi_mm]. A change of the light moves the whole image: the region must also move at
// least three times as much of itself as the whole frame does.
bool Tracker::Impl::MovingAtDepth(const cv::Rect& region, double need, double z_lo_mm,
                                  double z_hi_mm) {
  // A region clipped to nothing (the head at the image's bottom edge) shows no motion: with
  // need = a fraction of its area = 0 it would otherwise count as busy on every frame.
  if (region.area() <= 0) return false;
  const int in_region = CountInRect(motion_mask, region);
  if (in_region < need || in_region < 3.0 * region.area() * MotionPixels() / motion_mask.total())
    return false;
  // D is read only where M_m is set.
  EnsureMaskDepth(motion_mask(region), region.tl());
  cv::Mat moving = FilterDepth(depth, region, z_lo_mm, z_hi_mm);
  cv::bitwise_and(moving, motion_mask(region), moving);
  return cv::countNonZero(moving) >= need;
}

// explore_motion_depth: C_m AND M_m (a moving head shows its skin moving), without the pixels
// of each head state's searchRect, nor those of the column below its faceRect (five faceRect
// widths down to the image's bottom: its body, arms and hands) at its depth or behind it, each
// counted in the bin of the cycle's depth nearest its D. The bin with the most, when it holds
// explore_motion_min_pixels.
std::optional<double> Tracker::Impl::MotionDepth() {
  const TrackerParams& p = params;
  if (!motion_valid || depths.empty() || MotionPixels() < p.explore_motion_min_pixels)
    return std::nullopt;
  cv::bitwise_and(skin_mask, motion_mask, moving_skin);
  const int w = camera.width_px, hgt = camera.height_px;
  auto clear = [&](const cv::Rect& r) {
    const cv::Rect c = ClipRect(r, w, hgt);
    if (c.area() > 0) moving_skin(c).setTo(0);
  };
  struct Column {
    cv::Rect r;
    float z_min_mm;
  };
  std::vector<Column> columns;
  for (const HeadState& h : heads) {
    if (const auto s =
            SearchRect(camera, h.T_mm, p.head_width_mm, p.head_height_mm, p.search_border_mm))
      clear(*s);
    if (const auto fr = FaceRect(camera, h.T_mm, p.head_width_mm, p.head_height_mm)) {
      const cv::Rect c =
          ClipRect(cv::Rect(fr->x - 2 * fr->width, fr->y, 5 * fr->width, hgt - fr->y), w, hgt);
      if (c.area() > 0)
        columns.push_back({c, static_cast<float>(h.T_mm.z() - p.busy_depth_band_mm)});
    }
  }
  if (cv::countNonZero(moving_skin) < p.explore_motion_min_pixels) return std::nullopt;
  // D for these pixels: the main map holds only the horopter's 48 disparities, and a head farther
  // or nearer than that aliases into it; so our matcher's D here is the half-resolution map at
  // offset 0 (96 full-resolution disparities: every depth from about 0.55 m), matched on the
  // tiles of these pixels only, each of its pixels counting for the four it stands for. D given
  // with the frame is read as it is.
  const cv::Mat* z_map = &depth;
  cv::Mat mask = moving_skin;
  int weight = 1, scale = 1;
  if (matched) {
    const CameraModel cam = HalfResolution(camera);
    cv::resize(moving_skin, half_mask, cv::Size(cam.width_px, cam.height_px), 0, 0,
               cv::INTER_NEAREST);
    MatchCoarseOn(half_mask, 0, cam);
    z_map = &coarse_depth;
    mask = half_mask;
    weight = 4;
    scale = 2;
  }
  motion_bins.assign(depths.size(), 0);
  const double lo = depths.front(), step = p.explore_step_mm;
  for (int y = 0; y < mask.rows; ++y) {
    const std::uint8_t* m = mask.ptr<std::uint8_t>(y);
    const float* z = z_map->ptr<float>(y);
    for (int x = 0; x < mask.cols; ++x) {
      if (m[x] == 0 || !(z[x] > 0)) continue;
      const cv::Point q(x * scale, y * scale);
      if (std::any_of(columns.begin(), columns.end(),
                      [&](const Column& c) { return z[x] >= c.z_min_mm && c.r.contains(q); }))
        continue;
      const long i = std::lround((z[x] - lo) / step);
      if (i >= 0 && i < static_cast<long>(motion_bins.size())) motion_bins[i] += weight;
    }
  }
  const auto best = std::max_element(motion_bins.begin(), motion_bins.end());
  if (*best < p.explore_motion_min_pixels) return std::nullopt;
  return depths[best - motion_bins.begin()];
}

int Tracker::Impl::Explore(double r) {
  const TrackerParams& p = params;
  const double lo = r - p.explore_band_mm, hi = r + p.explore_band_mm;
  // Horopter (explore.h): use the main map when r's disparity lies in its range, else a coarse
  // half-resolution matcher centred on r's slice.
  const double d_r = camera.DisparityPx(r);
  const bool coarse =
      matched && !(d_r >= horopter_offset && d_r < horopter_offset + main_matcher.disparities());
  CameraModel cam = camera;
  cv::Mat skin_r, depth_r;
  int min_pixels = p.min_depth_pixels;
  if (coarse) {
    cam = HalfResolution(camera);
    const int offset =
        std::max(0, static_cast<int>(std::lround(d_r / 2 - coarse_matcher.disparities() / 2.0)));
    cv::resize(skin_mask, skin_r, cv::Size(cam.width_px, cam.height_px), 0, 0, cv::INTER_NEAREST);
    // Matched in regions (stereo_matcher.h), with the whole frame's values there: J below is 0
    // wherever skin_r is, and MeasureCandidate matches each match's searchRect before reading it.
    MatchCoarseOn(skin_r, offset, cam);
    depth_r = coarse_depth;
    min_pixels = std::max(1, min_pixels / 4);
  } else {
    EnsureSkinDepth();  // J below is 0 wherever there is no skin
    skin_r = skin_mask;
    depth_r = depth;
  }
  // seed 2.2.3: J = C_m AND filter(D, r - delta_r, r + delta_r).
  cv::Mat J;
  const cv::Rect box = FilterDepthMasked(depth_r, skin_r, lo, hi, &J);
  const ExploreTemplate t = MakeExploreTemplate(cam, p, r);
  const std::vector<ExploreMatch> matches = FindHeadMatches(J, t, p.explore_match_threshold, box);
  // skin_face_model: no head of the fixed bounds here: a face on a candidate blob may make one.
  // explore_after_turn: the extra depths make heads of the fixed bounds only (the face search's
  // tries keep their own schedule).
  const bool seed_face = !coarse && p.skin_face_model && SeedTryDue() && !turn_extra_exploring;
  if (matches.empty() && seed_face) return SeedFromFace(r, t);
  const Eigen::Isometry3d X_PL_now = X_PL(rig, frame->pantilt.pan_rad, frame->pantilt.tilt_rad);
  // background_surface_test: where one pixel of disparity spans more than delta_r, the match must
  // also stand out on the skin mask within that span (a surface fills the strips as well).
  cv::Mat wide_integral;
  if (p.background_surface_test && !matches.empty()) {
    const double k = p.surface_disparity_px;
    if (r * r / (cam.fx_px * cam.baseline_mm) * k > p.explore_band_mm) {
      // J's depths [r - delta_r, r + delta_r] widened by k pixels of disparity on either side.
      const double d_near = cam.DisparityPx(std::max(1.0, r - p.explore_band_mm)) + k;
      const double d_far = cam.DisparityPx(r + p.explore_band_mm) - k;
      const double z_far = d_far > 0 ? cam.DepthMm(d_far) : std::numeric_limits<double>::max();
      cv::Mat W = FilterDepth(depth_r, cv::Rect(0, 0, depth_r.cols, depth_r.rows),
                              cam.DepthMm(d_near), z_far);
      cv::bitwise_and(W, skin_r, W);
      cv::min(W, 1, W);
      cv::integral(W, wide_integral, CV_32S);
    }
  }
  int created = 0;
  for (const ExploreMatch& m : matches) {
    const auto c = MeasureCandidate(m, depth_r, cam, J, min_pixels,
                                    coarse ? DepthMap::kCoarse : DepthMap::kMain, X_PL_now);
    if (!c) continue;
    // background_heads, background_surface_test: no head at a background place, nor on a
    // surface, unless motion or a face is seen there.
    const bool surface = !wide_integral.empty() &&
                         !(ExploreScore(wide_integral, depth_r.cols, depth_r.rows, m.inner_px.x,
                                        m.inner_px.y, t) > p.explore_match_threshold);
    const bool background = p.background_heads && OnBackground(c->T, X_PL_now);
    if ((surface || background) && !MovingAt(c->T, c->face_rect) && !FaceAt(*c)) continue;
    // explore_after_turn: the extra depths make no head in the column of a person measured now
    // (their neck, chest, or the head above a state that slid down onto the body).
    if (turn_extra_exploring && InPersonsColumn(c->T)) continue;
    AddHead(c->T);
    ++created;
  }
  // skin_seed_at_every_depth: the heads of the fixed bounds here (a dark-skinned person's hand
  // or body, where highlights pass the bounds) do not keep the face search from this depth; its
  // candidate blobs exclude every head state, those just created included.
  if (seed_face && p.skin_seed_at_every_depth) created += SeedFromFace(r, t);
  return created;
}

// explore_after_turn: T lies within a head width across, beta_z_mm in depth and three head heights
// up or down of a head state measured lately (reported) that counts as a person (a face, or its
// shape with body_silhouette, within gamma_face_s).
bool Tracker::Impl::InPersonsColumn(const Eigen::Vector3d& T) const {
  const TrackerParams& p = params;
  for (const HeadState& h : heads) {
    if (h.invisible_s > p.report_invisible_max_s) continue;
    if (!(std::min(h.since_face_s, h.since_silhouette_s) < p.gamma_face_s)) continue;
    const Eigen::Vector3d d = T - h.T_mm;
    if (std::abs(d.x()) < p.head_width_mm && std::abs(d.z()) < p.beta_z_mm &&
        std::abs(d.y()) < 3 * p.head_height_mm)
      return true;
  }
  return false;
}

// seed 2.2.3: the head a match stands for, as the updating process measures it: T'' from J's
// pixels in the match, then T = calc3DPos(D, searchRect(T''), K); nullopt when it cannot be
// measured, lies where a head state already is (faceRects intersect, or within delta_q), or at a
// height the controlling process would remove at once (2.2.4). `map`: depth_r is the main map
// or the exploration's coarse one, each matched where it is read.
std::optional<Tracker::Impl::Candidate> Tracker::Impl::MeasureCandidate(
    const ExploreMatch& m, const cv::Mat& depth_r, const CameraModel& cam, const cv::Mat& J,
    int min_pixels, DepthMap map, const Eigen::Isometry3d& X_PL_now) {
  const TrackerParams& p = params;
  const auto T2 = Calc3DPos(depth_r, cam, m.inner_px, &J, min_pixels);
  if (!T2) return std::nullopt;
  const auto S2 = SearchRect(cam, *T2, p.head_width_mm, p.head_height_mm, p.search_border_mm);
  if (!S2) return std::nullopt;
  if (map == DepthMap::kMain) EnsureDepth(*S2);
  if (map == DepthMap::kCoarse) EnsureCoarseDepth(*S2, cam);
  const auto T = Calc3DPosInBand(depth_r, cam, *S2, T2->z() - p.depth_closer_mm,
                                 T2->z() + p.depth_further_mm, min_pixels);
  if (!T) return std::nullopt;
  const auto fr = FaceRect(camera, *T, p.head_width_mm, p.head_height_mm);
  if (!fr || Known(*T, *fr)) return std::nullopt;
  const double height = HeightAboveFloorMm(rig, X_PL_now * *T);
  if (height < p.min_head_height_mm || height > p.max_head_height_mm) return std::nullopt;
  return Candidate{*T, *S2, *fr};
}

// seed 2.2.2's detectFace(I, S_rect), or the oracle's faces when the frame carries them.
std::optional<cv::Rect> Tracker::Impl::DetectFace(const cv::Rect& S_rect, const cv::Rect& B) {
  return frame->known_faces ? faces.SelectKnown(*frame->known_faces, S_rect, B)
                            : faces.Detect(grey, S_rect, B, frame->left_bgr);
}

bool Tracker::Impl::Known(const Eigen::Vector3d& T, const cv::Rect& fr) const {
  for (const HeadState& h : heads) {
    const auto hr = FaceRect(camera, h.T_mm, params.head_width_mm, params.head_height_mm);
    if ((hr && (*hr & fr).area() > 0) || (h.T_mm - T).norm() < params.merge_distance_mm)
      return true;
  }
  return false;
}

void Tracker::Impl::AddHead(const Eigen::Vector3d& T) {
  const TrackerParams& p = params;
  HeadState h;
  h.id = next_id++;
  h.T_mm = T;
  h.V_hat_mm_s.Add(Eigen::Vector3d::Zero(), p.alpha_v);  // V-hat_0 = V_0 = 0 at creation
  if (p.interest_evidence) h.f_hat.Add(0.0, p.alpha_f);  // f-hat_0 = 0: faces must accumulate
  h.since_face_try_s = kNever;                           // never tried: the first update tries
  h.born_P_mm = X_PL(rig, frame->pantilt.pan_rad, frame->pantilt.tilt_rad) * T;
  if (p.reidentify_heads) {
    h.born_t_s = frame->timestamp_s;
    h.reid_open = true;
    if (const auto c = MeasureChest(frame->left_bgr, camera, T, p)) h.chest.Add(*c);
    TryReidentify(&h, X_PL(rig, frame->pantilt.pan_rad, frame->pantilt.tilt_rad));
  }
  heads.push_back(h);
}

// reidentify_heads: a removed head state that counted as a person becomes a dormant record.
void Tracker::Impl::LoseHead(const HeadState& h, const Eigen::Isometry3d& X) {
  // body_silhouette: a head shown to stand above a body counts as a person too.
  // A state that took a person's id and was lost before it showed evidence keeps that id too.
  const bool silhouette =
      ShownAboveBody(h, params) || (params.body_silhouette && h.claimed.has_value());
  if (!(h.since_face_s < params.gamma_face_s) && !silhouette) return;
  const double t = frame->timestamp_s;
  DormantHead d;
  d.id = h.id;
  d.lost_t_s = t - h.invisible_s;
  d.p_P_mm = X * h.T_mm;
  d.v_P_mm_s = X.linear() * h.V_mm_s;
  d.height_mm = HeightAboveFloorMm(rig, d.p_P_mm);
  d.face_t_s = t - h.since_face_s;
  d.chest = h.chest;
  d.skin_model = h.skin_model;
  reid.Lose(d);
}

// reidentify_heads: a new head state that matches a dormant record takes its id, its last face
// and its skin model (reid.h).
void Tracker::Impl::TryReidentify(HeadState* h, const Eigen::Isometry3d& X) {
  ReidQuery q;
  q.born_t_s = h->born_t_s;
  q.p_P_mm = X * h->T_mm;
  q.height_mm = HeightAboveFloorMm(rig, q.p_P_mm);
  q.chest = &h->chest;
  DormantHead d;
  if (!reid.Claim(q, frame->timestamp_s, &d)) return;
  h->id = d.id;
  h->since_face_s = std::min(h->since_face_s, frame->timestamp_s - d.face_t_s);
  if (!h->skin_model) h->skin_model = d.skin_model;
  if (!h->chest.Known()) h->chest = d.chest;
  h->reid_open = false;
  if (params.body_silhouette) h->claimed = std::move(d);
}

// reidentify_heads, after the updating process: each measured head's chest colour; a new head
// state still open tries the dormant records, for the last time at its first face or once it is
// reid_decide_s old.
void Tracker::Impl::Reidentify() {
  const double t = frame->timestamp_s;
  reid.Expire(t);
  const Eigen::Isometry3d X = X_PL(rig, frame->pantilt.pan_rad, frame->pantilt.tilt_rad);
  for (HeadState& h : heads) {
    if (!h.updated) continue;
    if (const auto c = MeasureChest(frame->left_bgr, camera, h.T_mm, params)) h.chest.Add(*c);
    if (h.age_s > params.reid_decide_s) h.reid_open = false;
    if (!h.reid_open) continue;
    if (!reid.dormant().empty()) TryReidentify(&h, X);
    if (h.face_found) h.reid_open = false;
  }
}

// skin_face_model: a face whose cheeks the fixed bounds mostly reject (very light or very dark
// skin) teaches its head a skin model; a face the fixed bounds accept needs none.
void Tracker::Impl::LearnSkin(HeadState* h, const cv::Rect& face) {
  const cv::Rect patch = FaceSkinPatch(face, camera.width_px, camera.height_px);
  if (patch.area() <= 0) return;
  if (CountInRect(skin_mask, patch) * 2 >= patch.area()) return;
  const auto m = LearnFaceSkinModel(frame->left_bgr, face);
  if (m) h->skin_model = *m;
}

// skin_face_model: the face search on candidate blobs runs at most once per
// skin_model_seed_interval_s.
bool Tracker::Impl::SeedTryDue() const {
  return frame->timestamp_s - last_seed_try_s >= params.skin_model_seed_interval_s;
}

// skin_face_model: the head-shaped blob of the candidate mask at depth r that is nearest to a
// head, if no head state is there, is tried for a face (one try per skin_model_seed_interval_s);
// a face creates the head with the skin model learned from it.
int Tracker::Impl::SeedFromFace(double r, const ExploreTemplate& t, const Eigen::Vector3d* near_P) {
  const TrackerParams& p = params;
  if (!candidate_done) {
    SkinCandidateMask(frame->left_bgr, p.skin_candidate_hue_max_deg, p.skin_candidate_sat_min,
                      p.skin_candidate_val_min, &candidate_mask);
    EnsureMaskDepth(candidate_mask);
    candidate_done = true;
  }
  cv::Mat J;
  const cv::Rect box =
      FilterDepthMasked(depth, candidate_mask, r - p.explore_band_mm, r + p.explore_band_mm, &J);
  const Eigen::Isometry3d X = X_PL(rig, frame->pantilt.pan_rad, frame->pantilt.tilt_rad);
  const std::vector<ExploreMatch> matches = FindHeadMatches(J, t, p.explore_match_threshold, box);
  // One candidate tried for a face (c: the blob's, or the place's; q: its place in P).
  auto try_candidate = [&](const Candidate* c, const Eigen::Vector3d& q) -> int {
    last_seed_try_s = frame->timestamp_s;
    // seed_revisit_blobs: a blob tried again may be the body below a turned face (its head
    // neither in the fixed mask nor a blob at this depth): the face is looked for above it too.
    cv::Rect S_wide = c->search_rect;
    if (near_P) {
      // seed_revisit_chest: a chest's blob lies about three head heights below the face.
      const double up_mm =
          p.head_height_mm * (p.seed_revisit_chest ? p.seed_revisit_up_heads : 1.0);
      const int up = static_cast<int>(std::lround(camera.fy_px * up_mm / c->T.z()));
      S_wide = cv::Rect(S_wide.x, S_wide.y - up, S_wide.width, S_wide.height + up);
    }
    const cv::Rect S = ClipRect(S_wide, camera.width_px, camera.height_px);
    std::optional<cv::Rect> face = DetectFace(S, c->face_rect);
    // seed_profile_faces: a face turned from the robot (the frontal cascade misses it beyond
    // about 30 degrees) makes its head as a frontal one does; updates find it by profile_faces.
    if (!face && p.seed_profile_faces && p.profile_faces && !frame->known_faces)
      face = faces.DetectProfile(grey, S, c->face_rect);
    if (!face && p.seed_revisit_blobs && !near_P &&
        !(p.background_heads && OnBackground(c->T, X))) {
      // seed_revisit_blobs: this place is tried again (a known place keeps its first try's time).
      const double now = frame->timestamp_s;
      auto it = std::find_if(pending_blobs.begin(), pending_blobs.end(), [&](const PendingBlob& b) {
        return (b.p_P_mm - q).norm() <= p.head_width_mm;
      });
      if (it != pending_blobs.end()) {
        it->last_try_s = now;
      } else {
        if (static_cast<int>(pending_blobs.size()) >= p.seed_revisit_max)
          pending_blobs.erase(pending_blobs.begin());
        pending_blobs.push_back({q, now, now});
      }
    }
    if (!face) return 0;
    // skin_seed_at_every_depth: the face must be as wide as a face at the blob's depth (within
    // face_depth_tolerance): a blob at a wrong depth (a stereo mismatch) whose search region
    // holds a face farther away or nearer makes no head there.
    if (p.skin_seed_at_every_depth) {
      const double ratio = face->width / (c->face_rect.width * p.face_width_ratio);
      if (ratio < 1.0 / p.face_depth_tolerance || ratio > p.face_depth_tolerance) return 0;
    }
    const auto model = LearnFaceSkinModel(frame->left_bgr, *face);
    if (!model) return 0;
    if (near_P) {
      // The head where the face is, at the blob's depth.
      AddHead(
          camera.BackProject(face->x + 0.5 * face->width, face->y + 0.5 * face->height, c->T.z()));
    } else {
      AddHead(c->T);
    }
    heads.back().skin_model = *model;
    heads.back().made_by_face = true;
    // seed_face_counts: the face that made the head is a face seen on it.
    if (p.seed_face_counts) heads.back().since_face_s = 0.0;
    return 1;
  };
  // seed_revisit_blobs: a place tried lately without a face waits for its turn while the depth
  // has another blob to try; with none, it is tried as before (pass 1).
  bool skipped = false;
  for (int pass = 0; pass < (p.seed_revisit_blobs && !near_P ? 2 : 1); ++pass) {
    if (pass == 1 && !skipped) break;
    for (const ExploreMatch& m : matches) {
      const auto c = MeasureCandidate(m, depth, camera, J, p.min_depth_pixels, DepthMap::kMain, X);
      if (!c) continue;
      const Eigen::Vector3d q = X * c->T;
      if (near_P && (q - *near_P).norm() > p.head_width_mm) continue;  // not the blob revisited
      if (pass == 0 && p.seed_revisit_blobs && !near_P &&
          std::any_of(pending_blobs.begin(), pending_blobs.end(), [&](const PendingBlob& b) {
            return (b.p_P_mm - q).norm() <= p.head_width_mm &&
                   frame->timestamp_s - b.last_try_s < p.seed_revisit_gap_s;
          })) {
        skipped = true;
        continue;
      }
      return try_candidate(&*c, q);
    }
  }
  // seed_revisit_at_place: no blob of the loose mask at the place revisited matches the head
  // template now (a chest's blob is noisy): the face is looked for at the place itself.
  if (near_P && p.seed_revisit_at_place) {
    Candidate c;
    c.T = X.inverse() * *near_P;
    const auto S = SearchRect(camera, c.T, p.head_width_mm, p.head_height_mm, p.search_border_mm);
    const auto B = FaceRect(camera, c.T, p.head_width_mm, p.head_height_mm);
    if (!(c.T.z() > 0) || !S || !B) return 0;
    c.search_rect = ClipRect(*S, camera.width_px, camera.height_px);
    c.face_rect = *B;
    return try_candidate(&c, *near_P);
  }
  return 0;
}

// seed_revisit_blobs: the pending blob tried longest ago is tried again at its place (when it
// lies in the image and on the main map's depths); places older than seed_revisit_s, or where
// a head state now is, are dropped.
void Tracker::Impl::RevisitBlob() {
  const TrackerParams& p = params;
  const double t = frame->timestamp_s;
  const Eigen::Isometry3d X = X_PL(rig, frame->pantilt.pan_rad, frame->pantilt.tilt_rad);
  const Eigen::Isometry3d X_LP = X.inverse();
  pending_blobs.erase(std::remove_if(pending_blobs.begin(), pending_blobs.end(),
                                     [&](const PendingBlob& b) {
                                       if (t - b.first_t_s > p.seed_revisit_s) return true;
                                       const Eigen::Vector3d q = X_LP * b.p_P_mm;
                                       return std::any_of(
                                           heads.begin(), heads.end(), [&](const HeadState& h) {
                                             return (h.T_mm - q).norm() <= p.head_width_mm;
                                           });
                                     }),
                      pending_blobs.end());
  PendingBlob* pick = nullptr;
  double pick_z = 0.0;  // the pick's depth in L
  for (PendingBlob& b : pending_blobs) {
    const Eigen::Vector3d q = X_LP * b.p_P_mm;
    if (!(q.z() > 0)) continue;
    const double d = camera.DisparityPx(q.z());
    if (!(d >= horopter_offset && d < horopter_offset + main_matcher.disparities())) continue;
    const auto fr = FaceRect(camera, q, p.head_width_mm, p.head_height_mm);
    if (!fr || (ClipRect(*fr, camera.width_px, camera.height_px).area() < fr->area())) continue;
    if (t - b.last_try_s < p.seed_revisit_gap_s) continue;
    // seed_revisit_nearest: a place nearer by more than beta_z goes first (ordering.h).
    if (!pick || RevisitBefore(q.z(), b.last_try_s, pick_z, pick->last_try_s, p)) {
      pick = &b;
      pick_z = q.z();
    }
  }
  if (!pick) return;
  pick->last_try_s = t;
  const Eigen::Vector3d q_P = pick->p_P_mm;
  const double z = (X_LP * q_P).z();
  SeedFromFace(z, MakeExploreTemplate(camera, p, z), &q_P);
}

// background_heads: a head state measured over background_after_s of still frames without a
// face or motion is background (a person shows a face, frontal or profile, or moves).
bool Tracker::Impl::BackgroundHead(const HeadState& h) const {
  // body_silhouette: a head shown to stand above a body is not background.
  if (ShownAboveBody(h, params)) return false;
  return h.updated && !std::isfinite(h.since_face_s) && !std::isfinite(h.since_motion_s) &&
         h.still_seen_s >= params.background_after_s;
}

// background_heads: background head states are removed, and the places where they were created
// and last measured remembered (base frame P); motion seen at a place's depth forgets it.
void Tracker::Impl::RemoveBackgroundHeads(int* removed) {
  const TrackerParams& p = params;
  const double t = frame->timestamp_s;
  const Eigen::Isometry3d X = X_PL(rig, frame->pantilt.pan_rad, frame->pantilt.tilt_rad);
  const Eigen::Isometry3d X_LP = X.inverse();
  background.erase(std::remove_if(background.begin(), background.end(),
                                  [&](const BackgroundPlace& b) {
                                    if (t - b.t_s > p.background_memory_s) return true;
                                    if (!motion_valid) return false;
                                    const Eigen::Vector3d q = X_LP * b.p_P_mm;
                                    const auto fr =
                                        FaceRect(camera, q, p.head_width_mm, p.head_height_mm);
                                    return fr && MovingAt(q, *fr);
                                  }),
                   background.end());
  const auto bg = std::stable_partition(heads.begin(), heads.end(),
                                        [&](const HeadState& h) { return !BackgroundHead(h); });
  *removed += static_cast<int>(heads.end() - bg);
  // body_silhouette: a background state that took a lost person's id gives the record back.
  if (p.body_silhouette && p.reidentify_heads)
    for (auto it = bg; it != heads.end(); ++it)
      if (it->claimed) reid.Lose(*it->claimed);
  constexpr std::size_t kMaxPlaces = 64;
  for (auto it = bg; it != heads.end(); ++it)
    for (const Eigen::Vector3d& q : {it->born_P_mm, Eigen::Vector3d(X * it->T_mm)}) {
      if (background.size() >= kMaxPlaces) background.erase(background.begin());
      background.push_back({q, t});
    }
  heads.erase(bg, heads.end());
}

// background_heads: motion (M_m, a still frame) at p_L's depth in face_rect, more than delta_m
// pixels of it, as a head's motion is told.
bool Tracker::Impl::MovingAt(const Eigen::Vector3d& p_L, const cv::Rect& face_rect) {
  if (!motion_valid) return false;
  const cv::Rect r = ClipRect(face_rect, camera.width_px, camera.height_px);
  const double band = std::max(params.background_depth_band_mm, 0.1 * p_L.z());
  return MovingAtDepth(r, params.motion_pixels_min + 1, p_L.z() - band, p_L.z() + band);
}

// background_heads: T (frame L) lies at a remembered background place: within one head width
// across, at its depth, and within background_depth_band_mm or a tenth of the depth in depth.
bool Tracker::Impl::OnBackground(const Eigen::Vector3d& T,
                                 const Eigen::Isometry3d& X_PL_now) const {
  const TrackerParams& p = params;
  const Eigen::Isometry3d X_LP = X_PL_now.inverse();
  for (const BackgroundPlace& b : background) {
    const Eigen::Vector3d q = X_LP * b.p_P_mm;
    if (!(q.z() > 0)) continue;
    const double band = std::max(p.background_depth_band_mm, 0.1 * q.z());
    if (std::abs(q.z() - T.z()) > band) continue;
    const Eigen::Vector3d at_depth = q * (T.z() / q.z());  // b's ray at T's depth
    if ((at_depth - T).head<2>().norm() < p.head_width_mm) return true;
  }
  return false;
}

// background_heads, background_surface_test: a candidate held back as background is tried for
// a face, one candidate per skin_model_seed_interval_s: someone standing still there who faces
// the robot is a head.
bool Tracker::Impl::FaceAt(const Candidate& c) {
  if (frame->timestamp_s - last_background_try_s < params.skin_model_seed_interval_s) return false;
  last_background_try_s = frame->timestamp_s;
  const auto S =
      SearchRect(camera, c.T, params.head_width_mm, params.head_height_mm, params.search_border_mm);
  if (!S) return false;
  const cv::Rect S_rect = ClipRect(*S, camera.width_px, camera.height_px);
  if (S_rect.area() <= 0) return false;
  return DetectFace(S_rect, c.face_rect).has_value();
}

void Tracker::Impl::Control(TrackerOutput* out, int* removed) {
  const TrackerParams& p = params;
  // seed 2.2.4: order (ordering.h), merge closer than delta_q (earlier wins), height band,
  // keep the first max_heads.
  const std::vector<int> order = OrderHeads(heads, p);
  std::vector<HeadState> merged = MergeClose(heads, order, p);
  const Eigen::Isometry3d X = X_PL(rig, frame->pantilt.pan_rad, frame->pantilt.tilt_rad);
  std::vector<bool> in_band(merged.size());
  for (std::size_t i = 0; i < merged.size(); ++i) {
    const double height = HeightAboveFloorMm(rig, X * merged[i].T_mm);
    in_band[i] = !(height < p.min_head_height_mm || height > p.max_head_height_mm);
  }
  // table_keeps_face_made: with more than max_heads in the band, those that give way are chosen
  // by TableRank (faceless and motionless first), the last in the order first.
  std::vector<bool> table(merged.size(), true);
  if (p.table_keeps_face_made) table = KeepInTable(merged, in_band, p);
  std::vector<HeadState> kept;
  for (std::size_t i = 0; i < merged.size(); ++i) {
    const HeadState& h = merged[i];
    const bool keep = in_band[i] && table[i] && static_cast<int>(kept.size()) < p.max_heads;
    if (keep)
      kept.push_back(h);
    else if (p.reidentify_heads)
      LoseHead(h, X);
  }
  *removed += static_cast<int>(heads.size() - kept.size());
  heads = std::move(kept);

  // busy_resume: the holder turned busy loses the status (MeetsInterest) and is marked.
  if (p.busy_motion && p.busy_resume && interested_id)
    for (HeadState& h : heads)
      if (h.id == *interested_id && h.since_busy_s <= p.busy_hold_s)
        h.interest_taken_by_busy = true;
  std::vector<const HeadState*> ordered;
  for (const HeadState& h : heads) ordered.push_back(&h);
  const Selection sel = SelectHeads(ordered, interested_id, p, tracked_id);
  if (sel.interested_id)
    for (HeadState& h : heads)
      if (h.id == *sel.interested_id) h.interest_taken_by_busy = false;
  interested_id = sel.interested_id;
  tracked_id = sel.tracked_id;
  out->interested_id = sel.interested_id;
  out->tracked_id = sel.tracked_id;
  out->tracked_reason = sel.reason;

  out->command.pan_rad = frame->pantilt.pan_rad;
  out->command.tilt_rad = frame->pantilt.tilt_rad;
  const HeadState* tracked = nullptr;
  for (const HeadState& h : heads)
    if (sel.tracked_id && h.id == *sel.tracked_id) tracked = &h;
  if (tracked) {
    double lead = p.centre_lead_s;
    if (p.centre_lead && p.centre_lead_adapt) {
      if (lead_head_id != tracked->id || lead_s < 0) lead_s = p.centre_lead_s;
      lead_head_id = tracked->id;
      lead = lead_s = AdaptLead(lead_s, *tracked, camera, p, frame->pantilt.moving);
    }
    out->command = PanTiltCommandFor(camera, rig, p, frame->pantilt, AimPoint(*tracked, p, lead));
  }
  // group_view: with nobody interested, a group that fits in the view is framed as a whole.
  if (p.group_view && sel.reason == TrackReason::kFallback) {
    if (const auto aim = GroupAimPoint(heads, camera, p)) {
      out->tracked_id = std::nullopt;
      out->tracked_reason = TrackReason::kGroup;
      out->command = PanTiltCommandFor(camera, rig, p, frame->pantilt, *aim);
    }
  }

  // seed 2.1.3: the offset follows the tracked head (else the first head in the order).
  const HeadState* follow = tracked ? tracked : (heads.empty() ? nullptr : &heads.front());
  std::optional<double> target;
  std::vector<double> others;
  for (const HeadState& h : heads) {
    if (!(h.T_mm.z() > 0)) continue;
    const double d = camera.DisparityPx(h.T_mm.z());
    if (&h == follow)
      target = d;
    else
      others.push_back(d);
  }
  horopter_offset =
      ChooseHoropterOffset(target, others, horopter_offset, main_matcher.disparities(), p);
}

// head_search (search.h): when no head state is in the view, the search's command replaces the
// controlling process's; the first head it finds is centred until a head is tracked.
void Tracker::Impl::Search(TrackerOutput* out, int explored) {
  const TrackerParams& p = params;
  const double t = frame->timestamp_s;
  const Eigen::Isometry3d X = X_PL(rig, frame->pantilt.pan_rad, frame->pantilt.tilt_rad);
  // A person in the view: a head state in the view with a face or motion within
  // search_evidence_s (or the tracked one); only such a sighting is followed where it went. A
  // head state that never shows a face or motion (a skin-coloured patch of wall, which the
  // exploration finds again and again) does not hold the search for long, nor is it centred.
  auto sighted = [&](const HeadState& h) {
    const bool tracked = out->tracked_id && h.id == *out->tracked_id;
    return tracked || h.since_face_s <= p.search_evidence_s ||
           h.since_motion_s <= p.search_evidence_s;
  };
  // Directions where a head state outlived its grace without a face or motion: a young head
  // state there again is the same patch, not someone new (search_memory_s x 3).
  auto dull = [&](const HeadState& h) {
    const Eigen::Vector3d d = (X * h.T_mm).normalized();
    return std::any_of(dull_dirs.begin(), dull_dirs.end(), [&](const DullDir& q) {
      return t - q.t_s <= 3 * p.search_memory_s && d.dot(q.dir) > std::cos(3 * M_PI / 180);
    });
  };
  for (const HeadState& h : heads) {
    if (!h.updated || sighted(h) || h.age_s <= p.search_grace_s || dull(h)) continue;
    if (dull_dirs.size() >= 16) dull_dirs.erase(dull_dirs.begin());
    dull_dirs.push_back({(X * h.T_mm).normalized(), t});
  }
  // A young head state being measured (its first face tries) is activity, not yet a person: it
  // holds the view the search is at (search.h), for at most search_hold_max_s, but neither ends
  // a look nor is centred; a face or motion makes it a person. Where a patch was, it is not even
  // activity.
  const HeadState* seen = nullptr;  // the tracked head if measured this step, else the first
  const HeadState* first_in_view = nullptr;
  bool young_in_view = false;
  // search_startup_cycle: in the first view at start-up a young head state tried twice for a
  // face without one (nor motion) is no longer activity: the wall's skin-coloured patches the
  // fast exploration finds there at once would otherwise hold the view for their grace.
  const bool startup = search.StartupWatch();
  for (const HeadState& h : heads) {
    if (!sighted(h)) {
      young_in_view = young_in_view || (h.in_view && h.updated && h.age_s <= p.search_grace_s &&
                                        !dull(h) && !(startup && h.face_run_misses >= 2));
      continue;
    }
    // In the view: predicted inside the image and measured lately (a state that stopped being
    // measured is where the head was, not where it is).
    // While the unit turns, the head states it turns away from are no longer measured, but are
    // predicted in the image for a few frames: only a measured one is in the view then.
    const bool here =
        h.in_view && (h.updated || (!frame->pantilt.moving && h.invisible_s <= p.search_grace_s));
    if (here && !first_in_view) first_in_view = &h;
    if (h.updated && (!seen || (out->tracked_id && h.id == *out->tracked_id))) seen = &h;
  }
  const bool in_view = first_in_view != nullptr;
  // The path of the head seen (WalkerPath, base frame P: the unit's own turning is compensated,
  // as every position is taken with the pan/tilt's reading of its frame). Another head state on
  // the same path (the person, re-found) carries it on; anyone else starts a new one. Only a
  // head that showed a face lately (search_look_face_s before it was last seen) is looked for
  // where it went: someone who turned away from the robot well before walking off is leaving.
  if (seen) {
    const Eigen::Vector3d q = X * seen->T_mm;
    if (seen->id != path_id && !path.Near(q, t)) path.Reset();
    path.Add(t, q);
    path_id = seen->id;
    path_faced = seen->since_face_s <= p.search_look_face_s;
  }
  // Looking: a head state measured on the path is the person, seen again though not yet with a
  // face or motion (walking sideways past a turning unit shows neither): the path is measured
  // on from it, so the look follows the walker, and is followed longer than the lookahead.
  if (!in_view && search.phase() == HeadSearch::Phase::kLook && !path.Empty()) {
    const HeadState* on_path = nullptr;
    double best = 0.0;
    const Eigen::Vector3d e = path.At(t);  // where the walker is predicted now
    for (const HeadState& h : heads) {
      if (!h.updated || !h.in_view) continue;
      const Eigen::Vector3d q = X * h.T_mm;
      if (!path.Near(q, t)) continue;
      const double d = std::hypot(q.x() - e.x(), q.z() - e.z());
      if (!on_path || d < best) {
        on_path = &h;
        best = d;
      }
    }
    if (on_path) {
      path.Add(t, X * on_path->T_mm, /*head_height=*/false);
      path_id = on_path->id;
      looked_for_s = t;  // the look goes on; no new look
    }
  }
  // The angles that centre a point of the path (exact with the camera's offset from the axes).
  auto angles_for = [&](const Eigen::Vector3d& q) {
    PanTiltState start;
    start.pan_rad = std::atan2(q.x(), q.z());
    start.tilt_rad = -std::atan2(q.y(), std::hypot(q.x(), q.z()));
    const Eigen::Vector3d q_L = X_PL(rig, start.pan_rad, start.tilt_rad).inverse() * q;
    const PanTiltCommand c = q_L.z() > 0 ? CentreTarget(rig, start, q_L) : PanTiltCommand{};
    return q_L.z() > 0 ? PanTiltAngles{c.pan_rad, c.tilt_rad}
                       : PanTiltAngles{start.pan_rad, start.tilt_rad};
  };
  std::optional<PanTiltAngles> went_to;
  double went_direction = 0.0;
  if (!in_view && !path.Empty() && path_faced && path.last_t_s() > looked_for_s &&
      t - path.last_t_s() <= p.search_memory_s) {
    looked_for_s = path.last_t_s();
    // Where it goes: the path's end (search_lookahead_s on). Only when that lies out of the
    // view (within 0.4 of the field of view: stay and watch) is the path followed, from where
    // the person is predicted now.
    const PanTiltAngles end = angles_for(path.At(path.last_t_s() + p.search_lookahead_s));
    const FieldOfView fov = FieldOfViewOf(camera);
    if (std::abs(end.pan_rad - frame->pantilt.pan_rad) > 0.4 * fov.x_rad ||
        std::abs(end.tilt_rad - frame->pantilt.tilt_rad) > 0.4 * fov.y_rad) {
      went_to = angles_for(path.At(t));
      went_direction = end.pan_rad - frame->pantilt.pan_rad;
    }
  }
  // Following the path: the look's target moves with the predicted person.
  if (!went_to && !in_view && search.phase() == HeadSearch::Phase::kLook && !path.Empty())
    search.Follow(angles_for(path.At(t)));
  // Activity: motion in the still view (someone may be walking in), or a new head state being
  // measured; the search stays there.
  const bool activity =
      young_in_view || (motion_valid && MotionPixels() >= std::max(1, p.search_motion_pixels));
  const bool looking = search.phase() == HeadSearch::Phase::kLook;
  const auto command = search.Step(t, frame->pantilt, camera, in_view, went_to, went_direction,
                                   explored, static_cast<int>(depths.size()), activity);
  if (command) {
    out->command = *command;
    centre_found = false;
    return;
  }
  // The head found is centred when the search was looking for someone who left the view facing
  // the robot (it is that person, walking on), or when it shows a face; a head found by motion
  // alone in a scan is left where it is (someone walking by or away).
  if (search.Found() && first_in_view &&
      (looking || first_in_view->since_face_s <= p.search_look_face_s))
    centre_found = true;
  if (out->tracked_id || out->tracked_reason == TrackReason::kGroup || !first_in_view)
    centre_found = false;
  if (centre_found)
    out->command = PanTiltCommandFor(camera, rig, p, frame->pantilt, first_in_view->T_mm);
}

TrackerOutput Tracker::Impl::Step(const StereoFrame& f) {
  ValidateFrame(f);
  frame = &f;
  camera = f.camera;
  const double dt_s = have_prev ? f.timestamp_s - prev_t_s : 0.0;
  TrackerOutput out;
  out.timestamp_s = f.timestamp_s;

  // seed 2.2.4: the pan/tilt turned since the last frame: T = X_PL(new)^-1 X_PL(old) T,
  // V and V-hat rotated only.
  if (have_prev &&
      (f.pantilt.pan_rad != prev_pantilt.pan_rad || f.pantilt.tilt_rad != prev_pantilt.tilt_rad)) {
    const Eigen::Isometry3d X_L1L0 = CameraMotion(rig, prev_pantilt, f.pantilt);
    for (HeadState& h : heads) CompensateHead(X_L1L0, &h);
  }

  // seed 2.1: channels.
  const int offset_used = horopter_offset;
  ComputeChannels(f);

  // seed 2.2.2: updating; removal after delta_inv invisible.
  int removed = 0;
  // silhouette_interval: the frames on which the head-and-shoulders test runs, one every
  // silhouette_interval_s (a quarter frame's slack: the sums of dt_s reach it only nearly).
  silhouette_clock_s += dt_s;
  silhouette_frame = silhouette_clock_s >= params.silhouette_interval_s - 0.25 * dt_s;
  if (silhouette_frame) silhouette_clock_s = 0.0;
  for (HeadState& h : heads) UpdateHead(&h, dt_s);
  const auto gone = std::stable_partition(heads.begin(), heads.end(), [&](const HeadState& h) {
    return !(h.invisible_s > params.invisible_timeout_s);
  });
  removed += static_cast<int>(heads.end() - gone);
  if (params.reidentify_heads) {
    const Eigen::Isometry3d X = X_PL(rig, f.pantilt.pan_rad, f.pantilt.tilt_rad);
    for (auto it = gone; it != heads.end(); ++it) LoseHead(*it, X);
  }
  heads.erase(gone, heads.end());
  if (params.reidentify_heads) Reidentify();
  if (params.background_heads) RemoveBackgroundHeads(&removed);

  // seed 2.2.3: exploring, cycling through the depths (head_search: more while searching).
  // explore_fast_unseen: while nobody counts as a person, the whole depth cycle in a few steps.
  const bool unseen = params.explore_fast_unseen &&
                      std::none_of(heads.begin(), heads.end(), [&](const HeadState& h) {
                        return h.since_face_s < params.gamma_face_s;
                      });
  const bool fast_search =
      (params.head_search && (search.Turned() || search.StartupWatch())) || unseen;
  const int per_step =
      fast_search ? std::max(params.explore_depths_per_step, params.search_explore_depths_per_step)
                  : params.explore_depths_per_step;
  int explored = 0;
  const std::size_t first_depth = next_depth;
  for (int k = 0; k < per_step && !depths.empty(); ++k, ++explored) {
    const double r = depths[next_depth];
    next_depth = (next_depth + 1) % depths.size();
    out.new_heads += Explore(r);
    out.explored_depth_mm = r;
  }
  // explore_motion_depth: also the depth of the moving skin no head state explains (someone
  // walking in), unless the cycle scanned it this step.
  if (params.explore_motion_depth)
    if (const auto r = MotionDepth()) {
      bool scanned = false;
      for (int k = 0; k < explored; ++k)
        scanned = scanned || depths[(first_depth + k) % depths.size()] == *r;
      if (!scanned) out.new_heads += Explore(*r);
    }
  // explore_after_turn: the unit reads still in a view moved by more than explore_turn_fraction
  // of the field of view from where the last such cycle began: the whole depth cycle there in a
  // few steps (search_explore_depths_per_step a step), on top of the regular step, whose cycle
  // goes on as before (the extra depths start where the regular steps of the cycle do not reach).
  if (params.explore_after_turn && !depths.empty()) {
    const PanTiltAngles now{f.pantilt.pan_rad, f.pantilt.tilt_rad};
    if (!explored_view) explored_view = now;
    const FieldOfView fov = FieldOfViewOf(camera);
    const int fast = std::max(per_step + 1, params.search_explore_depths_per_step);
    if (!f.pantilt.moving && (std::abs(now.pan_rad - explored_view->pan_rad) >
                                  params.explore_turn_fraction * fov.x_rad ||
                              std::abs(now.tilt_rad - explored_view->tilt_rad) >
                                  params.explore_turn_fraction * fov.y_rad)) {
      explored_view = now;
      const int n = static_cast<int>(depths.size());
      turn_cycle_steps = (n + fast - 1) / fast;
      // The regular steps of this cycle scan the next turn_cycle_steps depths (this step's
      // already); the extra ones the rest.
      turn_next_depth = (next_depth + turn_cycle_steps - 1) % depths.size();
      turn_extra_left = std::max(0, n - turn_cycle_steps * per_step);
    }
    if (turn_cycle_steps > 0 && !fast_search) {
      for (int k = 0; k < fast - per_step && turn_extra_left > 0; ++k, --turn_extra_left) {
        const double r = depths[turn_next_depth];
        turn_next_depth = (turn_next_depth + 1) % depths.size();
        turn_extra_exploring = true;
        out.new_heads += Explore(r);
        turn_extra_exploring = false;
      }
    }
    if (turn_cycle_steps > 0) --turn_cycle_steps;
  }

  // seed_revisit_blobs: a blob tried without a face is tried again before the depths of faceless
  // head states.
  if (params.skin_face_model && params.seed_revisit_blobs && SeedTryDue()) {
    const std::size_t before = heads.size();
    RevisitBlob();
    out.new_heads += static_cast<int>(heads.size() - before);
  }
  // skin_seed_at_every_depth: the face search also runs at the depth of each head state that has
  // shown no face (a dark-skinned person's hand or body: their face is near that depth), so it
  // does not wait for the exploration's cycle to come back to that depth.
  // skin_seed_head_rate: at most once per skin_model_seed_interval_s for each head state.
  if (params.skin_face_model && params.skin_seed_at_every_depth) {
    std::vector<std::size_t> faceless;  // indices: SeedFromFace may append a head state
    for (std::size_t i = 0; i < heads.size(); ++i) {
      const HeadState& h = heads[i];
      if (h.updated && !(h.since_face_s < params.gamma_face_s) && h.T_mm.z() > 0 &&
          !(params.skin_seed_head_rate && h.since_seed_scan_s < params.skin_model_seed_interval_s))
        faceless.push_back(i);
    }
    for (std::size_t i : faceless) {
      if (!SeedTryDue()) break;
      const double z = heads[i].T_mm.z();
      heads[i].since_seed_scan_s = 0.0;
      out.new_heads += SeedFromFace(z, MakeExploreTemplate(camera, params, z));
    }
  }

  // seed 2.2.4: controlling.
  Control(&out, &removed);
  if (params.head_search) Search(&out, explored);
  out.removed_heads = removed;
  out.horopter_offset_px = offset_used;

  const Eigen::Isometry3d X = X_PL(rig, f.pantilt.pan_rad, f.pantilt.tilt_rad);
  for (const HeadState& h : heads) {
    // hide_unmeasured_heads: a head state that has not been measured lately is not reported
    // (unless it holds interest or is followed); it is kept, and reported again once measured.
    // hide_unmeasured_followed: the followed one too, unless it holds interest.
    const bool held =
        (out.interested_id && h.id == *out.interested_id) ||
        (!params.hide_unmeasured_followed && out.tracked_id && h.id == *out.tracked_id);
    if (params.hide_unmeasured_heads && !held && h.invisible_s > params.report_invisible_max_s)
      continue;
    HeadReport r;
    r.id = h.id;
    // report_head_centre: the head's centre and whole box, else T and faceRect(T).
    Eigen::Vector3d centre = params.report_head_centre ? HeadCentre(h) : h.T_mm;
    // lost_face_box_from_top: a head that showed a face lately, on which a face try since found
    // none (turned away: T, the mean of its skin, lies on the neck and the ear), is reported
    // from its top as a head counted by its shape is (below), when that centre lies within half
    // a box of HeadCentre(T) (a top found further up ran up a surface behind the head).
    const bool face_lost = params.lost_face_box_from_top && h.since_face_s < params.gamma_face_s &&
                           h.since_face_s > h.since_face_try_s;
    if (params.report_head_centre && h.updated && face_lost)
      if (const auto top = HeadTopMm(h.T_mm)) {
        const double from_top = *top + params.head_box_height_mm / 2;
        if (std::abs(from_top - centre.y()) <= params.head_box_height_mm / 2) centre.y() = from_top;
      }
    // body_silhouette: a head that counts by its shape alone (no face: the state may lie on the
    // neck) is reported from its top, the box's height below it. silhouette_box_from_top: also
    // when that lies below HeadCentre(T) (T on the hair: the raise lifts it above the crown).
    if (params.report_head_centre && h.updated && !(h.since_face_s < params.gamma_face_s) &&
        ShownAboveBody(h, params))
      if (const auto top = HeadTopMm(h.T_mm)) {
        const double from_top = *top + params.head_box_height_mm / 2;
        centre.y() = params.silhouette_box_from_top ? from_top : std::min(centre.y(), from_top);
        // silhouette_box_at_edge: a head that runs past the image's edge is placed by its inner
        // side.
        if (params.silhouette_box_from_top && params.silhouette_box_at_edge) {
          const auto l = HeadSideU(h.T_mm, *top, true), r = HeadSideU(h.T_mm, *top, false);
          // The matcher leaves no depth within half its window of the image's edge.
          const double margin = 1.0 + (matched ? params.stereo_window_px / 2 : 0);
          const bool at_right = r && *r >= camera.width_px - margin, at_left = l && *l <= margin;
          if (l && r && at_right != at_left) {
            const double half = camera.fx_px * ReportedBoxWidthMm(h, centre) / (2 * centre.z());
            const double u = at_right ? *l + half : *r - half;
            centre.x() = (u - camera.cx_px) * centre.z() / camera.fx_px;
          }
        }
      }
    r.p_LoH_L_mm = centre;
    r.p_PoH_P_mm = X * centre;
    r.height_above_floor_mm = HeightAboveFloorMm(rig, r.p_PoH_P_mm);
    r.v_L_mm_s = h.V_mm_s;
    r.v_hat_L_mm_s = h.VHat();
    r.v_fit_L_mm_s = h.V_fit_mm_s;
    r.v_fit_front_L_mm_s = h.V_fit_front_mm_s;
    r.f_hat = h.FHat();
    r.m_hat = h.MHat();
    r.age_s = h.age_s;
    r.since_face_s = h.since_face_s;
    if (params.body_silhouette) {
      r.person_told = true;
      r.since_person_s = std::min(h.since_face_s, h.since_silhouette_s);
    }
    r.since_motion_s = h.since_motion_s;
    r.since_face_try_s = h.since_face_try_s;
    r.invisible_s = h.invisible_s;
    const auto fr =
        params.report_head_centre
            ? FaceRect(camera, centre, ReportedBoxWidthMm(h, centre), params.head_box_height_mm)
            : FaceRect(camera, h.T_mm, params.head_width_mm, params.head_height_mm);
    r.face_rect_px = fr ? *fr : cv::Rect();
    r.search_rect_px = h.search_rect_px;
    r.updated = h.updated;
    r.face_tried = h.face_tried;
    r.face_found = h.face_found;
    r.busy = params.busy_motion && h.since_busy_s <= params.busy_hold_s;
    out.heads.push_back(r);
  }

  if (full_debug_depth) EnsureDepth(cv::Rect(0, 0, camera.width_px, camera.height_px));
  debug.skin_mask = skin_mask;
  debug.motion_mask = motion_mask;
  debug.disparity_px16 = disparity;
  debug.depth_mm = depth;

  have_prev = true;
  prev_t_s = f.timestamp_s;
  prev_pantilt = f.pantilt;
  prev_size = f.left_bgr.size();
  std::swap(prev_grey, grey);  // grey's old buffer is reused by the next frame
  frame = nullptr;
  return out;
}

Tracker::Tracker(const TrackerParams& params, const RigGeometry& rig)
    : impl_(std::make_unique<Impl>(params, rig)) {}
Tracker::~Tracker() = default;
Tracker::Tracker(Tracker&&) noexcept = default;
Tracker& Tracker::operator=(Tracker&&) noexcept = default;

TrackerOutput Tracker::Step(const StereoFrame& frame) { return impl_->Step(frame); }
const TrackerDebugImages& Tracker::LastDebugImages() const { return impl_->debug; }
void Tracker::SetWholeFrameDepth(bool on) { impl_->full_debug_depth = on; }
void Tracker::SetPanTiltLimits(const PanTiltLimits& limits) { impl_->search.SetLimits(limits); }
const TrackerParams& Tracker::params() const { return impl_->params; }
const RigGeometry& Tracker::rig() const { return impl_->rig; }

}  // namespace heed
