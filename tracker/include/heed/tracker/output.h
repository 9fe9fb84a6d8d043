#pragma once
// What the tracker reports after each step (issue: outputs per frame). Plain data, so io/ can
// serialise it and scoring/ can read it without knowing the tracker's internals.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace heed {

/// The absolute pan/tilt target the controlling process asks for (seed 2.2.4).
struct PanTiltCommand {
  bool move = false;  ///< false: leave the pan/tilt where it is
  double pan_rad = 0.0;
  double tilt_rad = 0.0;
};

/// Why a head is being tracked (seed 2.2.4).
enum class TrackReason {
  kNone,        ///< nobody is tracked
  kInterested,  ///< the head holds the "interested" status
  kFallback,    ///< nobody is interested; the head meets m-hat > mu_motion and f-hat > mu_face
  kGroup,       ///< heed (group_view): nobody is interested; the unit frames a group, no one head
};
const char* ToString(TrackReason reason);

/// A snapshot of one head state (seed 2.2.1) after a step.
struct HeadReport {
  int id = 0;
  Eigen::Vector3d p_LoH_L_mm = Eigen::Vector3d::Zero();  ///< T, in the left camera frame
  Eigen::Vector3d p_PoH_P_mm = Eigen::Vector3d::Zero();  ///< T, in the pan/tilt base frame
  double height_above_floor_mm = 0.0;
  Eigen::Vector3d v_L_mm_s = Eigen::Vector3d::Zero();      ///< V, camera frame
  Eigen::Vector3d v_hat_L_mm_s = Eigen::Vector3d::Zero();  ///< V-hat, camera frame
  /// heed (interest_fit_velocity): T's slope over the last interest_fit_window_s, camera
  /// frame, which the interest rule reads beside V-hat (nullopt: not measured; not written to
  /// the outputs).
  std::optional<Eigen::Vector3d> v_fit_L_mm_s;
  /// heed (interest_fit_front): that slope's depth component, where the interest rule reads it
  /// (nullopt: not measured, or the newest depth a step; not written to the outputs).
  std::optional<double> v_fit_front_L_mm_s;
  double f_hat = 0.0;  ///< average face detection rate
  double m_hat = 0.0;  ///< average motion detection rate
  double age_s = 0.0;
  double since_face_s = 0.0;  ///< Delta_face
  /// heed (body_silhouette): seconds since the head was last shown to be a person's head: a
  /// face (Delta_face) or its shape in depth, a head standing free above a body (params.h).
  /// Meaningful only with person_told (false: the tracker does not tell, body_silhouette off;
  /// Delta_face alone then).
  double since_person_s = 0.0;
  bool person_told = false;
  std::optional<double> SincePerson() const {
    return person_told ? std::optional<double>(since_person_s) : std::nullopt;
  }
  double since_motion_s = 0.0;    ///< Delta_motion
  double since_face_try_s = 0.0;  ///< Delta_faceTry
  double invisible_s = 0.0;       ///< Delta_inv
  cv::Rect face_rect_px;          ///< faceRect(T) in the left image (the head box)
  cv::Rect search_rect_px;        ///< S_rect used by this step's update
  bool updated = false;           ///< this step's update succeeded
  bool face_tried = false;        ///< face detection was tried this step
  bool face_found = false;        ///< ... and found a face
  /// heed (busy_motion): the person is busy (hands at work below the head, something held
  /// before the face): the head neither gains nor keeps the interest status. Always false with
  /// busy_motion off.
  bool busy = false;
};

/// Everything the tracker decided in one step.
struct TrackerOutput {
  double timestamp_s = 0.0;
  std::vector<HeadReport> heads;     ///< kept head states, in the controlling order
  std::optional<int> interested_id;  ///< the head judged interested in the robot, if any
  std::optional<int> tracked_id;     ///< the head the pan/tilt follows, if any
  TrackReason tracked_reason = TrackReason::kNone;
  PanTiltCommand command;
  int horopter_offset_px = 0;      ///< the stereo matcher's minimum disparity (2.1.3)
  double explored_depth_mm = 0.0;  ///< the depth the exploration process scanned (2.2.3)
  int new_heads = 0;               ///< head states created this step
  int removed_heads = 0;           ///< head states removed this step
};

}  // namespace heed
