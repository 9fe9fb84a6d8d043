#pragma once
// The head state (seed 2.2.1) and the rectangles of the updating process (2.2.2):
//   faceRect(P)   = [project(P + [-W/2, -H/2, 0]), project(P + [W/2, H/2, 0])]
//   searchRect(P) = [project(P + [-W/2 - b, -H/2 - b, 0]), project(P + [W/2 + b, H/2 + b, 0])]
// The averages with forgetting rate alpha: X-hat_0 = X_0, X-hat_i = (1 - a) X-hat_{i-1} + a X_i.

#include <limits>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "heed/tracker/camera_model.h"
#include "heed/tracker/channels.h"
#include "heed/tracker/reid.h"

namespace heed {

/// An average with forgetting rate alpha (seed 2.2.1); the first sample initialises it.
template <typename T>
struct ForgettingAverage {
  T value{};
  bool initialised = false;
  void Add(const T& sample, double alpha) {
    if (!initialised) {
      value = sample;  // X-hat_0 = X_0
      initialised = true;
    } else {
      value = (1.0 - alpha) * value + alpha * sample;
    }
  }
};

/// heed (stop_detector): the positions T of the last successful updates within a short window
/// (two stop windows), and their robust velocity. A person who stops is told by these alone, while
/// V-hat, which forgets at tau_v_s, still remembers the walk.
struct RecentPositions {
  struct Sample {
    double t_s = 0.0;
    Eigen::Vector3d T_mm = Eigen::Vector3d::Zero();
  };
  std::vector<Sample> samples;  ///< oldest first

  /// Appends (t, T) and drops the samples older than t - window_s, except the newest of those
  /// (so the samples span at least window_s once there is that much history).
  void Add(double t_s, const Eigen::Vector3d& T_mm, double window_s);
  void Clear() { samples.clear(); }
  /// The robust velocity over the samples in [end_t_s - span_s, end_t_s]: the component-wise
  /// median of their later half minus that of their earlier half, over the time between the
  /// halves' median times. One outlying position in either half moves neither median. nullopt
  /// with fewer than 4 samples there or when they span less than 0.9 span_s.
  std::optional<Eigen::Vector3d> RobustVelocity(double end_t_s, double span_s) const;
  /// The median of the samples in [end_t_s - span_s, end_t_s] minus the median of the (up to 3)
  /// oldest samples before them, over the time between: how fast the head came to where it is
  /// now. nullopt without samples before the window or with fewer than 4 in it.
  std::optional<Eigen::Vector3d> VelocitySinceOldest(double end_t_s, double span_s) const;
  /// heed (interest_fit_velocity): the least-squares line of T through the samples in
  /// [end_t_s - span_s, end_t_s], per component (its slope v_mm_s: a position that jumps from
  /// frame to frame about where the head stands averages out, a steady walk does not), with how
  /// far from it the positions lie across (x, y): the root mean square of the samples before
  /// the newest, and the newest's own distance. nullopt with fewer than 4 samples there or when
  /// they span less than 0.9 span_s.
  struct Fit {
    Eigen::Vector3d v_mm_s = Eigen::Vector3d::Zero();
    double spread_mm = 0.0;      ///< RMS lateral distance from the line, all but the newest
    double newest_off_mm = 0.0;  ///< the newest sample's lateral distance from the line
    /// heed (interest_fit_front): the same along the depth (z)
    double front_spread_mm = 0.0;
    double newest_front_off_mm = 0.0;
  };
  std::optional<Fit> FitLine(double end_t_s, double span_s) const;
};

/// "Never happened" for the Delta clocks (Delta_face, Delta_motion): +infinity.
inline constexpr double kNever = std::numeric_limits<double>::infinity();

/// One possible human head (seed 2.2.1). Positions and velocities in the left camera frame L.
struct HeadState {
  int id = 0;                                        ///< unique, never reused
  Eigen::Vector3d T_mm = Eigen::Vector3d::Zero();    ///< T, centre of the head
  Eigen::Vector3d V_mm_s = Eigen::Vector3d::Zero();  ///< V
  ForgettingAverage<Eigen::Vector3d> V_hat_mm_s{Eigen::Vector3d::Zero(), false};  ///< V-hat
  double since_motion_s = kNever;                                                 ///< Delta_motion
  double since_face_s = kNever;                                                   ///< Delta_face
  double since_face_try_s = 0.0;                                                  ///< Delta_faceTry
  double since_profile_try_s = kNever;  ///< heed (profile_faces): since the last profile try
  /// heed (skin_seed_head_rate): since the face search last ran at this head state's depth.
  double since_seed_scan_s = kNever;
  /// heed (shape_face_offset): the shape rectangle's offset from the face found on the same frame
  /// (x, y, in units of faceRect(T')'s width and height), and the time since its last sample.
  ForgettingAverage<Eigen::Vector2d> shape_face_offset{Eigen::Vector2d::Zero(), false};
  /// ... and where the shape's rectangle lay in faceRect(T') on those frames (the same units).
  ForgettingAverage<Eigen::Vector2d> shape_in_box{Eigen::Vector2d::Zero(), false};
  double since_shape_face_offset_s = kNever;
  /// heed (interest_face_hold): how long the current run of faces has lasted, from its first
  /// face (-1: no run). One failed try does not end a run, two in a row do.
  double face_run_s = -1.0;
  int face_run_misses = 0;
  bool reseated = false;  ///< heed (reseat_wide_band): re-seated by a face, not measured since
  bool frontal_at_last_try = false;  ///< the last face try found a frontal face
  ForgettingAverage<double> m_hat;   ///< m-hat (alpha_m)
  ForgettingAverage<double> f_hat;   ///< f-hat (alpha_f)
  double age_s = 0.0;
  double invisible_s = 0.0;  ///< Delta_inv
  /// heed (stop_detector, interest_fit_velocity): T over the last 2 stop_window_s (or
  /// interest_fit_window_s, the longer)
  RecentPositions recent;
  /// heed (interest_fit_velocity): the slope of RecentPositions::FitLine at the last update
  /// (camera frame, compensated with V-hat); nullopt until the window is measured, and when
  /// that update's position was a step out of the window's scatter.
  std::optional<Eigen::Vector3d> V_fit_mm_s;
  /// heed (interest_fit_front): the slope's depth component (z) at the last update; nullopt
  /// until the window is measured, and when that update's depth was a step out of the window's
  /// depth scatter.
  std::optional<double> V_fit_front_mm_s;
  /// heed (velocity_same_source): the last T placed by each source of F_rect, [0] the shape or
  /// maxRect, [1] a face detection, with its time (t_s < 0: none yet). A face places T a few
  /// millimetres from where the shape does, so V-hat takes its samples between positions of
  /// the same source.
  struct Placed {
    double t_s = -1.0;
    Eigen::Vector3d T_mm = Eigen::Vector3d::Zero();
  };
  Placed placed[2];
  /// heed (busy_motion): successive still frames with motion below the head, and the time since
  /// the head was last told busy.
  int busy_frames = 0;
  double since_busy_s = kNever;
  /// heed (interest_stop_hold): the time since the walk ended, as stop_detector told it.
  double since_stop_s = kNever;
  /// heed (vhat_after_first_update): the source of the last update's F_rect (-1 the
  /// exploration's match at creation, 0 the shape or maxRect, 1 a face), and whether V-hat has
  /// taken a sample (its samples start between two updates of one source).
  int last_source = -1;
  bool vhat_sampled = false;
  /// heed (busy_motion): the usual depth gap T_z - T''_z (T behind the face's skin), learnt
  /// while not busy, and whether an object before the face keeps a busy head busy.
  ForgettingAverage<double> face_gap_mm;
  /// heed (cover_gap_per_posture): T'' where face_gap_mm last learnt (camera frame)
  Eigen::Vector3d face_gap_at_mm = Eigen::Vector3d::Zero();
  bool covered = false;
  double since_covered_s = kNever;  ///< since `covered` was last set
  /// heed (busy_resume): the head held the interest status when it turned busy, and has not
  /// regained it since.
  bool interest_taken_by_busy = false;
  /// heed (skin_face_model): the skin model learned from this head's face, when the fixed bounds
  /// reject its skin.
  std::optional<FaceSkinModel> skin_model;
  /// heed (reidentify_heads, reid.h): the colour of the chest below the head over its updates;
  /// when the state was created; whether it may still take a lost person's id.
  ChestAppearance chest;
  double born_t_s = 0.0;
  bool reid_open = false;
  /// heed (background_heads): where the state was created, in the base frame P, and how long it
  /// has been measured on still frames (the pan/tilt still), when motion could be seen.
  Eigen::Vector3d born_P_mm = Eigen::Vector3d::Zero();
  double still_seen_s = 0.0;
  /// heed (table_keeps_face_made): made from a face found on a candidate blob (skin_face_model),
  /// age_s ago.
  bool made_by_face = false;
  /// heed (body_silhouette): how long the state's successive measured updates have shown a head
  /// standing free above a body in depth, and the time since it last did once that lasted
  /// silhouette_confirm_s (kNever: not yet).
  double silhouette_s = 0.0;
  double since_silhouette_s = kNever;
  double silhouette_fail_s = 0.0;  ///< still frames measured since it last passed
  /// heed (walker_silhouette): how long its successive passing updates have been walking.
  double walker_s = 0.0;
  /// heed (walker_silhouette): told by its walk (counted first by walking passes, and walking on
  /// every pass since).
  bool walker_told = false;
  /// heed (body_silhouette): the time of the measured updates since its last head-and-shoulders
  /// test, and of the still ones among them (this update's alone unless silhouette_interval
  /// skips tests).
  double silhouette_wait_s = 0.0;
  double silhouette_wait_still_s = 0.0;
  /// heed (body_silhouette, reidentify_heads): the lost person's record this state claimed, if
  /// any. The state keeps that person's id when lost again before it showed evidence of its own
  /// (it is not scored until it does), and a state removed as background gives the record back.
  std::optional<DormantHead> claimed;
  // Per-step bookkeeping for the output (not part of the seed's state).
  cv::Rect search_rect_px;
  bool in_view = true;  ///< this step's predicted faceRect lies wholly inside the image
  bool updated = false;
  bool face_tried = false;
  bool face_found = false;

  Eigen::Vector3d VHat() const {
    return V_hat_mm_s.initialised ? V_hat_mm_s.value : Eigen::Vector3d::Zero();
  }
  double MHat() const { return m_hat.initialised ? m_hat.value : 0.0; }
  double FHat() const { return f_hat.initialised ? f_hat.value : 0.0; }
};

/// The pixel rectangle between two projected corners a (upper left) and b (lower right): columns
/// round(a.x) .. round(b.x) - 1, rows likewise. Empty when b is not right of / below a.
cv::Rect RectFromCorners(const Eigen::Vector2d& a, const Eigen::Vector2d& b);

/// faceRect(P) (seed 2.2.2); nullopt when P is not in front of the camera (z <= 1 mm).
std::optional<cv::Rect> FaceRect(const CameraModel& camera, const Eigen::Vector3d& p_mm,
                                 double width_mm, double height_mm);
/// searchRect(P) with border b (seed 2.2.2); nullopt when P is not in front of the camera.
std::optional<cv::Rect> SearchRect(const CameraModel& camera, const Eigen::Vector3d& p_mm,
                                   double width_mm, double height_mm, double border_mm);

/// True when r lies entirely inside the image (the seed's "B_rect lies within the visible window").
bool InsideImage(const cv::Rect& r, int width, int height);

}  // namespace heed
