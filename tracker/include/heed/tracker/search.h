#pragma once
// heed's search behaviour (not in the seed; TrackerParams::head_search): when no head state is in
// the view, the pan/tilt first follows the last head seen along its predicted path (WalkerPath:
// its base-frame velocity, carried on, and re-measured from head states found on the path while
// looking) and watches where the path ends, or, with nobody seen, watches the current view; that
// view is the search's home. Then it scans a grid of views inside the pan/tilt limits and the
// search range, dwelling at each view until the exploration process has scanned every depth
// there, and comes back to watch the home view after every search_home_every views (people who
// left the view mostly come back where they left it, or walk into it). While the view shows
// activity (motion in the still image: someone may be walking in), no view is left, for at most
// search_hold_max_s.
//
// Views of the scan: a grid of pan stops at 0, +-s, +-2s, ... within [-search_pan_max,
// +search_pan_max] and the unit's limits, s at most search_step_fraction of the horizontal field
// of view; rows at tilt 0, then downwards and upwards in steps of search_step_fraction of the
// vertical field of view while they stay within half a step of search_tilt_min / max. The views
// are visited nearest first from where the scan starts (straight ahead, or where the last head
// went), by angular distance; views equally far go first on the side the last head went, else
// on the left (pan < 0, an arbitrary fixed choice); after the last view the order starts again.
// Targets are absolute angles inside the limits; the unit moves at its own speed, and a stop
// counts as reached when the unit reads still within search_arrive_deg of it (or after
// search_travel_timeout_s).

#include <deque>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "heed/tracker/camera_model.h"
#include "heed/tracker/frame.h"
#include "heed/tracker/output.h"
#include "heed/tracker/params.h"
#include "heed/tracker/ports.h"

namespace heed {

/// The camera's whole field of view across the image's width and height (rad).
struct FieldOfView {
  double x_rad = 0.0, y_rad = 0.0;
};
FieldOfView FieldOfViewOf(const CameraModel& camera);

/// Absolute pan/tilt angles (rad).
struct PanTiltAngles {
  double pan_rad = 0.0;
  double tilt_rad = 0.0;
};

/// The pan and tilt range a search may use: the unit's limits within the parameters' range.
struct SearchRange {
  double pan_min_rad = 0.0, pan_max_rad = 0.0;
  double tilt_min_rad = 0.0, tilt_max_rad = 0.0;
  PanTiltAngles Clamp(const PanTiltAngles& a) const;
};
SearchRange MakeSearchRange(const TrackerParams& params, const PanTiltLimits& limits);

/// The scan's grid of views, row by row (header comment).
std::vector<PanTiltAngles> SearchViews(const TrackerParams& params, const CameraModel& camera,
                                       const SearchRange& range);

/// `views` ordered nearest first from `centre` (ties: on the side of pan_direction, else left).
std::vector<PanTiltAngles> OrderViews(std::vector<PanTiltAngles> views, const PanTiltAngles& centre,
                                      double pan_direction);

/// The predicted path of the person the search looks for, in the pan/tilt's base frame P (x
/// right, y down, z forward), which the unit's own turning does not move: every position of
/// that person's head measured in the last search_velocity_window_s, their velocity the
/// least-squares slope over them, horizontal (people walk on the floor: a head's vertical
/// motion is measurement noise or a bow) and at most max_head_speed_mm_s. The path starts at the
/// fit's position at the last measurement and runs on at that velocity for search_lookahead_s
/// (then the person is predicted to stand), never nearer the unit's axis than
/// explore_min_depth_mm (a path through the robot stops short of it).
class WalkerPath {
 public:
  explicit WalkerPath(const TrackerParams& params) : params_(params) {}
  void Reset() {
    samples_.clear();
    height_mm_.reset();
  }
  /// A measurement at t_s (increasing), the head's position in P. `head_height`: its height is
  /// the head's (a head state that showed a face or motion); a head state found on the path
  /// while looking may lie on the person's shirt or arm, below the head: its horizontal position
  /// is the person's, its height is not taken.
  void Add(double t_s, const Eigen::Vector3d& p_P_mm, bool head_height = true);
  bool Empty() const { return samples_.empty(); }
  double last_t_s() const { return samples_.empty() ? 0.0 : samples_.back().t_s; }
  /// The horizontal velocity (P's y component 0), bounded; 0 with one measurement.
  Eigen::Vector3d Velocity() const;
  /// Where the person's head is predicted at t_s (not before the last measurement), at the
  /// height last measured on the head.
  Eigen::Vector3d At(double t_s) const;
  /// q (in P, measured at t_s) lies on the path the person may have taken since the last
  /// measurement: horizontally within search_follow_radius_mm of the segment from At(last)
  /// along their velocity's direction as far as max_head_speed_mm_s takes them in the time
  /// since (they may have walked on faster than measured, or slowed or stopped anywhere along
  /// it), at most search_memory_s after the last measurement. Any height: the tracker keeps
  /// only head states within its height band.
  bool Near(const Eigen::Vector3d& q, double t_s) const;

 private:
  struct Sample {
    double t_s;
    Eigen::Vector3d p;
  };
  // The least-squares line through the samples: its value at the last sample and its slope.
  void Fit(Eigen::Vector3d* at_last, Eigen::Vector3d* slope) const;
  // Fit's value at the last sample, and its slope made horizontal and bounded (Velocity).
  void Line(Eigen::Vector3d* at_last, Eigen::Vector3d* velocity) const;
  TrackerParams params_;
  std::deque<Sample> samples_;
  std::optional<double> height_mm_;
};

class HeadSearch {
 public:
  enum class Phase {
    kOff,   ///< a head state is in the view: the controlling process decides (seed 2.2.4)
    kWait,  ///< nobody in the view yet: looking at the current view for search_idle_s
    kLook,  ///< turning to, then dwelling at, where the last head seen went
    kScan,  ///< the scan's views in turn
    kHome,  ///< back at the home view, watching it for search_home_dwell_s
  };

  HeadSearch(const TrackerParams& params, const PanTiltLimits& limits);
  void SetLimits(const PanTiltLimits& limits);

  /// One step. `someone_in_view`: a head state's predicted box lies inside the image.
  /// `went_to`: the angles that centre where the last head seen went, when that sighting is
  /// newer than the last one looked for (nullopt otherwise), and `went_pan_direction` its
  /// direction from the current pan (its sign orders the scan that follows). `explored` is the
  /// number of depths the exploration scanned this step and `depth_cycle` how many make one
  /// full cycle. `activity`: the still view shows motion (a view is not left while it does, for
  /// at most search_hold_max_s). Returns the command to issue, or nullopt to leave the
  /// controlling process's.
  std::optional<PanTiltCommand> Step(double t_s, const PanTiltState& pantilt,
                                     const CameraModel& camera, bool someone_in_view,
                                     const std::optional<PanTiltAngles>& went_to,
                                     double went_pan_direction, int explored, int depth_cycle,
                                     bool activity = false);

  /// While looking (kLook): the look's target moves to `target` (the walker's predicted path
  /// as it runs on, or a new measurement of them), without restarting the look; the unit is
  /// reached anew when the target moved away from where it arrived. Otherwise nothing.
  void Follow(const PanTiltAngles& target);

  Phase phase() const { return phase_; }
  /// Searching (wait, look or scan).
  bool Active() const { return phase_ != Phase::kOff; }
  /// The search has turned the unit to a view of its own (look, scan or home): the exploration
  /// may scan more depths per step there. Not while waiting: the first view is watched as the
  /// tracker without a search watches it (someone may be walking in, unmeasured yet), except at
  /// start-up with search_startup_cycle (StartupWatch).
  bool Turned() const {
    return phase_ == Phase::kLook || phase_ == Phase::kScan || phase_ == Phase::kHome;
  }
  /// search_startup_cycle: nobody has been in the view since the tracker started, and the
  /// search has not left the first view: it is explored at the search's rate, and left after one
  /// exploration cycle there that showed nobody.
  bool StartupWatch() const {
    return params_.search_startup_cycle && !seen_ && !left_first_view_ &&
           (phase_ == Phase::kOff || phase_ == Phase::kWait);
  }
  /// The search ended this step because a head state came into the view.
  bool Found() const { return found_; }
  const std::vector<PanTiltAngles>& views() const { return views_; }
  std::size_t view_index() const { return index_; }
  /// The view the search comes back to (where the last head went, or where it started).
  const PanTiltAngles& home() const { return home_; }

 private:
  void StartScan(const PanTiltAngles& from, double pan_direction, double t_s);
  void NextView(double t_s);
  void Aim(const PanTiltAngles& target, double t_s);
  void Arrive(double t_s, const PanTiltState& pantilt, int explored);
  bool Dwelt(double t_s, double dwell_s) const;
  void Advance(double t_s, const PanTiltState& pantilt, int explored);

  TrackerParams params_;
  SearchRange range_;
  Phase phase_ = Phase::kOff;
  bool found_ = false;
  double since_s_ = 0.0;  ///< wait: start time; look/scan: time the current target was set
  PanTiltAngles target_;
  bool arrived_ = false;
  double arrived_s_ = 0.0;
  PanTiltAngles arrived_at_;  ///< the target when the unit reached it
  int explored_since_arrival_ = 0;
  int depth_cycle_ = 1;
  double look_direction_ = 0.0;
  std::vector<PanTiltAngles> grid_;
  std::vector<PanTiltAngles> views_;  ///< the grid in this scan's order
  CameraModel grid_camera_;
  bool grid_valid_ = false;
  std::size_t index_ = 0;
  PanTiltAngles home_;
  int since_home_ = 0;  ///< views visited since the home view was last watched
  bool activity_ = false;
  double last_active_s_ = -1e300;
  bool seen_ = false;             ///< someone was in the view, or was looked for, since the start
  bool left_first_view_ = false;  ///< the first scan has started
};

}  // namespace heed
