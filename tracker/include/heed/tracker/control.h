#pragma once
// The controlling process (seed 2.2.4), apart from the ordering (ordering.h):
//   - the interest criterion on V-hat (camera frame) and f-hat, with hysteresis for the holder;
//   - the fallback criterion m-hat > mu_motion and f-hat > mu_face;
//   - the choice of the tracked head;
//   - the absolute pan/tilt target that centres the tracked head when project(T) deviates from
//     the image centre by more than centre_band_fraction of the image size in x or y;
//   - the compensation of T, V, V-hat when the pan/tilt turns;
//   - the horopter offset that keeps the tracked head's disparity inside the search range (2.1.3).

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "heed/tracker/camera_model.h"
#include "heed/tracker/frame.h"
#include "heed/tracker/geometry.h"
#include "heed/tracker/head_state.h"
#include "heed/tracker/output.h"
#include "heed/tracker/params.h"

namespace heed {

/// The interest criterion (seed 2.2.4): sqrt(Vhx^2 + Vhy^2) < eta_lat, |Vhz| < eta_front (or the
/// signed Vhz < eta_front when params.interest_front_abs is false), f-hat > theta_face. With
/// `relaxed` (to keep the status): eta_lat and eta_front multiplied and theta_face divided by
/// params.interest_hysteresis.
bool MeetsInterest(const HeadState& head, const TrackerParams& params, bool relaxed);

/// Whether a head that does not hold the interest status may gain it (besides the strict
/// criterion): interest_face_current, the last face try found a face; interest_face_hold, the
/// current run of faces has lasted interest_face_hold_s, or began at the head's first face try;
/// interest_stop_hold, a head whose walk stop_detector told ended interest_face_hold_s ago or
/// more. Each true when its switch is off.
bool MayGainInterest(const HeadState& head, const TrackerParams& params);

/// v within the interest criterion's velocity bounds scaled by k (1: strict;
/// params.interest_hysteresis: relaxed): |(v_x, v_y)| < k eta_lat and |v_z| < k eta_front.
bool WithinVelocityBounds(const Eigen::Vector3d& v, const TrackerParams& params, double k);

/// heed (stop_detector): a stop, the robust velocity of the head's recent positions within the
/// strict velocity bounds of the interest criterion over the last params.stop_window_s, after a
/// walk (RecentPositions::VelocitySinceOldest outside the relaxed bounds), while V-hat is outside
/// the strict bounds: V-hat re-settles to the last window's velocity (the person has stopped;
/// V-hat still remembers the walk). True when it did.
bool ResettleIfStopped(HeadState* head, const TrackerParams& params);

/// The fallback criterion (seed 2.2.4): m-hat > mu_motion and f-hat > mu_face.
bool MeetsFallback(const HeadState& head, const TrackerParams& params);

/// heed (profile_faces): `head` lies under the head of a person (another state with a face
/// within gamma_face_s), at its depth (within skin_depth_band_mm), within 1.5 head widths across
/// and more than a head height lower: on that person's body (a skin-coloured shirt, a hand), so
/// a profile face found there is not a second person.
bool UnderAPersonsHead(const HeadState& head, const std::vector<HeadState>& heads,
                       const TrackerParams& params);

struct Selection {
  std::optional<int> interested_id;
  std::optional<int> tracked_id;
  TrackReason reason = TrackReason::kNone;
};

/// Picks the interested and tracked heads among `ordered` (the kept heads in the controlling
/// order). The previous holder keeps the status while it meets the relaxed criterion; otherwise
/// the first head in the order meeting the strict criterion (and MayGainInterest) gets it. The
/// tracked head is the interested one, else the first one meeting the fallback criterion; with
/// params.follow_hold the previously tracked head (`previous_tracked_id`) first, while it meets
/// the fallback criterion.
Selection SelectHeads(const std::vector<const HeadState*>& ordered,
                      std::optional<int> previous_interested_id, const TrackerParams& params,
                      std::optional<int> previous_tracked_id = std::nullopt);

/// heed (group_view): the point to aim at to frame the group, or nullopt. The group: the head
/// states counting as people (a face within gamma_face_s) in front of the camera; with two or
/// more whose bearings (camera frame L, horizontally and vertically) span at most
/// 1 - 2 group_view_margin_fraction of the field of view, the point at the middle of those
/// bearings at their mean depth, so all of them lie inside the view with that margin.
std::optional<Eigen::Vector3d> GroupAimPoint(const std::vector<HeadState>& heads,
                                             const CameraModel& camera,
                                             const TrackerParams& params);

/// Where the pan/tilt rule looks at the tracked head: T, or with params.centre_lead the position
/// it will have in centre_lead_s, T + centre_lead_s V-hat (|V-hat| bounded by
/// max_head_speed_mm_s), when V-hat exceeds eta_lat (a head standing still is aimed at as it is).
/// `lead_s` (negative: params.centre_lead_s) replaces centre_lead_s (centre_lead_adapt).
Eigen::Vector3d AimPoint(const HeadState& head, const TrackerParams& params, double lead_s = -1);

/// heed (centre_lead_adapt): the lead for the tracked head after this frame, from `lead_s`, the
/// lead used so far for it. centre_lead_s when the switch (or centre_lead) is off or the head
/// stands still (|V-hat| within eta_lat, as AimPoint); unchanged while `unit_moving` is false or
/// the head's angular speed across the view, omega = |(V-hat x, V-hat y)| / T z, is under
/// centre_lead_adapt_min_rad_s; otherwise lead_s + centre_lead_gain d / omega within
/// [0, centre_lead_s], d the head's offset from the image centre along (V-hat x, V-hat y) in
/// radians (> 0: the unit lags the head).
double AdaptLead(double lead_s, const HeadState& head, const CameraModel& camera,
                 const TrackerParams& params, bool unit_moving);

/// Absolute pan/tilt angles that put p_LoH_L (camera frame at the current angles) on the optical
/// axis, accounting for the camera's offset from the axes (fixed-point iteration on X_PL).
PanTiltCommand CentreTarget(const RigGeometry& rig, const PanTiltState& current,
                            const Eigen::Vector3d& p_LoH_L_mm);

/// The seed's command rule: move (to CentreTarget) only when project(T) deviates from the image
/// centre by more than params.centre_band_fraction of the width in u or of the height in v.
PanTiltCommand PanTiltCommandFor(const CameraModel& camera, const RigGeometry& rig,
                                 const TrackerParams& params, const PanTiltState& current,
                                 const Eigen::Vector3d& p_LoH_L_mm);

/// The pose change of the camera between two pan/tilt readings: X_L1L0 = X_PL(new)^-1 X_PL(old),
/// mapping points of the old camera frame into the new one.
Eigen::Isometry3d CameraMotion(const RigGeometry& rig, const PanTiltState& old_pt,
                               const PanTiltState& new_pt);

/// Applies a camera motion to a head state: T transformed, V and V-hat rotated only (seed 2.2.4).
void CompensateHead(const Eigen::Isometry3d& X_L1L0, HeadState* head);

/// The horopter offset for the next frame (2.1.3). `target_disparity_px` is the disparity of the
/// head the offset follows (nullopt: none), `other_disparities_px` those of the other heads.
/// With a target, the result keeps it inside [offset + margin, offset + disparities - margin]
/// (clamped at offset >= 0) and, among such offsets, covers the most other heads inside
/// [offset, offset + disparities), ties going to the offset nearest to `current_offset`.
/// Without a target: params.horopter_default_offset_px.
int ChooseHoropterOffset(std::optional<double> target_disparity_px,
                         const std::vector<double>& other_disparities_px, int current_offset,
                         int disparities, const TrackerParams& params);

}  // namespace heed
