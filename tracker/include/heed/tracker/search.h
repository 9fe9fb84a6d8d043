#pragma once
// heed's search behaviour (not in the seed; TrackerParams::head_search): when no head state is in
// the view, the pan/tilt first looks where the last head seen went (its last position carried on
// along its velocity) and watches there, or, with nobody seen, watches the current view; that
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

#include <optional>
#include <vector>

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

  Phase phase() const { return phase_; }
  /// Searching (wait, look or scan).
  bool Active() const { return phase_ != Phase::kOff; }
  /// The search has turned the unit to a view of its own (look, scan or home): the exploration
  /// may scan more depths per step there. Not while waiting: the first view is watched as the
  /// tracker without a search watches it (someone may be walking in, unmeasured yet).
  bool Turned() const {
    return phase_ == Phase::kLook || phase_ == Phase::kScan || phase_ == Phase::kHome;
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
};

}  // namespace heed
